#include "mechanics/geometry_factors.hpp"

#include <cmath>
#include <numbers>

#include "require.hpp"

namespace perisif::mechanics {
namespace {

using detail::require;
constexpr double pi = std::numbers::pi;

} // namespace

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

} // namespace perisif::mechanics
