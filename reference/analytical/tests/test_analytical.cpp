// Tests of the analytical reference solutions. These functions define "correct" for the suite, so
// each is checked against something it was not built from: a published number, an exact special
// case, an independent formula, or the field equations themselves (finite differences, contour
// integrals). Wherever possible the reference quantity is recomputed here from E, nu, rho
// directly rather than through the library's own helpers.
#include "analytical/analytical.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace pa = perisif::analytical;
using pa::Matrix2;
using pa::Tensor2;
using pa::Vec2;

namespace {

constexpr double pi = std::numbers::pi;

// Maraging steel 18Ni300 (docs/scenes.md §2) and the assumed "Case 1" rock (§4), both states.
const pa::Material steel{{190e9, 0.3, true}, 8000.0};
const pa::Material rock_stress{{30.2e9, 0.25, false}, 2500.0};

// Independent elastic constants from E, nu (textbook formulas, not the library's).
struct RefElastic {
    double mu, lambda_in_plane, lambda_3d;
};
RefElastic ref_elastic(const pa::ElasticPlane& m) {
    const double E = m.E, nu = m.nu;
    return {E / (2.0 * (1.0 + nu)),
            m.plane_strain ? E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)) : E * nu / (1.0 - nu * nu),
            E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))};
}
// Plane strain: sigma = E/((1+nu)(1-2nu)) [(1-nu) e11 + nu e22, ...]; plane stress:
// sigma = E/(1-nu^2) [e11 + nu e22, ...]; both sigma12 = E/(1+nu) e12.
Tensor2 ref_hooke(const pa::ElasticPlane& m, const Matrix2& g) {
    const double E = m.E, nu = m.nu, e12 = 0.5 * (g.xy + g.yx);
    if (m.plane_strain) {
        const double c = E / ((1.0 + nu) * (1.0 - 2.0 * nu));
        return {c * ((1.0 - nu) * g.xx + nu * g.yy), c * ((1.0 - nu) * g.yy + nu * g.xx),
                E / (1.0 + nu) * e12};
    }
    const double c = E / (1.0 - nu * nu);
    return {c * (g.xx + nu * g.yy), c * (g.yy + nu * g.xx), E / (1.0 + nu) * e12};
}

double norm(Vec2 v) {
    return std::hypot(v.x, v.y);
}
double norm(const Tensor2& t) {
    return std::sqrt(t.xx * t.xx + t.yy * t.yy + 2.0 * t.xy * t.xy);
}
double norm(const Matrix2& m) {
    return std::sqrt(m.xx * m.xx + m.xy * m.xy + m.yx * m.yx + m.yy * m.yy);
}
Vec2 operator-(Vec2 a, Vec2 b) {
    return {a.x - b.x, a.y - b.y};
}
Vec2 operator+(Vec2 a, Vec2 b) {
    return {a.x + b.x, a.y + b.y};
}
Vec2 operator*(double s, Vec2 a) {
    return {s * a.x, s * a.y};
}
Tensor2 operator-(const Tensor2& a, const Tensor2& b) {
    return {a.xx - b.xx, a.yy - b.yy, a.xy - b.xy};
}
Matrix2 operator-(const Matrix2& a, const Matrix2& b) {
    return {a.xx - b.xx, a.xy - b.xy, a.yx - b.yx, a.yy - b.yy};
}
Vec2 rotate(Vec2 v, double a) {
    return {std::cos(a) * v.x - std::sin(a) * v.y, std::sin(a) * v.x + std::cos(a) * v.y};
}
Vec2 traction(const Tensor2& s, Vec2 n) {
    return {s.xx * n.x + s.xy * n.y, s.xy * n.x + s.yy * n.y};
}
Vec2 times(const Matrix2& m, Vec2 e) {
    return {m.xx * e.x + m.xy * e.y, m.yx * e.x + m.yy * e.y};
}

// Gauss–Legendre rule on [-1, 1] (Newton on P_n; Golub & Welsch give the same nodes).
struct Rule {
    std::vector<double> x, w;
};
Rule gauss_legendre(int n) {
    Rule q;
    for (int i = 0; i < n; ++i) {
        double z = std::cos(pi * (i + 0.75) / (n + 0.5)), dp = 0.0;
        for (int it = 0; it < 100; ++it) {
            double p0 = 1.0, p1 = z;
            for (int j = 2; j <= n; ++j) {
                const double p2 = ((2.0 * j - 1.0) * z * p1 - (j - 1.0) * p0) / j;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (z * p1 - p0) / (z * z - 1.0);
            const double dz = p1 / dp;
            z -= dz;
            if (std::abs(dz) < 1e-16) break;
        }
        q.x.push_back(z);
        q.w.push_back(2.0 / ((1.0 - z * z) * dp * dp));
    }
    return q;
}
// Composite Gauss–Legendre of f over [a, b].
double integrate(const std::function<double(double)>& f, double a, double b, int panels = 16) {
    static const Rule q = gauss_legendre(24);
    double sum = 0.0;
    const double h = (b - a) / panels;
    for (int p = 0; p < panels; ++p) {
        const double c = a + (p + 0.5) * h;
        for (std::size_t i = 0; i < q.x.size(); ++i)
            sum += 0.5 * h * q.w[i] * f(c + 0.5 * h * q.x[i]);
    }
    return sum;
}

// Evaluation points around a tip: radii r and angles kept clear of the faces by `margin`.
std::vector<Vec2> ring_points(double r, double margin, int n = 13) {
    std::vector<Vec2> pts;
    for (int i = 0; i < n; ++i) {
        const double th = -pi + margin + (2.0 * (pi - margin)) * i / (n - 1);
        pts.push_back({r * std::cos(th), r * std::sin(th)});
    }
    return pts;
}

const pa::Williams mixed{1.3e6, -0.7e6};
const pa::CrackTip tilted{{0.3, -0.2}, 0.7};

} // namespace

// =============================================================================== 1. wave speeds
TEST(WaveSpeeds, SteelMatchesPhysicsDoc) {
    const pa::WaveSpeeds w = pa::wave_speeds(steel);
    // docs/theory.md §6 [derived] and docs/scenes.md §2, quoted to 0.1 m/s.
    EXPECT_NEAR(w.c_d, 5654.3, 0.05);
    EXPECT_NEAR(w.c_s, 3022.4, 0.05);
    EXPECT_NEAR(w.c_R, 2803.0, 0.05);
}

TEST(WaveSpeeds, RayleighRatioForNu03) {
    // docs/theory.md §6: nu = 0.3 (plane strain) gives c_R = 0.927413 c_s.
    const double k = std::sqrt((1.0 - 2.0 * 0.3) / (2.0 * (1.0 - 0.3))); // c_s/c_d, plane strain
    EXPECT_NEAR(pa::rayleigh_ratio(k), 0.927413, 5e-7);
}

TEST(WaveSpeeds, PoissonSolidHasClosedForm) {
    // lambda = mu (nu = 1/4): the Rayleigh cubic factorises, c_R^2/c_s^2 = 2 - 2/sqrt(3)
    // (Rayleigh 1885; Achenbach, Wave Propagation in Elastic Solids, §5.11).
    const double k = std::sqrt(1.0 / 3.0);
    EXPECT_NEAR(pa::rayleigh_ratio(k), std::sqrt(2.0 - 2.0 / std::sqrt(3.0)), 1e-14);
}

TEST(WaveSpeeds, RootSatisfiesBothFormsOfTheRayleighEquation) {
    for (double nu : {-0.9, -0.5, 0.0, 0.2, 0.3, 0.4, 0.49}) {
        SCOPED_TRACE(nu);
        const double k2 = (1.0 - 2.0 * nu) / (2.0 * (1.0 - nu));
        const double c = pa::rayleigh_ratio(std::sqrt(k2));
        const double xi = c * c;
        ASSERT_GT(xi, 0.0);
        ASSERT_LT(xi, 1.0);
        // The equation as stated, and its rationalised cubic
        // xi^3 - 8 xi^2 + (24 - 16 k^2) xi - 16 (1 - k^2) = 0 (Achenbach §5.11).
        EXPECT_NEAR((2.0 - xi) * (2.0 - xi), 4.0 * std::sqrt(1.0 - k2 * xi) * std::sqrt(1.0 - xi),
                    1e-14);
        EXPECT_NEAR(xi * xi * xi - 8.0 * xi * xi + (24.0 - 16.0 * k2) * xi - 16.0 * (1.0 - k2), 0.0,
                    1e-13);
    }
}

TEST(WaveSpeeds, PlaneStressIsPlaneStrainWithEffectiveNu) {
    // Generalised plane stress with nu has the in-plane equations of plane strain with
    // nu' = nu/(1 + nu), same mu; its c_d is the plate speed sqrt(E/(rho (1 - nu^2))).
    const pa::WaveSpeeds w = pa::wave_speeds(rock_stress);
    const double E = 30.2e9, nu = 0.25, rho = 2500.0, nu_eff = nu / (1.0 + nu);
    EXPECT_NEAR(w.c_d, std::sqrt(E / (rho * (1.0 - nu * nu))), 1e-9 * w.c_d);
    EXPECT_NEAR(w.c_s, std::sqrt(E / (2.0 * (1.0 + nu) * rho)), 1e-9 * w.c_s);
    const double k_eff = std::sqrt((1.0 - 2.0 * nu_eff) / (2.0 * (1.0 - nu_eff)));
    EXPECT_NEAR(w.c_R / w.c_s, pa::rayleigh_ratio(k_eff), 1e-14);
}

TEST(WaveSpeeds, RejectsUnphysicalInput) {
    EXPECT_THROW(pa::wave_speeds(pa::Material{{190e9, 0.5, true}, 8000.0}), std::domain_error);
    EXPECT_THROW(pa::wave_speeds(pa::Material{{190e9, 0.3, true}, 0.0}), std::domain_error);
    EXPECT_THROW(pa::rayleigh_ratio(0.9), std::domain_error); // c_s/c_d > sqrt(3)/2
}

// ========================================================================== 2. geometry factors
TEST(GeometryFactors, TadaEdgeStripMatchesCasesDoc) {
    EXPECT_NEAR(pa::tada_edge_factor(0.2), 1.3667, 5e-5); // docs/scenes.md §1
}

TEST(GeometryFactors, TadaEdgeTendsToTheHalfPlaneEdgeCrack) {
    // Edge crack in a half-plane: F = 1.1215 (Koiter 1965; Wigglesworth 1957); Tada's formula
    // gives 0.752 + 0.37 = 1.122 at a/W -> 0.
    EXPECT_NEAR(pa::tada_edge_factor(0.0), 1.122, 1e-12);
    EXPECT_NEAR(pa::tada_edge_factor(1e-6), 1.1215, 1e-3);
}

TEST(GeometryFactors, BrownSrawleyPolynomial) {
    EXPECT_NEAR(pa::brown_srawley_edge_factor(0.2), 1.3707, 5e-5); // docs/scenes.md §1
    EXPECT_DOUBLE_EQ(pa::brown_srawley_edge_factor(0.0), 1.12);    // leading coefficient
    // Hand arithmetic: 1.12 - 0.0462 + 0.422 - 0.17376 + 0.048624 = 1.370664.
    EXPECT_NEAR(pa::brown_srawley_edge_factor(0.2), 1.370664, 1e-12);
}

TEST(GeometryFactors, TadaAndBrownSrawleyAgreeWhereBothHold) {
    // Each is stated to within 0.5 % of the boundary-collocation results (Tada handbook) for
    // a/W <= 0.6, so they can differ by ~1 %; allow 1.2 %. Beyond 0.6 the polynomial fails.
    // (Between 0.02 and 0.08 they differ by up to 1.3 %: one of the two claims is loose there.)
    for (double al = 0.1; al <= 0.6 + 1e-12; al += 0.05) {
        SCOPED_TRACE(al);
        EXPECT_NEAR(pa::tada_edge_factor(al) / pa::brown_srawley_edge_factor(al), 1.0, 0.012);
    }
    // Both approach the half-plane value 1.1215 (Koiter 1965) within 0.5 % as a/W -> 0.
    EXPECT_NEAR(pa::tada_edge_factor(0.01), 1.1215, 0.005 * 1.1215);
    EXPECT_NEAR(pa::brown_srawley_edge_factor(0.01), 1.1215, 0.005 * 1.1215);
    EXPECT_GT(pa::tada_edge_factor(0.8) / pa::brown_srawley_edge_factor(0.8), 1.1);
}

TEST(GeometryFactors, PaperComparisonFormulas) {
    // tan(pi/10) = sqrt(1 - 2/sqrt(5)) (exact), so the tangent factor at a/W = 0.2 is
    // sqrt(tan(pi/10)/(pi/10)), computed here without std::tan.
    const double tan18 = std::sqrt(1.0 - 2.0 / std::sqrt(5.0));
    EXPECT_NEAR(pa::tangent_factor(0.2), std::sqrt(tan18 / (pi / 10.0)), 1e-14);
    EXPECT_DOUBLE_EQ(pa::tangent_factor(0.0), 1.0); // limit tan(x)/x -> 1
    // Paper Eq. 15 at sigma = 1 MPa, a = 40 mm: 1.12 * sqrt(0.04 pi) = 0.3970297 MPa sqrt(m).
    EXPECT_NEAR(pa::paper_edge_K_half_plane(1e6, 0.04), 0.3970297e6, 0.1);
    // Eq. 16 at a/W = 0.2 (docs/scenes.md §1 scene): sigma sqrt(pi a) times the factor above.
    EXPECT_NEAR(pa::paper_edge_K_tangent(1e6, 0.04, 0.2),
                1e6 * std::sqrt(0.04 * pi) * std::sqrt(tan18 / (pi / 10.0)), 1e-6);
    // docs/scenes.md §1: 1.122 x the tangent factor lies 17 % (16.5 %) below Tada's strip factor.
    const double deficit = 1.0 - 1.122 * pa::tangent_factor(0.2) / pa::tada_edge_factor(0.2);
    EXPECT_GT(deficit, 0.16);
    EXPECT_LT(deficit, 0.175);
}

TEST(GeometryFactors, CentreCrackCorrections) {
    // Griffith: F = 1 for a crack in an infinite plate.
    EXPECT_DOUBLE_EQ(pa::feddersen_centre_factor(0.0), 1.0);
    EXPECT_DOUBLE_EQ(pa::tada_centre_factor(0.0), 1.0);
    // sec(pi/4) = sqrt(2): Feddersen F(0.5) = 2^(1/4); Tada's adds (1 - 0.025/4 + 0.06/16).
    EXPECT_NEAR(pa::feddersen_centre_factor(0.5), std::pow(2.0, 0.25), 1e-15);
    EXPECT_NEAR(pa::tada_centre_factor(0.5), 0.9975 * std::pow(2.0, 0.25), 1e-15);
    for (double al = 0.05; al <= 0.9 + 1e-12; al += 0.05) {
        SCOPED_TRACE(al);
        const double tada = pa::tada_centre_factor(al);
        // Feddersen is within 0.3 % of Tada's refined form for 2a/W <= 0.7 (Tada handbook).
        if (al <= 0.7 + 1e-12) {
            EXPECT_NEAR(pa::feddersen_centre_factor(al) / tada, 1.0, 3e-3);
        }
        // A strip with free edges is more compliant than the exact periodic array of cracks
        // (Koiter/Irwin: F = sqrt((W/(pi a)) tan(pi a/W)) = tangent_factor(2a/W)).
        EXPECT_GT(tada, pa::tangent_factor(al));
    }
    EXPECT_NEAR(pa::stress_intensity(2e6, 0.1, 1.5), 1.5 * 2e6 * std::sqrt(0.1 * pi), 1e-8);
    EXPECT_THROW(pa::tada_centre_factor(1.0), std::domain_error);
    EXPECT_THROW(pa::tada_edge_factor(-0.1), std::domain_error);
}

// ================================================================= 3. partially pressurised crack
TEST(PressurisedCentreCrack, CasesDocValue) {
    // docs/scenes.md §3: a = 1.5 m, b = 0.75 m: K_I = 0.7236 p;
    // exactly sqrt(1.5 pi)/3 (arcsin = pi/6).
    const double K = pa::partially_pressurised_K({1.5, 0.75, 1.0});
    EXPECT_NEAR(K, 0.7236, 5e-5);
    EXPECT_NEAR(K, std::sqrt(1.5 * pi) / 3.0, 1e-15);
}

TEST(PressurisedCentreCrack, FullyLoadedIsGriffith) {
    EXPECT_NEAR(pa::partially_pressurised_K({0.2, 0.2, 3e6}), 3e6 * std::sqrt(pi * 0.2), 1e-7);
}

TEST(PressurisedCentreCrack, EqualsIntegralOfPointForceGreensFunction) {
    // A pair of point forces P on the faces at x = s gives K(+a) = (P/sqrt(pi a)) sqrt((a+s)/(a-s))
    // (Tada handbook, centre crack with point loads); integrate p ds over |s| < b.
    const double a = 1.5, p = 10e6;
    for (double b : {0.1, 0.5, 0.75, 1.2, 1.4}) {
        SCOPED_TRACE(b);
        const double K = integrate(
            [&](double s) { return p / std::sqrt(pi * a) * std::sqrt((a + s) / (a - s)); }, -b, b);
        EXPECT_NEAR(pa::partially_pressurised_K({a, b, p}), K, 1e-10 * K);
    }
}

// ====================================================================== 4. Williams near-tip
// fields
namespace {
const pa::StaticCrack williams_cases[] = {
    {steel.elastic, mixed, {{0.0, 0.0}, 0.0}},
    {steel.elastic, mixed, tilted},
    {rock_stress.elastic, {-0.4e6, 2.1e6}, {{-1.0, 2.0}, -2.4}},
};
// Field scales at radius r: stress K/sqrt(2 pi r), displacement K sqrt(r)/mu.
double kmax(const pa::Williams& K) {
    return std::max(std::abs(K.K_I), std::abs(K.K_II));
}
} // namespace

TEST(Williams, StressAheadOfTipDefinesK) {
    // Irwin's definition: sigma22 = K_I/sqrt(2 pi r), sigma12 = K_II/sqrt(2 pi r) on theta = 0.
    const pa::StaticCrack c{steel.elastic, mixed, {{0, 0}, 0.0}};
    for (double r : {1e-4, 0.01, 1.0}) {
        const pa::TipField f = pa::williams_field(c, {r, 0.0});
        EXPECT_NEAR(f.stress.yy, mixed.K_I / std::sqrt(2 * pi * r), 1e-12 * std::abs(f.stress.yy));
        EXPECT_NEAR(f.stress.xy, mixed.K_II / std::sqrt(2 * pi * r), 1e-12 * std::abs(f.stress.xy));
    }
}

TEST(Williams, GradientMatchesFiniteDifference) {
    for (const auto& c : williams_cases) {
        for (double r : {2e-3, 0.5}) {
            const double h = 1e-6 * r,
                         scale = kmax(c.K) / (ref_elastic(c.elastic).mu * std::sqrt(r));
            for (Vec2 p : ring_points(r, 0.05)) {
                const Vec2 x = c.tip.position + rotate(p, c.tip.angle);
                const auto u = [&](Vec2 y) { return pa::williams_field(c, y).u; };
                const Vec2 dx = (1.0 / (2 * h)) * (u(x + Vec2{h, 0}) - u(x - Vec2{h, 0}));
                const Vec2 dy = (1.0 / (2 * h)) * (u(x + Vec2{0, h}) - u(x - Vec2{0, h}));
                const Matrix2 g = pa::williams_field(c, x).grad_u;
                EXPECT_LT(norm(g - Matrix2{dx.x, dy.x, dx.y, dy.y}), 1e-7 * scale);
            }
        }
    }
}

TEST(Williams, StressIsHookeOfTheGradient) {
    // The displacement formulas (with kappa) and the stress formulas are independent in
    // docs/theory.md §8; C : eps(grad u) == sigma ties them together, for each plane state.
    for (const auto& c : williams_cases) {
        for (Vec2 p : ring_points(0.01, 0.0, 17)) { // includes the faces theta = ±pi
            const Vec2 x = c.tip.position + rotate(p, c.tip.angle);
            const pa::TipField f = pa::williams_field(c, x);
            const double scale = kmax(c.K) / std::sqrt(2 * pi * 0.01);
            EXPECT_LT(norm(f.stress - ref_hooke(c.elastic, f.grad_u)), 1e-12 * scale);
            const RefElastic e = ref_elastic(c.elastic);
            const double szz =
                c.elastic.plane_strain ? e.lambda_3d * (f.grad_u.xx + f.grad_u.yy) : 0.0;
            EXPECT_NEAR(f.stress_zz, szz, 1e-12 * scale);
        }
    }
}

TEST(Williams, EquilibriumByFiniteDifference) {
    for (const auto& c : williams_cases) {
        for (double r : {2e-3, 0.5}) {
            const double h = 1e-5 * r, scale = kmax(c.K) / std::sqrt(2 * pi * r) / r;
            for (Vec2 p : ring_points(r, 0.05)) {
                const Vec2 x = c.tip.position + rotate(p, c.tip.angle);
                const auto s = [&](Vec2 y) { return pa::williams_field(c, y).stress; };
                const Tensor2 sx1 = s(x + Vec2{h, 0}), sx0 = s(x - Vec2{h, 0});
                const Tensor2 sy1 = s(x + Vec2{0, h}), sy0 = s(x - Vec2{0, h});
                const double fx = (sx1.xx - sx0.xx + sy1.xy - sy0.xy) / (2 * h);
                const double fy = (sx1.xy - sx0.xy + sy1.yy - sy0.yy) / (2 * h);
                EXPECT_LT(std::hypot(fx, fy), 1e-7 * scale);
            }
        }
    }
}

TEST(Williams, CrackFacesAreTractionFree) {
    for (const auto& c : williams_cases) {
        for (double r : {1e-3, 0.2}) {
            // Just off each face (1e-12 r) so that rounding in the rotation cannot swap the face.
            for (double side : {1.0, -1.0}) {
                const Vec2 p{-r, side * 1e-12 * r};
                const pa::TipField f =
                    pa::williams_field(c, c.tip.position + rotate(p, c.tip.angle));
                const Vec2 n = rotate({0.0, side}, c.tip.angle);
                EXPECT_LT(norm(traction(f.stress, n)), 1e-10 * kmax(c.K) / std::sqrt(2 * pi * r));
                // ...while the in-plane face stress sigma11 = -+ 2 K_II/sqrt(2 pi r) is not zero.
                EXPECT_GT(norm(f.stress), 1.0 * std::abs(c.K.K_II) / std::sqrt(2 * pi * r));
            }
        }
    }
}

TEST(Williams, OpeningDisplacement) {
    for (const auto& c : williams_cases) {
        const double r = 0.004;
        const double E_prime =
            c.elastic.plane_strain ? c.elastic.E / (1 - c.elastic.nu * c.elastic.nu) : c.elastic.E;
        // Textbook COD (Anderson 2005, §2.6): Delta u = (8 K/E') sqrt(r/2pi), both plane states.
        const double factor = 8.0 / E_prime * std::sqrt(r / (2 * pi));
        const Vec2 d = pa::williams_opening(c.elastic, c.K, r);
        EXPECT_NEAR(d.y, factor * c.K.K_I, 1e-12 * factor * kmax(c.K));
        EXPECT_NEAR(d.x, factor * c.K.K_II, 1e-12 * factor * kmax(c.K));
        // The same jump from the fields on the two faces, in the local frame.
        const auto u_face = [&](double side) {
            const Vec2 x = c.tip.position + rotate({-r, side * 1e-12 * r}, c.tip.angle);
            return rotate(pa::williams_field(c, x).u, -c.tip.angle);
        };
        const Vec2 jump = u_face(1.0) - u_face(-1.0);
        EXPECT_LT(norm(jump - d), 1e-9 * norm(d));
        // And back: K from the opening.
        const pa::Williams K = pa::williams_from_opening(c.elastic, d, r);
        EXPECT_NEAR(K.K_I, c.K.K_I, 1e-9 * kmax(c.K));
        EXPECT_NEAR(K.K_II, c.K.K_II, 1e-9 * kmax(c.K));
    }
    // Negative K_I is interpenetration (docs/theory.md §6, Kalthoff–Winkler).
    EXPECT_LT(pa::williams_opening(steel.elastic, {-1e6, 0.0}, 1e-3).y, 0.0);
}

TEST(Williams, StrainEnergyMatchesComplianceForm) {
    // W = (1/2E)[s11^2 + s22^2 + s33^2 - 2 nu (s11 s22 + s22 s33 + s33 s11) + 2 (1 + nu) s12^2],
    // isotropic compliance, with s33 = nu (s11 + s22) in plane strain and 0 in plane stress.
    for (const auto& c : williams_cases) {
        for (Vec2 p : ring_points(0.03, 0.0, 9)) {
            const pa::TipField f = pa::williams_field(c, c.tip.position + rotate(p, c.tip.angle));
            const double E = c.elastic.E, nu = c.elastic.nu;
            const double a = f.stress.xx, b = f.stress.yy, s12 = f.stress.xy;
            const double s33 = c.elastic.plane_strain ? nu * (a + b) : 0.0;
            const double W = (a * a + b * b + s33 * s33 - 2 * nu * (a * b + b * s33 + s33 * a) +
                              2 * (1 + nu) * s12 * s12) /
                             (2 * E);
            EXPECT_NEAR(f.strain_energy, W, 1e-12 * W);
        }
    }
}

TEST(Williams, RotatedTipRotatesTheFields) {
    const pa::StaticCrack local{steel.elastic, mixed, {{0, 0}, 0.0}};
    const pa::StaticCrack moved{steel.elastic, mixed, tilted};
    const double a = tilted.angle, c = std::cos(a), s = std::sin(a);
    for (Vec2 p : ring_points(0.02, 0.1)) {
        const pa::TipField f0 = pa::williams_field(local, p);
        const pa::TipField f1 = pa::williams_field(moved, tilted.position + rotate(p, a));
        EXPECT_LT(norm(f1.u - rotate(f0.u, a)), 1e-12 * norm(f0.u));
        // sigma' = R sigma R^T written out.
        const Tensor2 sr{c * c * f0.stress.xx - 2 * c * s * f0.stress.xy + s * s * f0.stress.yy,
                         s * s * f0.stress.xx + 2 * c * s * f0.stress.xy + c * c * f0.stress.yy,
                         c * s * (f0.stress.xx - f0.stress.yy) + (c * c - s * s) * f0.stress.xy};
        EXPECT_LT(norm(f1.stress - sr), 1e-12 * norm(f0.stress));
        EXPECT_NEAR(f1.strain_energy, f0.strain_energy, 1e-12 * f0.strain_energy); // invariant
    }
}

namespace {
// J_e = closed integral over the circle of radius r around the tip of
// [(W + T) n.e - t.(grad u e)] ds, with e the crack direction (docs/theory.md §6;
// Freund 1990 §5.2).
template <class FieldAt>
double circle_J(const pa::CrackTip& tip, double r, Vec2 e, FieldAt field) {
    return integrate(
        [&](double th) {
            const Vec2 p{r * std::cos(th), r * std::sin(th)};
            const Vec2 n = rotate({std::cos(th), std::sin(th)}, tip.angle);
            const auto [energy, stress, grad] = field(tip.position + rotate(p, tip.angle));
            const Vec2 t = traction(stress, n), gu = times(grad, e);
            return ((energy) * (n.x * e.x + n.y * e.y) - (t.x * gu.x + t.y * gu.y)) * r;
        },
        -pi, pi);
}
struct Sample {
    double energy;
    Tensor2 stress;
    Matrix2 grad;
};
} // namespace

TEST(Williams, JIntegralEqualsIrwin) {
    // Irwin: J = (K_I^2 + K_II^2)/E' (docs/theory.md §6), on any circle (the fields are r^(-1/2)).
    for (const auto& c : williams_cases) {
        const double E_prime =
            c.elastic.plane_strain ? c.elastic.E / (1 - c.elastic.nu * c.elastic.nu) : c.elastic.E;
        const double G = (c.K.K_I * c.K.K_I + c.K.K_II * c.K.K_II) / E_prime;
        EXPECT_NEAR(pa::static_energy_release_rate(c.elastic, c.K), G, 1e-12 * G);
        const Vec2 e1 = rotate({1, 0}, c.tip.angle), e2 = rotate({0, 1}, c.tip.angle);
        const auto at = [&](Vec2 x) {
            const pa::TipField f = pa::williams_field(c, x);
            return Sample{f.strain_energy, f.stress, f.grad_u};
        };
        for (double r : {1e-3, 0.3}) {
            EXPECT_NEAR(circle_J(c.tip, r, e1, at), G, 1e-10 * G);
            // docs/theory.md §6 [derived]: the circle part of J_2 is -2 K_I K_II/E'.
            EXPECT_NEAR(circle_J(c.tip, r, e2, at), -2 * c.K.K_I * c.K.K_II / E_prime, 1e-10 * G);
        }
    }
}

TEST(Williams, RejectsTheTipItself) {
    const pa::StaticCrack c{steel.elastic, mixed, tilted};
    EXPECT_THROW(pa::williams_field(c, tilted.position), std::domain_error);
}

// ================================================================== 5. moving-crack functions
namespace {
// Independent wave speeds for steel (plane strain) and the direct (cancelling) formulas.
struct Direct {
    double beta1, beta2, D, A_I, A_II;
};
Direct direct_functions(const pa::Material& m, double v) {
    const RefElastic e = ref_elastic(m.elastic);
    const double cd = std::sqrt((e.lambda_in_plane + 2 * e.mu) / m.rho),
                 cs = std::sqrt(e.mu / m.rho);
    Direct d;
    d.beta1 = std::sqrt(1 - v * v / (cd * cd));
    d.beta2 = std::sqrt(1 - v * v / (cs * cs));
    d.D = 4 * d.beta1 * d.beta2 - (1 + d.beta2 * d.beta2) * (1 + d.beta2 * d.beta2);
    d.A_I = d.beta1 * (1 - d.beta2 * d.beta2) / d.D;
    d.A_II = d.beta2 * (1 - d.beta2 * d.beta2) / d.D;
    return d;
}
} // namespace

TEST(MovingCrackFunctions, StaticLimit) {
    // A_I, A_II -> 1 - nu (plane strain), 1/(1 + nu) (plane stress): docs/theory.md §6, and the
    // second follows from G = K^2/E with E' = E in plane stress.
    const double cs = pa::wave_speeds(steel).c_s, cs2 = pa::wave_speeds(rock_stress).c_s;
    for (double v : {0.0, 1e-6 * cs}) {
        const pa::MovingCrackFunctions f = pa::moving_crack_functions(steel, v);
        EXPECT_NEAR(f.A_I, 1 - 0.3, 1e-11);
        EXPECT_NEAR(f.A_II, 1 - 0.3, 1e-11);
    }
    for (double v : {0.0, 1e-6 * cs2}) {
        const pa::MovingCrackFunctions f = pa::moving_crack_functions(rock_stress, v);
        EXPECT_NEAR(f.A_I, 1 / 1.25, 1e-11);
        EXPECT_NEAR(f.A_II, 1 / 1.25, 1e-11);
    }
    // (The direct formula of direct_functions() would lose ~eps/(v/c_s)^2 = 1e-4 here: D is a
    // difference of O(1) terms. Hence the rationalised form in the library.)
}

TEST(MovingCrackFunctions, MatchDirectFormulaAtFiniteSpeed) {
    const double cR = pa::wave_speeds(steel).c_R;
    for (double frac : {0.05, 0.2, 0.4, 0.6, 0.8, 0.95}) {
        SCOPED_TRACE(frac);
        const pa::MovingCrackFunctions f = pa::moving_crack_functions(steel, frac * cR);
        const Direct d = direct_functions(steel, frac * cR);
        EXPECT_NEAR(f.beta1, d.beta1, 1e-14);
        EXPECT_NEAR(f.beta2, d.beta2, 1e-14);
        EXPECT_NEAR(f.D, d.D, 1e-13);
        EXPECT_NEAR(f.A_I, d.A_I, 1e-10 * d.A_I);
        EXPECT_NEAR(f.A_II, d.A_II, 1e-10 * d.A_II);
        EXPECT_GT(f.D, 0.0);
        EXPECT_GT(f.A_I, 0.7); // increasing from the static 1 - nu
        EXPECT_GT(f.A_II, 0.7);
    }
}

TEST(MovingCrackFunctions, MonotoneWithASimplePoleAtRayleigh) {
    const double cR = pa::wave_speeds(steel).c_R;
    double prev_I = 0.0, prev_II = 0.0;
    for (int i = 0; i <= 40; ++i) {
        const pa::MovingCrackFunctions f = pa::moving_crack_functions(steel, 0.999 * cR * i / 40);
        EXPECT_GT(f.A_I, prev_I);
        EXPECT_GT(f.A_II, prev_II);
        prev_I = f.A_I;
        prev_II = f.A_II;
    }
    // D has a simple zero at c_R, so A ~ 1/(c_R - v): 100 times closer, 100 times larger.
    // The next term of the Laurent series shifts the ratio by O(1e-5) relative here.
    const pa::MovingCrackFunctions far = pa::moving_crack_functions(steel, cR * (1 - 1e-5));
    const pa::MovingCrackFunctions near = pa::moving_crack_functions(steel, cR * (1 - 1e-7));
    EXPECT_GT(near.A_I, 1e5);
    EXPECT_NEAR(near.A_I / far.A_I, 100.0, 0.05);
    EXPECT_NEAR(near.A_II / far.A_II, 100.0, 0.05);
    EXPECT_THROW(pa::moving_crack_functions(steel, cR), std::domain_error);
    EXPECT_THROW(pa::moving_crack_functions(steel, 1.01 * cR), std::domain_error);
    EXPECT_THROW(pa::moving_crack_functions(steel, -1.0), std::domain_error);
}

TEST(MovingCrackFunctions, DynamicEnergyReleaseRate) {
    const double cR = pa::wave_speeds(steel).c_R, mu = ref_elastic(steel.elastic).mu;
    // v -> 0: Irwin's (K_I^2 + K_II^2)/E'.
    EXPECT_NEAR(pa::dynamic_energy_release_rate(steel, 0.0, mixed),
                pa::static_energy_release_rate(steel.elastic, mixed),
                1e-12 * pa::static_energy_release_rate(steel.elastic, mixed));
    const Direct d = direct_functions(steel, 0.5 * cR);
    const double G = (d.A_I * mixed.K_I * mixed.K_I + d.A_II * mixed.K_II * mixed.K_II) / (2 * mu);
    EXPECT_NEAR(pa::dynamic_energy_release_rate(steel, 0.5 * cR, mixed), G, 1e-10 * G);
}

// =============================================================== 6. Freund steady-state fields
namespace {
pa::SteadyCrack steady(const pa::Material& m, double frac_cR, pa::Williams K = mixed,
                       pa::CrackTip tip = tilted) {
    return {m, frac_cR * pa::wave_speeds(m).c_R, K, tip};
}
const double speeds[] = {0.01, 0.2, 0.5, 0.8, 0.95}; // fractions of c_R

// Freund (1990) §4.3 printed forms (as re-derived in analytical.hpp), in the local tip frame.
struct Printed {
    Vec2 u;
    Tensor2 s;
};
Printed freund_printed(const pa::Material& m, double v, const pa::Williams& K, Vec2 p) {
    const Direct d = direct_functions(m, v);
    const double b1 = d.beta1, b2 = d.beta2, D = d.D, mu = ref_elastic(m.elastic).mu;
    const double rd = std::hypot(p.x, b1 * p.y), td = std::atan2(b1 * p.y, p.x);
    const double rs = std::hypot(p.x, b2 * p.y), ts = std::atan2(b2 * p.y, p.x);
    const double s = 1 + b2 * b2, q = std::sqrt(2 * pi);
    const double cd = std::cos(td / 2), sd = std::sin(td / 2), cs = std::cos(ts / 2),
                 ss = std::sin(ts / 2);
    const double KI = K.K_I, KII = K.K_II;
    Printed o;
    o.u.x = 2 * KI / (mu * D * q) * (s * std::sqrt(rd) * cd - 2 * b1 * b2 * std::sqrt(rs) * cs) +
            2 * KII * b2 / (mu * D * q) * (2 * std::sqrt(rd) * sd - s * std::sqrt(rs) * ss);
    o.u.y = 2 * KI * b1 / (mu * D * q) * (-s * std::sqrt(rd) * sd + 2 * std::sqrt(rs) * ss) +
            2 * KII / (mu * D * q) * (2 * b1 * b2 * std::sqrt(rd) * cd - s * std::sqrt(rs) * cs);
    const double id = 1 / std::sqrt(rd), is = 1 / std::sqrt(rs);
    o.s.xx =
        KI * s / (D * q) * ((1 + 2 * b1 * b1 - b2 * b2) * cd * id - 4 * b1 * b2 / s * cs * is) -
        2 * b2 * KII / (D * q) * ((1 + 2 * b1 * b1 - b2 * b2) * sd * id - s * ss * is);
    o.s.yy = KI * s / (D * q) * (-s * cd * id + 4 * b1 * b2 / s * cs * is) +
             2 * b2 * s * KII / (D * q) * (sd * id - ss * is);
    o.s.xy = 2 * b1 * s * KI / (D * q) * (sd * id - ss * is) +
             KII / (D * q) * (4 * b1 * b2 * cd * id - s * s * cs * is);
    return o;
}
} // namespace

TEST(Freund, MatchesPrintedFormulas) {
    for (double frac : speeds) {
        SCOPED_TRACE(frac);
        const pa::SteadyCrack c = steady(steel, frac);
        for (double r : {1e-3, 0.1}) {
            const double mu = ref_elastic(steel.elastic).mu;
            for (Vec2 p : ring_points(r, 1e-9, 15)) { // faces included, 1e-9 rad inside
                const Printed ref = freund_printed(steel, c.speed, c.K, p);
                const pa::MovingTipField f =
                    pa::freund_field(c, tilted.position + rotate(p, tilted.angle));
                const Vec2 u_loc = rotate(f.u, -tilted.angle);
                EXPECT_LT(norm(u_loc - ref.u), 1e-10 * kmax(c.K) * std::sqrt(r) / mu);
                const double a = -tilted.angle, co = std::cos(a), si = std::sin(a);
                const Tensor2 sg = f.stress;
                const Tensor2 s_loc{co * co * sg.xx - 2 * co * si * sg.xy + si * si * sg.yy,
                                    si * si * sg.xx + 2 * co * si * sg.xy + co * co * sg.yy,
                                    co * si * (sg.xx - sg.yy) + (co * co - si * si) * sg.xy};
                EXPECT_LT(norm(s_loc - ref.s), 1e-9 * kmax(c.K) / std::sqrt(r));
            }
        }
    }
}

TEST(Freund, StressAheadOfTipDefinesK) {
    // (d): sigma22 = K_I/sqrt(2 pi r) for mode I and sigma12 = K_II/sqrt(2 pi r) for mode II on
    // theta = 0, at every speed (Freund 1990, definition of the dynamic K).
    for (double frac : speeds) {
        for (pa::Williams K : {pa::Williams{2e6, 0.0}, pa::Williams{0.0, 2e6}}) {
            const pa::MovingTipField f =
                pa::freund_field(steady(steel, frac, K, {{0, 0}, 0.0}), {0.01, 0.0});
            const double s0 = 2e6 / std::sqrt(2 * pi * 0.01);
            EXPECT_NEAR(f.stress.yy, K.K_I / std::sqrt(2 * pi * 0.01), 1e-12 * s0);
            EXPECT_NEAR(f.stress.xy, K.K_II / std::sqrt(2 * pi * 0.01), 1e-12 * s0);
        }
    }
}

TEST(Freund, GradientAndVelocityMatchFiniteDifferences) {
    for (double frac : speeds) {
        SCOPED_TRACE(frac);
        const pa::SteadyCrack c = steady(steel, frac);
        const double r = 0.01, h = 1e-6 * r, mu = ref_elastic(steel.elastic).mu;
        const double scale = kmax(c.K) / (mu * std::sqrt(r));
        const Vec2 e = rotate({1, 0}, c.tip.angle);
        for (Vec2 p : ring_points(r, 0.05)) {
            const Vec2 x = c.tip.position + rotate(p, c.tip.angle);
            const auto u = [&](Vec2 y) { return pa::freund_field(c, y).u; };
            const Vec2 dx = (1.0 / (2 * h)) * (u(x + Vec2{h, 0}) - u(x - Vec2{h, 0}));
            const Vec2 dy = (1.0 / (2 * h)) * (u(x + Vec2{0, h}) - u(x - Vec2{0, h}));
            const pa::MovingTipField f = pa::freund_field(c, x);
            EXPECT_LT(norm(f.grad_u - Matrix2{dx.x, dy.x, dx.y, dy.y}), 1e-7 * scale);
            // du/dt at a fixed point: move the tip by ±v dt along its direction.
            const double dt = h / c.speed;
            pa::SteadyCrack later = c, earlier = c;
            later.tip.position = c.tip.position + (c.speed * dt) * e;
            earlier.tip.position = c.tip.position - (c.speed * dt) * e;
            const Vec2 udot =
                (1.0 / (2 * dt)) * (pa::freund_field(later, x).u - pa::freund_field(earlier, x).u);
            EXPECT_LT(norm(f.velocity - udot), 1e-7 * scale * c.speed);
            EXPECT_NEAR(f.kinetic_energy, 0.5 * steel.rho * norm(f.velocity) * norm(f.velocity),
                        1e-12 * f.kinetic_energy);
        }
    }
}

TEST(Freund, SatisfiesElastodynamicsInTheMovingFrame) {
    // (a): mu lap u + (lambda + mu) grad div u = rho v^2 d2u/dx1^2 (x1 along the motion), by
    // second differences of u; and div sigma = rho v^2 d(grad u e)/dx1 by first differences of
    // the returned stress and gradient. Lamé constants recomputed from E, nu.
    for (const pa::Material& m : {steel, rock_stress}) {
        const RefElastic el = ref_elastic(m.elastic);
        const double lam = el.lambda_in_plane, mu = el.mu;
        for (double frac : speeds) {
            SCOPED_TRACE(frac);
            const pa::SteadyCrack c = steady(m, frac);
            const double v = c.speed;
            const Vec2 e = rotate({1, 0}, c.tip.angle);
            for (double r : {2e-3, 0.4}) {
                const double scale_u = kmax(c.K) / std::sqrt(r) / r; // mu * |u|/r^2
                for (Vec2 p : ring_points(r, 0.1)) {
                    const Vec2 x = c.tip.position + rotate(p, c.tip.angle);
                    const auto u = [&](Vec2 y) { return pa::freund_field(c, y).u; };
                    const double h = 2e-4 * r;
                    const Vec2 ex{h, 0}, ey{0, h}, u0 = u(x);
                    const Vec2 uxx = (1 / (h * h)) * (u(x + ex) - 2.0 * u0 + u(x - ex));
                    const Vec2 uyy = (1 / (h * h)) * (u(x + ey) - 2.0 * u0 + u(x - ey));
                    const Vec2 uxy = (1 / (4 * h * h)) * (u(x + ex + ey) - u(x + ex - ey) -
                                                          u(x - ex + ey) + u(x - ex - ey));
                    const Vec2 ue = (1 / (h * h)) * (u(x + h * e) - 2.0 * u0 + u(x - h * e));
                    // grad div u = (u1,11 + u2,21, u1,12 + u2,22)
                    const Vec2 gdiv{uxx.x + uxy.y, uxy.x + uyy.y};
                    const Vec2 lhs = mu * (uxx + uyy) + (lam + mu) * gdiv;
                    const Vec2 rhs = (m.rho * v * v) * ue;
                    EXPECT_LT(norm(lhs - rhs), 1e-5 * scale_u);
                    EXPECT_GT(norm(rhs), 1e-3 * scale_u * frac * frac); // inertia is not zero

                    const double hs = 1e-5 * r;
                    const auto f = [&](Vec2 y) { return pa::freund_field(c, y); };
                    const pa::MovingTipField fx1 = f(x + Vec2{hs, 0}), fx0 = f(x - Vec2{hs, 0});
                    const pa::MovingTipField fy1 = f(x + Vec2{0, hs}), fy0 = f(x - Vec2{0, hs});
                    const Vec2 divs{
                        (fx1.stress.xx - fx0.stress.xx + fy1.stress.xy - fy0.stress.xy) / (2 * hs),
                        (fx1.stress.xy - fx0.stress.xy + fy1.stress.yy - fy0.stress.yy) / (2 * hs)};
                    const pa::MovingTipField fe1 = f(x + hs * e), fe0 = f(x - hs * e);
                    const Vec2 acc =
                        (m.rho * v * v / (2 * hs)) * (times(fe1.grad_u, e) - times(fe0.grad_u, e));
                    EXPECT_LT(norm(divs - acc), 1e-7 * scale_u);
                }
            }
        }
    }
}

TEST(Freund, CrackFacesAreTractionFree) {
    // (b) at every speed, both faces, both modes.
    for (double frac : speeds) {
        const pa::SteadyCrack c = steady(steel, frac);
        for (double r : {1e-3, 0.2}) {
            for (double side : {1.0, -1.0}) {
                const Vec2 p{-r, side * 1e-12 * r};
                const pa::MovingTipField f =
                    pa::freund_field(c, c.tip.position + rotate(p, c.tip.angle));
                const Vec2 n = rotate({0.0, side}, c.tip.angle);
                EXPECT_LT(norm(traction(f.stress, n)), 1e-9 * kmax(c.K) / std::sqrt(2 * pi * r));
            }
        }
    }
}

TEST(Freund, StaticLimitIsWilliams) {
    // (c): the moving fields tend to the static Williams fields (docs/theory.md §8) as v -> 0; they
    // are written without cancellation, so v = 0 itself gives Williams to rounding, and the
    // difference shrinks as (v/c_s)^2 (the speed enters through beta^2 = 1 - v^2/c^2).
    const double cs = pa::wave_speeds(steel).c_s, mu = ref_elastic(steel.elastic).mu;
    const pa::StaticCrack st{steel.elastic, mixed, tilted};
    // Largest difference over two rings, relative to K sqrt(r)/mu, K/(mu sqrt(r)), K/sqrt(r).
    const auto max_difference = [&](double v) {
        const pa::SteadyCrack c{steel, v, mixed, tilted};
        double d = 0.0;
        for (double r : {1e-3, 0.3}) {
            for (Vec2 p : ring_points(r, 0.0, 15)) {
                const Vec2 x = tilted.position + rotate(p, tilted.angle);
                const pa::MovingTipField f = pa::freund_field(c, x);
                const pa::TipField w = pa::williams_field(st, x);
                d = std::max({d, norm(f.u - w.u) / (kmax(mixed) * std::sqrt(r) / mu),
                              norm(f.grad_u - w.grad_u) / (kmax(mixed) / (mu * std::sqrt(r))),
                              norm(f.stress - w.stress) / (kmax(mixed) / std::sqrt(r))});
            }
        }
        return d;
    };
    EXPECT_LT(max_difference(0.0), 1e-14);
    EXPECT_LT(max_difference(1e-4 * cs), 1e-7); // brief: ~1e-4 at 1e-4 c_s; measured 4.4e-9
    EXPECT_NEAR(max_difference(2e-2 * cs) / max_difference(1e-2 * cs), 4.0, 0.05);
}

namespace {
// J along a square of half-side r (corners (±r, ±r)) around the tip, from face to face.
template <class FieldAt>
double square_J(const pa::CrackTip& tip, double r, FieldAt field) {
    const Vec2 e = rotate({1, 0}, tip.angle);
    // Segments in the local frame, counter-clockwise, each with its outward normal.
    struct Seg {
        Vec2 a, b, n;
    };
    // Start and end 1e-12 r off the faces so that rounding cannot put them on the wrong face.
    const double off = 1e-12 * r;
    const Seg segs[] = {{{-r, -off}, {-r, -r}, {-1, 0}},
                        {{-r, -r}, {r, -r}, {0, -1}},
                        {{r, -r}, {r, r}, {1, 0}},
                        {{r, r}, {-r, r}, {0, 1}},
                        {{-r, r}, {-r, off}, {-1, 0}}};
    double J = 0.0;
    for (const Seg& s : segs) {
        const double len = norm(s.b - s.a);
        J += integrate(
            [&](double t) {
                const Vec2 p = s.a + t * (s.b - s.a);
                const Vec2 n = rotate(s.n, tip.angle);
                const auto [energy, stress, grad] = field(tip.position + rotate(p, tip.angle));
                const Vec2 tr = traction(stress, n), gu = times(grad, e);
                return (energy * (n.x * e.x + n.y * e.y) - (tr.x * gu.x + tr.y * gu.y)) * len;
            },
            0.0, 1.0, 32);
    }
    return J;
}
} // namespace

TEST(Freund, DynamicJEqualsNishiokaAtluri) {
    // (e): the energy flux into a steadily moving tip, J = closed integral of
    // [(W + T) n1 - t.u,1] ds (Freund 1990 §5.3), equals (A_I K_I^2 + A_II K_II^2)/(2 mu) with A
    // from the direct formulas. On a circle and on a square: path independent.
    for (const pa::Material& m : {steel, rock_stress}) {
        const double mu = ref_elastic(m.elastic).mu;
        for (double frac : speeds) {
            SCOPED_TRACE(frac);
            for (pa::Williams K : {mixed, pa::Williams{1e6, 0}, pa::Williams{0, 1e6}}) {
                const pa::SteadyCrack c = steady(m, frac, K);
                const Direct d = direct_functions(m, c.speed);
                const double G = (d.A_I * K.K_I * K.K_I + d.A_II * K.K_II * K.K_II) / (2 * mu);
                EXPECT_NEAR(pa::dynamic_energy_release_rate(m, c.speed, K), G, 1e-10 * G);
                const auto at = [&](Vec2 x) {
                    const pa::MovingTipField f = pa::freund_field(c, x);
                    return Sample{f.strain_energy + f.kinetic_energy, f.stress, f.grad_u};
                };
                const Vec2 e = rotate({1, 0}, c.tip.angle);
                for (double r : {1e-3, 0.2}) {
                    EXPECT_NEAR(circle_J(c.tip, r, e, at), G, 1e-9 * G);
                    EXPECT_NEAR(square_J(c.tip, r, at), G, 1e-8 * G);
                }
            }
        }
    }
}

TEST(Freund, OpeningDisplacement) {
    for (double frac : {0.0, 0.2, 0.5, 0.8, 0.95}) {
        SCOPED_TRACE(frac);
        const pa::SteadyCrack c = steady(steel, frac);
        const double r = 0.003;
        const Vec2 d = pa::moving_opening(steel, c.speed, c.K, r);
        const auto u_face = [&](double side) {
            const Vec2 x = c.tip.position + rotate({-r, side * 1e-12 * r}, c.tip.angle);
            return rotate(pa::freund_field(c, x).u, -c.tip.angle);
        };
        EXPECT_LT(norm(u_face(1.0) - u_face(-1.0) - d), 1e-9 * norm(d));
        const pa::Williams K = pa::moving_from_opening(steel, c.speed, d, r);
        EXPECT_NEAR(K.K_I, c.K.K_I, 1e-9 * kmax(c.K));
        EXPECT_NEAR(K.K_II, c.K.K_II, 1e-9 * kmax(c.K));
    }
    // v = 0 is Williams' opening.
    const Vec2 d0 = pa::moving_opening(steel, 0.0, mixed, 0.01);
    EXPECT_LT(norm(d0 - pa::williams_opening(steel.elastic, mixed, 0.01)), 1e-12 * norm(d0));
}
