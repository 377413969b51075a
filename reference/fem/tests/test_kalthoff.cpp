// CI-level checks of the elastodynamic reference (docs/scenes.md §2) on the 1 mm mesh of the
// Kalthoff–Winkler scene (81k dofs, 600 steps, a few seconds). The mesh and Δt convergence study
// is in test_fem_campaign.cpp under the label campaign.
#include "fem_test_support.hpp"
#include "scene_adapter.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace perisif::fem {
namespace {

/// The 1 mm run, computed once (every check below reads it).
struct CoarseRun {
    ElasticMaterial material;
    double crack_length = 0;
    DynamicRunResult run;

    CoarseRun() {
        const DynamicSetup s = dynamic_setup(testing::scene(
            "kalthoff_winkler.toml", {{"fem.cell_sizes", "[1e-3]"}, {"fem.dt_halving", "false"}}));
        material = s.problem.material;
        crack_length = s.problem.geometry.crack_length;
        run = solve_elastodynamic_crack(s.problem, s.options, RunOutput{{}, false, false})
                  .runs.front();
    }
    std::size_t sample_at(double t) const { return std::lround(t / (run.t[1] - run.t[0])); }
    static double mean(const std::vector<std::vector<double>>& k, std::size_t i) {
        double s = 0;
        for (const auto& ring : k)
            s += ring[i];
        return s / k.size();
    }
};

void nothing_happens_before_the_p_wave(const CoarseRun& c) {
    // The incident P front reaches the tip at a / c_d = 8.84 µs (docs/scenes.md §2). Up to 90 % of
    // that the tip must be quiet; the explicit Q2 scheme's dispersive precursor is measured at 7e-5
    // of K_II(20 µs) at 8.0 µs (README.md), 1e-3 leaves a margin.
    const double arrival = c.crack_length / c.material.c_d();
    EXPECT_NEAR(arrival, 8.843e-6, 1e-9);
    const double scale = std::abs(c.mean(c.run.K_II, c.sample_at(20e-6)));
    for (std::size_t i = 0; c.run.t[i] < 0.9 * arrival; ++i)
        for (unsigned k = 0; k < c.run.K_II.size(); ++k) {
            EXPECT_LT(std::abs(c.run.K_II[k][i]), 1e-3 * scale) << "t = " << c.run.t[i];
            EXPECT_LT(std::abs(c.run.K_I[k][i]), 1e-3 * scale) << "t = " << c.run.t[i];
        }
}

void rings_agree(const CoarseRun& c) {
    // Path independence of the dynamic interaction integral (docs/theory.md §7) holds only with the
    // inertia term ∫ρ ü_i u^aux_i,1 q dA: measured spread 5e-4 at 20 and 25 µs on this mesh, while
    // the same run with the term's sign flipped spreads by 7 % at 25 µs (README.md).
    for (const double t : {15e-6, 20e-6, 25e-6, 30e-6}) {
        const std::size_t i = c.sample_at(t);
        const double m = c.mean(c.run.K_II, i);
        for (const auto& ring : c.run.K_II)
            EXPECT_NEAR(ring[i] / m, 1.0, 2e-3) << "t = " << t;
    }
}

void mode_two_dominates_and_the_faces_close(const CoarseRun& c) {
    // docs/scenes.md §2 / paper §3.2: K_I < 0 (faces pressed together), K_II dominates. With the
    // crack frame x1 = +x (towards the tip), x2 = +y, the impacted strip below the notch moves in
    // +x relative to the plate above: K_II < 0. Converged values (README.md, campaign run on the
    // 0.25 mm mesh): K_II(20 µs) = -2.3646e7, K_II(25 µs) = -3.3518e7 Pa m^½; this mesh measured
    // within 0.04 % of them, 1 % is the CI tolerance.
    const std::size_t i20 = c.sample_at(20e-6), i25 = c.sample_at(25e-6);
    EXPECT_LT(c.mean(c.run.K_I, i20), 0.0);
    EXPECT_LT(c.mean(c.run.K_II, i20), 0.0);
    EXPECT_GT(std::abs(c.mean(c.run.K_II, i20)), 2 * std::abs(c.mean(c.run.K_I, i20)));
    EXPECT_NEAR(c.mean(c.run.K_II, i20) / -2.3646e7, 1.0, 1e-2);
    EXPECT_NEAR(c.mean(c.run.K_II, i25) / -3.3518e7, 1.0, 1e-2);
}

void energy_is_conserved(const CoarseRun& c) {
    // Kinetic + strain energy = work of the traction (velocity Verlet conserves a shadow energy;
    // measured imbalance 5e-4 of the work at 30 µs on this mesh).
    const std::size_t n = c.run.t.size() - 1;
    EXPECT_NEAR((c.run.kinetic[n] + c.run.strain[n]) / c.run.work[n], 1.0, 2e-3);
    // J = (K_I² + K_II²)/E' for the stationary crack (docs/theory.md §6), ring by ring.
    const std::size_t i = c.sample_at(20e-6);
    for (unsigned k = 0; k < c.run.J.size(); ++k) {
        const double kk = c.run.K_I[k][i] * c.run.K_I[k][i] + c.run.K_II[k][i] * c.run.K_II[k][i];
        EXPECT_NEAR(c.run.J[k][i] * c.material.E_prime() / kk, 1.0, 5e-3) << "ring " << k;
    }
}

// One test, one run (ctest starts every test in its own process; four tests would run the
// simulation four times).
TEST(FemKalthoff, CoarseRunIsPhysical) {
    const CoarseRun c;
    {
        SCOPED_TRACE("before the P wave");
        nothing_happens_before_the_p_wave(c);
    }
    {
        SCOPED_TRACE("ring agreement");
        rings_agree(c);
    }
    {
        SCOPED_TRACE("signs and converged values");
        mode_two_dominates_and_the_faces_close(c);
    }
    {
        SCOPED_TRACE("energy and J");
        energy_is_conserved(c);
    }
}

} // namespace
} // namespace perisif::fem
