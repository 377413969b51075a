// Tests of the J-integral module: particle fields against the kernel and exact linear fields,
// J and K from exactly imposed Williams (static) and Freund (steady moving) near-tip fields,
// J = 0 without a crack, and the crack-tip tracker on hand-cut and simulated cracks.
//
// Every imposed field comes from reference/analytical (Williams 1957; Freund 1990 §4.3), whose
// own tests check it against the field equations. Lattices: 2D, m = 3, dx = 1 mm, steel
// (E = 190 GPa, ν = 0.3, ρ = 8000 kg/m³, docs/scenes.md §2), plane strain.
#include "jintegral/jintegral.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>

#include <fmt/format.h>
#include <omp.h>

#include "analytical/analytical.hpp"
#include "fracture/fracture.hpp"
#include "integrate/integrate.hpp"
#include "loads/loads.hpp"
#include "lps/kernel.hpp"

namespace pa = perisif::analytical;
using namespace perisif;
using namespace perisif::jint;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double dx = 1e-3, delta = 3e-3;
const pa::Material steel{{190e9, 0.3, true}, 8000.0};

/// A square or rectangular plate with an optional straight notch along y = y_notch.
struct PlateSpec {
    int nx = 120, ny = 120;
    double notch_end_x = 0.06; ///< the notch runs from x = 0 to here, at y = ny·dx/2 …
    std::optional<std::array<Vec2, 2>> segment; ///< … unless given here (start, end)
    bool notch = true;
    std::string notch_mode = "cut_only";
    std::string surface_correction = "none";
    std::string extra; ///< further TOML tables
};

std::string plate_toml(const PlateSpec& p) {
    const double Lx = p.nx * dx, Ly = p.ny * dx;
    const std::array<Vec2, 2> seg =
        p.segment.value_or(std::array<Vec2, 2>{{{0.0, 0.5 * Ly}, {p.notch_end_x, 0.5 * Ly}}});
    std::string notch = p.notch
                            ? fmt::format(R"([[geometry.notch]]
name = "crack"
start = [{}, {}]
end = [{}, {}]
mode = "{}"
)",
                                          seg[0][0], seg[0][1], seg[1][0], seg[1][1], p.notch_mode)
                            : "";
    return fmt::format(R"([scene]
name = "jint"
[discretization]
dimension = 2
dx = {dx}
m = 3
[geometry]
size = [{Lx}, {Ly}]
{notch}
[material]
E = 190e9
nu = 0.3
rho = 8000
surface_correction = "{sc}"
[solver]
steps = 1
{extra}
)",
                       fmt::arg("dx", dx), fmt::arg("Lx", Lx), fmt::arg("Ly", Ly),
                       fmt::arg("notch", notch), fmt::arg("sc", p.surface_correction),
                       fmt::arg("extra", p.extra));
}

Scene plate_scene(const PlateSpec& p) {
    return parse_scene(plate_toml(p), "test_jintegral");
}

/// After u (and v) are set: θ and f by the kernel, then b = ρ a − f so that the acceleration
/// (f + b)/ρ the J-integral reads is exactly `accel` (zero: the imposed state is in equilibrium).
void impose_acceleration(Model& m, const std::vector<std::array<double, 2>>* accel) {
    lps::evaluate(m);
    for (std::size_t p = 0; p < m.size(); ++p)
        for (int c = 0; c < 2; ++c)
            m.b[c][p] = m.rho * (accel ? (*accel)[p][c] : 0.0) - m.f[c][p];
}

/// The Williams field of a tip at `tip` (crack along −x), plus a uniform T-stress σ11 = T.
void impose_williams(Model& m, pa::Williams K, Vec2 tip, double T = 0) {
    const pa::StaticCrack crack{steel.elastic, K, {{tip[0], tip[1]}, 0.0}};
    const double E = steel.elastic.E, nu = steel.elastic.nu;
    for (std::size_t p = 0; p < m.size(); ++p) {
        const auto x = m.lat.position(p);
        const auto f = pa::williams_field(crack, {x[0], x[1]});
        // Plane-strain uniaxial σ11 = T: ε11 = (1 − ν²) T/E, ε22 = −ν(1 + ν) T/E.
        m.u[0][p] = f.u.x + T * (1 - nu * nu) / E * (x[0] - tip[0]);
        m.u[1][p] = f.u.y - T * nu * (1 + nu) / E * (x[1] - tip[1]);
    }
    impose_acceleration(m, nullptr);
}

double rel(double a, double b, double scale) {
    return (a - b) / scale;
}

// ------------------------------------------------------------------------------------ fields

/// The material options of each LPS form (lps/forms.hpp) and of linear kinematics.
const std::vector<std::vector<Override>> kFormOptions = {
    {},
    {{"material.kinematics", "\"linear\""}},
    {{"material.dilatation", "\"position_aware\""}},
    {{"material.dilatation", "\"position_aware\""}, {"material.deviatoric", "\"position_aware\""}}};

class FieldsPerForm : public ::testing::TestWithParam<std::size_t> {};

TEST_P(FieldsPerForm, StressAndEnergyAreTheKernelsOwn) {
    // Same bond sums as lps::partial_stress and lps::strain_energy (kernel.hpp), for each LPS
    // form and both kinematics, here on a non-linear displacement with a crack so that every
    // kind of family appears.
    PlateSpec spec;
    spec.nx = spec.ny = 40;
    spec.notch_end_x = 0.02;
    spec.surface_correction = "volume";
    Model m = build_model(parse_scene(plate_toml(spec), "test_jintegral", kFormOptions[GetParam()]));
    ASSERT_EQ(m.linear_kinematics, GetParam() == 1);
    ASSERT_EQ(m.position_aware(), GetParam() >= 2);
    ASSERT_EQ(m.position_aware_deviatoric(), GetParam() == 3);
    for (std::size_t p = 0; p < m.size(); ++p) {
        const auto x = m.lat.position(p);
        m.u[0][p] = 1e-6 * std::sin(100 * x[0]) + 2e-4 * x[1] * x[1];
        m.u[1][p] = 3e-6 * std::cos(80 * x[1] + 50 * x[0]);
    }
    lps::evaluate(m);
    std::array<Field, 6> sigma;
    Field W;
    lps::partial_stress(m, sigma);
    lps::strain_energy(m, W);
    const ParticleFields f = compute_fields(m, {false});
    double smax = 0, wmax = 0;
    for (std::size_t p = 0; p < m.size(); ++p) {
        smax = std::max(smax, std::abs(sigma[0][p]));
        wmax = std::max(wmax, W[p]);
    }
    for (std::size_t p = 0; p < m.size(); ++p) {
        // Same arithmetic in the same order: agreement to round-off.
        for (int c : {0, 1, 2, 3})
            ASSERT_NEAR(f.stress[c][p], sigma[c][p], 1e-13 * smax) << p;
        ASSERT_NEAR(f.W[p], W[p], 1e-13 * wmax) << p;
    }
    // A window holds the same values for its sites.
    const Window w = window_around(m.lat, {0.02, 0.02}, 0.007, 0);
    EXPECT_EQ(w.size(), 14u * 14u); // centres (i + ½) dx in [13, 27] mm: i = 13 … 26
    const ParticleFields g = compute_fields(m, {false}, w);
    for (int j = w.j0; j < w.j1; ++j)
        for (int i = w.i0; i < w.i1; ++i) {
            const std::size_t p = m.lat.index(i, j, 0), l = w.local(i, j, 0);
            ASSERT_EQ(g.W[l], f.W[p]);
            ASSERT_EQ(g.stress[3][l], f.stress[3][p]);
            ASSERT_EQ(g.grad_u[1][l], f.grad_u[1][p]);
        }
}
INSTANTIATE_TEST_SUITE_P(Forms, FieldsPerForm, ::testing::Range<std::size_t>(0, kFormOptions.size()));

TEST(Fields, GradientsAreExactForLinearFieldsEvenAtCrackFaces) {
    // ∇u = (Σ ω η⊗ξ βV) K⁻¹ with K = Σ ω ξ⊗ξ βV over the intact bonds is exact for a linear
    // field on any family with an invertible K (docs/theory.md §5): faces and corners included.
    PlateSpec spec;
    spec.nx = spec.ny = 30;
    spec.notch_end_x = 0.015;
    Model m = build_model(plate_scene(spec));
    const double G[4] = {1e-4, -3e-5, 2e-5, -5e-5}, H[4] = {2.0, 0.5, -1.0, 3.0}; // xx xy yx yy
    for (std::size_t p = 0; p < m.size(); ++p) {
        const auto x = m.lat.position(p);
        m.u[0][p] = G[0] * x[0] + G[1] * x[1];
        m.u[1][p] = G[2] * x[0] + G[3] * x[1];
        m.v[0][p] = H[0] * x[0] + H[1] * x[1] + 1.0;
        m.v[1][p] = H[2] * x[0] + H[3] * x[1] - 2.0;
    }
    lps::evaluate(m);
    for (std::size_t p = 0; p < m.size(); ++p)
        m.b[1][p] = 7.0;
    const ParticleFields f = compute_fields(m, {true});
    for (std::size_t p = 0; p < m.size(); ++p) {
        for (int c = 0; c < 4; ++c) {
            ASSERT_NEAR(f.grad_u[c][p], G[c], 1e-12) << p;
            ASSERT_NEAR(f.grad_v[c][p], H[c], 1e-9) << p;
        }
        const double v2 = m.v[0][p] * m.v[0][p] + m.v[1][p] * m.v[1][p];
        ASSERT_DOUBLE_EQ(f.kinetic[p], 0.5 * m.rho * v2);
        ASSERT_DOUBLE_EQ(f.accel[1][p], (m.f[1][p] + 7.0) / m.rho);
    }
}

TEST(Fields, SkinCorrectionScalesByTheBondRatio) {
    // A particle next to a straight cut between rows loses the offsets that cross it: with
    // δ = 3dx, 5 (dj = 1) + 5 (dj = 2) + 1 (dj = 3) = 11 of the 28 (docs/theory.md §1), ratio
    // 17/28; damage stays 0 because the reference bonds are counted after the notch (model.hpp).
    PlateSpec spec;
    spec.nx = spec.ny = 30;
    spec.notch_end_x = 0.015;
    Model m = build_model(plate_scene(spec));
    impose_williams(m, {1e6, 0.4e6}, {0.015, 0.015});
    const ParticleFields raw = compute_fields(m, {false}), cor = compute_fields(m, {true});
    const std::size_t face = m.lat.index(5, 15, 0), bulk = m.lat.index(20, 22, 0);
    EXPECT_DOUBLE_EQ(raw.bond_ratio[face], 17.0 / 28.0);
    EXPECT_DOUBLE_EQ(raw.bond_ratio[bulk], 1.0);
    EXPECT_DOUBLE_EQ(raw.damage[face], 0.0);
    EXPECT_DOUBLE_EQ(cor.W[face], 17.0 / 28.0 * raw.W[face]);
    EXPECT_DOUBLE_EQ(cor.stress[0][face], 17.0 / 28.0 * raw.stress[0][face]);
    EXPECT_DOUBLE_EQ(cor.W[bulk], raw.W[bulk]);
}

TEST(Fields, NearFaceStressUnderUniaxialStrainWithAndWithoutSkinCorrection) {
    // docs/theory.md §3 asks for the near-surface stress error under uniform strain before and
    // after the correction. Uniaxial σ11 = S along the cut (traction-free faces, an exact state):
    // the partial stress of the face row (17 of 28 bonds) against S.
    PlateSpec spec;
    spec.nx = spec.ny = 30;
    spec.notch_end_x = 0.03; // a cut through the whole plate: two half plates
    Model m = build_model(plate_scene(spec));
    const double E = 190e9, nu = 0.3, S = 1e8;
    for (std::size_t p = 0; p < m.size(); ++p) {
        const auto x = m.lat.position(p);
        m.u[0][p] = (1 - nu * nu) * S / E * x[0];
        m.u[1][p] = -nu * (1 + nu) * S / E * x[1];
    }
    lps::evaluate(m);
    const ParticleFields raw = compute_fields(m, {false}), cor = compute_fields(m, {true});
    std::printf("[skin] row : ratio  σ11/S raw  corrected   σ22/S raw\n");
    for (int j = 15; j <= 18; ++j) {
        const std::size_t p = m.lat.index(15, j, 0);
        std::printf("[skin] %d   : %.3f  %.4f     %.4f      %+.4f\n", j - 14, raw.bond_ratio[p],
                    raw.stress[0][p] / S, cor.stress[0][p] / S, raw.stress[1][p] / S);
        // Without a material surface correction the rows within δ of the face carry more than
        // S (the LPS m_i normalisation over a truncated family: +35 %, +31 %, +4 %); the
        // bond-ratio scaling reduces the error in each of them (to −18 %, +3 %, 0 %).
        if (j < 18) {
            EXPECT_GT(raw.stress[0][p] / S - 1, 0.0) << j;
            EXPECT_LT(std::abs(cor.stress[0][p] / S - 1), std::abs(raw.stress[0][p] / S - 1)) << j;
        }
    }
    // A full family is exact up to the square lattice's fourth-moment anisotropy at m = 3
    // (Σ ω ξx⁴/x² βV is 0.7 % below 3 Σ ω ξx² ξy²/x² βV; measured here −0.25 %).
    EXPECT_NEAR(raw.stress[0][m.lat.index(15, 22, 0)] / S, 1.0, 5e-3);
}

// ------------------------------------------------------------------- Williams (static) fields

struct WilliamsCase {
    double K_I, K_II;
    std::string surface_correction;
};

class WilliamsField : public ::testing::TestWithParam<WilliamsCase> {};

/// Runs the three contours 2r = 5δ, 10δ, 20δ; returns the max relative K error and spread.
struct KErrors {
    double max_err = 0, spread_I = 0, spread_II = 0;
};
KErrors williams_errors(const Model& m, pa::Williams K, Vec2 tip, const FieldOptions& fo,
                        const ContourOptions& co, const char* label) {
    const ParticleFields f = compute_fields(m, fo, window_around(m.lat, tip, 32 * dx, 0));
    const double Kn = std::hypot(K.K_I, K.K_II);
    KErrors e;
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    std::string line =
        fmt::format("[williams] {:<10} K_II/K_I={:<4g}", label, K.K_I != 0 ? K.K_II / K.K_I : 1e9);
    for (double side : {5 * delta, 10 * delta, 20 * delta}) {
        const ContourResult r = evaluate_contour(m, f, {tip, 0.0, 0.0}, side, co);
        EXPECT_TRUE(r.valid) << r.invalid_reason;
        const double eI = rel(r.K_I, K.K_I, Kn), eII = rel(r.K_II, K.K_II, Kn);
        e.max_err = std::max({e.max_err, std::abs(eI), std::abs(eII)});
        lo[0] = std::min(lo[0], r.K_I), hi[0] = std::max(hi[0], r.K_I);
        lo[1] = std::min(lo[1], r.K_II), hi[1] = std::max(hi[1], r.K_II);
        line += fmt::format(" | {:2.0f}δ: K_I {:+.2f}% K_II {:+.2f}% J2 {:+.2f}%", side / delta,
                            100 * eI, 100 * eII,
                            100 * (r.J2 + 2 * K.K_I * K.K_II / m.elastic.E_prime) /
                                (Kn * Kn / m.elastic.E_prime));
    }
    e.spread_I = (hi[0] - lo[0]) / Kn;
    e.spread_II = (hi[1] - lo[1]) / Kn;
    std::printf("%s\n", line.c_str());
    return e;
}

TEST_P(WilliamsField, KWithinOnePercentOnEveryContour) {
    const WilliamsCase c = GetParam();
    PlateSpec spec; // 120 × 120, cut-only notch from the left edge to the centre (a cell corner)
    spec.surface_correction = c.surface_correction;
    Model m = build_model(plate_scene(spec));
    const Vec2 tip{0.06, 0.06};
    impose_williams(m, {c.K_I, c.K_II}, tip);
    // The J-integral's stated accuracy (docs/verification.md): 1 % of |K| on each contour, 1 %
    // spread over the contours.
    const KErrors with = williams_errors(m, {c.K_I, c.K_II}, tip, {true}, {}, "skin");
    EXPECT_LT(with.max_err, 0.01);
    EXPECT_LT(with.spread_I, 0.01);
    EXPECT_LT(with.spread_II, 0.01);
    // Without the skin correction (reported; mode II at 5δ is 3–4 % high).
    const KErrors without = williams_errors(m, {c.K_I, c.K_II}, tip, {false}, {}, "no skin");
    if (c.K_II != 0) {
        EXPECT_GT(without.max_err, with.max_err);
    }
}

INSTANTIATE_TEST_SUITE_P(
    Modes, WilliamsField,
    ::testing::Values(WilliamsCase{1e6, 0, "none"}, WilliamsCase{0, 1e6, "none"},
                      WilliamsCase{1e6, 0.5e6, "none"}, WilliamsCase{0.5e6, 1e6, "none"},
                      WilliamsCase{-0.4e6, 1e6, "none"}, // faces pressed together (sign of K_I)
                      WilliamsCase{1e6, 0.5e6, "volume"}, WilliamsCase{0, 1e6, "volume"}),
    [](const auto& info) {
        const auto& c = info.param;
        const long kI = std::lround(c.K_I / 1e5);
        const long kII = std::lround(c.K_II / 1e5);
        return fmt::format("KI{}{}_KII{}_{}", kI < 0 ? "m" : "", std::abs(kI), kII,
                           c.surface_correction);
    });

TEST(WilliamsFieldVariants, TipAtAParticleColumnAndTStress) {
    // The tip half a spacing further (on a particle column, not a cell corner), and a T-stress
    // of −2 MPa (T √(2π r)/K = −0.43 on the 5δ contour): neither changes K (Williams 1957).
    PlateSpec spec;
    spec.notch_end_x = 0.0605;
    Model m = build_model(plate_scene(spec));
    const Vec2 tip{0.0605, 0.06};
    impose_williams(m, {1e6, 0.5e6}, tip, -2e6);
    const KErrors e = williams_errors(m, {1e6, 0.5e6}, tip, {true}, {}, "col+T");
    EXPECT_LT(e.max_err, 0.01);
}

TEST(WilliamsFieldVariants, J2SeparationIsExactForPureModesOnly) {
    // ModeSeparation::J2 (docs/theory.md §6 stationary relations). The crack-face term of J_2
    // sampled by the face particles (dx/2 off the face) carries a spurious O(1) part of
    // K_I K_II (the mode-I field's tangential terms at angle π − dx/2s, integrated down to
    // s ~ dx: scale free, it does not shrink with dx); pure modes have none (W even in θ on
    // the faces). Reported for mixed modes, asserted for pure ones.
    PlateSpec spec;
    const Vec2 tip{0.06, 0.06};
    ContourOptions co;
    co.separation = ModeSeparation::J2;
    for (pa::Williams K : {pa::Williams{1e6, 0}, pa::Williams{0, 1e6}, pa::Williams{1e6, 0.5e6}}) {
        Model m = build_model(plate_scene(spec));
        impose_williams(m, K, tip);
        const KErrors e = williams_errors(m, K, tip, {true}, co, "J2 sep");
        if (K.K_I == 0 || K.K_II == 0) {
            EXPECT_LT(e.max_err, 0.01);
        }
    }
}

TEST(WilliamsFieldVariants, InclinedCrack) {
    // A cut-only crack at 30° and 45° ending at the centre, the field rotated with it, J in
    // crack axes: the faces are lattice staircases whose particles lie 0.35–0.7 dx off the
    // crack line (dx/2 for 0°), which costs up to 1 % (30°, 5δ); 1.5 % allows for it. The square
    // aligned with the crack (nearest-particle sampling) does no better (up to 0.9 % here).
    for (double deg : {30.0, 45.0}) {
        const double a = deg * pi / 180;
        const Vec2 tip{0.06, 0.06};
        PlateSpec spec;
        spec.segment = {{{tip[0] - 0.05 * std::cos(a), tip[1] - 0.05 * std::sin(a)}, tip}};
        const Scene sc = plate_scene(spec);
        for (pa::Williams K :
             {pa::Williams{1e6, 0}, pa::Williams{0, 1e6}, pa::Williams{1e6, 0.5e6}}) {
            Model m = build_model(sc);
            const pa::StaticCrack crack{steel.elastic, K, {{tip[0], tip[1]}, a}};
            for (std::size_t p = 0; p < m.size(); ++p) {
                const auto x = m.lat.position(p);
                const auto f = pa::williams_field(crack, {x[0], x[1]});
                m.u[0][p] = f.u.x;
                m.u[1][p] = f.u.y;
            }
            impose_acceleration(m, nullptr);
            const ParticleFields f = compute_fields(m, {true});
            const double Kn = std::hypot(K.K_I, K.K_II);
            for (bool aligned : {false, true}) {
                ContourOptions co;
                co.align_with_crack = aligned;
                for (double side : {5 * delta, 10 * delta, 20 * delta}) {
                    const ContourResult r = evaluate_contour(m, f, {tip, a, 0.0}, side, co);
                    ASSERT_TRUE(r.valid) << r.invalid_reason;
                    EXPECT_NEAR(r.K_I, K.K_I, 0.015 * Kn)
                        << deg << "° aligned " << aligned << " side " << side;
                    EXPECT_NEAR(r.K_II, K.K_II, 0.015 * Kn)
                        << deg << "° aligned " << aligned << " side " << side;
                    // G = J_1 cos θ + J_2 sin θ is the crack-axis J_1'.
                    EXPECT_DOUBLE_EQ(r.G, r.J1 * std::cos(a) + r.J2 * std::sin(a));
                }
            }
        }
    }
}

TEST(WilliamsFieldVariants, ThreeDimensionalSlabOnItsMiddleLayer) {
    // A periodic 3D slab (7 layers) in the plane-strain Williams state, evaluated on the middle
    // layer. The cubic m = 3 stencil's fourth moment is 9 % anisotropic (Σ ω ξx⁴/x² βV is 0.907
    // of 3 Σ ω ξx²ξy²/x² βV; 0.993 for the 2D square one): in the bulk, W of a uniaxial strain
    // is 3.3 % low, of a shear along the axes 5.9 % high and at 45° 8.8 % low (measured with
    // these fields). Mode I carries it at every contour size (−2 % in J, −1 % in K); 1.5 %
    // allows for it. It is the model's, not the J-integral's.
    const std::string toml = R"([scene]
name = "slab"
[discretization]
dimension = 3
dx = 1e-3
m = 3
layers_z = 7
[geometry]
size = [0.06, 0.06, 0.007]
[[geometry.notch]]
name = "crack"
start = [0.0, 0.03]
end = [0.03, 0.03]
mode = "cut_only"
[material]
E = 190e9
nu = 0.3
rho = 8000
[solver]
steps = 1
)";
    const Scene sc = parse_scene(toml, "slab");
    const Vec2 tip{0.03, 0.03};
    for (pa::Williams K : {pa::Williams{1e6, 0}, pa::Williams{0, 1e6}, pa::Williams{1e6, 0.5e6}}) {
        Model m = build_model(sc);
        ASSERT_EQ(m.lat.nz, 7);
        impose_williams(m, K, tip);
        const int layer = evaluation_layer(m.lat);
        EXPECT_EQ(layer, 3);
        const ParticleFields f = compute_fields(m, {true}, window_around(m.lat, tip, 0.017, layer));
        const double Kn = std::hypot(K.K_I, K.K_II);
        for (double side : {5 * delta, 10 * delta}) {
            const ContourResult r = evaluate_contour(m, f, {tip, 0.0, 0.0}, side, {});
            ASSERT_TRUE(r.valid) << r.invalid_reason;
            EXPECT_NEAR(r.K_I, K.K_I, 0.015 * Kn) << side;
            EXPECT_NEAR(r.K_II, K.K_II, 0.015 * Kn) << side;
            std::printf("[slab] K = (%.1f, %.1f) MPa√m, %2.0fδ: K_I %+.2f%%, K_II %+.2f%%\n",
                        K.K_I / 1e6, K.K_II / 1e6, side / delta, 100 * (r.K_I - K.K_I) / Kn,
                        100 * (r.K_II - K.K_II) / Kn);
        }
    }
}

// ------------------------------------------------------------------------------- no crack

TEST(NoCrack, JVanishesForUniformStrainTranslationAndRotation) {
    // A homogeneous state has a constant integrand: ∮ n dΓ = 0 holds for the trapezoidal
    // weights exactly, so J = 0 to round-off: 1e-10 of (W + κ) × side, or of the J scale of a
    // 1e-3 strain (E·1e-6 × side) when W vanishes. Rotation: exact (finite) rotation, no bond
    // stretch beyond round-off, σ ≈ W ≈ 0 but ∇u ≠ 0.
    PlateSpec spec;
    spec.nx = spec.ny = 40;
    spec.notch = false;
    const Scene sc = plate_scene(spec);
    const Vec2 c{0.02, 0.02};
    const double side = 5 * delta;
    struct State {
        const char* name;
        double g[4];
        double phi;
        double v[2];
    };
    for (const State& s : {State{"strain", {1e-3, 2e-4, -5e-4, -3e-4}, 0, {0, 0}},
                           State{"strain+velocity", {1e-3, 2e-4, -5e-4, -3e-4}, 0, {3, -1}},
                           State{"translation", {0, 0, 0, 0}, 0, {0, 0}},
                           State{"rotation", {0, 0, 0, 0}, 0.01, {0, 0}}}) {
        Model m = build_model(sc);
        for (std::size_t p = 0; p < m.size(); ++p) {
            const auto x = m.lat.position(p);
            const double X = x[0] - c[0], Y = x[1] - c[1];
            m.u[0][p] =
                s.g[0] * X + s.g[1] * Y + 1e-5 + (std::cos(s.phi) - 1) * X - std::sin(s.phi) * Y;
            m.u[1][p] =
                s.g[2] * X + s.g[3] * Y - 2e-5 + std::sin(s.phi) * X + (std::cos(s.phi) - 1) * Y;
            m.v[0][p] = s.v[0];
            m.v[1][p] = s.v[1];
        }
        impose_acceleration(m, nullptr);
        const ParticleFields f = compute_fields(m, {true});
        const double Wc =
            std::max(f.W[m.lat.index(20, 20, 0)] + f.kinetic[m.lat.index(20, 20, 0)], 190e9 * 1e-6);
        const ContourResult r = evaluate_contour(m, f, {c, 0.0, 0.0}, side, {});
        EXPECT_TRUE(r.valid) << s.name;
        EXPECT_NEAR(r.J1, 0.0, 1e-10 * Wc * side) << s.name;
        EXPECT_NEAR(r.J2, 0.0, 1e-10 * Wc * side) << s.name;
    }
}

TEST(NoCrack, ContourNearTheEdgeIsInvalid) {
    PlateSpec spec;
    spec.nx = spec.ny = 40;
    spec.notch = false;
    Model m = build_model(plate_scene(spec));
    lps::evaluate(m);
    const ParticleFields f = compute_fields(m, {true});
    // Square of side 15 mm at 9 mm from the edge: its side lies 1.5 mm inside, closer than δ.
    const ContourResult r = evaluate_contour(m, f, {{0.009, 0.02}, 0.0, 0.0}, 5 * delta, {});
    EXPECT_FALSE(r.valid);
    EXPECT_NE(r.invalid_reason.find("leaves the body"), std::string::npos);
}

// -------------------------------------------------------------------- Freund (moving) fields

struct FreundCase {
    double speed_fraction; ///< of c_s
    double K_I, K_II;
};

class FreundField : public ::testing::TestWithParam<FreundCase> {};

/// u, v = −V ∂u/∂x1 and ü = V² ∂²u/∂x1² of a crack running along +x at V (the last by a central
/// difference of the analytic ∂u/∂x1, step 1e-3 of the distance to the tip: truncation ~1e-6).
Model freund_model(const Scene& sc, const pa::SteadyCrack& crack) {
    Model m = build_model(sc);
    std::vector<std::array<double, 2>> acc(m.size());
    const double V = crack.speed;
    for (std::size_t p = 0; p < m.size(); ++p) {
        const auto x = m.lat.position(p);
        const auto f = pa::freund_field(crack, {x[0], x[1]});
        m.u[0][p] = f.u.x;
        m.u[1][p] = f.u.y;
        m.v[0][p] = f.velocity.x;
        m.v[1][p] = f.velocity.y;
        const double h =
            1e-3 * std::hypot(x[0] - crack.tip.position.x, x[1] - crack.tip.position.y);
        const auto fp = pa::freund_field(crack, {x[0] + h, x[1]}),
                   fm = pa::freund_field(crack, {x[0] - h, x[1]});
        acc[p] = {V * V * (fp.grad_u.xx - fm.grad_u.xx) / (2 * h),
                  V * V * (fp.grad_u.yx - fm.grad_u.yx) / (2 * h)};
    }
    impose_acceleration(m, &acc);
    return m;
}

TEST_P(FreundField, KWithinTwoPercentWithTheDerivedAreaTerm) {
    const FreundCase c = GetParam();
    PlateSpec spec;
    spec.surface_correction = "volume";
    const Scene sc = plate_scene(spec);
    const auto ws = pa::wave_speeds(steel);
    const double V = c.speed_fraction * ws.c_s;
    const Vec2 tip{0.06, 0.06};
    const pa::SteadyCrack crack{steel, V, {c.K_I, c.K_II}, {{tip[0], tip[1]}, 0.0}};
    const Model m = freund_model(sc, crack);
    const ParticleFields f = compute_fields(m, {true}, window_around(m.lat, tip, 32 * dx, 0));
    const double Kn = std::hypot(c.K_I, c.K_II);
    const double J_exact =
        pa::dynamic_energy_release_rate(steel, V, {c.K_I, c.K_II}); // (A_I K_I² + A_II K_II²)/2μ
    ContourOptions derived, paper, no_inertia;
    paper.paper_area_sign = true;
    no_inertia.inertia = false;
    double worst_paper = 0, worst_static = 0, worst = 0;
    std::string line =
        fmt::format("[freund] v={:.1f}c_s K_II/K_I={:g}", c.speed_fraction, c.K_II / c.K_I);
    for (double side : {5 * delta, 10 * delta, 20 * delta}) {
        const CrackFrame fr{tip, 0.0, V};
        const ContourResult r = evaluate_contour(m, f, fr, side, derived);
        const ContourResult rp = evaluate_contour(m, f, fr, side, paper);
        const ContourResult rs = evaluate_contour(m, f, fr, side, no_inertia);
        ASSERT_TRUE(r.valid && r.moving);
        const double eI = rel(r.K_I, c.K_I, Kn), eII = rel(r.K_II, c.K_II, Kn);
        // The stated accuracy for a running crack: 2 % of |K| with the running-crack relations.
        EXPECT_LT(std::abs(eI), 0.02) << side;
        EXPECT_LT(std::abs(eII), 0.02) << side;
        // The area integrand ρ(ü·u,1 − u̇·u̇,1) of a steady field vanishes pointwise
        // (u̇ = −V u,1, ü = V² u,11): the derived sign leaves a discretisation residual only.
        EXPECT_LT(std::abs(r.area_term), 0.01 * J_exact) << side;
        worst = std::max({worst, std::abs(eI), std::abs(eII)});
        worst_paper = std::max(
            {worst_paper, std::abs(rel(rp.K_I, c.K_I, Kn)), std::abs(rel(rp.K_II, c.K_II, Kn))});
        worst_static = std::max(
            {worst_static, std::abs(rel(rs.K_I, c.K_I, Kn)), std::abs(rel(rs.K_II, c.K_II, Kn))});
        line += fmt::format(
            " | {:2.0f}δ: K_I {:+.2f}% K_II {:+.2f}% area {:+.2f}%J; paper sign: K_I {:+.2f}% "
            "K_II {:+.2f}% area {:+.2f}%J; no inertia: K_I {:+.2f}% K_II {:+.2f}%",
            side / delta, 100 * eI, 100 * eII, 100 * r.area_term / J_exact,
            100 * rel(rp.K_I, c.K_I, Kn), 100 * rel(rp.K_II, c.K_II, Kn),
            100 * rp.area_term / J_exact, 100 * rel(rs.K_I, c.K_I, Kn),
            100 * rel(rs.K_II, c.K_II, Kn));
        if (c.speed_fraction >= 0.6 && c.K_II == 0) {
            // The paper's "+ρ u̇ u̇,k" turns the area term into 2∮ κ n_1 over Γ and ∂Ω_ε, which
            // does not vanish (3.4 % of J here): the test tells the two signs apart.
            EXPECT_GT(std::abs(rp.area_term), 0.02 * J_exact) << side;
        }
    }
    std::printf("%s\n", line.c_str());
    // Without κ and the area term the static J misses the inertia (1 % at 0.3 c_s, 5.6 % at
    // 0.6 c_s for mode I).
    EXPECT_GT(worst_static, worst);
}

INSTANTIATE_TEST_SUITE_P(Speeds, FreundField,
                         ::testing::Values(FreundCase{0.3, 1e6, 0}, FreundCase{0.6, 1e6, 0},
                                           FreundCase{0.3, 0.0, 1e6}, FreundCase{0.6, 0.0, 1e6},
                                           FreundCase{0.3, 1e6, 0.5e6},
                                           FreundCase{0.6, 1e6, 0.5e6}),
                         [](const auto& info) {
                             const auto& c = info.param;
                             return fmt::format(
                                 "v{}_KI{}_KII{}", int(std::lround(10 * c.speed_fraction)),
                                 int(std::lround(c.K_I / 1e5)), int(std::lround(c.K_II / 1e5)));
                         });

TEST(Freund, BelowTheThresholdTheStationaryRelationsApply) {
    // 0.04 c_s < 0.05 c_s: the static relations, with A_I = A_II (at 0.05 c_s they differ from
    // 1 − ν by 0.18 %): K within 1 %.
    PlateSpec spec;
    const auto ws = pa::wave_speeds(steel);
    const Vec2 tip{0.06, 0.06};
    const pa::SteadyCrack crack{steel, 0.04 * ws.c_s, {1e6, 0.5e6}, {{tip[0], tip[1]}, 0.0}};
    const Model m = freund_model(plate_scene(spec), crack);
    const ParticleFields f = compute_fields(m, {true});
    const ContourResult r = evaluate_contour(m, f, {tip, 0.0, crack.speed}, 10 * delta, {});
    EXPECT_FALSE(r.moving);
    EXPECT_NEAR(r.K_I, 1e6, 0.01 * std::hypot(1e6, 0.5e6));
    EXPECT_NEAR(r.K_II, 0.5e6, 0.01 * std::hypot(1e6, 0.5e6));
}

// -------------------------------------------------------------------------------- the tracker

/// The bonds of m that cross the segment a–b, broken by hand (as a running crack would).
void cut(Model& m, Vec2 a, Vec2 b) {
    Notch n;
    n.start = a;
    n.end = b;
    const std::size_t N = m.size();
    for (std::size_t k = 0; k < m.stencil.offsets.size(); ++k)
        for (std::size_t i = 0; i < N; ++i) {
            if (!m.bond[k * N + i]) continue;
            const auto x = m.lat.position(i);
            const double p[2] = {x[0], x[1]}, q[2] = {x[0] + m.stencil.offsets[k].xi[0],
                                                      x[1] + m.stencil.offsets[k].xi[1]};
            if (fracture::crosses(n, p, q)) m.bond[k * N + i] = 0;
        }
}

PlateSpec tracker_plate() {
    PlateSpec spec; // 120 × 60 mm, edge notch to x = 30 mm at y = 30 mm (between rows)
    spec.nx = 120;
    spec.ny = 60;
    spec.notch_end_x = 0.03;
    spec.notch_mode = "delete_and_cut";
    spec.extra = R"([jintegral]
enabled = true
contours = [0.015, 0.03]
reference_point = [0.0, 0.03]
)";
    return spec;
}

TEST(Tracker, WithoutDamageTheTipIsTheNotchTip) {
    const Scene sc = plate_scene(tracker_plate());
    Model m = build_model(sc);
    lps::evaluate(m);
    Evaluator ev(m, sc);
    const Evaluation e = ev.evaluate(m, 0.0);
    EXPECT_TRUE(e.tip.found);
    EXPECT_DOUBLE_EQ(e.tip.position[0], 0.03);
    EXPECT_DOUBLE_EQ(e.tip.position[1], 0.03);
    EXPECT_EQ(e.tip.length, 0.0);
    EXPECT_EQ(e.tip.speed, 0.0);
    EXPECT_FALSE(e.tip.branched);
    ASSERT_EQ(e.contours.size(), 2u);
    EXPECT_TRUE(e.contours[0].valid) << e.contours[0].invalid_reason;
}

TEST(Tracker, FollowsAnInclinedCutAndFitsAngleAndSpeed) {
    // The crack is extended by hand by 2 mm along 30° every 2 µs: speed 1000 m/s exactly.
    // Tip positions jitter by up to dx/2 on the lattice; over the fit windows (4δ of path for
    // the angle, 10δ/c_R ≈ 10.7 µs for the speed) that allows a few degrees and ~10 %.
    const Scene sc = plate_scene(tracker_plate());
    Model m = build_model(sc);
    lps::evaluate(m);
    Evaluator ev(m, sc);
    const double th = pi / 6, step = 2e-3, dt = 2e-6;
    const Vec2 a{0.03, 0.03};
    Evaluation e;
    for (int k = 0; k <= 12; ++k) {
        const double L = k * step;
        if (k > 0)
            cut(m, {a[0] + (L - step) * std::cos(th), a[1] + (L - step) * std::sin(th)},
                {a[0] + L * std::cos(th), a[1] + L * std::sin(th)});
        e = ev.evaluate(m, k * dt);
        ASSERT_TRUE(e.tip.found);
        EXPECT_FALSE(e.tip.branched) << k;
        if (k > 0) {
            // The furthest damaged particles lie within about dx of the cut's end.
            EXPECT_NEAR(e.tip.position[0], a[0] + L * std::cos(th), 1.5 * dx) << k;
            EXPECT_NEAR(e.tip.position[1], a[1] + L * std::sin(th), 1.5 * dx) << k;
        }
    }
    const double L = 12 * step;
    EXPECT_NEAR(e.tip.length, L, 2 * dx);
    EXPECT_NEAR(e.tip.angle, th, 3 * pi / 180);
    EXPECT_NEAR(e.tip.speed, step / dt, 0.1 * step / dt);
    std::printf("[tracker] inclined cut: tip (%.4f, %.4f) length %.4f m, angle %.2f°, speed %.0f "
                "m/s (exact 1000)\n",
                e.tip.position[0], e.tip.position[1], e.tip.length, e.tip.angle * 180 / pi,
                e.tip.speed);
}

TEST(Tracker, DisconnectedDamageIsIgnoredButInvalidatesAContourItLiesIn) {
    const Scene sc = plate_scene(tracker_plate());
    Model m = build_model(sc);
    lps::evaluate(m);
    cut(m, {0.03, 0.03}, {0.04, 0.03});     // the tracked crack: tip at x ≈ 40 mm
    cut(m, {0.09, 0.01}, {0.10, 0.02});     // further from the reference point, unconnected
    cut(m, {0.048, 0.033}, {0.050, 0.036}); // unconnected, inside the 30 mm contour only
    Evaluator ev(m, sc);
    const Evaluation e = ev.evaluate(m, 0.0);
    EXPECT_NEAR(e.tip.position[0], 0.04, dx);
    EXPECT_NEAR(e.tip.position[1], 0.03, dx);
    ASSERT_EQ(e.contours.size(), 2u);
    EXPECT_TRUE(e.contours[0].valid) << e.contours[0].invalid_reason;
    EXPECT_FALSE(e.contours[1].valid);
    EXPECT_NE(e.contours[1].invalid_reason.find("not connected"), std::string::npos);
}

TEST(Tracker, AContourAroundLoadedCrackFacesIsInvalid) {
    // Pressure on both faces of the notch up to 12 mm before its tip (x = 30 mm): the 15 mm
    // square (x ≥ 22.5 mm) holds none of the loaded particles, the 30 mm square (x ≥ 15 mm)
    // holds those with 15 ≤ x ≤ 18 mm, whose work the contour integral does not contain.
    PlateSpec spec = tracker_plate();
    spec.extra += R"([[set]]
name = "faces"
kind = "notch_face"
notch = "crack"
side = "both"
range = [0.0, 0.018]
[[load]]
set = "faces"
kind = "pressure"
value = 1e6
)";
    const Scene sc = plate_scene(spec);
    Model m = build_model(sc);
    lps::evaluate(m);
    Evaluator ev(m, sc);
    const Evaluation e = ev.evaluate(m, 0.0);
    ASSERT_EQ(e.contours.size(), 2u);
    EXPECT_TRUE(e.contours[0].valid) << e.contours[0].invalid_reason;
    EXPECT_FALSE(e.contours[1].valid);
    EXPECT_NE(e.contours[1].invalid_reason.find("loaded crack faces"), std::string::npos)
        << e.contours[1].invalid_reason;
    // Without the load the same contour is valid.
    const Evaluation free = Evaluator(m, plate_scene(tracker_plate())).evaluate(m, 0.0);
    EXPECT_TRUE(free.contours[1].valid) << free.contours[1].invalid_reason;
}

TEST(Tracker, TwoFrontsAreFlaggedAsBranched) {
    // Two cuts from the notch tip at ±30°, 10δ long: their ends are 10δ apart, beyond the
    // 2δ of the definition; one cut of the same length is not branched.
    const Scene sc = plate_scene(tracker_plate());
    const Vec2 a{0.03, 0.03};
    const double L = 10 * delta, th = pi / 6;
    for (bool two : {false, true}) {
        Model m = build_model(sc);
        lps::evaluate(m);
        cut(m, a, {a[0] + L * std::cos(th), a[1] + L * std::sin(th)});
        if (two) cut(m, a, {a[0] + L * std::cos(th), a[1] - L * std::sin(th)});
        Evaluator ev(m, sc);
        const Evaluation e = ev.evaluate(m, 0.0);
        EXPECT_EQ(e.tip.branched, two);
        // The tip is still the damaged particle furthest from the reference point.
        EXPECT_NEAR(e.tip.position[0], a[0] + L * std::cos(th), 1.5 * dx);
        TrackerSettings ts;
        ts.reference = {0.0, 0.03};
        ts.notch_tip = a;
        Field phi;
        fracture::damage(m, phi);
        EXPECT_EQ(find_crack(m, phi, ts).fronts.size(), two ? 2u : 1u);
    }
}

TEST(Tracker, FollowsARunningModeICrack) {
    // An 80 × 40 mm steel strip, edge notch to 20 mm, the outer rows pulled apart at ±0.3 m/s
    // for 60 µs (given s0 = 1e-3): the crack starts near step 110 and runs along y = 20 mm.
    const std::string extra = R"([fracture]
enabled = true
critical_stretch = "given"
s0 = 1e-3
no_fail = ["top", "bottom"]
[[set]]
name = "top"
kind = "box"
min = [0.0, 0.0375]
[[set]]
name = "bottom"
kind = "box"
max = [0.08, 0.0025]
[[load]]
set = "top"
kind = "velocity"
component = "y"
value = 0.3
[[load]]
set = "bottom"
kind = "velocity"
component = "y"
value = -0.3
[jintegral]
enabled = true
contours = [0.009]
reference_point = [0.0, 0.02]
)";
    // 200 steps of 3200 particles: one thread, as OpenMP's barriers cost more than the work on
    // a lattice this small (results do not depend on the thread count, kernel.hpp).
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    PlateSpec spec;
    spec.nx = 80;
    spec.ny = 40;
    spec.notch_end_x = 0.02;
    spec.notch_mode = "delete_and_cut";
    spec.extra = extra;
    const Scene sc = plate_scene(spec);
    Model m = build_model(sc);
    const LoadSet loads = bind_loads(m, sc);
    const double dt = 0.7 * stable_time_step(m, loads).dt_limit;
    Verlet verlet(m, loads, dt);
    verlet.initialize();
    Evaluator ev(m, sc);
    const double c_R = m.elastic.c_R;
    double max_speed = 0;
    Evaluation last;
    for (int s = 1; s <= 200; ++s) {
        ASSERT_TRUE(verlet.step());
        if (s % 20) continue;
        last = ev.evaluate(m, m.time);
        ASSERT_TRUE(last.tip.found);
        max_speed = std::max(max_speed, last.tip.speed);
        EXPECT_FALSE(last.tip.branched) << s;
        EXPECT_NEAR(last.tip.position[1], 0.02, dx) << s; // mode I: straight ahead
        std::printf("[run] step %3d t %.3g µs tip x %.4f length %.4f speed %6.0f m/s K_I %.3g K_II "
                    "%.2g %s\n",
                    s, m.time * 1e6, last.tip.position[0], last.tip.length, last.tip.speed,
                    last.contours[0].K_I, last.contours[0].K_II,
                    last.contours[0].valid ? "" : last.contours[0].invalid_reason.c_str());
    }
    omp_set_num_threads(threads);
    EXPECT_GT(last.tip.length, 0.02);
    EXPECT_GT(last.tip.speed, 0.0);
    EXPECT_LT(max_speed, c_R);
    EXPECT_NEAR(last.tip.angle, 0.0, 2 * pi / 180);
}

TEST(Evaluator, LocalFieldsGiveTheWholeLatticeResultsBitForBit) {
    // The evaluator forms the damage only along the crack and σ, W only on the contours' lines
    // and faces: every tip, J and K must equal those from the whole lattice's damage and fields
    // (find_crack on fracture::damage, compute_fields everywhere), bit for bit, on a running
    // crack (area term, faces, moving-crack relations), lattice-aligned and rotated squares.
    // Without inertia (the static J) it forms the gradients on the lines and faces only too.
    const std::string extra = R"([fracture]
enabled = true
critical_stretch = "given"
s0 = 1e-3
no_fail = ["top", "bottom"]
[[set]]
name = "top"
kind = "box"
min = [0.0, 0.0375]
[[set]]
name = "bottom"
kind = "box"
max = [0.08, 0.0025]
[[load]]
set = "top"
kind = "velocity"
component = "y"
value = 0.3
[[load]]
set = "bottom"
kind = "velocity"
component = "y"
value = -0.3
[jintegral]
enabled = true
contours = [0.009, 0.015]
reference_point = [0.0, 0.02]
)";
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    PlateSpec spec;
    spec.nx = 80;
    spec.ny = 40;
    spec.notch_end_x = 0.02;
    spec.notch_mode = "delete_and_cut";
    spec.extra = extra;
    const Scene sc = plate_scene(spec);
    const Model m = build_model(sc);
    const LoadSet loads = bind_loads(m, sc);
    for (int variant = 0; variant < 4; ++variant) {
        const bool rotated = variant % 2, inertia = variant < 2;
        Model mr = m;
        Verlet vr(mr, loads, 0.7 * stable_time_step(mr, loads).dt_limit);
        vr.initialize();
        Evaluator ev(mr, sc);
        ASSERT_TRUE(ev.contour_options().inertia); // a dynamic scene
        ev.contour_options().align_with_crack = rotated;
        ev.contour_options().inertia = inertia;
        int compared = 0;
        for (int s = 1; s <= 200; ++s) {
            ASSERT_TRUE(vr.step());
            if (s % 20) continue;
            const Evaluation e = ev.evaluate(mr, mr.time);
            // The tip from the whole damage field.
            Field phi;
            fracture::damage(mr, phi);
            TrackerSettings ts;
            ts.threshold = sc.jintegral.damage_threshold;
            ts.reference = sc.jintegral.reference_point;
            ts.notch_tip = {0.02, 0.02};
            ts.layer = 0;
            const CrackCluster full = find_crack(mr, phi, ts), lazy = find_crack(mr, ts);
            EXPECT_EQ(full.particles, lazy.particles) << s;
            EXPECT_EQ(full.fronts, lazy.fronts) << s;
            EXPECT_EQ(locate_tip(mr, full, ts), e.tip.position) << s;
            const ParticleFields f = compute_fields(mr, ev.field_options());
            const CrackFrame frame{e.tip.position, e.tip.angle, e.tip.speed};
            ASSERT_EQ(e.contours.size(), sc.jintegral.contours.size());
            for (std::size_t c = 0; c < e.contours.size(); ++c) {
                const ContourResult r =
                    evaluate_contour(mr, f, frame, sc.jintegral.contours[c], ev.contour_options());
                const ContourResult& q = e.contours[c];
                EXPECT_EQ(q.J1, r.J1) << s << " " << c;
                EXPECT_EQ(q.J2, r.J2) << s << " " << c;
                EXPECT_EQ(q.K_I, r.K_I) << s << " " << c;
                EXPECT_EQ(q.K_II, r.K_II) << s << " " << c;
                EXPECT_EQ(q.area_term, r.area_term) << s << " " << c;
                EXPECT_EQ(q.face_J1, r.face_J1) << s << " " << c;
                EXPECT_EQ(q.opening, r.opening) << s << " " << c;
                compared += r.valid;
            }
        }
        EXPECT_GT(compared, 10) << (rotated ? "rotated" : "aligned") << (inertia ? "" : ", static J");
    }
    omp_set_num_threads(threads);
}

TEST(Evaluator, AQuasiStaticSceneHasTheStaticJ) {
    // FIRE's velocities and residual forces are the minimiser's: a quasi-static scene's J has
    // neither the kinetic term nor the area term, whatever the state's v and f.
    PlateSpec spec;
    spec.nx = spec.ny = 40;
    spec.notch_end_x = 0.02;
    spec.extra = "[jintegral]\nenabled = true\ncontours = [0.012]\nreference_point = [0.0, 0.02]\n";
    const Scene dynamic = plate_scene(spec);
    const Scene quasi_static = parse_scene(plate_toml(spec), "test_jintegral",
                                           {{"solver.mode", "\"quasi_static\""},
                                            {"solver.load_steps", "1"},
                                            {"solver.load_increment", "1.0"}});
    Model m = build_model(quasi_static);
    impose_williams(m, {1e6, 0}, {0.02, 0.02});
    for (std::size_t p = 0; p < m.size(); ++p) { // a velocity field with a gradient
        const auto x = m.lat.position(p);
        m.v[0][p] = 0.3 * std::sin(200 * x[1]);
        m.v[1][p] = 0.2 * std::cos(150 * x[0]);
    }
    lps::evaluate(m);
    Evaluator qs(m, quasi_static), dyn(m, dynamic);
    EXPECT_FALSE(qs.contour_options().inertia);
    EXPECT_TRUE(dyn.contour_options().inertia);
    const ContourResult a = qs.evaluate(m, 0).contours.at(0), b = dyn.evaluate(m, 0).contours.at(0);
    ASSERT_TRUE(a.valid && b.valid);
    EXPECT_EQ(a.area_term, 0.0);
    EXPECT_NE(b.area_term, 0.0);
    // The static J does not see v: the same with v = 0.
    for (auto& c : m.v)
        std::fill(c.begin(), c.end(), 0.0);
    Evaluator qs0(m, quasi_static);
    const ContourResult z = qs0.evaluate(m, 0).contours.at(0);
    EXPECT_EQ(a.J1, z.J1);
    EXPECT_EQ(a.K_I, z.K_I);
    EXPECT_NE(a.J1, b.J1);
}

} // namespace
