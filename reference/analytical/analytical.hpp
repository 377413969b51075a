// Closed-form solutions of linear elastic fracture mechanics that decide what "correct" means for
// the suite: wave speeds, geometry factors, Williams near-tip fields (stationary crack), the
// Nishioka–Atluri / Freund moving-crack functions and Freund's steady-state near-tip fields.
// Plain doubles, SI units, 2D (x, y in plane; z out of plane). Each formula cites its source;
// shared/docs/physics.md §6 and §8 list the same formulas with their provenance tags.
#pragma once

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
// Elastic constants
// ---------------------------------------------------------------------------------------------
struct ElasticPlane {
    double E = 0.0;  // Young's modulus [Pa]
    double nu = 0.0; // Poisson's ratio, -1 < nu < 1/2
    bool plane_strain = true;
};
struct Material {
    ElasticPlane elastic;
    double rho = 0.0; // mass density [kg/m^3]
};
// In-plane Lamé constants: sigma = lambda tr(eps) I + 2 mu eps for the in-plane components.
// Plane strain: the 3D lambda. Plane stress: lambda* = 2 lambda mu / (lambda + 2 mu) = E
// nu/(1-nu^2).
struct Lame {
    double lambda = 0.0, mu = 0.0;
};

Lame in_plane_lame(const ElasticPlane& m);
// Kolosov constant: 3 - 4 nu (plane strain), (3 - nu)/(1 + nu) (plane stress).
double kolosov(const ElasticPlane& m);
// E' = E/(1 - nu^2) (plane strain) or E (plane stress), so that G = K^2/E'.
double effective_modulus(const ElasticPlane& m);

// ---------------------------------------------------------------------------------------------
// 1. Wave speeds (physics.md §6)
// ---------------------------------------------------------------------------------------------
struct WaveSpeeds {
    double c_d = 0.0; // dilatational: sqrt((lambda + 2 mu)/rho) with the in-plane lambda
    double c_s = 0.0; // shear: sqrt(mu/rho)
    double c_R = 0.0; // Rayleigh
};
// Plane stress uses the plate speed c_d = sqrt(E/(rho (1 - nu^2))) (generalised plane stress).
WaveSpeeds wave_speeds(const Material& m);
// c_R / c_s as the root in (0, 1) of (2 - xi)^2 = 4 sqrt(1 - k^2 xi) sqrt(1 - xi), xi = c^2/c_s^2,
// k = c_s/c_d, found by bisection to machine precision.
double rayleigh_ratio(double cs_over_cd);

// ---------------------------------------------------------------------------------------------
// 2. Geometry factors, K = F sigma sqrt(pi a)
// ---------------------------------------------------------------------------------------------
// Single edge notched tension strip, crack length a, strip width W, 0 <= a/W < 1.
// Tada, Paris & Irwin, The Stress Analysis of Cracks Handbook (long strip; claimed 0.5 % for
// any a/W): F = sqrt((2W/(pi a)) tan(pi a/2W)) [0.752 + 2.02 a/W + 0.37 (1 - sin(pi a/2W))^3]
//               / cos(pi a/2W).  F(0.2) = 1.3667 (cases.md), F(0) = 1.122.
double tada_edge_factor(double a_over_W);
// Brown & Srawley (1966) polynomial, 0.5 % for a/W <= 0.6:
// F = 1.12 - 0.231 α + 10.55 α^2 - 21.72 α^3 + 30.39 α^4, α = a/W.  F(0.2) = 1.3707.
double brown_srawley_edge_factor(double a_over_W);
// Irwin's tangent factor sqrt((2W/(pi a)) tan(pi a/2W)), the paper's Eq. 16 (our copy prints the
// bracket without the square root; Anderson 2005, whom the paper cites, has it). Strictly the
// factor of a centre crack of half-length a in a strip of width 2W, not of an edge crack.
double tangent_factor(double a_over_W);
// The paper's two comparison formulas (paper Eqs. 15, 16).
double paper_edge_K_half_plane(double sigma, double a);        // 1.12 sigma sqrt(pi a)
double paper_edge_K_tangent(double sigma, double a, double W); // Eq. 16 with the sqrt
// Centre crack of half-length a in a strip of full width W, α = 2a/W in [0, 1).
// Feddersen (1966): F = sqrt(sec(pi a/W)).  Tada's refinement (handbook, 0.1 % for any α):
// F = (1 - 0.025 α^2 + 0.06 α^4) sqrt(sec(pi α/2)).
double feddersen_centre_factor(double two_a_over_W);
double tada_centre_factor(double two_a_over_W);
// K = F sigma sqrt(pi a).
double stress_intensity(double sigma, double a, double F);

// ---------------------------------------------------------------------------------------------
// 3. Centre crack (half-length a) in an infinite plane, faces loaded by pressure p over |x| < b.
// K_I = 2 p sqrt(a/pi) arcsin(b/a) (Tada handbook; the integral of the point-force Green's
// function (P/sqrt(pi a)) sqrt((a+s)/(a-s)) over the loaded part). a = 1.5, b = 0.75: 0.7236 p.
// ---------------------------------------------------------------------------------------------
struct PressurisedCentreCrack {
    double a = 0.0; // half-length [m]
    double b = 0.0; // the faces are loaded over |x| < b <= a [m]
    double p = 0.0; // pressure [Pa]
};
double partially_pressurised_K(const PressurisedCentreCrack& c);

// ---------------------------------------------------------------------------------------------
// 4. Williams near-tip fields of a stationary crack, modes I + II (physics.md §8)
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
// Williams (1957) leading terms, in the form of physics.md §8 with kappa = kolosov(elastic).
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
// 5. Moving-crack functions (Freund 1990 §4.3; Nishioka & Atluri 1983; physics.md §6)
// ---------------------------------------------------------------------------------------------
// beta1 = sqrt(1 - v^2/c_d^2), beta2 = sqrt(1 - v^2/c_s^2), D = 4 beta1 beta2 - (1 + beta2^2)^2,
// A_I = beta1 (1 - beta2^2)/D, A_II = beta2 (1 - beta2^2)/D; A_I, A_II -> 1 - nu (plane strain),
// 1/(1 + nu) (plane stress) as v -> 0 and -> infinity as v -> c_R.
// Computed in a form free of cancellation: with b = v^2/c_s^2 and k = c_s/c_d,
// D = b N(b) / (4 beta1 beta2 + (2 - b)^2), N(b) = 16(1-k^2) + (16k^2 - 24) b + 8 b^2 - b^3
// (N = 0 is the rationalised Rayleigh equation), so A_I = beta1 (4 beta1 beta2 + (2-b)^2)/N.
// Valid for 0 <= v < c_R; throws std::domain_error otherwise.
struct MovingCrackFunctions {
    double beta1 = 1.0, beta2 = 1.0, D = 0.0, A_I = 0.0, A_II = 0.0;
};
MovingCrackFunctions moving_crack_functions(const Material& m, double v);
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
