# perisif_io: result files (VTK frames, HDF5 histories/checkpoints, JSON, run directories).
# Self-contained (no other project headers) so it builds and tests while other modules do not.
#
# perisif_io_json: the part without HDF5 or VTK (atomic files, result.json and its provenance,
# run directories), so that the deal.II references, which load deal.II's own HDF5 build, share
# the run-directory convention without linking a second HDF5.
add_library(perisif_io_json STATIC
  atomic_file.cpp
  json_result.cpp
  run_dir.cpp)
target_include_directories(perisif_io_json PUBLIC ${CMAKE_SOURCE_DIR}/solver)
target_link_libraries(perisif_io_json PUBLIC nlohmann_json::nlohmann_json fmt::fmt)

add_library(perisif_io STATIC
  checkpoint.cpp
  h5_file.cpp
  history.cpp
  particle_frames.cpp
  vtk_fields.cpp)
target_include_directories(perisif_io PUBLIC ${CMAKE_SOURCE_DIR}/solver)
target_link_libraries(perisif_io PUBLIC perisif_io_json hdf5::hdf5 ${VTK_LIBRARIES}
                      nlohmann_json::nlohmann_json fmt::fmt)

target_link_libraries(perisif_core PUBLIC perisif_io)

perisif_add_test(NAME test_io LABELS unit SOURCES tests/test_io.cpp LIBS perisif_io)
