#include "mechanics/moving_crack.hpp"

#include <cmath>

#include "require.hpp"

namespace perisif::mechanics {

using detail::require;

SpeedTerms speed_terms(const Material& m, double v) {
    const WaveSpeeds w = wave_speeds(m);
    require(v >= 0.0 && v < w.c_R, "crack speed must lie in [0, c_R)");
    SpeedTerms t;
    t.k2 = (w.c_s / w.c_d) * (w.c_s / w.c_d);
    t.b = (v / w.c_s) * (v / w.c_s);
    t.beta1 = std::sqrt(1.0 - t.k2 * t.b);
    t.beta2 = std::sqrt(1.0 - t.b);
    // 16 beta1^2 beta2^2 - (2 - b)^4 = b N(b): the rationalised numerator of D.
    t.den = 4.0 * t.beta1 * t.beta2 + (2.0 - t.b) * (2.0 - t.b);
    t.N = 16.0 * (1.0 - t.k2) + t.b * ((16.0 * t.k2 - 24.0) + t.b * (8.0 - t.b));
    require(t.N > 0.0, "crack speed indistinguishable from c_R");
    t.D_hat = t.N / t.den;
    return t;
}

MovingCrackFunctions moving_crack_functions(const Material& m, double v) {
    const SpeedTerms t = speed_terms(m, v);
    MovingCrackFunctions f;
    f.beta1 = t.beta1;
    f.beta2 = t.beta2;
    f.D = t.b * t.D_hat;
    // A = beta (1 - beta2^2)/D = beta b/(b D_hat).
    f.A_I = t.beta1 / t.D_hat;
    f.A_II = t.beta2 / t.D_hat;
    return f;
}

} // namespace perisif::mechanics
