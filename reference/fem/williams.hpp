#pragma once
// Williams near-tip fields of a straight crack (docs/theory.md §8), the auxiliary fields of the
// interaction integral. Plain C++ (no deal.II) so that the unit tests can check them on their own.
//
// Crack-tip frame: x1 along the crack's extension (the crack lies behind the tip, on θ = ±π),
// x2 normal to it; r, θ ∈ (−π, π] are polar coordinates about the tip. Unit stress intensity:
// the caller scales by K. κ = 3 − 4ν (plane strain) or (3 − ν)/(1 + ν) (plane stress).
#include <array>
#include <cmath>
#include <numbers>

#include "mechanics/elastic.hpp"

namespace perisif::fem::williams {

using Vec = std::array<double, 2>;
using Mat = std::array<std::array<double, 2>, 2>; ///< m[i][j]

enum class Mode { I, II };

/// Everything the interaction integral needs from one auxiliary field at one point.
struct Field {
    Vec u{};      ///< displacement
    Mat grad{};   ///< grad[i][j] = ∂u_i/∂x_j
    Mat stress{}; ///< σ_ij
};

/// Angular functions u_i = C sqrt(r) f_i(θ) and their θ-derivatives, C = 1/(2μ sqrt(2π)).
struct Angular {
    double f[2], df[2];
};

inline Angular angular(Mode mode, double theta, double kappa) {
    const double c = std::cos(theta / 2), s = std::sin(theta / 2);
    const double ct = std::cos(theta), st = std::sin(theta);
    Angular a{};
    if (mode == Mode::I) {
        a.f[0] = c * (kappa - ct);
        a.f[1] = s * (kappa - ct);
        a.df[0] = -0.5 * s * (kappa - ct) + c * st;
        a.df[1] = 0.5 * c * (kappa - ct) + s * st;
    } else {
        a.f[0] = s * (kappa + 2 + ct);
        a.f[1] = -c * (kappa - 2 + ct);
        a.df[0] = 0.5 * c * (kappa + 2 + ct) - s * st;
        a.df[1] = 0.5 * s * (kappa - 2 + ct) + c * st;
    }
    return a;
}

/// The field of unit K (K_I = 1 for Mode::I, K_II = 1 for Mode::II) at local point x (x ≠ 0).
/// Gradient by the chain rule ∂/∂x1 = cos θ ∂/∂r − (sin θ / r) ∂/∂θ,
/// ∂/∂x2 = sin θ ∂/∂r + (cos θ / r) ∂/∂θ applied to sqrt(r) f(θ).
inline Field field(Mode mode, const Vec& x, double mu, double kappa) {
    const double r = std::hypot(x[0], x[1]);
    const double theta = std::atan2(x[1], x[0]);
    const double sr = std::sqrt(r);
    const double C = 1.0 / (2 * mu * std::sqrt(2 * std::numbers::pi));
    const Angular a = angular(mode, theta, kappa);
    const double ct = std::cos(theta), st = std::sin(theta);
    Field out;
    for (int i = 0; i < 2; ++i) {
        out.u[i] = C * sr * a.f[i];
        out.grad[i][0] = C / sr * (0.5 * ct * a.f[i] - st * a.df[i]);
        out.grad[i][1] = C / sr * (0.5 * st * a.f[i] + ct * a.df[i]);
    }
    const double k = 1.0 / std::sqrt(2 * std::numbers::pi * r);
    const double c2 = std::cos(theta / 2), s2 = std::sin(theta / 2);
    const double c32 = std::cos(1.5 * theta), s32 = std::sin(1.5 * theta);
    if (mode == Mode::I) {
        out.stress[0][0] = k * c2 * (1 - s2 * s32);
        out.stress[1][1] = k * c2 * (1 + s2 * s32);
        out.stress[0][1] = k * c2 * s2 * c32;
    } else {
        out.stress[0][0] = -k * s2 * (2 + c2 * c32);
        out.stress[1][1] = k * s2 * c2 * c32;
        out.stress[0][1] = k * c2 * (1 - s2 * s32);
    }
    out.stress[1][0] = out.stress[0][1];
    return out;
}

/// Kolosov constant and the effective modulus E' of the 2D assumption (mechanics/elastic.hpp;
/// the Kolosov constant does not depend on E).
inline double kappa(double nu, bool plane_stress) {
    return mechanics::kolosov({1.0, nu, !plane_stress});
}
inline double E_prime(double E, double nu, bool plane_stress) {
    return mechanics::effective_modulus({E, nu, !plane_stress});
}

} // namespace perisif::fem::williams
