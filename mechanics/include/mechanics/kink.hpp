#pragma once
// The maximum-hoop-stress criterion of a mixed-mode crack (Erdogan & Sih 1963; docs/theory.md
// §9): the direction a crack kinks into and the equivalent K compared with the toughness. Used
// by the deal.II references' LEFM initiation (reference/fem/lefm.hpp) and by the verification
// cases that compare a PD path with it.
#include <cmath>
#include <limits>

namespace perisif::mechanics {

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


} // namespace perisif::mechanics
