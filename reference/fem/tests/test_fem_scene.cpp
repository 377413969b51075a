// The scene → FEM problem adapter: the real scene files are read as intended, and bad [fem]
// input is a SceneError that names the key (exit status 2 at the command line).
#include "fem_test_support.hpp"
#include "scene_adapter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include <fmt/format.h>

namespace perisif::fem {
namespace {

using testing::scene;

/// The SceneError `f` throws, if it throws one.
template <class F>
std::optional<SceneError> scene_error(F&& f) {
    try {
        f();
    } catch (const SceneError& e) {
        return e;
    }
    return std::nullopt;
}
/// Its key and its message ("" if it throws none).
template <class F>
std::string error_key(F&& f) {
    const auto e = scene_error(f);
    return e ? e->key() : "";
}
template <class F>
std::string error_text(F&& f) {
    const auto e = scene_error(f);
    return e ? e->what() : "";
}

TEST(FemScene, EdgeCrackSceneGivesThePlateOfCasesMd) {
    // docs/scenes.md §1: 200 × 200 mm, notch a = 40 mm at mid-height, σ = 1 MPa on top and bottom.
    const StaticSetup s = static_setup(scene("edge_crack.toml"));
    const SlitRectangle& g = s.problem.geometry;
    EXPECT_DOUBLE_EQ(g.Lx, 0.2);
    EXPECT_DOUBLE_EQ(g.Ly, 0.2);
    EXPECT_DOUBLE_EQ(g.crack_y, 0.1);
    EXPECT_DOUBLE_EQ(g.crack_length, 0.04);
    EXPECT_DOUBLE_EQ(s.problem.sigma_nominal, 1e6);
    ASSERT_EQ(s.problem.tractions.size(), 2u);
    EXPECT_TRUE(s.problem.dirichlet.empty()); // the program supplies the minimal gauge
    EXPECT_EQ(s.problem.rings.sides, (std::vector<double>{0.02, 0.04, 0.06})); // paper Fig. 5a
    EXPECT_FALSE(s.problem.material.plane_stress);
}

TEST(FemScene, KalthoffSceneGivesTheHalfModelOfCasesMd) {
    // docs/scenes.md §2: 100 × 100 mm upper half, notch at y = 25 mm, 50 mm long, u_y = 0 on y = 0,
    // 200 MPa on x = 0 for 0 < y < 25 mm pushing in +x.
    const DynamicSetup s = dynamic_setup(scene("kalthoff_winkler.toml"));
    const SlitRectangle& g = s.problem.geometry;
    EXPECT_DOUBLE_EQ(g.crack_y, 0.025);
    EXPECT_DOUBLE_EQ(g.crack_length, 0.05);
    ASSERT_EQ(s.problem.tractions.size(), 1u);
    const TractionLoad& t = s.problem.tractions.front();
    EXPECT_EQ(t.face_axis, 0);
    EXPECT_EQ(t.face_sign, -1);
    EXPECT_EQ(t.component, 0);
    EXPECT_DOUBLE_EQ(t.value, 200e6);
    EXPECT_DOUBLE_EQ(t.profile(0.0), 1.0); // Heaviside at t = 0
    EXPECT_TRUE(t.region.contains({0.0, 0.01}, 0));
    EXPECT_FALSE(t.region.contains({0.0, 0.03}, 0));
    ASSERT_EQ(s.problem.dirichlet.size(), 1u);
    EXPECT_EQ(s.problem.dirichlet.front().kind, DirichletLoad::Kind::Symmetry);
    EXPECT_EQ(s.problem.dirichlet.front().component, 1);
    EXPECT_EQ(s.problem.rings.sides,
              (std::vector<double>{3.75e-3, 7.5e-3, 15e-3})); // paper Fig. 11
}

TEST(FemScene, KalthoffImpactSceneGivesTheVelocityLoadAndTheToughness) {
    // docs/scenes.md §2: the crack-path scene imposes 16.5 m/s on x = 0 below the notch, sustained;
    // K_f = sqrt(E' G_c) of the scene's G_c = 2.2e4 J/m² (plane strain).
    const DynamicSetup s = dynamic_setup(scene("kalthoff_winkler_impact.toml"));
    EXPECT_TRUE(s.problem.tractions.empty());
    ASSERT_EQ(s.problem.dirichlet.size(), 2u);
    const DirichletLoad& v = s.problem.dirichlet[1];
    EXPECT_EQ(v.kind, DirichletLoad::Kind::Velocity);
    EXPECT_EQ(v.component, 0);
    EXPECT_DOUBLE_EQ(v.value, 16.5);
    EXPECT_DOUBLE_EQ(v.profile(0.0), 1.0);
    EXPECT_DOUBLE_EQ(v.profile(50e-6), 1.0);
    EXPECT_TRUE(v.region.contains({0.0, 0.02}, 0));
    EXPECT_FALSE(v.region.contains({0.0, 0.03}, 0));
    const double E_prime = 190e9 / (1 - 0.3 * 0.3);
    EXPECT_NEAR(s.K_f, std::sqrt(E_prime * 2.2e4), 1e-9 * s.K_f);
    EXPECT_EQ(s.problem.rings.sides, (std::vector<double>{3.75e-3, 7.5e-3, 15e-3}));
}

TEST(FemScene, PressurizedSceneGivesTheQuarterModel) {
    // docs/scenes.md §3: 30 m box, crack 13.5 < x < 16.5 m at y = 15 m, pressure 10 MPa on both
    // faces over |x − 15| < 0.75 m. The quarter: x >= 15, y >= 15, the crack face on the bottom
    // edge up to the tip at x = 16.5, u_x = 0 on x = 15, u_y = 0 on the ligament.
    const PressurizedStaticSetup ps = pressurized_static_setup(scene("pressurized_crack.toml"));
    const StaticProblem& p = ps.setup.problem;
    const SlitRectangle& g = p.geometry;
    EXPECT_TRUE(g.mirrored);
    EXPECT_DOUBLE_EQ(g.x0, 15.0);
    EXPECT_DOUBLE_EQ(g.y0, 15.0);
    EXPECT_DOUBLE_EQ(g.Lx, 15.0);
    EXPECT_DOUBLE_EQ(g.Ly, 15.0);
    EXPECT_DOUBLE_EQ(g.crack_y, 15.0);
    EXPECT_DOUBLE_EQ(g.tip()[0], 16.5);
    EXPECT_DOUBLE_EQ(ps.crack.a, 1.5);
    EXPECT_DOUBLE_EQ(ps.crack.b, 0.75);
    EXPECT_DOUBLE_EQ(ps.crack.pressure, 10e6);
    EXPECT_DOUBLE_EQ(ps.crack.K_f, 1.26e6);
    // Tada's infinite-plate value for a = 1.5 m, b = 0.75 m: 2 sqrt(a/π) arcsin(1/2) = 0.7236.
    EXPECT_NEAR(ps.crack.infinite_plate_K_over_p(), 0.7236013, 1e-7);
    ASSERT_EQ(p.tractions.size(), 1u);
    const TractionLoad& t = p.tractions.front();
    EXPECT_EQ(t.surface, TractionLoad::Surface::CrackUpper);
    EXPECT_EQ(t.component, 1);
    EXPECT_DOUBLE_EQ(t.value, 10e6); // +p e_y on the upper face: pushes the faces apart
    EXPECT_TRUE(t.region.contains({15.7, 15.0}, 1e-9));
    EXPECT_FALSE(t.region.contains({15.8, 15.0}, 1e-9));
    EXPECT_DOUBLE_EQ(t.profile(5e-3), 0.5); // the scene's ramp_hold, t0 = 10 ms
    ASSERT_EQ(p.dirichlet.size(), 2u);
    EXPECT_EQ(p.dirichlet[0].component, 0); // x = 15
    EXPECT_TRUE(p.dirichlet[0].region.contains({15.0, 20.0}, 1e-9));
    EXPECT_FALSE(p.dirichlet[0].region.contains({15.1, 20.0}, 1e-9));
    EXPECT_EQ(p.dirichlet[1].component, 1); // the ligament only
    EXPECT_TRUE(p.dirichlet[1].region.contains({20.0, 15.0}, 1e-9));
    EXPECT_FALSE(p.dirichlet[1].region.contains({16.0, 15.0}, 1e-9));
    EXPECT_EQ(p.rings.sides, (std::vector<double>{0.45, 0.75, 1.5}));

    const PressurizedDynamicSetup pd = pressurized_dynamic_setup(scene("pressurized_crack.toml"));
    EXPECT_EQ(pd.ramp_times.size(), 8u);
    EXPECT_DOUBLE_EQ(pd.ramp_times.back(), 1e-3);
    EXPECT_TRUE(pd.setup.options.graded.graded());
    const DynamicProblem unit = unit_rate_ramp(pd.setup.problem);
    EXPECT_DOUBLE_EQ(unit.tractions.front().value * unit.tractions.front().profile(2e-3), 2e-3);
}

TEST(FemScene, PressurizedSceneRejectsWhatTheQuarterModelCannotRepresent) {
    // An off-centre crack, a range not centred on the crack, a misspelt key in either program's
    // table (both programs validate both tables).
    EXPECT_EQ(error_key([] {
                  pressurized_static_setup(scene("pressurized_crack.toml",
                                                 {{"geometry.notch[0].start", "[13.0, 15.0]"}}));
              }),
              "geometry.notch[0]");
    EXPECT_EQ(error_key([] {
                  pressurized_static_setup(
                      scene("pressurized_crack.toml", {{"set[0].range", "[0.5, 2.25]"}}));
              }),
              "set[0].range");
    EXPECT_EQ(error_key([] {
                  pressurized_static_setup(
                      scene("pressurized_crack.toml", {{"fem.dynamic.levelz", "[0]"}}));
              }),
              "fem.dynamic.levelz");
    EXPECT_EQ(error_key([] {
                  pressurized_dynamic_setup(
                      scene("pressurized_crack.toml", {{"fem.static.h_tip", "-1.0"}}));
              }),
              "fem.static.h_tip");
    EXPECT_EQ(error_key([] {
                  pressurized_dynamic_setup(
                      scene("pressurized_crack.toml", {{"fem.dynamic.ramp_times", "[1.0001e-3]"}}));
              }),
              "fem.dynamic.ramp_times");
    EXPECT_EQ(error_key([] {
                  pressurized_dynamic_setup(
                      scene("pressurized_crack.toml", {{"fem.stattic", "{ levels = [0] }"}}));
              }),
              "fem.stattic");
    // A ring of side 3.2 m around the tip at x = 16.5 m crosses the symmetry line x = 15 m.
    EXPECT_EQ(error_key([] {
                  pressurized_static_setup(
                      scene("pressurized_crack.toml", {{"fem.contours", "[0.75, 3.2]"}}));
              }),
              "fem.contours");
}

TEST(FemScene, BadFemKeysNameTheKey) {
    EXPECT_EQ(error_key([] {
                  static_setup(scene("edge_crack.toml", {{"fem.levelz", "[0]"}}));
              }),
              "fem.levelz");
    EXPECT_EQ(error_key([] {
                  static_setup(scene("edge_crack.toml", {{"fem.levels", "[2, 1]"}}));
              }),
              "fem.levels");
    EXPECT_EQ(error_key([] {
                  static_setup(scene("edge_crack.toml", {{"fem.degree", "7"}}));
              }),
              "fem.degree");
    EXPECT_EQ(error_key([] {
                  static_setup(scene("edge_crack.toml", {{"fem.degree", "\"two\""}}));
              }),
              "fem.degree");
    EXPECT_EQ(error_key([] {
                  static_setup(scene("edge_crack.toml", {{"fem.linear_solver", "\"lu\""}}));
              }),
              "fem.linear_solver");
    // A ring of side 90 mm around the tip at x = 40 mm crosses the left edge.
    EXPECT_EQ(error_key([] {
                  static_setup(scene("edge_crack.toml", {{"fem.contours", "[0.09]"}}));
              }),
              "fem.contours");
    // 2 mm does not divide the 25 mm between the symmetry plane and the notch.
    EXPECT_EQ(error_key([] {
                  dynamic_setup(scene("kalthoff_winkler.toml", {{"fem.cell_sizes", "[2e-3]"}}));
              }),
              "fem.cell_sizes");
    EXPECT_EQ(error_key([] {
                  dynamic_setup(scene("kalthoff_winkler.toml", {{"fem.dt_safety", "1.5"}}));
              }),
              "fem.dt_safety");
    // Keys of the other program are unknown here.
    EXPECT_EQ(error_key([] {
                  dynamic_setup(scene("kalthoff_winkler.toml", {{"fem.levels", "[0]"}}));
              }),
              "fem.levels");
}

TEST(FemScene, FemTableIsReadByTheScenesOwnReader) {
    // The same rules as every other table of the scene: a misspelt key gets the nearest known
    // one, a value given by --set is named as such, and a bad value from the file names its line.
    const std::string typo = error_text(
        [] { static_setup(scene("edge_crack.toml", {{"fem.tip_refinement", "3"}})); });
    EXPECT_NE(typo.find("fem.tip_refinement"), std::string::npos) << typo;
    EXPECT_NE(typo.find("did you mean 'tip_refinements'?"), std::string::npos) << typo;
    EXPECT_NE(typo.find("--set fem.tip_refinement=3"), std::string::npos) << typo;
    const std::string range = error_text(
        [] { static_setup(scene("edge_crack.toml", {{"fem.degree", "7"}})); });
    EXPECT_NE(range.find("--set fem.degree=7: expected an integer in [1, 4], got 7"),
              std::string::npos)
        << range;
    // A value in the file: its own line (the [fem] table's degree key of edge_crack.toml).
    const std::string text = [] {
        std::ifstream in(testing::scene_path("edge_crack.toml"));
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    }();
    const std::size_t at = text.find("\ndegree = 2");
    ASSERT_NE(at, std::string::npos);
    const int line = 2 + int(std::count(text.begin(), text.begin() + long(at), '\n'));
    std::string bad = text;
    bad.replace(at, 11, "\ndegree = \"two\"");
    const std::string typed = error_text([&] { static_setup(parse_scene(bad, "bad.toml")); });
    EXPECT_NE(typed.find(fmt::format("bad.toml:{}: fem.degree: expected an integer, got a string",
                                     line)),
              std::string::npos)
        << typed;
}

TEST(FemScene, UnsupportedGeometryIsRejected) {
    // The references model a horizontal edge notch from the left edge only.
    EXPECT_EQ(
        error_key([] {
            static_setup(scene("edge_crack.toml", {{"geometry.notch[0].start", "[0.01, 0.1]"}}));
        }),
        "geometry.notch[0]");
    EXPECT_EQ(
        error_key([] {
            static_setup(scene("edge_crack.toml", {{"geometry.notch[0].end", "[0.04, 0.11]"}}));
        }),
        "geometry.notch[0]");
}

} // namespace
} // namespace perisif::fem
