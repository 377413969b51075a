// FIRE on a plate under uniform tension (issue 3): the quasi-static solve converges, meets its
// criterion (max|f + b| ≤ 1e-6 max|b|, reported with the iteration count), and the converged
// displacement is the classical one within 0.5 % away from the surfaces (the gauge of
// plate_support.hpp), on the 120 × 90 plate and on a 240 × 60 tension strip.
#include <gtest/gtest.h>

#include "plate_support.hpp"

namespace perisif {
namespace {

// The surface-accurate configuration (docs/solver.md, "Free surfaces"): the position-aware
// dilatation makes θ = tr ε at the surface rows too (LPS's is 15–17 % off there), the
// position-aware deviatoric weights give them the bulk's deviatoric energy, and the isotropic
// partial volumes make the bulk's own response classical (LAMMPS' rule leaves the square
// lattice 0.5 % anisotropic, which is 0.9 % of ε_yy under uniaxial stress).
const char* kSurfaceAccurate = "dilatation = \"position_aware\"\ndeviatoric = \"position_aware\"\n"
                               "partial_volume = \"isotropic\"";

class FirePlate : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(FirePlate, UnderTensionMatchesClassicalDisplacement) {
    const auto [n, ny] = GetParam();
    const test::PlateResult r = test::plate(n, ny, kSurfaceAccurate);
    ASSERT_TRUE(r.converged) << "residual " << r.fire_residual << " after " << r.fire_iterations;
    EXPECT_LE(r.fire_residual, 1e-6);
    RecordProperty("fire_iterations", std::to_string(r.fire_iterations));
    RecordProperty("fire_residual", std::to_string(r.fire_residual));
    // Measured (ε_xx, ε_yy, u): 120 × 90 0.23 %, 0.36 %, 0.22 %; 240 × 60 0.05 %, 0.04 %, 0.05 %.
    EXPECT_LT(std::abs(r.exx), 0.005);
    EXPECT_LT(std::abs(r.eyy), 0.005);
    EXPECT_LT(r.u_error, 0.005);
}

INSTANTIATE_TEST_SUITE_P(Plates, FirePlate,
                         ::testing::Values(std::pair{120, 90}, std::pair{240, 60}),
                         [](const ::testing::TestParamInfo<std::pair<int, int>>& p) {
                             return std::to_string(p.param.first) + "x" +
                                    std::to_string(p.param.second);
                         });

TEST(Fire, FromRestReachesTheLinearSolution) {
    // FIRE alone, from u = 0, against the CG solve of the same (linear) problem: the minimiser,
    // not the predictor, meets the criterion, and both find one equilibrium. Smaller plate, as
    // FIRE from rest needs thousands of iterations.
    const test::PlateResult cg = test::plate(80, 40, kSurfaceAccurate, true);
    const test::PlateResult fire = test::plate(80, 40, kSurfaceAccurate, false);
    ASSERT_TRUE(fire.converged) << "residual " << fire.fire_residual;
    EXPECT_GT(fire.fire_iterations, 100); // it did the work
    double du = 0, umax = 0;
    for (std::size_t i = 0; i < cg.model.size(); ++i)
        for (int a = 0; a < 2; ++a) {
            du = std::max(du, std::abs(fire.model.u[a][i] - cg.model.u[a][i]));
            umax = std::max(umax, std::abs(cg.model.u[a][i]));
        }
    std::printf("FIRE from rest vs CG: max |Δu| / max |u| = %.2e\n", du / umax);
    EXPECT_LT(du / umax, 1e-4);
}

TEST(Fire, PlateSurfaceOptionsJustifyTheDefaults) {
    // The near-surface error of each surface treatment on the 120 × 90 plate (docs/solver.md):
    // the scalar corrections stiffen the surface rows, which already carry too much load under
    // LPS, so the default is none; the default LPS itself misses the 0.5 % (measured ε_yy
    // 2.44 %; bond_count and volume 4.98 % and 4.94 %), the surface-accurate options meet it.
    auto eyy = [](const std::string& mat) {
        const test::PlateResult r = test::plate(120, 90, mat);
        EXPECT_TRUE(r.converged) << mat;
        return std::abs(r.eyy);
    };
    const double none = eyy("surface_correction = \"none\"");
    const double bond_count = eyy("surface_correction = \"bond_count\"");
    const double volume = eyy("surface_correction = \"volume\"");
    const double accurate = eyy(kSurfaceAccurate);
    EXPECT_LT(none, bond_count);
    EXPECT_LT(none, volume);
    EXPECT_GT(none, 0.005);
    EXPECT_LT(accurate, 0.2 * none);
}

} // namespace
} // namespace perisif
