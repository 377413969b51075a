// The pressurised centre crack (docs/scenes.md §3) on coarse meshes (label unit): the crack-face
// term of the interaction integral, and the unit-ramp superposition against a direct ramp-hold run.
// The comparison with Tada's formula is in test_pressurized_box.cpp (verification), the converged
// studies in test_fem_campaign.cpp.
#include "fem_test_support.hpp"
#include "lefm.hpp"
#include "scene_adapter.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace perisif::fem {
namespace {

const RunOutput no_output{{}, false, false};

/// A coarse graded grid (tens of cells per side): enough for the checks below, about a second.
const std::vector<Override> coarse_static{{"fem.static.levels", "[0]"},
                                          {"fem.static.h_tip", "0.1"},
                                          {"fem.static.growth", "1.3"},
                                          {"fem.static.h_max", "1.5"},
                                          {"fem.static.tip_refinements", "3"}};

std::vector<Override> with(std::vector<Override> a, const std::vector<Override>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

TEST(FemPressurized, RingReachingTheLoadedFacesCarriesTheFaceTerm) {
    // Rings 2r = 0.45, 0.75 and 2.4 m around the tip at x = 16.5 m: the largest one's q is > 0
    // down to x = 15.3 m, inside the loaded part (x < 15.75 m), so the face term
    // −∫ t_i u^aux_i,1 q ds enters (fem_common.hpp). With it the three rings agree (path
    // independence); the term itself is a large part of that ring's K_I (measured 22 %), so a
    // ring without it, or with its sign wrong, would be far off. The smaller rings do not reach
    // the load: their face term is exactly zero.
    const PressurizedStaticSetup ps = pressurized_static_setup(testing::scene(
        "pressurized_crack.toml", with(coarse_static, {{"fem.contours", "[0.45, 0.75, 2.4]"}})));
    const StaticResult r = solve_static_crack(ps.setup.problem, ps.setup.options, no_output);
    const auto& rings = r.levels.back().rings;
    ASSERT_EQ(rings.size(), 3u);
    EXPECT_FALSE(rings[0].reaches_loaded_face);
    EXPECT_FALSE(rings[1].reaches_loaded_face);
    EXPECT_TRUE(rings[2].reaches_loaded_face);
    EXPECT_EQ(rings[0].K_I_face, 0.0);
    EXPECT_EQ(rings[1].K_I_face, 0.0);
    EXPECT_GT(std::abs(rings[2].K_I_face), 0.1 * rings[2].K_I);
    // Measured spread 4e-5 on this coarse mesh.
    for (const auto& ring : rings)
        EXPECT_NEAR(ring.K_I / rings[1].K_I, 1.0, 2e-4) << "ring " << ring.side;
    // The domain J carries the same face term: J = K_I²/E' on every ring. J converges at first
    // order here (the pressure jumps at the load's edge, so u_2,1 on the loaded face is poorly
    // resolved): measured sqrt(E' J)/K_I − 1 = 4e-4 on the small rings, −7.5e-3 on the large one
    // at this level, −3.2e-3 and −1.4e-3 on the next two. Without its face term J would be off by
    // about twice the K_I share (~45 %).
    EXPECT_NEAR(rings[0].K_from_J / rings[0].K_I, 1.0, 1e-3);
    EXPECT_NEAR(rings[1].K_from_J / rings[1].K_I, 1.0, 1e-3);
    EXPECT_NEAR(rings[2].K_from_J / rings[2].K_I, 1.0, 1.5e-2);
    EXPECT_EQ(rings[2].K_II, 0.0); // mirrored model: mode I by symmetry
}

TEST(FemPressurized, UnitRampSuperpositionEqualsTheDirectRampHoldRun) {
    // The explicit scheme is linear in the load history: the ramp-hold response built from the
    // unit-rate ramp run, K = (P0/t0)[R(t) − R(t − t0)], must equal a direct run under the
    // scene's ramp-hold profile (t0 = 1 ms here) to round-off, sample by sample and ring by
    // ring, since t0 is a whole number of time steps. A coarse grid, 2 ms.
    const PressurizedDynamicSetup ps = pressurized_dynamic_setup(
        testing::scene("pressurized_crack.toml", {{"load[0].t0", "1e-3"},
                                                  {"fem.dynamic.levels", "[0]"},
                                                  {"fem.dynamic.h_tip", "0.2"},
                                                  {"fem.dynamic.growth", "1.3"},
                                                  {"fem.dynamic.h_max", "1.5"},
                                                  {"fem.dynamic.end_time", "2e-3"},
                                                  {"fem.dynamic.sample_interval", "2.5e-5"},
                                                  {"fem.dynamic.dt_halving", "false"},
                                                  {"fem.dynamic.ramp_times", "[1e-3]"}}));
    const DynamicOptions& o = ps.setup.options;
    const DynamicRunResult unit =
        solve_elastodynamic_crack(unit_rate_ramp(ps.setup.problem), o, no_output).runs.front();
    const DynamicRunResult direct =
        solve_elastodynamic_crack(ps.setup.problem, o, no_output).runs.front();
    ASSERT_EQ(unit.t.size(), direct.t.size());
    ASSERT_EQ(unit.dt, direct.dt);
    for (unsigned k = 0; k < direct.K_I.size(); ++k) {
        const std::vector<double> K =
            lefm::ramp_hold_response(unit.K_I[k], o.sample_interval, 1e-3, ps.crack.pressure);
        double peak = 0;
        for (const double x : direct.K_I[k])
            peak = std::max(peak, std::abs(x));
        ASSERT_GT(peak, 0.0);
        for (std::size_t i = 0; i < K.size(); ++i)
            EXPECT_NEAR(K[i], direct.K_I[k][i], 1e-9 * peak) << "ring " << k << " t " << unit.t[i];
    }
    // And the response is causal: nothing before the P wave from the load's edge (0.75 m from
    // the tip) arrives, 0.75 m / c_d = 0.197 ms.
    const double arrival = 0.75 / ps.setup.problem.material.c_d();
    double peak = 0;
    for (const double x : direct.K_I[0])
        peak = std::max(peak, std::abs(x));
    for (std::size_t i = 0; i < direct.t.size() && direct.t[i] < 0.8 * arrival; ++i)
        EXPECT_LT(std::abs(direct.K_I[0][i]), 1e-3 * peak) << "t = " << direct.t[i];
}

} // namespace
} // namespace perisif::fem
