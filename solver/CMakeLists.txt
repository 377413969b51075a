# perisif_scene: the scene format alone (also used by the deal.II programs, which must not pull in
# the solver). perisif_core: the peridynamic solver and its post-processing. perisif: the program.
add_library(perisif_scene STATIC scene/scene.cpp)
# Every program links perisif_scene: build_info.hpp is written before any of them compiles.
add_dependencies(perisif_scene perisif_build_info)
target_include_directories(perisif_scene PUBLIC ${CMAKE_SOURCE_DIR}/solver ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(perisif_scene PUBLIC perisif_mechanics PkgConfig::TOMLPP fmt::fmt)

add_library(perisif_core STATIC)
target_include_directories(perisif_core PUBLIC ${CMAKE_SOURCE_DIR}/solver ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(perisif_core PUBLIC perisif_scene perisif_mechanics OpenMP::OpenMP_CXX
                      Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt
                      hdf5::hdf5 ${VTK_LIBRARIES})

# Each module lists its own sources and tests.
foreach(module lattice lps fracture loads integrate jintegral io parallel simulation app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
add_subdirectory(tests)
