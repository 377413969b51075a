#include "analytical/analytical.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>

namespace perisif::analytical {
namespace {

constexpr double pi = std::numbers::pi;

void require(bool ok, const std::string& what) {
    if (!ok) throw std::domain_error("perisif::analytical: " + what);
}

void check_elastic(const ElasticPlane& m) {
    require(m.E > 0.0, "E must be positive");
    require(m.nu > -1.0 && m.nu < 0.5, "nu must lie in (-1, 1/2)");
}

// Rotation between the global axes and the local tip frame (x1 along tip.angle).
struct Frame {
    double c, s;
    Vec2 origin;
    explicit Frame(const CrackTip& tip)
        : c(std::cos(tip.angle)), s(std::sin(tip.angle)), origin(tip.position) {}
    Vec2 to_local(Vec2 x) const {
        const double dx = x.x - origin.x, dy = x.y - origin.y;
        return {c * dx + s * dy, -s * dx + c * dy};
    }
    Vec2 to_global(Vec2 v) const { return {c * v.x - s * v.y, s * v.x + c * v.y}; }
    // R M R^T with R = [[c, -s], [s, c]].
    Matrix2 to_global(const Matrix2& m) const {
        const double a = c * m.xx - s * m.yx, b = c * m.xy - s * m.yy; // first row of R M
        const double d = s * m.xx + c * m.yx, e = s * m.xy + c * m.yy; // second row of R M
        return {a * c - b * s, a * s + b * c, d * c - e * s, d * s + e * c};
    }
    Tensor2 to_global(const Tensor2& t) const {
        const Matrix2 g = to_global(Matrix2{t.xx, t.xy, t.xy, t.yy});
        return {g.xx, g.yy, g.xy};
    }
};

// In-plane Hooke's law with the in-plane Lamé constants.
Tensor2 hooke(const Lame& l, const Matrix2& g) {
    const double tr = g.xx + g.yy;
    return {l.lambda * tr + 2.0 * l.mu * g.xx, l.lambda * tr + 2.0 * l.mu * g.yy,
            l.mu * (g.xy + g.yx)};
}

double strain_energy(const Tensor2& s, const Matrix2& g) {
    return 0.5 * (s.xx * g.xx + s.yy * g.yy + s.xy * (g.xy + g.yx));
}

double stress_zz(const ElasticPlane& m, const Tensor2& s) {
    return m.plane_strain ? m.nu * (s.xx + s.yy) : 0.0;
}

// Fields in the local tip frame.
struct LocalField {
    Vec2 u;
    Matrix2 grad;
    Tensor2 stress;
};

// Williams fields, physics.md §8. u_i = (1/2mu) sqrt(r/2pi) g_i(theta); the gradient follows from
// du/dr = u/(2r) and the theta-derivatives g_i' written out below.
LocalField williams_local(const Williams& K, double kappa, double mu, Vec2 p) {
    const double r = std::hypot(p.x, p.y);
    require(r > 0.0, "field evaluated at the crack tip");
    const double th = std::atan2(p.y, p.x);
    const double ch = std::cos(0.5 * th), sh = std::sin(0.5 * th);
    const double c1 = std::cos(th), s1 = std::sin(th);
    const double c3 = std::cos(1.5 * th), s3 = std::sin(1.5 * th);

    // Angular shape functions and their theta-derivatives, mode I and mode II.
    const double gI1 = ch * (kappa - c1), gI2 = sh * (kappa - c1);
    const double dgI1 = -0.5 * sh * (kappa - c1) + ch * s1;
    const double dgI2 = 0.5 * ch * (kappa - c1) + sh * s1;
    const double gII1 = sh * (kappa + 2.0 + c1), gII2 = -ch * (kappa - 2.0 + c1);
    const double dgII1 = 0.5 * ch * (kappa + 2.0 + c1) - sh * s1;
    const double dgII2 = 0.5 * sh * (kappa - 2.0 + c1) + ch * s1;

    const double pre = std::sqrt(r / (2.0 * pi)) / (2.0 * mu);
    LocalField f;
    f.u = {pre * (K.K_I * gI1 + K.K_II * gII1), pre * (K.K_I * gI2 + K.K_II * gII2)};
    const Vec2 du_dr{f.u.x / (2.0 * r), f.u.y / (2.0 * r)};
    const Vec2 du_dth{pre * (K.K_I * dgI1 + K.K_II * dgII1), pre * (K.K_I * dgI2 + K.K_II * dgII2)};
    // d/dx = cos(th) d/dr - sin(th)/r d/dth, d/dy = sin(th) d/dr + cos(th)/r d/dth.
    f.grad = {c1 * du_dr.x - s1 / r * du_dth.x, s1 * du_dr.x + c1 / r * du_dth.x,
              c1 * du_dr.y - s1 / r * du_dth.y, s1 * du_dr.y + c1 / r * du_dth.y};

    const double sI = K.K_I / std::sqrt(2.0 * pi * r), sII = K.K_II / std::sqrt(2.0 * pi * r);
    f.stress = {sI * ch * (1.0 - sh * s3) - sII * sh * (2.0 + ch * c3),
                sI * ch * (1.0 + sh * s3) + sII * sh * ch * c3,
                sI * ch * sh * c3 + sII * ch * (1.0 - sh * s3)};
    return f;
}

TipField assemble(const ElasticPlane& m, const Frame& frame, const LocalField& f) {
    TipField out;
    out.u = frame.to_global(f.u);
    out.grad_u = frame.to_global(f.grad);
    out.stress = frame.to_global(f.stress);
    out.stress_zz = stress_zz(m, f.stress);
    out.strain_energy = strain_energy(f.stress, f.grad);
    return out;
}

// The speed-dependent terms in a form free of cancellation as v -> 0 (see analytical.hpp):
// b = v^2/c_s^2, k2 = c_s^2/c_d^2, D = b * D_hat.
struct SpeedTerms {
    double b, k2, beta1, beta2, den, N, D_hat;
};
SpeedTerms speed_terms(const Material& m, double v) {
    const WaveSpeeds w = wave_speeds(m);
    require(v >= 0.0 && v < w.c_R, "crack speed must lie in [0, c_R)");
    SpeedTerms t;
    t.k2 = (w.c_s / w.c_d) * (w.c_s / w.c_d);
    t.b = (v / w.c_s) * (v / w.c_s);
    t.beta1 = std::sqrt(1.0 - t.k2 * t.b);
    t.beta2 = std::sqrt(1.0 - t.b);
    // 16 beta1^2 beta2^2 - (2 - b)^4 = b N(b): the rationalised numerator of D.
    t.den = 4.0 * t.beta1 * t.beta2 + (2.0 - t.b) * (2.0 - t.b);
    t.N = 16.0 * (1.0 - t.k2) + t.b * ((16.0 * t.k2 - 24.0) + t.b * (8.0 - t.b));
    require(t.N > 0.0, "crack speed indistinguishable from c_R");
    t.D_hat = t.N / t.den;
    return t;
}

} // namespace

// ----------------------------------------------------------------------------- elastic constants
Lame in_plane_lame(const ElasticPlane& m) {
    check_elastic(m);
    const double mu = m.E / (2.0 * (1.0 + m.nu));
    const double lambda = m.plane_strain ? m.E * m.nu / ((1.0 + m.nu) * (1.0 - 2.0 * m.nu))
                                         : m.E * m.nu / (1.0 - m.nu * m.nu);
    return {lambda, mu};
}

double kolosov(const ElasticPlane& m) {
    check_elastic(m);
    return m.plane_strain ? 3.0 - 4.0 * m.nu : (3.0 - m.nu) / (1.0 + m.nu);
}

double effective_modulus(const ElasticPlane& m) {
    check_elastic(m);
    return m.plane_strain ? m.E / (1.0 - m.nu * m.nu) : m.E;
}

// ----------------------------------------------------------------------------------- wave speeds
double rayleigh_ratio(double cs_over_cd) {
    const double k2 = cs_over_cd * cs_over_cd;
    // k^2 = mu/(lambda + 2 mu) < 3/4 for any stable isotropic solid.
    require(cs_over_cd > 0.0 && k2 < 0.75, "c_s/c_d must lie in (0, sqrt(3)/2)");
    // f(xi) = 4 sqrt(1 - k^2 xi) sqrt(1 - xi) - (2 - xi)^2 = D(v) with xi = v^2/c_s^2:
    // f ~ 2 (1 - k^2) xi > 0 just above 0 and f(1) = -1, with a single root in between.
    const auto f = [k2](double xi) {
        return 4.0 * std::sqrt(1.0 - k2 * xi) * std::sqrt(1.0 - xi) - (2.0 - xi) * (2.0 - xi);
    };
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 200 && hi - lo > 1e-17; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        (f(mid) > 0.0 ? lo : hi) = mid;
    }
    return std::sqrt(0.5 * (lo + hi));
}

WaveSpeeds wave_speeds(const Material& m) {
    require(m.rho > 0.0, "rho must be positive");
    const Lame l = in_plane_lame(m.elastic);
    WaveSpeeds w;
    w.c_d = std::sqrt((l.lambda + 2.0 * l.mu) / m.rho);
    w.c_s = std::sqrt(l.mu / m.rho);
    w.c_R = rayleigh_ratio(w.c_s / w.c_d) * w.c_s;
    return w;
}

// ------------------------------------------------------------------------------ geometry factors
double tangent_factor(double a_over_W) {
    require(a_over_W >= 0.0 && a_over_W < 1.0, "a/W must lie in [0, 1)");
    const double x = 0.5 * pi * a_over_W;
    return x == 0.0 ? 1.0 : std::sqrt(std::tan(x) / x);
}

double tada_edge_factor(double a_over_W) {
    const double x = 0.5 * pi * a_over_W;
    const double bracket = 0.752 + 2.02 * a_over_W + 0.37 * std::pow(1.0 - std::sin(x), 3);
    return tangent_factor(a_over_W) * bracket / std::cos(x);
}

double brown_srawley_edge_factor(double a_over_W) {
    require(a_over_W >= 0.0 && a_over_W < 1.0, "a/W must lie in [0, 1)");
    const double al = a_over_W;
    return 1.12 + al * (-0.231 + al * (10.55 + al * (-21.72 + al * 30.39)));
}

double paper_edge_K_half_plane(double sigma, double a) {
    require(a >= 0.0, "a must be non-negative");
    return 1.12 * sigma * std::sqrt(pi * a);
}

double paper_edge_K_tangent(double sigma, double a, double W) {
    require(W > 0.0, "W must be positive");
    return stress_intensity(sigma, a, tangent_factor(a / W));
}

double feddersen_centre_factor(double two_a_over_W) {
    require(two_a_over_W >= 0.0 && two_a_over_W < 1.0, "2a/W must lie in [0, 1)");
    return 1.0 / std::sqrt(std::cos(0.5 * pi * two_a_over_W));
}

double tada_centre_factor(double two_a_over_W) {
    const double a2 = two_a_over_W * two_a_over_W;
    return (1.0 - 0.025 * a2 + 0.06 * a2 * a2) * feddersen_centre_factor(two_a_over_W);
}

double stress_intensity(double sigma, double a, double F) {
    require(a >= 0.0, "a must be non-negative");
    return F * sigma * std::sqrt(pi * a);
}

double partially_pressurised_K(const PressurisedCentreCrack& c) {
    require(c.a > 0.0 && c.b >= 0.0 && c.b <= c.a, "need 0 <= b <= a, a > 0");
    return 2.0 * c.p * std::sqrt(c.a / pi) * std::asin(c.b / c.a);
}

// -------------------------------------------------------------------------------------- Williams
TipField williams_field(const StaticCrack& crack, Vec2 x) {
    const Lame l = in_plane_lame(crack.elastic);
    const Frame frame(crack.tip);
    const LocalField f = williams_local(crack.K, kolosov(crack.elastic), l.mu, frame.to_local(x));
    return assemble(crack.elastic, frame, f);
}

Vec2 williams_opening(const ElasticPlane& m, const Williams& K, double r) {
    require(r >= 0.0, "r must be non-negative");
    const double c = (kolosov(m) + 1.0) / in_plane_lame(m).mu * std::sqrt(r / (2.0 * pi));
    return {c * K.K_II, c * K.K_I};
}

Williams williams_from_opening(const ElasticPlane& m, Vec2 opening, double r) {
    require(r > 0.0, "r must be positive");
    const double c = (kolosov(m) + 1.0) / in_plane_lame(m).mu * std::sqrt(r / (2.0 * pi));
    return {opening.y / c, opening.x / c};
}

double static_energy_release_rate(const ElasticPlane& m, const Williams& K) {
    return (K.K_I * K.K_I + K.K_II * K.K_II) / effective_modulus(m);
}

// ------------------------------------------------------------------------- moving-crack functions
MovingCrackFunctions moving_crack_functions(const Material& m, double v) {
    const SpeedTerms t = speed_terms(m, v);
    MovingCrackFunctions f;
    f.beta1 = t.beta1;
    f.beta2 = t.beta2;
    f.D = t.b * t.D_hat;
    // A = beta (1 - beta2^2)/D = beta b/(b D_hat).
    f.A_I = t.beta1 / t.D_hat;
    f.A_II = t.beta2 / t.D_hat;
    return f;
}

double dynamic_energy_release_rate(const Material& m, double v, const Williams& K) {
    const MovingCrackFunctions f = moving_crack_functions(m, v);
    const double mu = in_plane_lame(m.elastic).mu;
    return (f.A_I * K.K_I * K.K_I + f.A_II * K.K_II * K.K_II) / (2.0 * mu);
}

// --------------------------------------------------------------------------------- Freund fields
// Potentials phi = Re F(z_d), psi = Re G(z_s) with (mode I) F = A z^{3/2}, G = -i B z^{3/2},
// (mode II) F = -i C z^{3/2}, G = E z^{3/2}. Traction-free faces give B = -2 beta1 A/s and
// E = s C/(2 beta2), s = 1 + beta2^2; sigma22 (sigma12) = K/sqrt(2 pi r) ahead of the tip gives
// A = 4 K_I s/(3 mu D sqrt(2 pi)), C = 8 beta2 K_II/(3 mu D sqrt(2 pi)). Every component is then
// P [c1 X(z_d) - c2 X(z_s)] with X = Re or Im of h = z^{1/2} or g = z^{-1/2}, P ~ 1/D ~ 1/b and
// c1 - c2 = O(b). Written as P b [c1 (X_d - X_s)/b + ((c1 - c2)/b) X_s] with both quotients in
// closed form, e.g. (h_d - h_s)/b = i delta x2/(h_d + h_s), delta = (beta1 - beta2)/b
// = (1 - k2)/(beta1 + beta2), nothing cancels, and v = 0 gives the Williams field exactly.
MovingTipField freund_field(const SteadyCrack& crack, Vec2 x) {
    using C = std::complex<double>;
    const Material& m = crack.material;
    const SpeedTerms t = speed_terms(m, crack.speed);
    const Lame l = in_plane_lame(m.elastic);
    const double mu = l.mu, v = crack.speed;
    const Frame frame(crack.tip);
    const Vec2 p = frame.to_local(x);
    require(p.x != 0.0 || p.y != 0.0, "field evaluated at the crack tip");

    const double b1 = t.beta1, b2 = t.beta2, s = 1.0 + b2 * b2;
    const double delta = (1.0 - t.k2) / (b1 + b2);                            // (beta1 - beta2)/b
    const double e1 = (t.b + 4.0 * t.k2 * (1.0 - t.b)) / (s + 2.0 * b1 * b2); // (s - 2b1b2)/b
    const C hd = std::sqrt(C(p.x, b1 * p.y)), hs = std::sqrt(C(p.x, b2 * p.y));
    const C gs = 1.0 / hs;
    const C dh = C(0.0, delta * p.y) / (hd + hs); // (h_d - h_s)/b
    const C dg = -dh / (hd * hs);                 // (g_d - g_s)/b
    const double q = mu * t.D_hat * std::sqrt(2.0 * pi);
    const double PI = 4.0 * crack.K.K_I * s / (3.0 * q);    // A b
    const double PII = 8.0 * b2 * crack.K.K_II / (3.0 * q); // C b

    // Mode I: u1 = (3/2) A [Re h_d - (2 b1 b2/s) Re h_s], u2 = -(3/2) A b1 [Im h_d - (2/s) Im h_s],
    // u1,1 = (3/4) A [Re g_d - (2 b1 b2/s) Re g_s], u1,2 = -(3/4) A b1 [Im g_d - (2 b2^2/s) Im
    // g_s], u2,1 = -(3/4) A b1 [Im g_d - (2/s) Im g_s], u2,2 = -(3/4) A b1 [b1 Re g_d - (2 b2/s) Re
    // g_s].
    const double uI1 = 1.5 * PI * (dh.real() + e1 / s * hs.real());
    const double uI2 = -1.5 * PI * b1 * (dh.imag() - hs.imag() / s);
    const double gI11 = 0.75 * PI * (dg.real() + e1 / s * gs.real());
    const double gI12 = -0.75 * PI * b1 * (dg.imag() + gs.imag() / s);
    const double gI21 = -0.75 * PI * b1 * (dg.imag() - gs.imag() / s);
    const double gI22 = -0.75 * PI * b1 * (b1 * dg.real() + (2.0 * delta - b1) / s * gs.real());
    // Mode II: u1 = (3/2) C [Im h_d - (s/2) Im h_s], u2 = (3/2) C [b1 Re h_d - (s/2b2) Re h_s],
    // u1,1 = (3/4) C [Im g_d - (s/2) Im g_s], u1,2 = (3/4) C [b1 Re g_d - (b2 s/2) Re g_s],
    // u2,1 = (3/4) C [b1 Re g_d - (s/2b2) Re g_s], u2,2 = -(3/4) C [b1^2 Im g_d - (s/2) Im g_s].
    const double uII1 = 1.5 * PII * (dh.imag() + 0.5 * hs.imag());
    const double uII2 = 1.5 * PII * (b1 * dh.real() - e1 / (2.0 * b2) * hs.real());
    const double gII11 = 0.75 * PII * (dg.imag() + 0.5 * gs.imag());
    const double gII12 = 0.75 * PII * (b1 * dg.real() + (delta + 0.5 * b2) * gs.real());
    const double gII21 = 0.75 * PII * (b1 * dg.real() - e1 / (2.0 * b2) * gs.real());
    const double gII22 = -0.75 * PII * (b1 * b1 * dg.imag() + (0.5 - t.k2) * gs.imag());

    LocalField loc;
    loc.u = {uI1 + uII1, uI2 + uII2};
    loc.grad = {gI11 + gII11, gI12 + gII12, gI21 + gII21, gI22 + gII22};
    loc.stress = hooke(l, loc.grad);

    MovingTipField out;
    static_cast<TipField&>(out) = assemble(m.elastic, frame, loc);
    // Steady field u(x1 - v t, x2): du/dt = -v du/dx1 in the local frame.
    out.velocity = frame.to_global(Vec2{-v * loc.grad.xx, -v * loc.grad.yx});
    out.kinetic_energy =
        0.5 * m.rho * (out.velocity.x * out.velocity.x + out.velocity.y * out.velocity.y);
    return out;
}

Vec2 moving_opening(const Material& m, double v, const Williams& K, double r) {
    require(r >= 0.0, "r must be non-negative");
    const MovingCrackFunctions f = moving_crack_functions(m, v);
    const double c = 4.0 / in_plane_lame(m.elastic).mu * std::sqrt(r / (2.0 * pi));
    return {c * f.A_II * K.K_II, c * f.A_I * K.K_I};
}

Williams moving_from_opening(const Material& m, double v, Vec2 opening, double r) {
    require(r > 0.0, "r must be positive");
    const MovingCrackFunctions f = moving_crack_functions(m, v);
    const double c = 4.0 / in_plane_lame(m.elastic).mu * std::sqrt(r / (2.0 * pi));
    return {opening.y / (c * f.A_I), opening.x / (c * f.A_II)};
}

} // namespace perisif::analytical
