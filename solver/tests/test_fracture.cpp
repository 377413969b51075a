// Fracture set-up: the notch cut, critical-stretch rules, tip weakening, breaking, damage.
#include <cmath>

#include <gtest/gtest.h>

#include "fracture/fracture.hpp"
#include "loads/loads.hpp"
#include "lps/kernel.hpp"
#include "test_support.hpp"

namespace perisif {
namespace {

std::string notched(const std::string& mode, double y) {
    return test::block_scene(2, 20, 20, 1, 1e-3, 3.0,
                             fmt::format(R"(
[[geometry.notch]]
name = "crack"
start = [0.0, {}]
end = [0.008, {}]
mode = "{}"
)",
                                         y, y, mode),
                             "G_c = 2.2e4");
}

TEST(Notch, CutRemovesExactlyTheCrossingBonds) {
    // Independent count: every (particle, offset) whose segment strictly straddles y = 0.01 with
    // the crossing point at x <= 0.008 (the notch runs between lattice rows, so no particle lies
    // on it and "delete_and_cut" deletes nothing).
    const Scene sc = test::scene_from(notched("cut_only", 0.01));
    Model m = build_model(sc);
    Model full = build_model(test::scene_from(test::block_scene(2, 20, 20, 1, 1e-3, 3.0)));
    long expected = 0;
    const std::size_t N = m.size();
    for (std::size_t k = 0; k < m.stencil.offsets.size(); ++k)
        for (std::size_t i = 0; i < N; ++i) {
            if (!full.bond[k * N + i]) continue;
            const auto p = m.lat.position(i);
            const auto& o = m.stencil.offsets[k];
            const double y0 = p[1], y1 = p[1] + o.xi[1];
            if ((y0 - 0.01) * (y1 - 0.01) >= 0) continue;
            const double t = (0.01 - y0) / (y1 - y0);
            if (p[0] + t * o.xi[0] <= 0.008 + 1e-12) ++expected; // through the tip: cut
        }
    EXPECT_GT(expected, 0);
    EXPECT_EQ(long(full.bond_count() - m.bond_count()), expected);
    for (std::size_t i = 0; i < N; ++i)
        EXPECT_EQ(m.exists[i], 1);
}

TEST(Notch, DeleteAndCutRemovesTheParticlesOnThePlane) {
    // Notch on the row y = 10.5 dx: the 8 particles with x < 8 mm on that row are deleted.
    const Scene sc = test::scene_from(notched("delete_and_cut", 0.0105));
    Model m = build_model(sc);
    long deleted = 0;
    for (std::size_t i = 0; i < m.size(); ++i)
        deleted += !m.exists[i];
    EXPECT_EQ(deleted, 8);
    Field phi;
    fracture::damage(m, phi);
    for (double d : phi)
        EXPECT_EQ(d, 0.0); // damage counts from the notched reference
}

TEST(Fracture, CriticalStretchRules) {
    Scene sc = test::scene_from(notched("cut_only", 0.01));
    const Elastic c = elastic_constants(sc.material, sc.discretization);
    // The paper's Eq. (3): s0 = sqrt(5 G / (9 K δ)).
    EXPECT_DOUBLE_EQ(fracture::critical_stretch(sc), std::sqrt(5 * 2.2e4 / (9 * c.K * 3e-3)));
    sc.fracture.rule = StretchRule::BondBased2D;
    EXPECT_DOUBLE_EQ(fracture::critical_stretch(sc),
                     std::sqrt(M_PI * 2.2e4 / (3 * c.kappa2d * 3e-3)));
    // stretch_scale multiplies whichever rule is chosen.
    const Scene scaled = test::scene_from(notched("cut_only", 0.01) +
                                          "\n[fracture]\ncritical_stretch = \"bond_based_2d\"\n"
                                          "stretch_scale = 1.25\n");
    EXPECT_DOUBLE_EQ(fracture::critical_stretch(scaled),
                     1.25 * std::sqrt(M_PI * 2.2e4 / (3 * c.kappa2d * 3e-3)));
}

TEST(Fracture, OverstretchedBondsBreakOnBothSidesAndTipIsWeakened) {
    Scene sc = test::scene_from(notched("cut_only", 0.01) +
                                "\n[fracture]\nenabled = true\ntip_weakening = 0.5\n");
    Model m = build_model(sc);
    const double s0 = fracture::critical_stretch(sc);
    const auto ahead = fracture::particles_ahead_of_tip(m, sc.geometry.notches[0], true);
    ASSERT_EQ(ahead.size(), 2u); // the two particles straddling the notch line at x = 8.5 mm
    for (std::size_t p : ahead)
        EXPECT_DOUBLE_EQ(m.s0[p], 0.5 * s0);
    // Uniform stretch 0.75 s0 in y: only bonds touching a weakened particle (s0/2) break.
    for (std::size_t i = 0; i < m.size(); ++i)
        m.u[1][i] = 0.75 * s0 * m.lat.position(i)[1];
    const long broken = lps::bonds_and_dilatation(m);
    EXPECT_GT(broken, 0);
    const std::size_t N = m.size();
    for (std::size_t k = 0; k < m.stencil.offsets.size(); ++k)
        for (std::size_t i = 0; i < N; ++i) {
            std::size_t j;
            if (!partner(m.lat, i, m.stencil.offsets[k], j)) continue;
            // Symmetry: the pair is broken from both ends or from neither.
            EXPECT_EQ(m.bond[k * N + i], m.bond[m.stencil.opposite[k] * N + j]);
        }
}

TEST(Loads, TractionTotalForceOnEveryFace) {
    // Total force = value × the face length (2D) or area (3D) covered by the set (loads.hpp).
    for (int dim : {2, 3})
        for (const char* face : {"+x", "-x", "+y", "-y"}) {
            const int axis = face[1] - 'x';
            const bool plus = face[0] == '+';
            const double L = 0.02, H = 0.012, T = 0.009; // 20 × 12 (× 9) particles at dx = 1 mm
            std::string mn = dim == 2 ? "[-1, -1]" : "[-1, -1, -1]",
                        mx = dim == 2 ? "[1, 1]" : "[1, 1, 1]";
            const double edge =
                axis == 0 ? (plus ? L - 0.0009 : 0.0009) : (plus ? H - 0.0009 : 0.0009);
            std::string lo = axis == 0 ? fmt::format("{}", plus ? edge : -1.0) : "-1";
            std::string hi = axis == 0 ? fmt::format("{}", plus ? 1.0 : edge) : "1";
            std::string lo2 = axis == 1 ? fmt::format("{}", plus ? edge : -1.0) : "-1";
            std::string hi2 = axis == 1 ? fmt::format("{}", plus ? 1.0 : edge) : "1";
            const std::string z = dim == 3 ? ", -1" : "", z2 = dim == 3 ? ", 1" : "";
            const std::string text = test::block_scene(dim, 20, 12, 9, 1e-3, 3.0,
                                                       fmt::format(R"(
[[set]]
name = "face"
kind = "box"
min = [{}, {}{}]
max = [{}, {}{}]
[[load]]
set = "face"
kind = "traction"
face = "{}"
component = "y"
value = 1.0
)",
                                                                   lo, lo2, z, hi, hi2, z2, face));
            const Scene sc = test::scene_from(text);
            Model m = build_model(sc);
            const LoadSet ls = bind_loads(m, sc);
            const double length = axis == 0 ? H : L;
            const double expected = dim == 2 ? length : length * T;
            EXPECT_NEAR(ls.loads[0].total_force_per_value, expected, 1e-12)
                << dim << "D face " << face;
            ls.body_force(m, 0.0, 1.0);
            double total = 0;
            for (std::size_t i = 0; i < m.size(); ++i)
                total += m.b[1][i] * m.lat.volume;
            EXPECT_NEAR(total, expected, 1e-12) << dim << "D face " << face;
        }
}

} // namespace
} // namespace perisif
