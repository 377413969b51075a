# Solver tests: the test tree mirrors the modules (scene, lps, integrate, fracture, loads, run).
perisif_add_test(NAME test_scene LABELS unit SOURCES test_scene.cpp LIBS perisif_scene)
perisif_add_test(NAME test_lps LABELS unit SOURCES test_lps.cpp LIBS perisif_core)
perisif_add_test(NAME test_dynamics LABELS unit SOURCES test_dynamics.cpp LIBS perisif_core)
perisif_add_test(NAME test_fracture LABELS unit SOURCES test_fracture.cpp LIBS perisif_core)
perisif_add_test(NAME test_run LABELS unit SOURCES test_run.cpp LIBS perisif_core)
perisif_add_test(NAME test_post LABELS unit SOURCES test_post.cpp LIBS perisif_core)
