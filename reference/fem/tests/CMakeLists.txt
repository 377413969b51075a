# Tests of the deal.II references. Labels: unit (seconds), verification (coarse meshes, the CI
# level, well under a minute together), campaign (the converged studies; their runs are cached by
# scene hash under ${CMAKE_BINARY_DIR}/fem-cache so that a rerun does not recompute).
set(fem_programs PERISIF_FEM_EDGE_CRACK="$<TARGET_FILE:perisif_fem_edge_crack>"
                 PERISIF_FEM_KALTHOFF="$<TARGET_FILE:perisif_fem_kalthoff>"
                 PERISIF_FEM_PRESSURIZED="$<TARGET_FILE:perisif_fem_pressurized>"
                 PERISIF_FEM_PRESSURIZED_RAMPS="$<TARGET_FILE:perisif_fem_pressurized_ramps>")
set(fem_program_targets perisif_fem_edge_crack perisif_fem_kalthoff perisif_fem_pressurized
                        perisif_fem_pressurized_ramps)

perisif_add_test(NAME test_fem_unit LABELS unit
                 SOURCES test_williams.cpp test_lefm.cpp test_fem_scene.cpp test_fem_program.cpp
                         test_pressurized.cpp
                 LIBS perisif_fem)
target_compile_definitions(test_fem_unit PRIVATE ${fem_programs})
add_dependencies(test_fem_unit ${fem_program_targets})

perisif_add_test(NAME test_fem_verification LABELS verification
                 SOURCES test_edge_crack.cpp test_kalthoff.cpp test_kalthoff_impact.cpp
                         test_pressurized_box.cpp
                 LIBS perisif_fem TIMEOUT 300)

perisif_add_test(NAME test_fem_campaign LABELS campaign SOURCES test_fem_campaign.cpp
                 LIBS perisif_fem TIMEOUT 7200)
target_compile_definitions(test_fem_campaign PRIVATE ${fem_programs})
add_dependencies(test_fem_campaign ${fem_program_targets})
