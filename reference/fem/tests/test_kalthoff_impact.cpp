// CI-level checks of the elastodynamic reference on the Kalthoff–Winkler impact scene (16.5 m/s
// sustained on x = 0 below the notch; docs/scenes.md §2) on the 1 mm mesh (81k dofs, 500 steps, a
// few seconds), and its LEFM initiation by the maximum-hoop-stress criterion (docs/theory.md §9).
// The converged study is in test_fem_campaign.cpp; the values quoted are in README.md.
#include "fem_json.hpp"
#include "fem_test_support.hpp"
#include "lefm.hpp"
#include "scene_adapter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace perisif::fem {
namespace {

TEST(FemKalthoffImpact, CoarseRunIsPhysicalAndInitiatesAsTheConvergedOne) {
    const DynamicSetup s =
        dynamic_setup(testing::scene("kalthoff_winkler_impact.toml",
                                     {{"fem.cell_sizes", "[1e-3]"}, {"fem.dt_halving", "false"}}));
    const DynamicRunResult r =
        solve_elastodynamic_crack(s.problem, s.options, RunOutput{{}, false, false}).runs.front();
    const auto at = [&](double t) {
        return std::size_t(std::lround(t / s.options.sample_interval));
    };
    const std::vector<double> kI = ring_mean(r.K_I), kII = ring_mean(r.K_II);

    // Quiet until the P front arrives (a/c_d = 8.84 µs): the precursor of the explicit scheme
    // measured < 1e-4 of |K_II(15 µs)| at 8 µs; 1e-3 leaves a margin.
    const double arrival = s.problem.geometry.crack_length / s.problem.material.c_d();
    for (std::size_t i = 0; r.t[i] < 0.9 * arrival; ++i)
        EXPECT_LT(std::abs(kII[i]), 1e-3 * std::abs(kII[at(15e-6)])) << "t = " << r.t[i];
    // Faces pressed together and the impacted strip sliding in +x below the notch: K_I < 0,
    // K_II < 0 in the crack frame x1 = +x, x2 = +y (as the 200 MPa study, README.md).
    for (const double t : {10e-6, 12.5e-6, 15e-6, 20e-6}) {
        EXPECT_LT(kI[at(t)], 0.0) << "t = " << t;
        EXPECT_LT(kII[at(t)], 0.0) << "t = " << t;
        // Path independence with the inertia term: measured spreads <= 4.8e-4 from 10 µs on.
        EXPECT_LT(ring_spread(r.K_I, at(t)), 2e-3) << "t = " << t;
        EXPECT_LT(ring_spread(r.K_II, at(t)), 2e-3) << "t = " << t;
    }
    // Energy: kinetic + strain = the work of the velocity support (measured 7e-4 at 25 µs).
    const std::size_t n = r.t.size() - 1;
    EXPECT_NEAR((r.kinetic[n] + r.strain[n]) / r.work[n], 1.0, 2e-3);

    // LEFM initiation: K_eq(t) of the maximum-hoop-stress criterion first reaches
    // K_f = sqrt(E' G_c) = 67.77 MPa√m. Converged (0.25 mm, README.md): 15.742 µs at a kink of
    // 77.64°; this mesh measured 15.759 µs (+0.11 %) and 77.62°.
    std::vector<double> K_eq;
    for (std::size_t i = 0; i < r.t.size(); ++i)
        K_eq.push_back(lefm::max_hoop_stress(kI[i], kII[i]).K_eq);
    const double t_init = lefm::first_crossing(r.t, K_eq, s.K_f);
    ASSERT_TRUE(std::isfinite(t_init));
    EXPECT_NEAR(t_init / 15.742e-6, 1.0, 5e-3);
    const auto kink =
        lefm::max_hoop_stress(lefm::at_time(r.t, kI, t_init), lefm::at_time(r.t, kII, t_init));
    EXPECT_NEAR(kink.theta * 180 / std::numbers::pi, 77.64, 0.1);
    // With K_I < 0 the kink turns beyond the pure-mode-II 70.53° (away from the impacted side,
    // toward +y: θ > 0 for K_II < 0).
    EXPECT_GT(kink.theta, std::acos(1.0 / 3));
}

} // namespace
} // namespace perisif::fem
