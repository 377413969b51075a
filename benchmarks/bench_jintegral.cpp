// One J-integral evaluation (tip tracking, particle fields in the window around the tip, the
// three contours of the edge-crack scene: 2r = 20, 40, 60 mm) on a loaded edge-crack plate
// (200 × 200, m = 3, σ = 1 MPa, 200 FIRE iterations from rest). Built only when the J module
// (solver/jintegral) compiles and links: CMake option PERISIF_BENCH_JINTEGRAL.
#include <chrono>
#include <string>

#include <benchmark/benchmark.h>
#include <omp.h>

#include "bench_registry.hpp"
#include "bench_support.hpp"
#include "integrate/integrate.hpp"
#include "jintegral/jintegral.hpp"
#include "loads/loads.hpp"
#include "lps/kernel.hpp"
#include "lps/model.hpp"

namespace perisif::bench {
namespace {

void BM_JEvaluation(benchmark::State& st) {
    omp_set_num_threads(int(st.range(0)));
    const Scene scene =
        load_scene(std::string(PERISIF_SOURCE_DIR) + "/verification/scenes/edge_crack.toml");
    Model m = build_model(scene);
    const LoadSet loads = bind_loads(m, scene);
    loads.body_force(m, 0.0, 1.0);
    FireSettings fs;
    fs.dt = 1e-8;
    fs.max_iterations = 200;
    fire_minimize(m, loads, fs);
    lps::evaluate(m);
    jint::Evaluator ev(m, scene);
    std::size_t contours = ev.evaluate(m, m.time).contours.size(); // warm-up
    const Meter meter;
    for (auto _ : st) {
        const jint::Evaluation e = ev.evaluate(m, m.time);
        contours = e.contours.size();
        benchmark::DoNotOptimize(e.contours.data());
    }
    const double iters = double(st.iterations());
    using C = benchmark::Counter;
    st.counters["evaluations_per_s"] = C(iters, C::kIsRate);
    // The particle-steps of the whole plate that one evaluation costs as much as: compare with
    // BM_Evaluate2D's particle_steps_per_s to get "J costs x force evaluations".
    st.counters["contours"] = double(contours);
    st.counters["particles"] = double(m.size());
    st.counters["threads"] = omp_get_max_threads();
    st.counters["allocs_per_iter"] = double(meter.allocations()) / iters;
    st.counters["cpu_share"] = meter.cpu_share(omp_get_max_threads());
    st.SetLabel(fmt::format("edge_crack N={} contours={} threads={}", m.size(), contours,
                            omp_get_max_threads()));
}

/// What one J-integral evaluation costs against one force evaluation of the whole body, on the
/// edge-crack plate at 300 × 300 particles (dx = 200 mm / 300, the three contours). Each
/// iteration times one force evaluation and one J evaluation back to back, so that both see
/// the same machine load; the counter j_over_force is the ratio of their summed times.
/// inertia:0 is the scene's own J (quasi-static: the static J, fields on the contour lines
/// only); inertia:1 adds the kinetic and area terms, as a dynamic scene's evaluation does
/// (fields over the whole window).
void BM_JCostRatio(benchmark::State& st) {
    omp_set_num_threads(int(st.range(0)));
    const Scene scene =
        load_scene(std::string(PERISIF_SOURCE_DIR) + "/verification/scenes/edge_crack.toml",
                   {{"discretization.dx", fmt::format("{:.17g}", 0.2 / 300)}});
    Model m = build_model(scene);
    const LoadSet loads = bind_loads(m, scene);
    loads.body_force(m, 0.0, 1.0);
    FireSettings fs;
    fs.dt = 1e-8;
    fs.max_iterations = 200;
    fire_minimize(m, loads, fs);
    jint::Evaluator ev(m, scene);
    ev.contour_options().inertia = st.range(1) != 0;
    ev.evaluate(m, m.time); // warm-up
    double t_force = 0, t_j = 0;
    using clock = std::chrono::steady_clock;
    for (auto _ : st) {
        const auto a = clock::now();
        lps::evaluate(m);
        const auto b = clock::now();
        const jint::Evaluation e = ev.evaluate(m, m.time);
        const auto c = clock::now();
        benchmark::DoNotOptimize(e.contours.data());
        t_force += std::chrono::duration<double>(b - a).count();
        t_j += std::chrono::duration<double>(c - b).count();
    }
    const double iters = double(st.iterations());
    st.counters["force_ms"] = 1e3 * t_force / iters;
    st.counters["j_ms"] = 1e3 * t_j / iters;
    st.counters["j_over_force"] = t_j / t_force;
    st.counters["particles"] = double(m.size());
    st.counters["threads"] = omp_get_max_threads();
    st.counters["inertia"] = double(st.range(1));
    st.SetLabel(fmt::format("edge_crack 300x300 N={} threads={} {}", m.size(),
                            omp_get_max_threads(), st.range(1) ? "dynamic J" : "static J"));
}

} // namespace

void register_jintegral_benchmarks() {
    benchmark::RegisterBenchmark("BM_JCostRatio/edge_crack_300x300", BM_JCostRatio)
        ->ArgNames({"threads", "inertia"})
        ->ArgsProduct({{1, 2}, {0, 1}})
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("BM_JEvaluation/edge_crack", BM_JEvaluation)
        ->ArgNames({"threads"})
        ->Arg(1)
        ->Arg(2)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
}

} // namespace perisif::bench
