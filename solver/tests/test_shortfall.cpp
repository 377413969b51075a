// Requirements of issue 3 that the solver does not meet yet (ctest label `shortfall`, outside CI,
// kept runnable and visible; docs/verification-status.md has the diagnosis):
// - FIRE on a plate under uniform tension: measured 0.70 % (ε_xx) and 2.4 % (ε_yy) off on a
//   120 × 90 plate against the issue's 0.5 %. Not FIRE's convergence: a CG solve of the linear
//   problem to 1e-10 first (below) gives the same strains. On a 60 × 30 plate the errors were
//   −1.9 % / −0.8 %: the near-surface layers of an LPS body respond differently from the bulk,
//   and the end and surface perturbations reach the measuring region. Measured in detail: on
//   long plates (240 × 60, 360 × 40) the centre carries σ_xx = 0.980 σ and 0.970 σ (σ_yy = 0),
//   i.e. the rows under each free surface carry the load of 0.6 extra bulk rows; on 120 × 90
//   the ends still act at the centre (σ_yy = −0.011 σ). The cause is LPS's dilatation
//   θ = (d/m_i) Σ ω |ξ| e β V, exact only for an isotropic family: in the three rows under a
//   free surface it is 15–17 % high under a strain along the surface and 15–17 % low across
//   it. A scalar factor on the deviatoric stiffness (both implemented corrections) cannot undo
//   a direction-dependent dilatation. The position-aware dilatation (material.dilatation)
//   makes θ exact everywhere; what it leaves is below.
#include <cmath>

#include <gtest/gtest.h>

#include "integrate/integrate.hpp"
#include "loads/loads.hpp"
#include "lps/kernel.hpp"
#include "test_support.hpp"
#include "wave_support.hpp"

namespace perisif {
namespace {

/// A 2D plane-strain plate n × ny (dx = 1 mm, m = 3) under traction σ on ±x, free elsewhere,
/// solved by CG then FIRE; returns the interior strains' relative errors against classical
/// (ε_xx = σ(1 − ν²)/E, ε_yy = −σ ν (1 + ν)/E), from displacement differences between the
/// quarter points.
struct PlateErrors {
    double exx = NAN, eyy = NAN;
};
PlateErrors plate(int n, int ny, const std::string& material) {
    // 2D plane strain plate, traction σ on ±x faces, free elsewhere: ε_xx = σ(1 − ν²)/E,
    // ε_yy = −σ ν (1 + ν)/E (classical plane strain, uniaxial stress).
    const double dx = 1e-3, sigma = 10e6;
    Scene sc =
        test::scene_from(test::block_scene(2, n, ny, 1, dx, 3.0,
                                           fmt::format(R"(
[[set]]
name = "left"
kind = "box"
max = [{0}, 1]
[[set]]
name = "right"
kind = "box"
min = [{1}, -1]
[[load]]
set = "left"
kind = "traction"
face = "-x"
component = "x"
value = {2}
[[load]]
set = "right"
kind = "traction"
face = "+x"
component = "x"
value = {3}
[solver]
mode = "quasi_static"
load_increment = 1.0
load_steps = 1
)",
                                                       1.01 * dx, (n - 1.01) * dx, -sigma, sigma),
                                           material));
    Model m = build_model(sc);
    LoadSet loads = bind_loads(m, sc);
    EXPECT_NEAR(loads.loads[1].total_force_per_value, ny * dx, 1e-12); // the edge's length
    const StableStep lim = stable_time_step(m, loads);
    loads.body_force(m, 0.0, 1.0);
    FireSettings fs;
    fs.dt = 0.7 * lim.dt_limit;
    fs.tolerance = 1e-6;
    fs.max_iterations = 200000;
    const PredictorResult pr = linear_predictor(m, loads, 1e-10, 20000);
    std::printf("CG predictor: %d iterations, residual %.2e\n", pr.iterations,
                pr.relative_residual);
    EXPECT_LE(pr.relative_residual, 1e-10);
    const FireResult r = fire_minimize(m, loads, fs);
    EXPECT_TRUE(r.converged) << "residual " << r.residual << " after " << r.iterations;
    if (!r.converged) return {};
    EXPECT_LE(r.residual, 1e-6);
    const double E = m.elastic.mu * 2 * 1.3, nu = 0.3;
    const double exx = sigma * (1 - nu * nu) / E, eyy = -sigma * nu * (1 + nu) / E;
    // Strain from displacement differences between interior points (away from surfaces by
    // more than 2δ, where the surface layer's stiffness differs).
    const int a = n / 4, bx = 3 * n / 4, jy = ny / 2, ya = ny / 4, yb = 3 * ny / 4;
    const double mx =
        (m.u[0][m.lat.index(bx, jy, 0)] - m.u[0][m.lat.index(a, jy, 0)]) / ((bx - a) * dx);
    const double my =
        (m.u[1][m.lat.index(n / 2, yb, 0)] - m.u[1][m.lat.index(n / 2, ya, 0)]) / ((yb - ya) * dx);
    std::printf("plate %d x %d %s: FIRE %ld iterations, residual %.2e; eps_xx err %.3f %%, "
                "eps_yy err %.3f %%\n",
                n, ny, material.c_str(), r.iterations, r.residual, 100 * (mx / exx - 1),
                100 * (my / eyy - 1));
    return {mx / exx - 1, my / eyy - 1};
}

TEST(Fire, PlateUnderTensionMatchesClassicalStrain) {
    // The issue's 0.5 %. Measured 0.70 % / 2.4 % with LPS (the surface rows' dilatation).
    const PlateErrors e = plate(120, 90, "");
    EXPECT_LT(std::abs(e.exx), 0.005);
    EXPECT_LT(std::abs(e.eyy), 0.005);
}

TEST(Fire, PlateUnderTensionPositionAware) {
    // With the position-aware dilatation the surface rows carry their share: measured 0.79 % /
    // 1.77 % on 120 × 90 (the loaded ends still act at the centre of so short a plate) and
    // 0.03 % / 0.52 % on 240 × 60, where what is left of ε_yy is the square lattice's own
    // fourth-moment anisotropy at m = 3 (Stencil.FourthMomentSetsTheDefault: 0.995).
    const PlateErrors e = plate(240, 60, "dilatation = \"position_aware\"");
    EXPECT_LT(std::abs(e.exx), 0.005);
    EXPECT_LT(std::abs(e.eyy), 0.005);
}

} // namespace
} // namespace perisif
