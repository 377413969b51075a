// The converged FEM references (label campaign): each program runs its scene as a user would,
// with results cached by scene hash under ${CMAKE_BINARY_DIR}/fem-cache, so that a rerun of the
// campaign reads them back instead of recomputing. Run times on the development machine are in
// README.md (the Kalthoff–Winkler study is the long one, several minutes on 2 cores).
#include "fem_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace perisif::fem {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json run_program(const std::string& program, const std::string& scene_name,
                 const std::string& out_name) {
    const fs::path bin(PERISIF_BINARY_DIR);
    const fs::path out = bin / "campaign" / "fem" / out_name;
    std::string log;
    const std::string cmd = program + " --scene " + testing::scene_path(scene_name) + " --out " +
                            out.string() + " --cache " + (bin / "fem-cache").string();
    const int rc = testing::run(cmd, &log);
    EXPECT_EQ(rc, 0) << log;
    return testing::read_json(out / "result.json");
}

TEST(FemCampaign, SquareEdgeCrackPlateIsConverged) {
    // cases.md §1: the reference for this scene is the converged deal.II solution. Converged =
    // F changes by < 0.1 % between the two finest levels and the rings agree to < 0.1 %.
    const json j = run_program(PERISIF_FEM_EDGE_CRACK, "edge_crack.toml", "edge_crack");
    const json& levels = j.at("levels");
    ASSERT_GE(levels.size(), 3u);
    const double F = levels[levels.size() - 1].at("F"), F_prev = levels[levels.size() - 2].at("F");
    EXPECT_LT(std::abs(F / F_prev - 1), 1e-3);
    EXPECT_LT(levels.back().at("ring_spread").get<double>(), 1e-3);
    // The value the CI test compares its coarse levels with (test_edge_crack.cpp, README.md).
    EXPECT_NEAR(F / 1.48695, 1.0, 5e-5);
}

TEST(FemCampaign, LongStripReproducesTadaWithinPointThreePercent) {
    // cases.md §1: a long strip (H/W >= 6) run of the same program must reproduce Tada's
    // F(0.2) = 1.3667 within 0.3 %.
    const json j =
        run_program(PERISIF_FEM_EDGE_CRACK, "edge_crack_long_strip.toml", "edge_crack_long_strip");
    EXPECT_GE(j.at("geometry").at("H_over_W").get<double>(), 6.0 - 1e-9);
    const json& levels = j.at("levels");
    const double F = levels.back().at("F"), F_prev = levels[levels.size() - 2].at("F");
    EXPECT_NEAR(F / 1.3667, 1.0, 3e-3);
    EXPECT_LT(std::abs(F / F_prev - 1), 1e-3);
    EXPECT_LT(levels.back().at("ring_spread").get<double>(), 1e-3);
}

TEST(FemCampaign, KalthoffWinklerIsConvergedInMeshAndTimeStep) {
    // cases.md §2: the reference up to initiation is a converged elastodynamic run, with mesh and
    // time-step convergence shown. Accepted: K_II at 20 and 25 µs changes by < 0.5 % from the
    // second-finest to the finest mesh and by < 0.5 % when Δt is halved; rings agree to 0.2 %.
    // (Measured: README.md.)
    const json j = run_program(PERISIF_FEM_KALTHOFF, "kalthoff_winkler.toml", "kalthoff_winkler");
    const json& fin = j.at("final");
    ASSERT_EQ(j.at("convergence").size(), 4u); // three meshes and the Δt/2 rerun
    for (std::size_t k = 0; k < 2; ++k) {
        EXPECT_LT(std::abs(fin.at("K_II_change_from_previous_mesh")[k].get<double>()), 5e-3);
        EXPECT_LT(std::abs(fin.at("K_II_change_with_dt_half")[k].get<double>()), 5e-3);
    }
    for (const auto& row : j.at("convergence"))
        for (const auto& s : row.at("K_II_ring_spread"))
            EXPECT_LT(s.get<double>(), 2e-3);
    // The values the CI test compares its 1 mm mesh with (test_kalthoff.cpp, README.md).
    EXPECT_NEAR(fin.at("K_II")[0].get<double>() / -2.3646e7, 1.0, 2e-4);
    EXPECT_NEAR(fin.at("K_II")[1].get<double>() / -3.3518e7, 1.0, 2e-4);
}

} // namespace
} // namespace perisif::fem
