// Tests of the shared mechanics formulas that reference/analytical's tests do not reach through
// its re-exports: the bulk-modulus relations and the plane-stress plate speed. The geometry
// factors, wave speeds and moving-crack functions are checked against published numbers and
// independent forms in reference/analytical/tests/test_analytical.cpp.
#include "mechanics/elastic.hpp"
#include "mechanics/geometry_factors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace pm = perisif::mechanics;

TEST(Mechanics, BulkShearRoundTrip) {
    // K = E/(3(1 - 2ν)), μ = E/(2(1 + ν)) and back: E = 9Kμ/(3K + μ), ν = (3K - 2μ)/(2(3K + μ)).
    for (const double nu : {0.0, 0.25, 0.3, 0.45}) {
        const double E = 190e9;
        const double K = pm::bulk_modulus(E, nu), mu = pm::in_plane_lame({E, nu, true}).mu;
        const pm::YoungPoisson back = pm::young_poisson(K, mu);
        EXPECT_NEAR(back.E / E, 1.0, 1e-14) << "nu = " << nu;
        EXPECT_NEAR(back.nu, nu, 1e-14);
    }
    // Steel, ν = 0.3: K = E/1.2.
    EXPECT_DOUBLE_EQ(pm::bulk_modulus(1.2, 0.3), 1.0);
}

TEST(Mechanics, PlaneStressPlateSpeed) {
    // Generalised plane stress: c_d = sqrt(E/(ρ(1 - ν²))), c_s unchanged from plane strain.
    const pm::Material strain{{190e9, 0.3, true}, 8000.0}, stress{{190e9, 0.3, false}, 8000.0};
    const pm::WaveSpeeds ws = pm::wave_speeds(strain), wp = pm::wave_speeds(stress);
    EXPECT_NEAR(wp.c_d, std::sqrt(190e9 / (8000.0 * (1 - 0.09))), 1e-9);
    EXPECT_DOUBLE_EQ(wp.c_s, ws.c_s);
    EXPECT_LT(wp.c_d, ws.c_d);
    EXPECT_GT(wp.c_R, 0.9 * wp.c_s);
    EXPECT_LT(wp.c_R, wp.c_s);
}

TEST(Mechanics, FormulasRejectArgumentsOutsideTheirDomain) {
    EXPECT_THROW(pm::in_plane_lame({0.0, 0.3, true}), std::domain_error);
    EXPECT_THROW(pm::in_plane_lame({1.0, 0.5, true}), std::domain_error);
    EXPECT_THROW(pm::wave_speeds({{1.0, 0.3, true}, 0.0}), std::domain_error);
    EXPECT_THROW(pm::rayleigh_ratio(0.9), std::domain_error);
    EXPECT_THROW(pm::brown_srawley_edge_factor(1.0), std::domain_error);
    EXPECT_THROW(pm::tada_edge_factor(-0.1), std::domain_error);
    EXPECT_THROW(pm::partially_pressurised_K({1.0, 2.0, 1.0}), std::domain_error);
}
