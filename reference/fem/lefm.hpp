#pragma once
// LEFM post-processing of the deal.II K(t) histories, plain C++ (no deal.II) so that the unit
// tests check it on its own:
//  - the maximum-hoop-stress criterion (mechanics/kink.hpp) applied to K(t) for the initiation
//    time and the kink angle of a mixed-mode stationary crack;
//  - the ramp-hold response of a linear problem by superposition of the unit-rate ramp response;
//  - first crossings, interpolation and the RMS change between two K(t) histories.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "mechanics/kink.hpp"

namespace perisif::fem::lefm {

// The maximum-hoop-stress criterion itself is in mechanics/kink.hpp (the verification cases use
// it too).
using mechanics::hoop_stress_factor;
using mechanics::Kink;
using mechanics::max_hoop_stress;

// ---------------------------------------------------------------------------------------------
// Time series on a uniform sample grid t_k = k Δ

/// y at `time` by linear interpolation of the samples (clamped to the first and last one).
inline double at_time(const std::vector<double>& t, const std::vector<double>& y, double time) {
    if (t.empty()) return std::numeric_limits<double>::quiet_NaN();
    if (time <= t.front()) return y.front();
    if (time >= t.back()) return y.back();
    const std::size_t j = std::upper_bound(t.begin(), t.end(), time) - t.begin();
    const double w = (time - t[j - 1]) / (t[j] - t[j - 1]);
    return (1 - w) * y[j - 1] + w * y[j];
}

/// The first time the samples reach `level` (linear interpolation between the two samples
/// around the crossing); NaN if they never do.
inline double first_crossing(const std::vector<double>& t, const std::vector<double>& y,
                             double level) {
    for (std::size_t k = 0; k < y.size(); ++k)
        if (y[k] >= level) {
            if (k == 0) return t[0];
            return t[k - 1] + (t[k] - t[k - 1]) * (level - y[k - 1]) / (y[k] - y[k - 1]);
        }
    return std::numeric_limits<double>::quiet_NaN();
}

/// The response to the ramp-hold load p(t) = P0 min(t/t0, 1) (t >= 0) of a linear system at rest,
/// from its response R to the unit-rate ramp p(t) = t on the same samples: the ramp-hold is the
/// unit ramp times P0/t0 minus the same ramp delayed by t0, so
///   K(t_k) = (P0/t0) [R(t_k) − R(t_k − t0)],  R = 0 before t = 0.
/// t0 must be a whole number of sample intervals (checked by the scene adapter).
inline std::vector<double> ramp_hold_response(const std::vector<double>& R, double interval,
                                              double t0, double P0) {
    const long shift = std::lround(t0 / interval);
    std::vector<double> K(R.size());
    for (std::size_t k = 0; k < R.size(); ++k) {
        const long j = static_cast<long>(k) - shift;
        K[k] = P0 / t0 * (R[k] - (j >= 0 ? R[static_cast<std::size_t>(j)] : 0.0));
    }
    return K;
}

/// RMS over the samples with t <= t_end of (a − b), divided by max |a| there: the change of a
/// history between two resolutions, relative to its peak.
inline double rms_change(const std::vector<double>& t, const std::vector<double>& a,
                         const std::vector<double>& b, double t_end) {
    double se = 0, peak = 0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < t.size() && k < a.size() && k < b.size(); ++k) {
        if (t[k] > t_end * (1 + 1e-12)) break;
        se += (a[k] - b[k]) * (a[k] - b[k]);
        peak = std::max(peak, std::abs(a[k]));
        ++n;
    }
    return n > 0 && peak > 0 ? std::sqrt(se / n) / peak : std::numeric_limits<double>::quiet_NaN();
}

} // namespace perisif::fem::lefm
