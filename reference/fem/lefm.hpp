#pragma once
// LEFM post-processing of the deal.II K(t) histories, plain C++ (no deal.II) so that the unit
// tests check it on its own:
//  - the maximum-hoop-stress criterion (Erdogan & Sih 1963; docs/theory.md §9) for the initiation
//    time and the kink angle of a mixed-mode stationary crack;
//  - the ramp-hold response of a linear problem by superposition of the unit-rate ramp response;
//  - first crossings, interpolation and the RMS change between two K(t) histories.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace perisif::fem::lefm {

// ---------------------------------------------------------------------------------------------
// Maximum hoop stress
//
// Crack frame: x1 along the crack's extension, x2 normal to it; θ is measured from x1, positive
// toward x2 (counterclockwise). The near-tip hoop stress is
//   σ_θθ sqrt(2π r) = cos(θ/2) [K_I cos²(θ/2) − (3/2) K_II sin θ],
// and the crack kinks at the θ_c that maximises it, K_eq = σ_θθ(θ_c) sqrt(2π r) being compared
// with K_f. dσ_θθ/dθ = 0 gives K_I sin θ + K_II (3 cos θ − 1) = 0, i.e. with t = tan(θ/2)
//   2 K_II t² − K_I t − K_II = 0,  t = [K_I ± sqrt(K_I² + 8 K_II²)] / (4 K_II),
// two stationary points (a maximum and a minimum); at θ → ±π the hoop stress vanishes. Pure
// mode I: θ_c = 0, K_eq = K_I. Pure mode II: θ_c = ∓70.53° (sign opposite to K_II),
// K_eq = 2|K_II|/√3. A negative K_I (faces pressed together in a model without contact) enters
// as it is: it lowers the hoop stress and turns the kink further from the crack line; with
// K_I < 0 and K_II = 0 no direction is in tension (K_eq = 0, θ_c undefined: NaN).

/// σ_θθ sqrt(2π r) at angle θ (radians).
inline double hoop_stress_factor(double K_I, double K_II, double theta) {
    const double c = std::cos(theta / 2);
    return c * (K_I * c * c - 1.5 * K_II * std::sin(theta));
}

struct Kink {
    double theta = 0; ///< θ_c, radians, crack frame (see above); NaN when K_eq = 0 for K_I < 0
    double K_eq = 0;  ///< max over θ of σ_θθ sqrt(2π r), Pa m^½ (>= 0)
};

inline Kink max_hoop_stress(double K_I, double K_II) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (K_II == 0) return K_I >= 0 ? Kink{0.0, K_I} : Kink{nan, 0.0};
    const double root = std::sqrt(K_I * K_I + 8 * K_II * K_II);
    Kink best{nan, 0.0};
    for (const double t : {(K_I - root) / (4 * K_II), (K_I + root) / (4 * K_II)}) {
        const double theta = 2 * std::atan(t);
        const double k = hoop_stress_factor(K_I, K_II, theta);
        if (k > best.K_eq) best = {theta, k};
    }
    return best;
}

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
