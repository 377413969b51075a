#pragma once
// The benchmark groups of perisif_bench, registered by bench_main.cpp.
namespace perisif::bench {
void register_default_benchmarks();   ///< bench_kernel.cpp: kernel, passes, Verlet, FIRE, set-up
void register_scaling_benchmarks();   ///< bench_kernel.cpp: 1e4…4e6 particles (--scaling only)
void register_jintegral_benchmarks(); ///< bench_jintegral.cpp (when the J module is built)
} // namespace perisif::bench
