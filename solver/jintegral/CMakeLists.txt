# The dynamic J-integral: particle fields, crack-tip tracking, contours and K_I, K_II.
target_sources(perisif_core PRIVATE fields.cpp tip.cpp contour.cpp)

# The imposed fields come from the reference solutions (reference/analytical).
perisif_add_test(NAME test_jintegral LABELS unit SOURCES tests/test_jintegral.cpp LIBS perisif_core perisif_analytical)
