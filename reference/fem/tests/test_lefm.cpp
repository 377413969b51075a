// The LEFM post-processing of lefm.hpp: the maximum-hoop-stress criterion (docs/theory.md §9)
// against its closed-form special cases and a brute-force maximisation, and the ramp-hold
// superposition, crossing and RMS helpers against hand-computed values.
#include "lefm.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace perisif::fem {
namespace {

using lefm::hoop_stress_factor;
using lefm::max_hoop_stress;
constexpr double pi = std::numbers::pi;

TEST(FemLefm, PureModeIKinksStraightAhead) {
    // K_II = 0, K_I > 0: σ_θθ ∝ K_I cos³(θ/2), largest at θ = 0 with K_eq = K_I.
    const auto k = max_hoop_stress(2.5e6, 0.0);
    EXPECT_EQ(k.theta, 0.0);
    EXPECT_DOUBLE_EQ(k.K_eq, 2.5e6);
}

TEST(FemLefm, PureModeIIKinksAtSeventyPointFiveDegrees) {
    // K_I = 0: 3 cos θ = 1, θ_c = ∓arccos(1/3) = ∓70.529° (opposite in sign to K_II), and
    // K_eq = cos(θ/2)·1.5 |K_II| sin|θ| = sqrt(2/3)·1.5·(2√2/3) |K_II| = 2|K_II|/√3.
    const double theta = std::acos(1.0 / 3);
    EXPECT_NEAR(theta * 180 / pi, 70.5288, 1e-4);
    for (const double K_II : {-3.0e7, 1.0e6}) {
        const auto k = max_hoop_stress(0.0, K_II);
        EXPECT_NEAR(k.theta, K_II < 0 ? theta : -theta, 1e-12) << "K_II = " << K_II;
        EXPECT_NEAR(k.K_eq, 2 * std::abs(K_II) / std::sqrt(3.0), 1e-9 * std::abs(K_II));
    }
}

TEST(FemLefm, NegativeModeIAloneHasNoTensileDirection) {
    const auto k = max_hoop_stress(-1e6, 0.0);
    EXPECT_EQ(k.K_eq, 0.0);
    EXPECT_TRUE(std::isnan(k.theta));
}

TEST(FemLefm, MaximumMatchesABruteForceSearchForMixedModes) {
    // Any (K_I, K_II), K_I of either sign: the closed form must find the global maximum of the
    // hoop stress over (−π, π) (a grid of 2·10⁵ angles, then its neighbourhood refined), and
    // satisfy the stationarity condition K_I sin θ + K_II (3 cos θ − 1) = 0.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int n = 0; n < 200; ++n) {
        const double K_I = u(rng), K_II = u(rng);
        double best = -1e300, best_theta = 0;
        const int N = 200000;
        for (int i = 1; i < N; ++i) {
            const double th = -pi + 2 * pi * i / N;
            const double f = hoop_stress_factor(K_I, K_II, th);
            if (f > best) best = f, best_theta = th;
        }
        const auto k = max_hoop_stress(K_I, K_II);
        const double scale = std::hypot(K_I, K_II);
        EXPECT_NEAR(k.K_eq, std::max(best, 0.0), 1e-9 * scale) << K_I << " " << K_II;
        EXPECT_NEAR(k.theta, best_theta, 1e-4) << K_I << " " << K_II;
        EXPECT_NEAR(K_I * std::sin(k.theta) + K_II * (3 * std::cos(k.theta) - 1), 0.0,
                    1e-12 * scale);
    }
}

TEST(FemLefm, NegativeModeITurnsTheKinkBeyondPureModeII) {
    // K_I/K_II = 0.315, both negative (the ratio of the Kalthoff–Winkler stationary crack): the
    // stationarity condition gives tan(θ/2) = (K_I − sqrt(K_I² + 8 K_II²))/(4 K_II) = 0.7902,
    // θ = 76.63°, beyond the 70.5° of pure mode II, and a lower K_eq.
    const auto k = max_hoop_stress(-0.315, -1.0);
    const double t = (-0.315 - std::sqrt(0.315 * 0.315 + 8.0)) / -4.0;
    EXPECT_NEAR(k.theta, 2 * std::atan(t), 1e-12);
    EXPECT_NEAR(k.theta * 180 / pi, 76.63, 0.01);
    EXPECT_LT(k.K_eq, 2 / std::sqrt(3.0));
}

TEST(FemLefm, RampHoldIsTheDifferenceOfShiftedUnitRamps) {
    // A system whose unit-rate ramp response is R(t) = t² (t >= 0): the ramp-hold to P0 over t0
    // must be (P0/t0) t² for t <= t0 and (P0/t0)(t² − (t − t0)²) after.
    const double dt = 0.5e-3, t0 = 2e-3, P0 = 10e6;
    std::vector<double> R;
    for (int k = 0; k <= 20; ++k)
        R.push_back(std::pow(k * dt, 2));
    const auto K = lefm::ramp_hold_response(R, dt, t0, P0);
    for (int k = 0; k <= 20; ++k) {
        const double t = k * dt;
        const double expected = P0 / t0 * (t * t - (t > t0 ? (t - t0) * (t - t0) : 0.0));
        EXPECT_NEAR(K[k], expected, 1e-9 * P0) << "t = " << t;
    }
}

TEST(FemLefm, CrossingInterpolationAndRms) {
    const std::vector<double> t{0, 1, 2, 3}, y{0, 1, 3, 2};
    EXPECT_DOUBLE_EQ(lefm::first_crossing(t, y, 2.0), 1.5);
    EXPECT_DOUBLE_EQ(lefm::first_crossing(t, y, 0.0), 0.0);
    EXPECT_TRUE(std::isnan(lefm::first_crossing(t, y, 5.0)));
    EXPECT_DOUBLE_EQ(lefm::at_time(t, y, 2.25), 2.75);
    // RMS of (a − b) over t <= 2: sqrt((0 + 0.01 + 0.09)/3), over max |a| = 3.
    const std::vector<double> b{0, 0.9, 3.3, 0};
    EXPECT_NEAR(lefm::rms_change(t, y, b, 2.0), std::sqrt(0.1 / 3) / 3, 1e-15);
}

} // namespace
} // namespace perisif::fem
