// FIRE on a plate under uniform tension (verification/scenes/plate_tension.toml): the
// quasi-static solve converges, meets its criterion (max|f + b| ≤ 1e-6 max|b|, reported with the
// iteration count), and the converged displacement is the classical one within 0.5 % away from
// the surfaces (the gauge of plate_tension.hpp), on the 120 × 90 plate and on a 240 × 60 strip.
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "verification/cases/plate_tension.hpp"

namespace perisif::verification {
namespace {

std::vector<Override> with(std::vector<Override> a, const std::vector<Override>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

PlateTension solve(const std::vector<Override>& o, bool predictor = true) {
    const PlateTension r = solve_plate_tension(plate_tension_scene(o), predictor);
    std::string label;
    for (const auto& x : o)
        label += x.key + "=" + x.value + " ";
    std::printf("plate %d x %d [%s]%s: FIRE %ld iterations, residual %.2e (criterion 1e-6); "
                "eps_xx err %.3f %%, eps_yy err %.3f %%, max |u - u_classical| %.3f %%\n",
                r.model.lat.nx, r.model.lat.ny, label.c_str(),
                predictor ? " CG + FIRE" : " FIRE from rest", r.fire_iterations, r.fire_residual,
                100 * r.exx, 100 * r.eyy, 100 * r.u_error);
    return r;
}

const std::vector<Override> kStrip = {{"geometry.size", "[0.240, 0.060]"}};

class FirePlate : public ::testing::TestWithParam<bool> {}; // strip?

TEST_P(FirePlate, UnderTensionMatchesClassicalDisplacement) {
    const PlateTension r =
        solve(with(surface_accurate_material(), GetParam() ? kStrip : std::vector<Override>{}));
    ASSERT_TRUE(r.converged) << "residual " << r.fire_residual << " after " << r.fire_iterations;
    EXPECT_LE(r.fire_residual, 1e-6);
    RecordProperty("fire_iterations", std::to_string(r.fire_iterations));
    RecordProperty("fire_residual", std::to_string(r.fire_residual));
    // Measured (ε_xx, ε_yy, u): 120 × 90 0.23 %, 0.36 %, 0.22 %; 240 × 60 0.05 %, 0.04 %, 0.05 %.
    EXPECT_LT(std::abs(r.exx), 0.005);
    EXPECT_LT(std::abs(r.eyy), 0.005);
    EXPECT_LT(r.u_error, 0.005);
}

INSTANTIATE_TEST_SUITE_P(Plates, FirePlate, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& p) {
                             return std::string(p.param ? "240x60" : "120x90");
                         });

TEST(Fire, FromRestReachesTheLinearSolution) {
    // FIRE alone, from u = 0, against the CG-predicted solve of the same (linear) problem: the
    // minimiser, not the predictor, meets the criterion, and both find one equilibrium. A
    // smaller plate, as FIRE from rest needs thousands of iterations.
    const auto o = with(surface_accurate_material(), {{"geometry.size", "[0.080, 0.040]"}});
    const PlateTension cg = solve(o, true), fire = solve(o, false);
    ASSERT_TRUE(fire.converged) << "residual " << fire.fire_residual;
    EXPECT_GT(fire.fire_iterations, 100); // it did the work
    double du = 0, umax = 0;
    for (std::size_t i = 0; i < cg.model.size(); ++i)
        for (int a = 0; a < 2; ++a) {
            du = std::max(du, std::abs(fire.model.u[a][i] - cg.model.u[a][i]));
            umax = std::max(umax, std::abs(cg.model.u[a][i]));
        }
    std::printf("FIRE from rest vs CG: max |du| / max |u| = %.2e\n", du / umax);
    EXPECT_LT(du / umax, 1e-4);
}

TEST(Fire, PlateSurfaceOptionsJustifyTheDefaults) {
    // The near-surface error of each surface treatment on the 120 × 90 plate (docs/solver.md):
    // the scalar corrections stiffen the surface rows, which already carry too much load under
    // LPS, so the default is none; the default LPS itself misses the 0.5 % (measured ε_yy
    // 2.44 %; bond_count and volume 4.98 % and 4.94 %), the surface-accurate options meet it.
    auto eyy = [](const std::vector<Override>& o) {
        const PlateTension r = solve(o);
        EXPECT_TRUE(r.converged);
        return std::abs(r.eyy);
    };
    const double none = eyy({});
    const double bond_count = eyy({{"material.surface_correction", "bond_count"}});
    const double volume = eyy({{"material.surface_correction", "volume"}});
    const double accurate = eyy(surface_accurate_material());
    EXPECT_LT(none, bond_count);
    EXPECT_LT(none, volume);
    EXPECT_GT(none, 0.005);
    EXPECT_LT(accurate, 0.2 * none);
}

} // namespace
} // namespace perisif::verification
