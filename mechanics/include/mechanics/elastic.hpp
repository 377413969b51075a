// Isotropic linear elasticity in the plane and in 3D: elastic constants and wave speeds.
// Plain doubles, SI units, no project dependencies. docs/theory.md §1 (the constants the
// peridynamic model takes) and §6 (wave speeds) give the same formulas with their provenance.
#pragma once

namespace perisif::mechanics {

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
// Plane strain (and 3D): lambda = E nu/((1 + nu)(1 - 2 nu)). Plane stress:
// lambda* = 2 lambda mu / (lambda + 2 mu) = E nu/(1 - nu^2).  mu = E/(2 (1 + nu)) in both.
struct Lame {
    double lambda = 0.0, mu = 0.0;
};

Lame in_plane_lame(const ElasticPlane& m);
// Kolosov constant: 3 - 4 nu (plane strain), (3 - nu)/(1 + nu) (plane stress).
double kolosov(const ElasticPlane& m);
// E' = E/(1 - nu^2) (plane strain) or E (plane stress), so that G = K^2/E' (Irwin).
double effective_modulus(const ElasticPlane& m);
// 3D bulk modulus K = E/(3 (1 - 2 nu)).
double bulk_modulus(double E, double nu);
// The inverse relations from the bulk and shear moduli: E = 9 K mu/(3 K + mu),
// nu = (3 K - 2 mu)/(2 (3 K + mu)).
struct YoungPoisson {
    double E = 0.0, nu = 0.0;
};
YoungPoisson young_poisson(double K, double mu);

// Wave speeds (docs/theory.md §6).
struct WaveSpeeds {
    double c_d = 0.0; // dilatational: sqrt((lambda + 2 mu)/rho) with the in-plane lambda
    double c_s = 0.0; // shear: sqrt(mu/rho)
    double c_R = 0.0; // Rayleigh
};
// Plane stress uses the plate speed c_d = sqrt(E/(rho (1 - nu^2))) (generalised plane stress).
WaveSpeeds wave_speeds(const Material& m);
// c_R / c_s as the root in (0, 1) of (2 - xi)^2 = 4 sqrt(1 - k^2 xi) sqrt(1 - xi), xi = c^2/c_s^2,
// k = c_s/c_d (Rayleigh 1885; Freund 1990 §1.3), found by bisection to machine precision.
double rayleigh_ratio(double cs_over_cd);

} // namespace perisif::mechanics
