// The static quarter model of the pressurised centre crack (docs/scenes.md §3) against Tada's
// infinite-plate formula, in boxes large enough for the formula to hold (label verification).
#include "fem_test_support.hpp"
#include "scene_adapter.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace perisif::fem {
namespace {

const RunOutput no_output{{}, false, false};

StaticLevelResult in_box(double L) {
    // The scene's crack and load centred in an L × L box, level 0 of the graded
    // grid (40–50k dofs; its own error ≈ 1e-6, from the scene's levels 0–1).
    const double c = L / 2;
    const auto pair = [](double x, double y) { return fmt::format("[{}, {}]", x, y); };
    const std::vector<Override> o{{"geometry.size", pair(L, L)},
                                  {"geometry.notch[0].start", pair(c - 1.5, c)},
                                  {"geometry.notch[0].end", pair(c + 1.5, c)},
                                  {"fem.static.levels", "[0]"},
                                  {"fem.static.h_tip", "0.02"},
                                  {"fem.static.growth", "1.2"},
                                  {"fem.static.h_max", "4.0"},
                                  {"fem.static.tip_refinements", "6"}};
    const PressurizedStaticSetup ps =
        pressurized_static_setup(testing::scene("pressurized_crack.toml", o));
    return solve_static_crack(ps.setup.problem, ps.setup.options, no_output).levels.back();
}

TEST(FemPressurized, LargeBoxesApproachTadasInfinitePlate) {
    // K_I = 2 p sqrt(a/π) arcsin(b/a) (Tada, Paris & Irwin; docs/scenes.md §3) holds for an
    // infinite plate. The finite box raises K by a term ∝ (a/L)² (measured: 2.55 %, 0.64 %, 0.16 %,
    // 0.040 % for L = 30, 60, 120, 240 m, a factor 4 per doubling), so the boxes of 120 and 240 m
    // extrapolate to L → ∞ as K(240) − (K(120) − K(240))/3. Measured: 3.6e-6 below the formula;
    // 1e-4 allows for the coarse mesh and would catch a wrong load, symmetry or doubling (each
    // an error of order 1).
    const double p = 10e6;
    const double formula = 2 * std::sqrt(1.5 / std::numbers::pi) * std::asin(0.5);
    const double k120 = in_box(120).K_I / p, k240 = in_box(240).K_I / p;
    EXPECT_GT(k120, k240);
    EXPECT_GT(k240, formula);
    EXPECT_NEAR((k120 - formula) / (k240 - formula), 4.0, 0.2); // ∝ (a/L)²
    EXPECT_NEAR((k240 - (k120 - k240) / 3) / formula, 1.0, 1e-4);
}

} // namespace
} // namespace perisif::fem
