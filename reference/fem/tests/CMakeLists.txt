# Tests of the deal.II references. Labels: unit (seconds), verification (coarse meshes, the CI
# level, well under a minute together), campaign (the converged studies; their runs are cached by
# scene hash under ${CMAKE_BINARY_DIR}/fem-cache so that a rerun does not recompute).
set(fem_programs PERISIF_FEM_EDGE_CRACK="$<TARGET_FILE:perisif_fem_edge_crack>"
                 PERISIF_FEM_KALTHOFF="$<TARGET_FILE:perisif_fem_kalthoff>")

perisif_add_test(NAME test_fem_unit LABELS unit
                 SOURCES test_williams.cpp test_fem_scene.cpp test_fem_program.cpp LIBS perisif_fem)
target_compile_definitions(test_fem_unit PRIVATE ${fem_programs})
add_dependencies(test_fem_unit perisif_fem_edge_crack perisif_fem_kalthoff)

perisif_add_test(NAME test_fem_verification LABELS verification
                 SOURCES test_edge_crack.cpp test_kalthoff.cpp LIBS perisif_fem TIMEOUT 300)

perisif_add_test(NAME test_fem_campaign LABELS campaign SOURCES test_fem_campaign.cpp
                 LIBS perisif_fem TIMEOUT 3600)
target_compile_definitions(test_fem_campaign PRIVATE ${fem_programs})
add_dependencies(test_fem_campaign perisif_fem_edge_crack perisif_fem_kalthoff)
