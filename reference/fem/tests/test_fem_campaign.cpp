// The converged FEM references (label campaign): each program runs its scene as a user would,
// with results cached by scene hash under ${CMAKE_BINARY_DIR}/fem-cache, so that a rerun of the
// campaign reads them back instead of recomputing (the hash includes the build's results
// fingerprint: any change of a source reruns them). Run times on the development machine are in
// README.md (the two Kalthoff–Winkler studies and the pressurised ramps take minutes each on
// 2 cores).
#include "fem_test_support.hpp"
#include "lefm.hpp"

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
    // docs/scenes.md §1: the reference for this scene is the converged deal.II solution. Converged
    // = F changes by < 0.1 % between the two finest levels and the rings agree to < 0.1 %.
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
    // docs/scenes.md §1: a long strip (H/W >= 6) run of the same program must reproduce Tada's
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
    // docs/scenes.md §2: the reference up to initiation is a converged elastodynamic run, with mesh
    // and time-step convergence shown. Accepted: K_II at 20 and 25 µs changes by < 0.5 % from the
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

TEST(FemCampaign, PressurizedCrackStaticIsConverged) {
    // The static reference of the pressurised centre crack's own 30 m box: K_I/p changes by
    // <= 0.01 % between the two finest levels, and the rings (2r = 0.45, 0.75, 1.5 m) agree to
    // 0.01 %. The infinite-plate formula is reported beside it, not compared: the finite box
    // raises K (test_pressurized_box.cpp measures that effect and the formula's limit).
    const json j =
        run_program(PERISIF_FEM_PRESSURIZED, "pressurized_crack.toml", "pressurized_crack_static");
    const json& levels = j.at("levels");
    ASSERT_GE(levels.size(), 2u);
    EXPECT_LE(std::abs(j.at("final").at("K_I_change_from_previous_level").get<double>()), 1e-4);
    EXPECT_LE(levels.back().at("ring_spread").get<double>(), 1e-4);
    for (const auto& ring : levels.back().at("rings"))
        EXPECT_FALSE(ring.at("reaches_loaded_face").get<bool>()) << ring.at("side");
}

TEST(FemCampaign, PressurizedCrackRampsAreConvergedInMeshAndTimeStep) {
    // K_I(t) under every ramp of the rate study, stationary crack: between the two finest meshes
    // and with Δt/2 on the finest, the ring-mean K_I(t) changes by <= 0.1 % (RMS over the window
    // [0, 1.5 t_f] over its peak, and at t_f/2, t_f and the window's end over the same peak), and
    // t_f by <= 0.1 %; the rings agree to 0.1 % at those times; every ramp reaches K_f.
    const json j = run_program(PERISIF_FEM_PRESSURIZED_RAMPS, "pressurized_crack.toml",
                               "pressurized_crack_ramps");
    ASSERT_EQ(j.at("ramps").size(), j.at("ramp_times").size());
    for (const auto& r : j.at("ramps")) {
        SCOPED_TRACE("t0 = " + std::to_string(r.at("t0").get<double>()));
        ASSERT_TRUE(r.at("reaches_K_f").get<bool>());
        for (const char* name : {"from_previous_mesh", "with_dt_half"}) {
            EXPECT_LE(r.at(std::string("rms_change_") + name).get<double>(), 1e-3) << name;
            for (const auto& d : r.at(std::string("change_at_report_times_") + name))
                EXPECT_LE(std::abs(d.get<double>()), 1e-3) << name;
            EXPECT_LE(std::abs(r.at(std::string("t_f_change_") + name).get<double>()), 1e-3)
                << name;
        }
        for (const auto& s : r.at("ring_spread"))
            EXPECT_LE(s.get<double>(), 1e-3);
    }
}

TEST(FemCampaign, KalthoffImpactIsConvergedAndGivesTheLefmInitiation) {
    // The 16.5 m/s impact scene. Its LEFM initiation (maximum hoop stress) and the K there move
    // by <= 0.1 % from the second-finest to the finest mesh and with Δt/2, the kink angle by
    // <= 0.1°; the rings agree to 0.2 % at the report times (as the 200 MPa study).
    const json j = run_program(PERISIF_FEM_KALTHOFF, "kalthoff_winkler_impact.toml",
                               "kalthoff_winkler_impact");
    const json& in = j.at("initiation");
    for (const char* name : {"from_previous_mesh", "with_dt_half"}) {
        EXPECT_LE(std::abs(in.at(std::string("t_init_change_") + name).get<double>()), 1e-3)
            << name;
        EXPECT_LE(std::abs(in.at(std::string("theta_change_") + name + "_deg").get<double>()), 0.1)
            << name;
    }
    const json& runs = in.at("runs"); // meshes coarse to fine, then the Δt/2 rerun
    ASSERT_EQ(runs.size(), 4u);
    for (const std::size_t i : {std::size_t(1), std::size_t(3)})
        for (const char* K : {"K_I", "K_II"})
            EXPECT_NEAR(runs[i].at(K).get<double>() / runs[2].at(K).get<double>(), 1.0, 1e-3)
                << K << " " << runs[i].at("label");
    for (const auto& row : j.at("convergence"))
        for (const char* K : {"K_I_ring_spread", "K_II_ring_spread"})
            for (const auto& s : row.at(K))
                EXPECT_LT(s.get<double>(), 2e-3) << row.at("label") << " " << K;

    // K(t) up to the initiation, RMS over the peak. The step in velocity sends a discontinuous P
    // front; over its passage (8.5–10 µs) K(t) converges at first order in h, and that part
    // dominates the RMS change: measured 0.23 % then 0.13 % (K_I), 0.19 % then 0.097 % (K_II)
    // for 1 → 0.5 → 0.25 mm (README.md). So the 0.1 % holds for K_II only; the check here is the
    // convergence itself: the change halves with h (ratio >= 1.5), and the finest change, which
    // first-order convergence makes an estimate of the finest mesh's own error, stays below
    // 0.2 %. Δt/2 on the finest mesh: <= 0.1 %.
    const json& fin = j.at("final");
    const double window = fin.at("rms_window_end");
    std::vector<std::vector<double>> mean_I, mean_II;
    for (const auto& r : j.at("runs")) {
        std::vector<double> a(r.at("t").size(), 0.0), b(a.size(), 0.0);
        for (const auto& ring : r.at("K_I"))
            for (std::size_t i = 0; i < a.size(); ++i)
                a[i] += ring[i].get<double>() / r.at("K_I").size();
        for (const auto& ring : r.at("K_II"))
            for (std::size_t i = 0; i < b.size(); ++i)
                b[i] += ring[i].get<double>() / r.at("K_II").size();
        mean_I.push_back(a);
        mean_II.push_back(b);
    }
    const std::vector<double> t = j.at("runs")[0].at("t");
    for (const auto* m : {&mean_I, &mean_II}) {
        const double coarse = lefm::rms_change(t, (*m)[1], (*m)[0], window);
        const double fine = lefm::rms_change(t, (*m)[2], (*m)[1], window);
        EXPECT_GE(coarse / fine, 1.5);
        EXPECT_LE(fine, 2e-3);
        EXPECT_LE(lefm::rms_change(t, (*m)[3], (*m)[2], window), 1e-3);
    }
}

} // namespace
} // namespace perisif::fem
