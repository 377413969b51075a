# Benchmarks (benchmarks/README.md). Measurements only, except the scalar reference check, which
# also runs as two `unit` tests (a small 2D and a small 3D slab).
#   perisif_bench             Google Benchmark suite (kernel, passes, Verlet, FIRE, J, set-up;
#                             --scaling adds the 1e4…4e6-particle runs)
#   perisif_bench_memory      peak RSS per particle, one process per size
#   perisif_reference_check   perisif's kinetic energy against a plain scalar LPS
option(PERISIF_BENCH_JINTEGRAL "Include the J-integral evaluation in perisif_bench" ON)

add_executable(perisif_bench bench_main.cpp bench_kernel.cpp alloc_counter.cpp)
if(PERISIF_BENCH_JINTEGRAL)
  target_sources(perisif_bench PRIVATE bench_jintegral.cpp)
  target_compile_definitions(perisif_bench PRIVATE PERISIF_BENCH_JINTEGRAL=1)
endif()
target_link_libraries(perisif_bench PRIVATE perisif_core benchmark::benchmark)

add_executable(perisif_bench_memory bench_memory.cpp)
target_link_libraries(perisif_bench_memory PRIVATE perisif_core)

add_executable(perisif_reference_check reference_lps.cpp)
target_link_libraries(perisif_reference_check PRIVATE perisif_core)

foreach(t perisif_bench perisif_bench_memory perisif_reference_check)
  target_compile_definitions(${t} PRIVATE PERISIF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()

# perisif's kinetic energy against the plain scalar LPS to 1e-9: the LAMMPS example's scenes, cut
# down so that the serial reference takes about a second.
add_test(NAME lps.reference_check_2d
         COMMAND perisif_reference_check ${CMAKE_SOURCE_DIR}/verification/scenes/lammps_peri_example_2d.toml
                 --steps 100 --threads 2)
add_test(NAME lps.reference_check_3d
         COMMAND perisif_reference_check ${CMAKE_SOURCE_DIR}/verification/scenes/lammps_peri_example.toml
                 --set "geometry.size=[0.04, 0.04, 0.007]" --steps 30 --threads 2)
set_tests_properties(lps.reference_check_2d lps.reference_check_3d PROPERTIES LABELS unit TIMEOUT 300)
