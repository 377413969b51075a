// Functions of a crack running at speed v (Freund, Dynamic Fracture Mechanics, 1990, §4.3;
// Nishioka & Atluri 1983; docs/theory.md §6). Plain doubles, no project dependencies.
#pragma once

#include "mechanics/elastic.hpp"

namespace perisif::mechanics {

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

// The speed-dependent terms above, for the near-tip fields that need them (Freund's steady
// fields, reference/analytical): b = v^2/c_s^2, k2 = c_s^2/c_d^2, den = 4 beta1 beta2 + (2-b)^2,
// N = N(b), D_hat = N/den so that D = b D_hat. Throws std::domain_error unless 0 <= v < c_R.
struct SpeedTerms {
    double b, k2, beta1, beta2, den, N, D_hat;
};
SpeedTerms speed_terms(const Material& m, double v);

} // namespace perisif::mechanics
