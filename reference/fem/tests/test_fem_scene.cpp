// The scene → FEM problem adapter: the real scene files are read as intended, and bad [fem]
// input is a SceneError that names the key (exit status 2 at the command line).
#include "fem_test_support.hpp"
#include "scene_adapter.hpp"

#include <gtest/gtest.h>

namespace perisif::fem {
namespace {

using testing::scene;

/// The key of the SceneError `f` throws ("" if it throws none).
template <class F>
std::string error_key(F&& f) {
    try {
        f();
    } catch (const SceneError& e) {
        return e.key();
    }
    return "";
}

TEST(FemScene, EdgeCrackSceneGivesThePlateOfCasesMd) {
    // cases.md §1: 200 × 200 mm, notch a = 40 mm at mid-height, σ = 1 MPa on top and bottom.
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
    // cases.md §2: 100 × 100 mm upper half, notch at y = 25 mm, 50 mm long, u_y = 0 on y = 0,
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
