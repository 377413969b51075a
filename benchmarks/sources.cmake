# Benchmarks (benchmarks/README.md). Measurements only: nothing here is a ctest test.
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
