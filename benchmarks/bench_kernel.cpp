// perisif_bench: throughput of the LPS hot loops and of the set-up steps (benchmarks/README.md).
// Every benchmark reports
//   particle_steps_per_s  particles × force evaluations per second of wall time,
//   bond_updates_per_s    intact bonds (each pair counted twice, as result.json counts them)
//                         × force evaluations (or × passes) per second,
//   s_per_particle_step   the inverse of the first (the cost whose size dependence is checked),
//   threads               omp_get_max_threads() during the run,
//   allocs_per_iter       global operator new calls per iteration (0 for the kernel and Verlet).
// Models are built once per argument set and kept (one slot) so that Google Benchmark's repeated
// calls of a benchmark function time the loop, not the set-up.
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <omp.h>

#include "bench_support.hpp"
#include "fracture/fracture.hpp"
#include "integrate/integrate.hpp"
#include "loads/loads.hpp"
#include "lps/kernel.hpp"
#include "lps/model.hpp"
#include "scene/scene.hpp"

#include "bench_registry.hpp"

namespace perisif::bench {
namespace {

/// A scene with its model and bound loads, kept between the calls of one benchmark.
struct Case {
    Scene scene;
    Model model;
    LoadSet loads;
};

/// One slot: the benchmarks of one argument set run one after another, so a single cached case
/// avoids rebuilding multi-million-particle models without holding all of them at once.
Case& cached_case(const std::string& key, const std::function<Scene()>& make_scene) {
    static std::string slot_key;
    static std::unique_ptr<Case> slot;
    if (!slot || slot_key != key) {
        slot.reset(); // free the previous model before building the next one
        auto c = std::make_unique<Case>();
        c->scene = make_scene();
        c->model = build_model(c->scene);
        c->loads = bind_loads(c->model, c->scene);
        slot = std::move(c);
        slot_key = key;
    }
    return *slot;
}

/// A smooth displacement of 1 µm amplitude, so that every bond is stretched and the force
/// evaluation works on representative numbers (the cost does not depend on them: no branches).
void perturb(Model& m) {
    const double L = m.lat.nx * m.lat.dx;
    for (std::size_t i = 0; i < m.size(); ++i) {
        const auto x = m.lat.position(i);
        m.u[0][i] = 1e-6 * std::sin(2 * std::numbers::pi * x[0] / L + 0.3 * x[1] / L);
        m.u[1][i] = 1e-6 * std::cos(2 * std::numbers::pi * x[1] / L);
        m.u[2][i] = m.dim() == 3 ? 1e-7 * std::sin(x[2] / m.lat.dx) : 0.0;
    }
}

Scene block(int dim, int side, double m, bool linear = false) {
    return parse_scene(impact_block(dim, side, side, dim == 3 ? 7 : 1, m,
                                    linear ? "kinematics = \"linear\"" : ""),
                       "bench_block.toml");
}

/// The counters every benchmark reports (see the header comment). `evals` = force evaluations
/// (or passes) per iteration.
void report(benchmark::State& st, const Model& m, double evals, const Meter& meter,
            const std::string& what) {
    const std::uint64_t allocs = meter.allocations();
    st.counters["cpu_share"] = meter.cpu_share(omp_get_max_threads());
    const double iters = double(st.iterations());
    const double N = double(m.size()), bonds = double(m.bond_count());
    using C = benchmark::Counter;
    st.counters["particle_steps_per_s"] = C(N * evals * iters, C::kIsRate);
    st.counters["bond_updates_per_s"] = C(bonds * evals * iters, C::kIsRate);
    st.counters["s_per_particle_step"] = C(N * evals * iters, C::kIsRate | C::kInvert);
    st.counters["threads"] = omp_get_max_threads();
    st.counters["particles"] = N;
    st.counters["bonds_per_particle"] = bonds / N;
    st.counters["allocs_per_iter"] = iters > 0 ? double(allocs) / iters : 0.0;
    st.SetLabel(fmt::format("{}D {}x{}x{} N={} {} ({}) threads={}", m.dim(), m.lat.nx, m.lat.ny,
                            m.lat.nz, m.size(), what, lps::kernel_path(m), omp_get_max_threads()));
}

// --- the force evaluation and its passes -------------------------------------------------------

enum class Pass { Both, Dilatation, Force };

void BM_Kernel(benchmark::State& st, int dim, double mh, Pass pass, bool linear = false) {
    const int side = int(st.range(0));
    omp_set_num_threads(int(st.range(1)));
    Case& c = cached_case(fmt::format("block {} {} {} {}", dim, side, mh, linear),
                          [&] { return block(dim, side, mh, linear); });
    Model& m = c.model;
    perturb(m);
    lps::evaluate(m); // warm-up: OpenMP team, first touch, θ for the force-only pass
    const Meter meter;
    for (auto _ : st) {
        switch (pass) {
        case Pass::Both:
            lps::evaluate(m);
            break;
        case Pass::Dilatation:
            lps::bonds_and_dilatation(m);
            break;
        case Pass::Force:
            lps::internal_force(m);
            break;
        }
        benchmark::ClobberMemory();
    }
    report(st, m, 1.0, meter,
           std::string(pass == Pass::Both         ? "evaluate"
                       : pass == Pass::Dilatation ? "dilatation"
                                                  : "force") +
               (linear ? " linear kinematics" : ""));
}

// --- the machine's peak -------------------------------------------------------------------------

/// Double-precision fused multiply–add throughput: 16 independent chains of the widest vector
/// the compiler targets (GCC vector extension of 64 bytes: AVX-512 where -march allows it,
/// otherwise pairs of AVX2 or SSE2 operations), 2 flops per lane. The kernel figures' "fraction
/// of peak" divides by this (per thread; 2 threads run two copies).
void BM_PeakFma(benchmark::State& st) {
    using v8 = double __attribute__((vector_size(64)));
    const int threads = int(st.range(0));
    omp_set_num_threads(threads);
    constexpr long kIters = 1 << 22;
    constexpr int kChains = 16;
    double flops = 0;
    const Meter meter;
    for (auto _ : st) {
#pragma omp parallel reduction(+ : flops)
        {
            v8 acc[kChains], a, b;
            for (int l = 0; l < 8; ++l) {
                a[l] = 0.999999 + 1e-9 * l;
                b[l] = 1e-7;
            }
            for (int c = 0; c < kChains; ++c)
                acc[c] = a + c;
            for (long i = 0; i < kIters; ++i)
                for (int c = 0; c < kChains; ++c)
                    acc[c] = acc[c] * a + b; // contracted to one FMA (-ffp-contract=fast)
            double sum = 0;
            for (int c = 0; c < kChains; ++c)
                for (int l = 0; l < 8; ++l)
                    sum += acc[c][l];
            benchmark::DoNotOptimize(sum);
            flops += 2.0 * 8 * kChains * double(kIters);
        }
    }
    using C = benchmark::Counter;
    st.counters["flops_per_s"] = C(flops, C::kIsRate);
    st.counters["threads"] = threads;
    st.counters["cpu_share"] = meter.cpu_share(threads);
    st.SetLabel(fmt::format("64-byte vectors, {} chains, threads={}", kChains, threads));
}

// --- one velocity-Verlet step -----------------------------------------------------------------

void run_verlet(benchmark::State& st, Case& c) {
    Model& m = c.model;
    Verlet verlet(m, c.loads, 1e-8);
    verlet.initialize();
    if (!verlet.step()) st.SkipWithError("non-finite state in the warm-up step");
    const Meter meter;
    bool finite = true;
    for (auto _ : st)
        finite = verlet.step() && finite;
    if (!finite) st.SkipWithError("non-finite state during the benchmark");
    report(st, m, 1.0, meter, "verlet step");
}

void BM_VerletStep(benchmark::State& st, int dim, double mh) {
    const int side = int(st.range(0));
    omp_set_num_threads(int(st.range(1)));
    run_verlet(st, cached_case(fmt::format("block {} {} {}", dim, side, mh),
                               [&] { return block(dim, side, mh); }));
}

/// The LAMMPS PERI example scene itself (3D 101×101×7, δ = 3.0001 mm, 122 bonds).
void BM_VerletStepLammpsScene(benchmark::State& st) {
    omp_set_num_threads(int(st.range(0)));
    run_verlet(st, cached_case("lammps_peri_example", [] {
                   return load_scene(std::string(PERISIF_SOURCE_DIR) +
                                     "/verification/scenes/lammps_peri_example.toml");
               }));
}

// --- FIRE ---------------------------------------------------------------------------------------

/// fire_minimize with a tolerance of 0 (never converged) and a fixed iteration count: one call =
/// 1 + iterations force evaluations. Reported per FIRE iteration.
void BM_Fire(benchmark::State& st) {
    const int side = int(st.range(0));
    const long its = long(st.range(1));
    omp_set_num_threads(int(st.range(2)));
    Case& c = cached_case(fmt::format("traction {}", side), [&] {
        return parse_scene(traction_block(side, side, 3), "bench_traction.toml");
    });
    Model& m = c.model;
    c.loads.body_force(m, 0.0, 1.0);
    FireSettings fs;
    fs.dt = 1e-8;
    fs.tolerance = 0;
    fs.max_iterations = its;
    fire_minimize(m, c.loads, fs); // warm-up
    const Meter meter;
    long done = 0;
    for (auto _ : st)
        done += fire_minimize(m, c.loads, fs).iterations;
    const std::uint64_t allocs = meter.allocations();
    const double evals = double(its + 1);
    report(st, m, evals, meter, fmt::format("fire_minimize x{} iterations", its));
    // Per FIRE iteration as well (the set-up evaluation of each call amortised over `its`).
    using C = benchmark::Counter;
    st.counters["fire_iterations_per_s"] = C(double(done), C::kIsRate);
    st.counters["allocs_per_fire_iteration"] = done > 0 ? double(allocs) / double(done) : 0.0;
}

// --- set-up: bond family, pre-notch -----------------------------------------------------------

Scene edge_crack() {
    return load_scene(std::string(PERISIF_SOURCE_DIR) + "/verification/scenes/edge_crack.toml");
}

/// build_model on the edge-crack scene (200 × 200, m = 3, one notch, surface correction):
/// lattice, stencil, bond states, the notch, weighted volumes and per-particle constants.
void BM_BuildModel(benchmark::State& st) {
    omp_set_num_threads(int(st.range(0)));
    const Scene scene = edge_crack();
    std::size_t N = 0;
    double bonds = 0;
    { // warm-up
        const Model m = build_model(scene);
        N = m.size();
        bonds = double(m.bond_count());
    }
    const Meter meter;
    for (auto _ : st) {
        Model m = build_model(scene);
        benchmark::DoNotOptimize(m.mvol.data());
    }
    const double iters = double(st.iterations());
    using C = benchmark::Counter;
    st.counters["particles_per_s"] = C(double(N) * iters, C::kIsRate);
    st.counters["bonds_per_s"] = C(bonds * iters, C::kIsRate);
    st.counters["threads"] = omp_get_max_threads();
    st.counters["particles"] = double(N);
    st.counters["allocs_per_iter"] = double(meter.allocations()) / iters;
    st.counters["cpu_share"] = meter.cpu_share(omp_get_max_threads());
    st.SetLabel(
        fmt::format("edge_crack N={} bonds={} threads={}", N, bonds, omp_get_max_threads()));
}

/// apply_notch alone (serial): the edge-crack notch on the model built without it; the bond
/// states are restored, untimed, before each application.
void BM_ApplyNotch(benchmark::State& st) {
    Scene scene = edge_crack();
    const Notch notch = scene.geometry.notches.at(0);
    scene.geometry.notches.clear();
    Model m = build_model(scene);
    const std::vector<uint8_t> bond0 = m.bond, exists0 = m.exists;
    const double bonds = double(m.bond_count());
    fracture::NotchStats ns;
    std::uint64_t allocs = 0;
    const Meter meter; // for cpu_share only (the untimed restores are inside its window)
    for (auto _ : st) {
        st.PauseTiming();
        std::copy(bond0.begin(), bond0.end(), m.bond.begin());
        std::copy(exists0.begin(), exists0.end(), m.exists.begin());
        const std::uint64_t a0 = allocation_count();
        st.ResumeTiming();
        ns = fracture::apply_notch(m, notch);
        allocs += allocation_count() - a0;
    }
    const double iters = double(st.iterations());
    using C = benchmark::Counter;
    st.counters["bonds_checked_per_s"] = C(bonds * iters, C::kIsRate);
    st.counters["particles"] = double(m.size());
    st.counters["bonds_cut"] = double(ns.bonds_cut);
    st.counters["deleted"] = double(ns.deleted);
    st.counters["allocs_per_iter"] = double(allocs) / iters;
    st.counters["cpu_share"] = meter.cpu_share(1);
    st.SetLabel(fmt::format("edge_crack notch N={} bonds={} (serial)", m.size(), bonds));
}

benchmark::internal::Benchmark* common(benchmark::internal::Benchmark* b) {
    return b->UseRealTime()->Unit(benchmark::kMillisecond);
}

} // namespace

void register_default_benchmarks() {
    // Force evaluation (dilatation + force): 2D m = 3, 4, 6 on 256 × 256 (65 536 particles, the
    // model well beyond the 2 MiB L2 per core), 3D m = 3 on the periodic slab 101 × 101 × 7.
    for (double mh : {3.0, 4.0, 6.0})
        common(benchmark::RegisterBenchmark(fmt::format("BM_Evaluate2D/m:{}", mh).c_str(),
                                            BM_Kernel, 2, mh, Pass::Both, false))
            ->ArgNames({"side", "threads"})
            ->Args({256, 1})
            ->Args({256, 2});
    common(benchmark::RegisterBenchmark("BM_Evaluate3D/m:3", BM_Kernel, 3, 3.0, Pass::Both, false))
        ->ArgNames({"side", "threads"})
        ->Args({101, 1})
        ->Args({101, 2});
    // The same with linear kinematics (material.kinematics = "linear").
    common(benchmark::RegisterBenchmark("BM_Evaluate2D/linear/m:3", BM_Kernel, 2, 3.0,
                                        Pass::Both, true))
        ->ArgNames({"side", "threads"})
        ->Args({256, 1})
        ->Args({256, 2});
    common(benchmark::RegisterBenchmark("BM_Evaluate3D/linear/m:3", BM_Kernel, 3, 3.0,
                                        Pass::Both, true))
        ->ArgNames({"side", "threads"})
        ->Args({101, 1})
        ->Args({101, 2});
    // The machine's double-precision FMA peak, for the kernels' fraction of it.
    common(benchmark::RegisterBenchmark("BM_PeakFma", BM_PeakFma))
        ->ArgNames({"threads"})
        ->Arg(1)
        ->Arg(2);
    // The two passes alone.
    common(benchmark::RegisterBenchmark("BM_Dilatation2D/m:3", BM_Kernel, 2, 3.0, Pass::Dilatation, false))
        ->ArgNames({"side", "threads"})
        ->Args({256, 1})
        ->Args({256, 2});
    common(benchmark::RegisterBenchmark("BM_Dilatation3D/m:3", BM_Kernel, 3, 3.0, Pass::Dilatation, false))
        ->ArgNames({"side", "threads"})
        ->Args({101, 1})
        ->Args({101, 2});
    common(benchmark::RegisterBenchmark("BM_Force2D/m:3", BM_Kernel, 2, 3.0, Pass::Force, false))
        ->ArgNames({"side", "threads"})
        ->Args({256, 1})
        ->Args({256, 2});
    common(benchmark::RegisterBenchmark("BM_Force3D/m:3", BM_Kernel, 3, 3.0, Pass::Force, false))
        ->ArgNames({"side", "threads"})
        ->Args({101, 1})
        ->Args({101, 2});
    // One full velocity-Verlet step (kicks, drift, loads, force evaluation, external work).
    common(benchmark::RegisterBenchmark("BM_VerletStep2D/m:3", BM_VerletStep, 2, 3.0))
        ->ArgNames({"side", "threads"})
        ->Args({256, 1})
        ->Args({256, 2});
    common(benchmark::RegisterBenchmark("BM_VerletStepLammpsScene", BM_VerletStepLammpsScene))
        ->ArgNames({"threads"})
        ->Arg(1)
        ->Arg(2);
    // FIRE: 10 iterations per call (11 force evaluations).
    common(benchmark::RegisterBenchmark("BM_Fire2D/m:3", BM_Fire))
        ->ArgNames({"side", "iterations", "threads"})
        ->Args({256, 10, 1})
        ->Args({256, 10, 2});
    // Set-up.
    common(benchmark::RegisterBenchmark("BM_BuildModel/edge_crack", BM_BuildModel))
        ->ArgNames({"threads"})
        ->Arg(1)
        ->Arg(2);
    common(benchmark::RegisterBenchmark("BM_ApplyNotch/edge_crack", BM_ApplyNotch));
}

void register_scaling_benchmarks() {
    // Cost per particle-step against size: 2D m = 3 from 1e4 to 4e6 particles, 3D m = 3 slab
    // (7 periodic layers) from 1e4 to 2e6, each at 1 and 2 threads.
    auto* b2 =
        common(benchmark::RegisterBenchmark("BM_Scaling2D/m:3", BM_Kernel, 2, 3.0, Pass::Both, false))
            ->ArgNames({"side", "threads"});
    for (int side : {100, 200, 400, 800, 1400, 2000})
        for (int t : {1, 2})
            b2->Args({side, t});
    auto* b3 =
        common(benchmark::RegisterBenchmark("BM_Scaling3D/m:3", BM_Kernel, 3, 3.0, Pass::Both, false))
            ->ArgNames({"side", "threads"});
    for (int side : {38, 76, 151, 302, 535})
        for (int t : {1, 2})
            b3->Args({side, t});
}

} // namespace perisif::bench
