// Geometry factors of linear elastic fracture mechanics, K = F sigma sqrt(pi a), and the
// pressurised centre crack. Plain doubles, no project dependencies; each formula cites its
// source (docs/scenes.md quotes the values the cases use).
#pragma once

namespace perisif::mechanics {

// Single edge notched tension strip, crack length a, strip width W, 0 <= a/W < 1.
// Tada, Paris & Irwin, The Stress Analysis of Cracks Handbook (long strip; claimed 0.5 % for
// any a/W): F = sqrt((2W/(pi a)) tan(pi a/2W)) [0.752 + 2.02 a/W + 0.37 (1 - sin(pi a/2W))^3]
//               / cos(pi a/2W).  F(0.2) = 1.3667 (docs/scenes.md §1), F(0) = 1.122.
double tada_edge_factor(double a_over_W);
// Brown & Srawley (1966) polynomial, 0.5 % for a/W <= 0.6:
// F = 1.12 - 0.231 α + 10.55 α^2 - 21.72 α^3 + 30.39 α^4, α = a/W.  F(0.2) = 1.3707.
double brown_srawley_edge_factor(double a_over_W);
// Irwin's tangent factor sqrt((2W/(pi a)) tan(pi a/2W)) (Anderson 2005; the paper's Eq. 16).
// Strictly the factor of a centre crack of half-length a in a strip of width 2W, not of an edge
// crack; the first factor of Tada's edge-crack formula.
double tangent_factor(double a_over_W);
// Centre crack of half-length a in a strip of full width W, α = 2a/W in [0, 1).
// Feddersen (1966): F = sqrt(sec(pi a/W)).  Tada's refinement (handbook, 0.1 % for any α):
// F = (1 - 0.025 α^2 + 0.06 α^4) sqrt(sec(pi α/2)).
double feddersen_centre_factor(double two_a_over_W);
double tada_centre_factor(double two_a_over_W);
// K = F sigma sqrt(pi a).
double stress_intensity(double sigma, double a, double F);

// Centre crack (half-length a) in an infinite plane, faces loaded by pressure p over |x| < b.
// K_I = 2 p sqrt(a/pi) arcsin(b/a) (Tada handbook; the integral of the point-force Green's
// function (P/sqrt(pi a)) sqrt((a+s)/(a-s)) over the loaded part). a = 1.5, b = 0.75: 0.7236 p.
struct PressurisedCentreCrack {
    double a = 0.0; // half-length [m]
    double b = 0.0; // the faces are loaded over |x| < b <= a [m]
    double p = 0.0; // pressure [Pa]
};
double partially_pressurised_K(const PressurisedCentreCrack& c);

} // namespace perisif::mechanics
