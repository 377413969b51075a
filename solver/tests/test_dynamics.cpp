// Time integration: wave speed, energy conservation, the stable time step, 2D vs 3D slab, FIRE.
#include <cmath>

#include <gtest/gtest.h>
#include <omp.h>

#include "integrate/integrate.hpp"
#include "loads/loads.hpp"
#include "lps/kernel.hpp"
#include "test_support.hpp"
#include "wave_support.hpp"

namespace perisif {
namespace {

/// Deterministic noise so that every mode (the highest included) is excited.
void perturb(Model& m, double amplitude, uint64_t seed) {
    for (std::size_t i = 0; i < m.size(); ++i)
        for (int d = 0; d < m.dim(); ++d) {
            seed = seed * 6364136223846793005ull + 1442695040888963407ull;
            m.u[d][i] = amplitude * (double(seed >> 11) / double(1ull << 53) - 0.5);
        }
}

TEST(Dynamics, PWaveSpeedPlaneStrain2D) {
    double c_d;
    const double c = test::wave_speed(2, c_d);
    // c_d within 2 % at m = 3 (c_d = 5654.3 m/s for this steel, docs/theory.md §6).
    EXPECT_NEAR(c_d, 5654.3, 0.1);
    EXPECT_NEAR(c / c_d, 1.0, 0.02) << "measured " << c << " m/s";
    std::printf("2D front speed %.1f m/s vs c_d %.1f m/s (%.3f %%)\n", c, c_d, 100 * (c / c_d - 1));
}

struct FreeBlock {
    Scene scene;
    Model model;
    LoadSet loads;
    explicit FreeBlock(int n)
        : scene(test::scene_from(test::block_scene(2, n, n, 1, 1e-3, 3.0))),
          model(build_model(scene)), loads(bind_loads(model, scene)) {}
};

TEST(Dynamics, EnergyConservedOverTwoThousandSteps) {
    FreeBlock b(30);
    // A smooth initial velocity field, no loads.
    for (std::size_t i = 0; i < b.model.size(); ++i) {
        const auto x = b.model.lat.position(i);
        b.model.v[0][i] = 0.1 * std::sin(M_PI * x[0] / 0.03) * std::cos(M_PI * x[1] / 0.03);
    }
    const StableStep lim = stable_time_step(b.model, b.loads);
    Verlet vv(b.model, b.loads, 0.7 * lim.dt_limit);
    vv.initialize();
    const double E0 = vv.energies().kinetic;
    // Drift = the secular change: the mean energy over the last 200 steps against the first
    // 200. Verlet's energy sampled at whole steps also oscillates, boundedly, by O((ω Δt)²)
    // (its shadow energy is what it conserves); that oscillation is reported, not drift.
    double first = 0, last = 0, worst = 0;
    for (int s = 0; s < 2000; ++s) {
        ASSERT_TRUE(vv.step());
        const Energies e = vv.energies();
        const double E = e.kinetic + e.strain;
        if (s < 200) first += E / 200;
        if (s >= 1800) last += E / 200;
        worst = std::max(worst, std::abs(E - E0) / E0);
    }
    const double drift = std::abs(last - first) / E0;
    EXPECT_LT(drift, 1e-3); // the solver's stated bound: 0.1 % over 2000 steps at safety 0.7
    EXPECT_LT(worst, 1e-2); // bounded oscillation (measured 0.44 %; it scales as Δt²)
    std::printf("2000 steps at 0.7 x limit: drift %.3e, largest excursion %.3e\n", drift, worst);
}

/// Kinetic energy growth after `steps` at dt = factor × limit, from a noisy start.
double growth(double factor, int steps) {
    FreeBlock b(24);
    perturb(b.model, 1e-9, 11);
    const StableStep lim = stable_time_step(b.model, b.loads);
    Verlet vv(b.model, b.loads, factor * lim.dt_limit);
    vv.initialize();
    double e0 = 0;
    for (int s = 0; s < 5; ++s)
        vv.step();
    e0 = vv.energies().kinetic + vv.energies().strain;
    for (int s = 0; s < steps; ++s)
        if (!vv.step()) return INFINITY;
    const Energies e = vv.energies();
    return (e.kinetic + e.strain) / e0;
}

TEST(Dynamics, StableStepLimitIsSharp) {
    // Above the computed limit the highest mode grows by |z| > 1 per step (for 1.1×: |z| ≈ 2.4),
    // below it every mode is bounded.
    // Bounded at 0.9× means no exponential growth: the energy stays within its O(1) shadow
    // oscillation (for noise at the top mode, ωΔt = 1.8, that is a factor of a few).
    EXPECT_GT(growth(1.1, 300), 1e6);
    EXPECT_LT(growth(0.9, 300), 3.0);
    EXPECT_LT(growth(0.9, 1000), 3.0);
}

TEST(Dynamics, StableStepMatchesBondBasedBoundOrder) {
    FreeBlock b(20);
    const StableStep lim = stable_time_step(b.model, b.loads);
    // A sanity bound: the step is below the 1D lattice limit dx / c_d (the highest lattice
    // frequency of a non-local model is at least that of its nearest-neighbour part).
    // Order of magnitude only: the sharp check is StableStepLimitIsSharp.
    EXPECT_LT(lim.dt_limit, 3 * b.model.lat.dx / b.model.elastic.c_d);
    EXPECT_GT(lim.dt_limit, 0.3 * b.model.lat.dx / b.model.elastic.c_d);
    EXPECT_LT(lim.rel_change, 1e-6);
}

/// A plane pulse u_x = A exp(−(x − x0)²/(2 w²)) released from rest in the middle of a
/// 300 × 10 mm strip; it splits into two fronts that reach the ±x faces. Returns the energies
/// after `time` and the initial energy.
struct PulseResult {
    Energies end;
    double E0 = 0;
    std::size_t damped = 0;
};
/// The absorbing bands of the pulse tests ([absorbing] keys after enabled = true and the faces).
const std::string kGradedLayers = "thickness = 0.06\nreflection = 1e-3\n";
PulseResult pulse(const std::string& absorbing, double time, double safety = 0.7, double w = 8e-3) {
    // u_y = 0 on the long edges: a one-dimensional (uniaxial-strain) wave without the slow
    // lateral modes of a free strip, so what stays in the body is what the layers reflect.
    std::string extra = R"([[set]]
name = "top"
kind = "box"
min = [-1, 0.009]
max = [1, 1]
[[set]]
name = "bottom"
kind = "box"
min = [-1, -1]
max = [1, 0.001]
[[load]]
set = "top"
kind = "symmetry"
component = "y"
[[load]]
set = "bottom"
kind = "symmetry"
component = "y"
)";
    if (!absorbing.empty())
        extra += "[absorbing]\nenabled = true\nfaces = [\"-x\", \"+x\"]\n" + absorbing;
    const Scene scene = test::scene_from(test::block_scene(2, 300, 10, 1, 1e-3, 3.0, extra));
    Model m = build_model(scene);
    const LoadSet loads = bind_loads(m, scene);
    for (std::size_t i = 0; i < m.size(); ++i) {
        const double x = m.lat.position(i)[0] - 0.15;
        m.u[0][i] = 1e-6 * std::exp(-x * x / (2 * w * w));
    }
    Damping damping = absorbing_layers(m, scene.absorbing);
    PulseResult r;
    r.damped = damping.particles.size();
    Verlet vv(m, loads, safety * stable_time_step(m, loads).dt_limit, std::move(damping));
    vv.initialize();
    r.E0 = vv.energies().strain;
    while (m.time < time)
        EXPECT_TRUE(vv.step());
    r.end = vv.energies();
    return r;
}

TEST(Dynamics, AnImpedanceBandTakesAWaveLongerThanItself) {
    // A pulse 25 mm wide (its fronts about 100 mm long) against 10 mm bands: the graded layer,
    // much thinner than the wave, acts on it as one over-damped dashpot (∫ρc dx = ρ c_d
    // ln(1/R) = 6.9 ρ c_d) and sends most of it back; the impedance band, ∫ρc dx = ρ c_d, is the
    // matched dashpot for normal incidence at every frequency (Lysmer & Kuhlemeyer).
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    const double w = 25e-3;
    const PulseResult free = pulse("", 80e-6, 0.7, w),
                      graded = pulse("thickness = 0.01\nreflection = 1e-3\n", 80e-6, 0.7, w),
                      impedance = pulse("thickness = 0.01\nprofile = \"impedance\"\n", 80e-6, 0.7, w);
    omp_set_num_threads(threads);
    const auto left = [](const PulseResult& r) { return (r.end.kinetic + r.end.strain) / r.E0; };
    EXPECT_EQ(impedance.damped, 2u * 10 * 10);
    std::printf("long pulse energy left after 80 us: free %.4f, graded 10 mm %.4f, impedance 10 mm "
                "%.4f\n",
                left(free), left(graded), left(impedance));
    EXPECT_NEAR(left(free), 1.0, 2e-2);
    EXPECT_LT(left(impedance), 0.05);
    EXPECT_LT(left(impedance), 0.2 * left(graded));
    // Its energy is accounted for too.
    EXPECT_LT(std::abs((impedance.end.kinetic + impedance.end.strain + impedance.end.absorbed) /
                           impedance.E0 - 1),
              0.02);
}

TEST(Dynamics, AbsorbingLayersTakeTheWaveOutAndKeepTheEnergyBalance) {
    // The fronts (c_d = 5654 m/s for this steel) reach the inner edge of the 60 mm bands after
    // 90 mm (16 µs) and the faces after 150 mm (27 µs); by 80 µs a plain strip has reflected them
    // back through the middle, while the layers keep only what they reflect (c_max =
    // 3 c_d ln(1/R)/L targets R = 1e-3 in amplitude for the round trip).
    // 3000 particles: one thread (the kernel's threading is tested in test_lps and test_run;
    // here a team of two on shared cores costs more than the whole step).
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    const PulseResult free = pulse("", 80e-6), damped = pulse(kGradedLayers, 80e-6);
    EXPECT_EQ(free.damped, 0u);
    EXPECT_EQ(damped.damped, 2u * 60 * 10); // two bands of 60 columns × 10 rows
    const double left_free = (free.end.kinetic + free.end.strain) / free.E0;
    const double left_damped = (damped.end.kinetic + damped.end.strain) / damped.E0;
    EXPECT_NEAR(left_free, 1.0, 2e-2); // Verlet's bounded O(Δt²) excursion (measured −0.7 %)
    EXPECT_LT(left_damped, 0.01);      // measured 0.62 %
    // Every joule is accounted for: what is left plus what the layers took is the initial
    // energy, up to the time-discretisation error, which must fall as Δt² (the split damping is
    // symmetric): measured +0.18 % at 0.7 × the limit, +0.05 % at 0.35 ×. With the decay on
    // one side of the drift only it fell as Δt (+2.2 %, +1.1 % on a 30-row strip).
    const auto balance = [](const PulseResult& r) {
        return (r.end.kinetic + r.end.strain + r.end.absorbed) / r.E0 - 1;
    };
    const PulseResult fine = pulse(kGradedLayers, 80e-6, 0.35);
    EXPECT_LT(std::abs(balance(damped)), 0.02);
    EXPECT_LT(std::abs(balance(fine)), 0.4 * std::abs(balance(damped)));
    std::printf("pulse energy left after 80 us: free %.4f, with layers %.4f; balance error %+.4f "
                "(0.7 x limit), %+.4f (0.35 x)\n",
                left_free, left_damped, balance(damped), balance(fine));
    omp_set_num_threads(threads);
}

TEST(Dynamics, TwoDimensionalAndPeriodicSlabAgree) {
    double c2, c3;
    const double s2 = test::wave_speed(2, c2), s3 = test::wave_speed(3, c3);
    EXPECT_NEAR(c2, c3, 1e-9 * c2);
    // The 2D model and the slab must give the same elastic response within 1 %. Measured −0.52 % with the 3D
    // default of isotropic partial volumes (−0.35 % with exact ones); with LAMMPS' linear rule
    // the cubic lattice's deviatoric response to a uniaxial strain is 8.8 % soft (fourth-moment
    // anisotropy 0.907 at m = 3) and the fronts differed by 2.3 %.
    EXPECT_NEAR(s3 / s2, 1.0, 0.01) << "2D " << s2 << " m/s, 3D slab " << s3 << " m/s";
    std::printf("front speed 2D %.1f m/s, 3D slab %.1f m/s (%.3f %%)\n", s2, s3,
                100 * (s3 / s2 - 1));
}

} // namespace
} // namespace perisif
