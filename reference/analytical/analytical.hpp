// Closed-form solutions of linear elastic fracture mechanics that decide what "correct" means for
// the suite: wave speeds, geometry factors, Williams near-tip fields (stationary crack), the
// Nishioka–Atluri / Freund moving-crack functions and Freund's steady-state near-tip fields.
// Plain doubles, SI units, 2D (x, y in plane; z out of plane). Each formula cites its source;
// docs/theory.md §6 and §8 give the same formulas with their provenance.
//
// The formulas that the solver and the finite-element references share with these solutions
// (elastic constants, wave speeds, geometry factors, the moving-crack functions) live in
// mechanics/ and are re-exported here under their old names.
#pragma once

#include "mechanics/elastic.hpp"
#include "mechanics/geometry_factors.hpp"
#include "mechanics/moving_crack.hpp"

namespace perisif::analytical {

// ---------------------------------------------------------------------------------------------
// Small value types
// ---------------------------------------------------------------------------------------------
struct Vec2 {
    double x = 0.0, y = 0.0;
};
// Symmetric in-plane tensor (stress, strain).
struct Tensor2 {
    double xx = 0.0, yy = 0.0, xy = 0.0;
};
// General 2x2 matrix; for a displacement gradient, xy = du_x/dy and yx = du_y/dx.
struct Matrix2 {
    double xx = 0.0, xy = 0.0, yx = 0.0, yy = 0.0;
};

// ---------------------------------------------------------------------------------------------
// 1. Elastic constants and wave speeds (mechanics/elastic.hpp; docs/theory.md §6)
// ---------------------------------------------------------------------------------------------
using mechanics::effective_modulus;
using mechanics::ElasticPlane;
using mechanics::in_plane_lame;
using mechanics::kolosov;
using mechanics::Lame;
using mechanics::Material;
using mechanics::rayleigh_ratio;
using mechanics::wave_speeds;
using mechanics::WaveSpeeds;

// ---------------------------------------------------------------------------------------------
// 2. Geometry factors, K = F sigma sqrt(pi a)
// ---------------------------------------------------------------------------------------------
// Tada's and Brown & Srawley's edge-crack factors, Irwin's tangent factor, Feddersen's and
// Tada's centre-crack factors, K = F sigma sqrt(pi a): mechanics/geometry_factors.hpp.
using mechanics::brown_srawley_edge_factor;
using mechanics::feddersen_centre_factor;
using mechanics::stress_intensity;
using mechanics::tada_centre_factor;
using mechanics::tada_edge_factor;
using mechanics::tangent_factor;
// The paper's two comparison formulas (paper Eqs. 15, 16).
double paper_edge_K_half_plane(double sigma, double a);        // 1.12 sigma sqrt(pi a)
double paper_edge_K_tangent(double sigma, double a, double W); // Eq. 16 with the sqrt

// ---------------------------------------------------------------------------------------------
// 3. Centre crack (half-length a) in an infinite plane, faces loaded by pressure p over |x| < b:
// K_I = 2 p sqrt(a/pi) arcsin(b/a) (mechanics/geometry_factors.hpp).
// ---------------------------------------------------------------------------------------------
using mechanics::partially_pressurised_K;
using mechanics::PressurisedCentreCrack;

// ---------------------------------------------------------------------------------------------
// 4. Williams near-tip fields of a stationary crack, modes I + II (docs/theory.md §8)
// ---------------------------------------------------------------------------------------------
struct Williams {
    double K_I = 0.0, K_II = 0.0; // [Pa sqrt(m)]
};
// Local tip frame: x1 along `angle` (the direction the crack would grow), x2 normal to it; the
// crack lies on the negative x1 axis, theta = atan2(x2, x1) in (-pi, pi], faces at theta = ±pi
// (theta = +pi is the upper face, x2 > 0 side).
struct CrackTip {
    Vec2 position;
    double angle = 0.0; // [rad] from the global x axis
};
struct StaticCrack {
    ElasticPlane elastic;
    Williams K;
    CrackTip tip;
};
// Fields at one point, in global axes.
struct TipField {
    Vec2 u;                     // displacement
    Matrix2 grad_u;             // du_i/dx_j, analytic
    Tensor2 stress;             // in-plane stress
    double stress_zz = 0.0;     // nu (s_xx + s_yy) in plane strain, 0 in plane stress
    double strain_energy = 0.0; // W = (1/2) sigma : eps (exact in both plane states)
};
// Williams (1957) leading terms, in the form of docs/theory.md §8 with kappa = kolosov(elastic).
// Throws std::domain_error at the tip itself.
TipField williams_field(const StaticCrack& crack, Vec2 x);

// Crack face displacement jump u(theta = +pi) - u(theta = -pi) at distance r behind the tip, in
// the local frame: x = sliding (Delta u1), y = opening (Delta u2).
// Delta u2 = ((kappa + 1)/mu) sqrt(r/2pi) K_I, Delta u1 = ((kappa + 1)/mu) sqrt(r/2pi) K_II.
Vec2 williams_opening(const ElasticPlane& m, const Williams& K, double r);
// The inverse: K from a measured jump; K_I < 0 means the faces interpenetrate.
Williams williams_from_opening(const ElasticPlane& m, Vec2 opening, double r);
// G = J = (K_I^2 + K_II^2)/E' (Irwin).
double static_energy_release_rate(const ElasticPlane& m, const Williams& K);

// ---------------------------------------------------------------------------------------------
// 5. Moving-crack functions (Freund 1990 §4.3; Nishioka & Atluri 1983; docs/theory.md §6)
// ---------------------------------------------------------------------------------------------
// beta1, beta2, D, A_I, A_II of a crack running at v < c_R: mechanics/moving_crack.hpp.
using mechanics::moving_crack_functions;
using mechanics::MovingCrackFunctions;
// Energy release rate of a crack running at v: G = (A_I K_I^2 + A_II K_II^2)/(2 mu).
double dynamic_energy_release_rate(const Material& m, double v, const Williams& K);

// ---------------------------------------------------------------------------------------------
// 6. Freund's steady-state near-tip fields of a crack running at constant v < c_R
// ---------------------------------------------------------------------------------------------
// Freund, Dynamic Fracture Mechanics (1990) §4.3, re-derived here from the potentials
// phi = Re[a z_d^{3/2}], psi = Re[b z_s^{3/2}], z_d = x1 + i beta1 x2, z_s = x1 + i beta2 x2,
// u1 = phi,1 + psi,2, u2 = phi,2 - psi,1, with a, b fixed by traction-free faces and
// sigma22 = K_I/sqrt(2 pi r), sigma12 = K_II/sqrt(2 pi r) ahead of the tip. Mode I, e.g.:
// u1 = (2 K_I/(mu D sqrt(2pi))) [(1 + beta2^2) sqrt(r_d) cos(theta_d/2)
//                                - 2 beta1 beta2 sqrt(r_s) cos(theta_s/2)].
// `tip` is the current tip; the crack runs along tip.angle. Velocity = -v du/dx1 (steady field).
// Evaluated in a form free of cancellation (analytical.cpp): the 1/D ~ c_s^2/v^2 prefactors are
// divided out analytically, so the fields are accurate to rounding for every 0 <= v < c_R and
// v = 0 returns the static Williams field. Plane stress is accepted (generalised plane stress
// with the plate speed).
struct SteadyCrack {
    Material material;
    double speed = 0.0; // v [m/s], 0 <= v < c_R
    Williams K;
    CrackTip tip;
};
struct MovingTipField : TipField {
    Vec2 velocity;               // du/dt at a fixed material point
    double kinetic_energy = 0.0; // (1/2) rho |du/dt|^2
};
MovingTipField freund_field(const SteadyCrack& crack, Vec2 x);
// Face jump behind a running tip (local frame, as williams_opening):
// Delta u2 = (4 A_I/mu) sqrt(r/2pi) K_I, Delta u1 = (4 A_II/mu) sqrt(r/2pi) K_II.
Vec2 moving_opening(const Material& m, double v, const Williams& K, double r);
Williams moving_from_opening(const Material& m, double v, Vec2 opening, double r);

} // namespace perisif::analytical
