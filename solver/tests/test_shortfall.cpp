// What issue 3 asked for that the solver does not reach in every geometry (ctest label
// `shortfall`, outside CI, kept runnable and visible; docs/verification-status.md).
//
// FIRE's plate under tension meets the 0.5 % on a tension strip (test_fire), but not on a
// plate nearly as wide as it is long. On 120 × 90 with the surface-accurate configuration the
// gauge strains are 0.40 % (ε_xx) and 0.86 % (ε_yy) off (the displacement 0.38 %); with the
// default LPS 0.71 % and 2.4 % (0.82 %). The
// solver converges (FIRE's criterion met; a CG solve to 1e-10 gives the same strains): it is the
// model. The loaded ends are surfaces too: their rows respond unlike the bulk, which perturbs
// the load's distribution across the width, and such a self-equilibrated perturbation decays
// over about a plate width (Saint-Venant), so it still acts 30 spacings from the ends of a
// plate 90 wide. The remaining near-surface error is in the deviatoric part: a truncated
// family's fourth moment is anisotropic, and a scalar factor per particle cannot make it
// classical in every direction.
#include <gtest/gtest.h>

#include "plate_support.hpp"

namespace perisif {
namespace {

TEST(Fire, SquarePlateUnderTensionSurfaceAccurate) {
    const test::PlateResult r = test::plate(
        120, 90, "dilatation = \"position_aware\"\npartial_volume = \"isotropic\"");
    ASSERT_TRUE(r.converged);
    EXPECT_LT(std::abs(r.exx), 0.005);
    EXPECT_LT(std::abs(r.eyy), 0.005);
}

TEST(Fire, SquarePlateUnderTensionDefaultLps) {
    const test::PlateResult r = test::plate(120, 90, "");
    ASSERT_TRUE(r.converged);
    EXPECT_LT(std::abs(r.exx), 0.005);
    EXPECT_LT(std::abs(r.eyy), 0.005);
}

} // namespace
} // namespace perisif
namespace perisif {
TEST(Experiment, Profiles) {
    if (!std::getenv("PLATE_PROFILE")) GTEST_SKIP();
    for (auto [n, ny] : {std::pair{120, 90}, std::pair{240, 60}}) {
        test::PlateResult r = test::plate(
            n, ny, "dilatation = \"position_aware\"\npartial_volume = \"isotropic\"");
        Model& m = r.model;
        lps::evaluate(m);
        std::array<Field, 6> s;
        lps::partial_stress(m, s);
        const double sig = 10e6;
        std::printf("sxx across width at x = n/2 (rows 0..ny/2):");
        for (int j = 0; j <= ny / 2; j += (j < 6 ? 1 : 5))
            std::printf(" %d:%.4f", j, s[0][m.lat.index(n / 2, j, 0)] / sig);
        std::printf("\nsyy along centre line y = ny/2 (cols 0..n/2):");
        for (int i = 0; i <= n / 2; i += (i < 6 ? 1 : 6))
            std::printf(" %d:%.4f", i, s[1][m.lat.index(i, ny / 2, 0)] / sig);
        std::printf("\nsxx along centre line:");
        for (int i = 0; i <= n / 2; i += (i < 6 ? 1 : 6))
            std::printf(" %d:%.4f", i, s[0][m.lat.index(i, ny / 2, 0)] / sig);
        std::printf("\n");
    }
}
}
