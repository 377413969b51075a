# The ranks of a run (comm: MPI when started by a launcher, else one rank) and the lattice cut
# into slabs along y with its halo exchange (decomposition). MPI is optional: without Open MPI's
# development files the program runs on one rank as before.
target_sources(perisif_core PRIVATE comm.cpp decomposition.cpp)
find_package(MPI COMPONENTS CXX)
set(PERISIF_WITH_MPI ${MPI_CXX_FOUND} CACHE INTERNAL "perisif runs on several MPI ranks")
if(MPI_CXX_FOUND)
  target_link_libraries(perisif_core PUBLIC MPI::MPI_CXX)
  set_source_files_properties(comm.cpp TARGET_DIRECTORY perisif_core
                              PROPERTIES COMPILE_DEFINITIONS PERISIF_WITH_MPI=1)
  message(STATUS "perisif: MPI ${MPI_CXX_VERSION} (${MPIEXEC_EXECUTABLE}): runs on several ranks")
else()
  message(STATUS "perisif: no MPI found: runs on one rank")
endif()

# The same answers on 1, 2 and 3 ranks (2D and 3D, fracture and J on), restarts across rank
# counts, and the failures on several ranks (solver/parallel/tests/check_ranks.py).
find_program(PERISIF_MPIRUN mpirun)
if(MPI_CXX_FOUND AND PERISIF_MPIRUN)
  add_test(NAME parallel.ranks_2d
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_ranks.py
                   $<TARGET_FILE:perisif> ${CMAKE_BINARY_DIR}/test-parallel/ranks_2d
                   --dim 2 --ranks 2 3 --restart --failures
                   --compare-fields $<TARGET_FILE:perisif_compare_fields>)
  add_test(NAME parallel.ranks_3d
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_ranks.py
                   $<TARGET_FILE:perisif> ${CMAKE_BINARY_DIR}/test-parallel/ranks_3d
                   --dim 3 --ranks 2 3 --restart
                   --compare-fields $<TARGET_FILE:perisif_compare_fields>)
  # The position-aware dilatation and deviatoric part: their tensors and θ cross the cuts too.
  add_test(NAME parallel.ranks_2d_position_aware
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_ranks.py
                   $<TARGET_FILE:perisif> ${CMAKE_BINARY_DIR}/test-parallel/ranks_2d_pa
                   --dim 2 --ranks 3 --set material.dilatation=position_aware
                   --set material.deviatoric=position_aware)
  set_tests_properties(parallel.ranks_2d parallel.ranks_3d parallel.ranks_2d_position_aware
                       PROPERTIES LABELS unit TIMEOUT 300 PROCESSORS 2)
endif()
