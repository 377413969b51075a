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

// Williams fields, docs/theory.md §8. u_i = (1/2mu) sqrt(r/2pi) g_i(theta); the gradient follows
// from du/dr = u/(2r) and the theta-derivatives g_i' written out below.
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

using mechanics::speed_terms;
using mechanics::SpeedTerms;

} // namespace

// ------------------------------------------------------------------------------ geometry factors
double paper_edge_K_half_plane(double sigma, double a) {
    require(a >= 0.0, "a must be non-negative");
    return 1.12 * sigma * std::sqrt(pi * a);
}

double paper_edge_K_tangent(double sigma, double a, double W) {
    require(W > 0.0, "W must be positive");
    return stress_intensity(sigma, a, tangent_factor(a / W));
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
