// FIRE on a plate under uniform tension (issue 3): the quasi-static solve converges, meets its
// criterion (max|f + b| ≤ 1e-6 max|b|, reported with the iteration count), and the converged
// displacement is the classical one within 0.5 % away from the surfaces. The plate is a tension
// strip, 240 × 60 spacings: the gauge (plate_support.hpp) is a plate width from the loaded ends,
// where the ends' perturbation has decayed (on a 120 × 90 plate it has not: test_shortfall).
#include <gtest/gtest.h>

#include "plate_support.hpp"

namespace perisif {
namespace {

// The surface-accurate configuration (docs/solver.md, "Free surfaces"): the position-aware
// dilatation makes θ = tr ε at the surface rows too (LPS's is 15–17 % off there), and the
// isotropic partial volumes make the bulk's deviatoric response classical (LAMMPS' rule leaves
// the square lattice 0.5 % anisotropic, which is 0.9 % of ε_yy under uniaxial stress).
const char* kSurfaceAccurate = "dilatation = \"position_aware\"\npartial_volume = \"isotropic\"";

TEST(Fire, PlateUnderTensionMatchesClassicalDisplacement) {
    const test::PlateResult r = test::plate(240, 60, kSurfaceAccurate);
    ASSERT_TRUE(r.converged) << "residual " << r.fire_residual << " after " << r.fire_iterations;
    EXPECT_LE(r.fire_residual, 1e-6);
    RecordProperty("fire_iterations", std::to_string(r.fire_iterations));
    RecordProperty("fire_residual", std::to_string(r.fire_residual));
    // Measured: ε_xx −0.22 %, ε_yy −0.07 %.
    EXPECT_LT(std::abs(r.exx), 0.005);
    EXPECT_LT(std::abs(r.eyy), 0.005);
    EXPECT_LT(r.u_error, 0.005);
}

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
    // The near-surface error of each surface treatment on the same strip (docs/solver.md): the
    // scalar corrections stiffen the surface rows, which already carry too much load under LPS
    // (measured ε_xx −1.6 % with none, −3.8 % with bond_count or volume), so the default is none;
    // the position-aware dilatation removes most of it.
    auto exx = [](const std::string& mat) {
        const test::PlateResult r = test::plate(240, 60, mat);
        EXPECT_TRUE(r.converged) << mat;
        return std::abs(r.exx);
    };
    const double none = exx("surface_correction = \"none\"");
    const double bond_count = exx("surface_correction = \"bond_count\"");
    const double volume = exx("surface_correction = \"volume\"");
    const double position_aware = exx("dilatation = \"position_aware\"");
    EXPECT_LT(none, bond_count);
    EXPECT_LT(none, volume);
    EXPECT_LT(position_aware, 0.5 * none);
    EXPECT_GT(none, 0.005); // the default LPS misses the 0.5 % here: the option is needed
}

} // namespace
} // namespace perisif
