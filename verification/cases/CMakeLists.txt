# The verification cases, the studies and the campaign runner (linked into the perisif program).
add_library(perisif_verification STATIC
  check.cpp campaign.cpp case_support.cpp registry.cpp plate_tension.cpp
  edge_crack.cpp kalthoff_winkler.cpp pressurized_crack.cpp centre_crack.cpp
  ${CMAKE_SOURCE_DIR}/verification/studies/study_support.cpp
  ${CMAKE_SOURCE_DIR}/verification/studies/time_step.cpp
  ${CMAKE_SOURCE_DIR}/verification/studies/horizon.cpp
  ${CMAKE_SOURCE_DIR}/verification/studies/contour_size.cpp
  ${CMAKE_SOURCE_DIR}/verification/studies/rate_branching.cpp
  ${CMAKE_SOURCE_DIR}/verification/studies/fem_discretisation.cpp
  ${CMAKE_SOURCE_DIR}/verification/studies/critical_stretch.cpp
  ${CMAKE_SOURCE_DIR}/verification/studies/surface_treatment.cpp
  ${CMAKE_SOURCE_DIR}/verification/studies/tip_weakening.cpp
  ${CMAKE_SOURCE_DIR}/verification/studies/stiff_material.cpp
  ${CMAKE_SOURCE_DIR}/verification/studies/pressurized_k_convergence.cpp
  ${CMAKE_SOURCE_DIR}/verification/studies/absorbing_box.cpp
  ${CMAKE_SOURCE_DIR}/verification/studies/dimension_study.cpp
  ${CMAKE_SOURCE_DIR}/verification/studies/model_equivalence.cpp)
target_include_directories(perisif_verification PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(perisif_verification PUBLIC perisif_core perisif_analytical)
if(TARGET perisif_fem_edge_crack)
  target_compile_definitions(perisif_verification PRIVATE
    PERISIF_FEM_EDGE_CRACK="$<TARGET_FILE:perisif_fem_edge_crack>"
    PERISIF_FEM_KALTHOFF="$<TARGET_FILE:perisif_fem_kalthoff>"
    PERISIF_FEM_PRESSURIZED="$<TARGET_FILE:perisif_fem_pressurized>"
    PERISIF_FEM_PRESSURIZED_RAMPS="$<TARGET_FILE:perisif_fem_pressurized_ramps>")
  add_dependencies(perisif_verification perisif_fem_edge_crack perisif_fem_kalthoff
                   perisif_fem_pressurized perisif_fem_pressurized_ramps)
endif()
