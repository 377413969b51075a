// perisif_bench's main: Google Benchmark's own flags, plus
//   --scaling   also register the size-scaling benchmarks (1e4…4e6 particles; a few minutes)
// The commit, build type, OpenMP threads and the load average at the start are written into the
// benchmark context (the JSON output's "context"), so every baseline says where it came from.
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <omp.h>

#include "bench_registry.hpp"
#include "bench_support.hpp"
#include "perisif/build_info.hpp"

int main(int argc, char** argv) {
    bool scaling = false;
    std::vector<char*> args;
    for (int i = 0; i < argc; ++i) {
        if (std::strcmp(argv[i], "--scaling") == 0)
            scaling = true;
        else
            args.push_back(argv[i]);
    }
    int n = int(args.size());
    perisif::bench::register_default_benchmarks();
#ifdef PERISIF_BENCH_JINTEGRAL
    perisif::bench::register_jintegral_benchmarks();
#endif
    if (scaling) perisif::bench::register_scaling_benchmarks();

    benchmark::AddCustomContext("perisif_commit", perisif::build_info::git_commit);
    benchmark::AddCustomContext("perisif_build_type", perisif::build_info::build_type);
    benchmark::AddCustomContext("perisif_compiler", perisif::build_info::compiler);
    benchmark::AddCustomContext("omp_max_threads_default", std::to_string(omp_get_max_threads()));
    benchmark::AddCustomContext("load_average_at_start", perisif::bench::load_average());
    // On a busy machine libgomp's default spin-waiting at barriers makes 2-thread runs collapse
    // (README); OMP_WAIT_POLICY=passive avoids that. Recorded so that runs can be compared.
    const char* wait = std::getenv("OMP_WAIT_POLICY");
    benchmark::AddCustomContext("OMP_WAIT_POLICY", wait ? wait : "(unset: libgomp default)");
#ifdef PERISIF_BENCH_JINTEGRAL
    benchmark::AddCustomContext("jintegral_benchmark", "included");
#else
    benchmark::AddCustomContext("jintegral_benchmark", "not built (PERISIF_BENCH_JINTEGRAL=OFF)");
#endif
    benchmark::Initialize(&n, args.data());
    if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    std::fprintf(stderr, "load average at the end: %s\n", perisif::bench::load_average().c_str());
    return 0;
}
