// CI-level checks of the static edge-crack reference (docs/scenes.md §1) on coarse meshes of the
// scene files themselves. The converged checks (Tada within 0.3 %, level-to-level change < 0.1 %)
// are in test_fem_campaign.cpp under the label campaign.
#include "fem_test_support.hpp"
#include "scene_adapter.hpp"

#include "mechanics/geometry_factors.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace perisif::fem {
namespace {

StaticResult solve(const std::string& scene_name, const std::vector<Override>& overrides) {
    const StaticSetup s = static_setup(testing::scene(scene_name, overrides));
    return solve_static_crack(s.problem, s.options, RunOutput{{}, false, false});
}

TEST(FemEdgeCrack, LongStripReproducesTadaOnACoarseMesh) {
    // Level 0 of the scene's mesh (≈ 25k dofs, < 1 s). Tada's long-strip factor F(0.2) = 1.3667
    // (docs/scenes.md §1; Tada, Paris & Irwin) is itself quoted as accurate to 0.5 %, which is the
    // tolerance here; this coarse mesh measures 1.36728 (+0.045 %, README.md), and the 0.3 %
    // criterion of docs/scenes.md §1 is checked on the converged mesh in the campaign.
    const StaticResult r = solve("edge_crack_long_strip.toml", {{"fem.levels", "[0]"}});
    const StaticLevelResult& l = r.levels.back();
    EXPECT_NEAR(l.F / mechanics::tada_edge_factor(0.2), 1.0, 5e-3);
    // Path independence: the three rings (2r = 20, 40, 60 mm) agree. Measured spread 1.1e-5 at
    // this level; 1e-4 leaves a margin while still catching a wrong q gradient or a missing term.
    EXPECT_LT(l.ring_spread, 1e-4);
    for (const auto& ring : l.rings) {
        // J = K_I²/E' for pure mode I (docs/theory.md §6): the domain J is an independent
        // integrand.
        EXPECT_NEAR(ring.K_from_J / ring.K_I, 1.0, 1e-4) << "ring " << ring.side;
        // Mirror symmetry about the crack plane: no mode II (relative to K_I, round-off and
        // the mesh's tiny asymmetry from the crack-face vertex duplication only).
        EXPECT_LT(std::abs(ring.K_II / ring.K_I), 1e-4) << "ring " << ring.side;
    }
    // The supports only fix the rigid-body gauge: they carry no force (round-off, see
    // static_crack.cpp).
    EXPECT_LT(l.reaction, 1e-9);
}

TEST(FemEdgeCrack, SquarePlateCoarseLevelsAgreeWithTheConvergedValue) {
    // Levels 0 and 1 (9k and 30k dofs, < 1 s). The converged F of this plate is 1.48695
    // (levels 0–3 with 10 tip cycles, change 2e-6 between the last two: the campaign run in
    // README.md); the coarse levels measured 1.486882 and 1.486936.
    const StaticResult r = solve("edge_crack.toml", {{"fem.levels", "[0, 1]"}});
    ASSERT_EQ(r.levels.size(), 2u);
    const double converged_F = 1.48695; // README.md, campaign run of perisif_fem_edge_crack
    for (const auto& l : r.levels)
        EXPECT_NEAR(l.F / converged_F, 1.0, 2e-4) << "level " << l.level;
    EXPECT_NEAR(r.levels[1].F / r.levels[0].F, 1.0, 1e-3); // change between the two < 0.1 %
    EXPECT_LT(r.levels[1].ring_spread, 1e-4);
    // A finite plate (H/W = 1, free ends) is more flexible than the long strip: F above 1.3667.
    EXPECT_GT(r.levels[1].F, mechanics::tada_edge_factor(0.2));
}

TEST(FemEdgeCrack, KScalesWithTheLoadAndNotWithTheMaterial) {
    // Linear elasticity: doubling the tractions doubles K_I (to round-off). And K_I/σ depends on
    // the geometry only (docs/scenes.md §1): the stresses of a simply connected plane body loaded
    // by tractions alone do not depend on E or ν (Michell), and the slit plate is simply connected.
    // The FE solution inherits this up to its discretisation error, measured 4e-6 for the steel
    // of docs/scenes.md §2 on this coarse mesh; 1e-4 would still catch a misplaced E or ν.
    const std::vector<Override> coarse{{"fem.levels", "[0]"}, {"fem.tip_refinements", "6"}};
    auto with = [&](std::vector<Override> extra) {
        extra.insert(extra.end(), coarse.begin(), coarse.end());
        return solve("edge_crack.toml", extra).levels.back();
    };
    const auto base = with({});
    const auto doubled = with({{"load[0].value", "2.0e6"}, {"load[1].value", "-2.0e6"}});
    EXPECT_NEAR(doubled.K_I / base.K_I, 2.0, 1e-10);
    const auto steel = with({{"material.E", "190e9"}, {"material.nu", "0.3"}});
    EXPECT_NEAR(steel.F / base.F, 1.0, 1e-4);
}

} // namespace
} // namespace perisif::fem
