#include "mechanics/elastic.hpp"

#include <cmath>

#include "require.hpp"

namespace perisif::mechanics {
namespace {

using detail::require;

void check_elastic(const ElasticPlane& m) {
    require(m.E > 0.0, "E must be positive");
    require(m.nu > -1.0 && m.nu < 0.5, "nu must lie in (-1, 1/2)");
}

} // namespace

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

double bulk_modulus(double E, double nu) {
    return E / (3 * (1 - 2 * nu));
}

YoungPoisson young_poisson(double K, double mu) {
    return {9 * K * mu / (3 * K + mu), (3 * K - 2 * mu) / (2 * (3 * K + mu))};
}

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

} // namespace perisif::mechanics
