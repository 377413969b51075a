// Unit tests of the Williams auxiliary fields (williams.hpp) and of the interaction integral on an
// imposed exact field: the pieces of the FEM references that have closed-form answers.
#include "fem_problem.hpp"
#include "williams.hpp"

#include "mechanics/geometry_factors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace perisif::fem {
namespace {

using williams::Mode;

// Case 1 material (docs/scenes.md §4, assumed): any positive E and 0 < ν < 0.5 would do.
constexpr double E = 30.2e9, nu = 0.25;
const double mu = E / (2 * (1 + nu));
const double kappa = williams::kappa(nu, false);

const double angles[] = {-3.1, -2.2, -1.0, -0.2, 0.4, 1.3, 2.5, 3.1};

TEST(FemWilliams, GradientMatchesCentralDifferences) {
    // Central differences with step 1e-6 r: truncation ~1e-12 relative, so 1e-6 is loose.
    const double r = 0.01, h = 1e-6 * r;
    for (const Mode mode : {Mode::I, Mode::II})
        for (const double th : angles) {
            const williams::Vec x{r * std::cos(th), r * std::sin(th)};
            const auto f = williams::field(mode, x, mu, kappa);
            const double scale = std::abs(f.stress[0][0]) / mu + std::abs(f.stress[0][1]) / mu +
                                 std::abs(f.stress[1][1]) / mu;
            for (int j = 0; j < 2; ++j) {
                williams::Vec xp = x, xm = x;
                xp[j] += h;
                xm[j] -= h;
                const auto fp = williams::field(mode, xp, mu, kappa);
                const auto fm = williams::field(mode, xm, mu, kappa);
                for (int i = 0; i < 2; ++i)
                    EXPECT_NEAR(f.grad[i][j], (fp.u[i] - fm.u[i]) / (2 * h), 1e-6 * scale)
                        << "mode " << int(mode) << " theta " << th << " du" << i << "/dx" << j;
            }
        }
}

TEST(FemWilliams, StressAndDisplacementAreCompatible) {
    // Plane strain: ε = (σ − ν tr σ I)/(2μ) must equal the symmetric displacement gradient
    // (docs/theory.md §8 lists the two separately; this ties them together).
    for (const Mode mode : {Mode::I, Mode::II})
        for (const double th : angles) {
            const auto f =
                williams::field(mode, {0.02 * std::cos(th), 0.02 * std::sin(th)}, mu, kappa);
            const double tr = f.stress[0][0] + f.stress[1][1];
            const double scale =
                (std::abs(f.stress[0][0]) + std::abs(f.stress[1][1])) / mu + 1e-300;
            for (int i = 0; i < 2; ++i)
                for (int j = 0; j < 2; ++j)
                    EXPECT_NEAR((f.stress[i][j] - (i == j ? nu * tr : 0)) / (2 * mu),
                                0.5 * (f.grad[i][j] + f.grad[j][i]), 1e-12 * scale);
        }
}

TEST(FemWilliams, StressIsInEquilibrium) {
    // σ_ij,j = 0 by central differences (step 1e-5 r; the second-order error is ~1e-10).
    const double r = 0.01, h = 1e-5 * r;
    for (const Mode mode : {Mode::I, Mode::II})
        for (const double th : angles) {
            const williams::Vec x{r * std::cos(th), r * std::sin(th)};
            const double s0 = std::abs(williams::field(mode, x, mu, kappa).stress[0][0]) +
                              std::abs(williams::field(mode, x, mu, kappa).stress[1][1]);
            for (int i = 0; i < 2; ++i) {
                double div = 0;
                for (int j = 0; j < 2; ++j) {
                    williams::Vec xp = x, xm = x;
                    xp[j] += h;
                    xm[j] -= h;
                    div += (williams::field(mode, xp, mu, kappa).stress[i][j] -
                            williams::field(mode, xm, mu, kappa).stress[i][j]) /
                           (2 * h);
                }
                EXPECT_NEAR(div * r, 0.0, 1e-6 * s0);
            }
        }
}

TEST(FemWilliams, CrackFacesAreTractionFreeAndOpenAsPhysicsMdSays) {
    const double r = 0.005;
    for (const Mode mode : {Mode::I, Mode::II}) {
        const auto up = williams::field(mode, {-r, +0.0}, mu, kappa); // θ = +π
        const auto lo = williams::field(mode, {-r, -0.0}, mu, kappa); // θ = −π
        const double s = 1 / std::sqrt(2 * std::numbers::pi * r);
        for (const auto* f : {&up, &lo}) {
            EXPECT_NEAR(f->stress[1][1], 0.0, 1e-12 * s);
            EXPECT_NEAR(f->stress[0][1], 0.0, 1e-12 * s);
        }
        // docs/theory.md §8: Δu2 = ((κ+1)/μ) sqrt(r/2π) K_I, Δu1 = ((κ+1)/μ) sqrt(r/2π) K_II.
        const double opening = (kappa + 1) / mu * std::sqrt(r / (2 * std::numbers::pi));
        const int c = mode == Mode::I ? 1 : 0;
        EXPECT_NEAR(up.u[c] - lo.u[c], opening, 1e-12 * opening);
        EXPECT_NEAR(up.u[1 - c] - lo.u[1 - c], 0.0, 1e-12 * opening);
    }
}

TEST(FemInteractionIntegral, ReturnsKOfAnInterpolatedWilliamsField) {
    // The exact mixed-mode field K_I u^I + K_II u^II interpolated on a Q2 slit mesh of a 0.1 m
    // square patch (32 × 32 cells) around the tip: the interaction integral must return the K
    // that built it on every ring. What is left is interpolation error of the sqrt(r) field on
    // the rings: measured 5.5e-5 (K_I), 1.7e-5 (K_II) and 7.4e-5 (J) on the smallest ring,
    // decreasing ~30× per refinement (README.md); the tolerance keeps a 4× margin.
    ExactFieldCheck c;
    c.K_I = 1.0e6;  // arbitrary, Pa m^½
    c.K_II = 0.4e6; // arbitrary, mixed mode
    c.cells_per_side = 8;
    c.refinements = 2;
    const auto rings = check_exact_williams_field(c);
    ASSERT_EQ(rings.size(), 3u);
    // J = (K_I² + K_II²)/E' (docs/theory.md §6, stationary crack).
    const double J = (c.K_I * c.K_I + c.K_II * c.K_II) / c.material.E_prime();
    for (const auto& r : rings) {
        EXPECT_NEAR(r.K_I / c.K_I, 1.0, 3e-4) << "ring " << r.side;
        EXPECT_NEAR((r.K_II - c.K_II) / c.K_I, 0.0, 3e-4) << "ring " << r.side;
        EXPECT_NEAR(r.J / J, 1.0, 3e-4) << "ring " << r.side;
    }
}

TEST(FemInteractionIntegral, ReturnsKOfASolvedPatchWithWilliamsBoundaryValues) {
    // The same field imposed on the outer boundary only and the interior solved on a 16 × 16 Q2
    // mesh graded toward the tip (8 cycles): checks the slit mesh, the assembly with hanging
    // nodes and the integral together. Measured: 2.8e-5 to 4.9e-5 (K_I), 1e-4 (J) (README.md);
    // without the tip grading the error is 8e-3, so the tolerance also guards the grading.
    ExactFieldCheck c;
    c.K_I = 0.7e6;
    c.K_II = -0.3e6;
    c.solve = true;
    c.cells_per_side = 8;
    c.refinements = 1;
    c.tip_refinements = 8;
    const auto rings = check_exact_williams_field(c);
    const double J = (c.K_I * c.K_I + c.K_II * c.K_II) / c.material.E_prime();
    for (const auto& r : rings) {
        EXPECT_NEAR(r.K_I / c.K_I, 1.0, 3e-4) << "ring " << r.side;
        EXPECT_NEAR((r.K_II - c.K_II) / c.K_I, 0.0, 3e-4) << "ring " << r.side;
        EXPECT_NEAR(r.J / J, 1.0, 5e-4) << "ring " << r.side;
    }
}

TEST(FemTada, EdgeCrackFactorAtOneFifth) {
    // docs/scenes.md §1 quotes Tada's long-strip factor F(0.2) = 1.3667.
    EXPECT_NEAR(mechanics::tada_edge_factor(0.2), 1.3667, 5e-5);
}

} // namespace
} // namespace perisif::fem
