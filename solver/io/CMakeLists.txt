# perisif_io: result files (VTK frames, HDF5 histories/checkpoints, JSON, run directories).
# Self-contained (no other project headers) so it builds and tests while other modules do not.
add_library(perisif_io STATIC
  atomic_file.cpp
  h5_file.cpp
  history.cpp
  json_result.cpp
  particle_frames.cpp
  run_dir.cpp
  vtk_fields.cpp)
target_include_directories(perisif_io PUBLIC ${CMAKE_SOURCE_DIR}/solver)
target_link_libraries(perisif_io PUBLIC hdf5::hdf5 ${VTK_LIBRARIES} nlohmann_json::nlohmann_json
                      fmt::fmt)

target_link_libraries(perisif_core PUBLIC perisif_io)

perisif_add_test(NAME test_io LABELS unit SOURCES tests/test_io.cpp LIBS perisif_io)
