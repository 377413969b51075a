// The scene format: a valid scene resolves with defaults; every malformed scene is refused with
// the file, the line, the key and what was expected (docs/scene-format.md).
#include <cctype>
#include <cmath>

#include <gtest/gtest.h>

#include "scene/scene.hpp"

namespace perisif {
namespace {

const char* kValid = R"([scene]
name = "block"
[geometry]
size = [0.1, 0.05]
[[geometry.notch]]
name = "crack"
start = [0.0, 0.025]
end = [0.02, 0.025]
[discretization]
dimension = 2
dx = 1e-3
m = 3
[material]
E = 190e9
nu = 0.3
rho = 8000.0
G_c = 2.2e4
[fracture]
enabled = true
[[set]]
name = "left"
kind = "box"
max = [0.001, 1.0]
[[load]]
set = "left"
kind = "velocity"
component = "x"
value = 16.5
[solver]
end_time = 1e-6
[jintegral]
enabled = true
contours = [0.015]
)";

TEST(Scene, ValidSceneResolvesDefaults) {
    const Scene s = parse_scene(kValid, "valid.toml");
    EXPECT_EQ(s.info.name, "block");
    EXPECT_DOUBLE_EQ(s.discretization.delta, 3e-3);
    EXPECT_NEAR(s.material.K_f, std::sqrt(2.2e4 * 190e9 / (1 - 0.09)), 1e-6); // K = sqrt(G E')
    EXPECT_EQ(s.loads.size(), 1u);
    EXPECT_EQ(s.solver.safety, 0.7);
    // The resolved scene holds the defaults and parses back to the same scene.
    EXPECT_NE(s.resolved_toml.find("safety = "), std::string::npos) << s.resolved_toml;
    const Scene again = parse_scene(s.resolved_toml, "resolved.toml");
    EXPECT_EQ(again.solver.safety, 0.7);
    EXPECT_EQ(again.resolved_toml, s.resolved_toml);
}

TEST(Scene, KinematicsDefaultsToNonlinear) {
    EXPECT_FALSE(parse_scene(kValid, "valid.toml").material.linear_kinematics);
    EXPECT_TRUE(parse_scene(kValid, "valid.toml", {{"material.kinematics", "\"linear\""}})
                    .material.linear_kinematics);
}

TEST(Scene, OverrideReplacesValue) {
    const Scene s =
        parse_scene(kValid, "valid.toml", {{"material.E", "2.1e11"}, {"load[0].value", "4.42"}});
    EXPECT_DOUBLE_EQ(s.material.E, 2.1e11);
    EXPECT_DOUBLE_EQ(s.loads[0].value, 4.42);
}

TEST(Scene, ProfileShapes) {
    Profile p;
    p.kind = Profile::Kind::RampHold;
    p.t0 = 2.0;
    EXPECT_DOUBLE_EQ(p(1.0), 0.5);
    EXPECT_DOUBLE_EQ(p(3.0), 1.0);
    p.kind = Profile::Kind::Table;
    p.table = {{0, 0}, {1, 2}, {3, 2}};
    EXPECT_DOUBLE_EQ(p(0.5), 1.0);
    EXPECT_DOUBLE_EQ(p(5.0), 2.0);
}

TEST(Scene, ElasticConstantsAndRayleighSpeed) {
    Material mat;
    mat.E = 190e9, mat.nu = 0.3, mat.rho = 8000;
    Discretization d;
    const Elastic c = elastic_constants(mat, d);
    // docs/theory.md §6: c_d = 5654.3, c_s = 3022.4, c_R = 2803.0 m/s for this steel
    // (plane strain).
    EXPECT_NEAR(c.c_d, 5654.3, 0.1);
    EXPECT_NEAR(c.c_s, 3022.4, 0.1);
    EXPECT_NEAR(c.c_R, 2803.0, 0.1);
    EXPECT_NEAR(c.c_R / c.c_s, 0.927413, 1e-6); // docs/theory.md §6: Rayleigh root at ν = 0.3
}

/// One malformed input: a text edit of the valid scene (or an override) and the expected error.
struct Bad {
    const char* what;
    std::string from, to; ///< replace `from` by `to` in the valid scene
    Override set;         ///< or apply this override (when key non-empty)
    const char* key;      ///< expected key in the error
    const char* reason;   ///< expected fragment of the reason
    int line;             ///< expected line (0: not checked; -1: absent key)
};

std::string edit(const Bad& b) {
    std::string s = kValid;
    if (!b.from.empty()) {
        const auto p = s.find(b.from);
        EXPECT_NE(p, std::string::npos) << b.what;
        s.replace(p, b.from.size(), b.to);
    }
    return s;
}

class Malformed : public ::testing::TestWithParam<Bad> {};

TEST_P(Malformed, IsRefusedWithFileKeyAndReason) {
    const Bad& b = GetParam();
    std::vector<Override> ov;
    if (!b.set.key.empty()) ov.push_back(b.set);
    try {
        parse_scene(edit(b), "bad.toml", ov);
        FAIL() << b.what << ": accepted";
    } catch (const SceneError& e) {
        EXPECT_EQ(e.file(), "bad.toml") << b.what;
        EXPECT_EQ(e.key(), b.key) << b.what << ": " << e.what();
        EXPECT_NE(e.reason().find(b.reason), std::string::npos) << b.what << ": " << e.what();
        if (b.line > 0) EXPECT_EQ(e.line(), b.line) << b.what << ": " << e.what();
        EXPECT_NE(std::string(e.what()).find("bad.toml"), std::string::npos);
    }
}

INSTANTIATE_TEST_SUITE_P(
    Catalogue, Malformed,
    ::testing::Values(
        Bad{"syntax error", "E = 190e9", "E = = 190e9", {}, "(syntax)", "", 14},
        Bad{"misspelt key", "nu = 0.3", "nuu = 0.3", {}, "material.nuu", "did you mean 'nu'", 15},
        Bad{"unknown section",
            "[fracture]",
            "[fractur]",
            {},
            "fractur",
            "did you mean 'fracture'",
            0},
        Bad{"wrong type",
            "E = 190e9",
            "E = \"steel\"",
            {},
            "material.E",
            "expected a number (Pa), got a string",
            14},
        Bad{"missing key", "rho = 8000.0\n", "", {}, "material.rho", "missing", 0},
        Bad{"negative modulus",
            "E = 190e9",
            "E = -190e9",
            {},
            "material.E",
            "expected a value in (0",
            14},
        Bad{"NaN", "E = 190e9", "E = nan", {}, "material.E", "finite", 14},
        Bad{"infinite value", "dx = 1e-3", "dx = inf", {}, "discretization.dx", "finite", 11},
        Bad{"Poisson ratio out of range",
            "nu = 0.3",
            "nu = 0.7",
            {},
            "material.nu",
            "expected a value in [0, 0.5]",
            15},
        Bad{"both m and delta",
            "m = 3",
            "m = 3\ndelta = 3e-3",
            {},
            "discretization.delta",
            "not both",
            0},
        Bad{"m below one",
            "m = 3",
            "m = 0.5",
            {},
            "discretization.m",
            "expected a value in [1",
            12},
        Bad{"dx larger than the body",
            "dx = 1e-3",
            "dx = 0.04",
            {},
            "discretization.dx",
            "fewer than 3 particles",
            11},
        Bad{"horizon larger than the body",
            "m = 3",
            "m = 30",
            {},
            "discretization.m",
            "at least half the smallest side",
            12},
        Bad{"notch outside the body",
            "end = [0.02, 0.025]",
            "end = [0.2, 0.025]",
            {},
            "geometry.notch[0].end",
            "outside the body",
            0},
        Bad{"load on an unknown set",
            "set = \"left\"",
            "set = \"lefft\"",
            {},
            "load[0].set",
            "did you mean 'left'",
            0},
        Bad{"bad enum",
            "kind = \"velocity\"",
            "kind = \"speed\"",
            {},
            "load[0].kind",
            "expected one of velocity",
            0},
        Bad{"component outside 2D",
            "component = \"x\"",
            "component = \"z\"",
            {},
            "load[0].component",
            "not a direction of a 2D",
            0},
        Bad{"both end_time and steps",
            "end_time = 1e-6",
            "end_time = 1e-6\nsteps = 10",
            {},
            "solver.steps",
            "exactly one",
            0},
        Bad{"contour larger than the body",
            "contours = [0.015]",
            "contours = [0.2]",
            {},
            "jintegral.contours",
            "does not fit",
            0},
        Bad{"contour smaller than 2 delta",
            "contours = [0.015]",
            "contours = [0.004]",
            {},
            "jintegral.contours",
            "smaller than 2",
            0},
        Bad{"absorbing band thinner than 2 delta",
            "contours = [0.015]",
            "contours = [0.015]\n[absorbing]\nenabled = true\nthickness = 0.004",
            {},
            "absorbing.thickness",
            "at least 2δ",
            0},
        Bad{"absorbing band of an unknown profile",
            "contours = [0.015]",
            "contours = [0.015]\n[absorbing]\nenabled = true\nthickness = 0.01\nprofile = \"impedence\"",
            {},
            "absorbing.profile",
            "did you mean 'impedance'",
            0},
        Bad{"impedance band with a reflection target",
            "contours = [0.015]",
            "contours = [0.015]\n[absorbing]\nenabled = true\nthickness = 0.01\nprofile = \"impedance\"\n"
            "reflection = 1e-3",
            {},
            "absorbing.reflection",
            "sized by the wave speeds",
            0},
        Bad{"absorbing band on an unknown face",
            "contours = [0.015]",
            "contours = [0.015]\n[absorbing]\nenabled = true\nthickness = 0.01\nfaces = [\"+z\"]",
            {},
            "absorbing.faces",
            "unknown face",
            0},
        Bad{"absorbing layers in a quasi-static run",
            "end_time = 1e-6",
            "mode = \"quasi_static\"\nload_increment = 0.1\nload_steps = 2\n[absorbing]\nenabled = "
            "true\nthickness = 0.01",
            {},
            "absorbing.enabled",
            "dynamic runs only",
            0},
        Bad{"table out of order",
            "value = 16.5",
            "value = 16.5\nprofile = \"table\"\ntable = [[0, 0], [2e-6, 1], [1e-6, 1]]",
            {},
            "load[0].table",
            "increase strictly",
            0},
        Bad{"safety out of range",
            "end_time = 1e-6",
            "end_time = 1e-6\nsafety = 3",
            {},
            "solver.safety",
            "(0, 2]",
            0},
        Bad{"--set names no key",
            "",
            "",
            {"material.Young", "1e9"},
            "material.Young",
            "--set material.Young=1e9: unknown key",
            0},
        Bad{"--set wrong type",
            "",
            "",
            {"material.E", "\"hard\""},
            "material.E",
            "got a string",
            0},
        Bad{"--set into missing array element",
            "",
            "",
            {"load[3].value", "1"},
            "load[3].value",
            "names no key",
            0},
        Bad{"--set a section that does not exist",
            "",
            "",
            {"solvr.safety", "0.5"},
            "solvr",
            "did you mean 'solver'",
            0},
        Bad{"notches crossing",
            "end = [0.02, 0.025]\n",
            "end = [0.02, 0.025]\n[[geometry.notch]]\nname = \"second\"\nstart = [0.01, 0.01]\nend "
            "= [0.01, 0.04]\n",
            {},
            "geometry.notch[1].end",
            "crosses notch",
            0},
        Bad{"unknown output field",
            "[jintegral]",
            "[output]\nfields = [\"damge\"]\n[jintegral]",
            {},
            "output.fields",
            "did you mean 'damage'",
            0},
        Bad{"fracture without toughness",
            "G_c = 2.2e4\n",
            "",
            {},
            "fracture.critical_stretch",
            "K_f or material.G_c",
            0},
        Bad{"dimension out of range",
            "dimension = 2",
            "dimension = 4",
            {},
            "discretization.dimension",
            "[2, 3]",
            10},
        Bad{"size of the wrong length",
            "size = [0.1, 0.05]",
            "size = [0.1, 0.05, 0.01]",
            {},
            "geometry.size",
            "expected 2 numbers",
            4},
        Bad{"zero-length notch",
            "end = [0.02, 0.025]",
            "end = [0.0, 0.025]",
            {},
            "geometry.notch[0].end",
            "zero length",
            0},
        Bad{"duplicate set name",
            "[[load]]",
            "[[set]]\nname = \"left\"\nkind = \"box\"\n[[load]]",
            {},
            "set[1].name",
            "exists already",
            0},
        Bad{"unknown set kind",
            "kind = \"box\"",
            "kind = \"sphere\"",
            {},
            "set[0].kind",
            "expected one of box",
            0},
        Bad{"box with max below min",
            "max = [0.001, 1.0]",
            "min = [0.01, 0.0]\nmax = [0.001, 1.0]",
            {},
            "set[0].max",
            "max >= min",
            0},
        Bad{"box outside the body",
            "max = [0.001, 1.0]",
            "min = [0.5, 0.0]\nmax = [0.6, 1.0]",
            {},
            "set[0].min",
            "does not intersect",
            0},
        Bad{"notch_face on an unknown notch",
            "kind = \"box\"\nmax = [0.001, 1.0]",
            "kind = \"notch_face\"\nnotch = \"crak\"",
            {},
            "set[0].notch",
            "did you mean 'crack'",
            0},
        Bad{"notch_face range beyond the notch",
            "kind = \"box\"\nmax = [0.001, 1.0]",
            "kind = \"notch_face\"\nnotch = \"crack\"\nrange = [0.0, 0.5]",
            {},
            "set[0].range",
            "notch length",
            0},
        Bad{"pressure on a box set",
            "kind = \"velocity\"\ncomponent = \"x\"",
            "kind = \"pressure\"",
            {},
            "load[0].set",
            "notch_face",
            0},
        Bad{"traction without a face",
            "kind = \"velocity\"",
            "kind = \"traction\"",
            {},
            "load[0].face",
            "missing",
            0},
        Bad{"ramp without t0",
            "value = 16.5",
            "value = 16.5\nprofile = \"ramp\"",
            {},
            "load[0].t0",
            "missing",
            0},
        Bad{"quasi-static without load steps",
            "end_time = 1e-6",
            "mode = \"quasi_static\"\nload_increment = 0.1",
            {},
            "solver.load_steps",
            "missing",
            0},
        Bad{"given critical stretch without s0",
            "enabled = true\n[[set]]",
            "enabled = true\ncritical_stretch = \"given\"\n[[set]]",
            {},
            "fracture.s0",
            "missing",
            0},
        Bad{"tip weakening above one",
            "enabled = true\n[[set]]",
            "enabled = true\ntip_weakening = 1.5\n[[set]]",
            {},
            "fracture.tip_weakening",
            "(0, 1]",
            0},
        Bad{"no-fail on an unknown set",
            "enabled = true\n[[set]]",
            "enabled = true\nno_fail = [\"right\"]\n[[set]]",
            {},
            "fracture.no_fail",
            "no set named 'right'",
            0},
        Bad{"J-integral on an unknown notch",
            "contours = [0.015]",
            "contours = [0.015]\nnotch = \"other\"",
            {},
            "jintegral.notch",
            "no notch named",
            0},
        Bad{"negative output interval",
            "[jintegral]",
            "[output]\nfield_interval = -1\n[jintegral]",
            {},
            "output.field_interval",
            "[0,",
            0},
        Bad{"integer expected",
            "[jintegral]",
            "[output]\nhistory_interval = 2.5\n[jintegral]",
            {},
            "output.history_interval",
            "expected an integer",
            0},
        Bad{"G_c and K_f both",
            "G_c = 2.2e4",
            "G_c = 2.2e4\nK_f = 6.8e7",
            {},
            "material.G_c",
            "not both",
            0},
        Bad{"unknown kinematics",
            "G_c = 2.2e4",
            "G_c = 2.2e4\nkinematics = \"small\"",
            {},
            "material.kinematics",
            "expected one of nonlinear",
            0},
        Bad{"linear kinematics with the position-aware dilatation",
            "G_c = 2.2e4",
            "G_c = 2.2e4\nkinematics = \"linear\"\ndilatation = \"position_aware\"",
            {},
            "material.kinematics",
            "LPS dilatation only",
            0},
        Bad{"unknown top-level key",
            "[scene]",
            "solver_mode = 1\n[scene]",
            {},
            "solver_mode",
            "unknown key",
            1}),
    [](const ::testing::TestParamInfo<Bad>& info) {
        std::string n = info.param.what;
        for (char& c : n)
            if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
        return n;
    });

} // namespace
} // namespace perisif
