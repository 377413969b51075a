# The verification cases and the campaign runner (linked into the perisif program).
add_library(perisif_verification STATIC cases.cpp campaign.cpp case_support.cpp plate_tension.cpp
  ${CMAKE_SOURCE_DIR}/verification/studies/stability.cpp
  ${CMAKE_SOURCE_DIR}/verification/studies/pressurized_studies.cpp
  ${CMAKE_SOURCE_DIR}/verification/studies/dimension_study.cpp)
target_include_directories(perisif_verification PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(perisif_verification PUBLIC perisif_core perisif_analytical)
if(TARGET perisif_fem_edge_crack)
  target_compile_definitions(perisif_verification PRIVATE
    PERISIF_FEM_EDGE_CRACK="$<TARGET_FILE:perisif_fem_edge_crack>"
    PERISIF_FEM_KALTHOFF="$<TARGET_FILE:perisif_fem_kalthoff>")
  add_dependencies(perisif_verification perisif_fem_edge_crack perisif_fem_kalthoff)
endif()
