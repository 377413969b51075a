// LPS kernel: patch tests (homogeneous strain, rigid motion), the partial stress, the stencil
// counts and the thread independence of the force (docs/theory.md §1, §5).
#include <cmath>

#include <gtest/gtest.h>
#include <omp.h>

#include "lps/kernel.hpp"
#include "test_support.hpp"

namespace perisif {
namespace {

/// Interior particles: the whole horizon (plus one spacing) lies inside the box.
bool interior(const Model& m, std::size_t i, double margin) {
    const auto x = m.lat.position(i);
    for (int a = 0; a < m.dim(); ++a) {
        const int n = a == 0 ? m.lat.nx : a == 1 ? m.lat.ny : m.lat.nz;
        if (a == 2 && m.lat.periodic_z) continue;
        if (x[a] - m.lat.origin[a] < margin || m.lat.origin[a] + n * m.lat.dx - x[a] < margin)
            return false;
    }
    return true;
}

struct Strain {
    double e[3][3];
};

void impose(Model& m, const Strain& s) {
    for (std::size_t i = 0; i < m.size(); ++i) {
        const auto x = m.lat.position(i);
        for (int a = 0; a < 3; ++a) {
            m.u[a][i] = 0;
            for (int b = 0; b < m.dim(); ++b)
                m.u[a][i] += s.e[a][b] * x[b];
        }
    }
}

/// Classical linear elasticity (plane strain in 2D: ε_zz = 0).
void classical(const Model& m, const Strain& s, double sigma[3][3], double& W) {
    const double lam = m.elastic.lambda, mu = m.elastic.mu;
    double tr = 0;
    for (int a = 0; a < m.dim(); ++a)
        tr += s.e[a][a];
    W = 0;
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
            const double eab = (a < m.dim() && b < m.dim()) ? 0.5 * (s.e[a][b] + s.e[b][a]) : 0.0;
            sigma[a][b] = (a == b ? lam * tr : 0.0) + 2 * mu * eab;
            W += 0.5 * sigma[a][b] * eab;
        }
}

struct PatchCase {
    int dim;
    double m;
    const char* partial_volume = ""; ///< "": the dimension's default
};

class PatchTest : public ::testing::TestWithParam<PatchCase> {};

TEST_P(PatchTest, HomogeneousStrainGivesClassicalFields) {
    const auto pc = GetParam();
    const int n = pc.dim == 2 ? 30 : 22;
    const double dx = 1e-3;
    // 3D without periodicity: a homogeneous ε_zz or ε_xz is not periodic in z.
    const std::string pv =
        *pc.partial_volume ? fmt::format("partial_volume = \"{}\"", pc.partial_volume) : "";
    Model m =
        build_model(test::scene_from(test::block_scene(pc.dim, n, n, n, dx, pc.m, "", pv, false)));
    // Small strains (1e-6): the bond stretch is linear in ε to ~1e-12 relative.
    const Strain s{{{1.0e-6, 0.4e-6, 0.3e-6},
                    {0.4e-6, -0.5e-6, 0.2e-6},
                    {0.3e-6, 0.2e-6, pc.dim == 3 ? 0.7e-6 : 0.0}}};
    impose(m, s);
    lps::evaluate(m);
    Field W;
    lps::strain_energy(m, W);
    std::array<Field, 6> sig;
    lps::partial_stress(m, sig);
    double sc[3][3], Wc;
    classical(m, s, sc, Wc);
    const double tr = s.e[0][0] + s.e[1][1] + (pc.dim == 3 ? s.e[2][2] : 0.0);
    // Interior: the particle's partners have full families too (2δ from every surface).
    const double margin = 2 * m.stencil.offsets.back().length + dx;
    const double smax = std::abs(sc[0][0]) + std::abs(sc[1][1]) + std::abs(sc[0][1]);
    const double fscale = smax / dx; // force density of a stress σ varying over one spacing
    int checked = 0;
    double worst_W = 0, worst_s = 0;
    for (std::size_t i = 0; i < m.size(); ++i) {
        if (!interior(m, i, margin)) continue;
        ++checked;
        // θ = tr ε exactly: the lattice's second moment Σ ω ξ⊗ξ β V is isotropic (= m/d I).
        // (1e-5: the bond stretch is nonlinear in ε at O(ε) = 1e-6 relative.)
        EXPECT_NEAR(m.theta[i], tr, 1e-5 * std::abs(tr));
        // Net force zero to round-off: the bonds ±ξ cancel in pairs under a homogeneous field.
        for (int a = 0; a < pc.dim; ++a)
            EXPECT_NEAR(m.f[a][i], 0.0, 1e-8 * fscale);
        worst_W = std::max(worst_W, std::abs(W[i] / Wc - 1));
        const int idx[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {1, 2}, {0, 2}};
        for (int c = 0; c < 6; ++c)
            worst_s = std::max(worst_s, std::abs(sig[c][i] - sc[idx[c][0]][idx[c][1]]) / smax);
    }
    EXPECT_GT(checked, 10);
    // W and σ depend on the lattice's fourth moment, which is isotropic on a continuum family
    // (docs/theory.md §1) but not on a lattice: with LAMMPS' partial volumes the anisotropy
    // Σξx⁴/(3Σξx²ξy²) is 0.993 at m = 3 (2D) — a per-cent level deviatoric error is the
    // lattice's, not the kernel's. The bound 3 % would catch any wrong constant (a factor
    // 15 vs 8, or K vs κ', changes W by > 10 %).
    EXPECT_LT(worst_W, 0.03) << "strain energy vs classical";
    EXPECT_LT(worst_s, 0.03) << "partial stress vs classical";
    // The 3D default, isotropic partial volumes, makes the cubic lattice's fourth moment
    // isotropic (0.907 with the linear rule, 1.012 with exact partial volumes, which measured
    // 0.26 % / 0.34 % here, against 2.3 % / 2.9 % with the linear rule).
    if (pc.dim == 3) {
        EXPECT_LT(worst_W, 0.01);
        EXPECT_LT(worst_s, 0.01);
    }
    // Isotropic partial volumes make the fourth moment isotropic by construction, so W and σ
    // are classical up to the stretch's nonlinearity (1e-6 relative at these strains).
    if (std::string(pc.partial_volume) == "isotropic") {
        EXPECT_LT(worst_W, 1e-4);
        EXPECT_LT(worst_s, 1e-4);
    }
    RecordProperty("worst_W_rel_error", std::to_string(worst_W));
    RecordProperty("worst_stress_rel_error", std::to_string(worst_s));
    std::printf("dim %d m %.1f: worst |W/W_classical - 1| = %.3e, worst stress error = %.3e\n",
                pc.dim, pc.m, worst_W, worst_s);
}

TEST_P(PatchTest, RigidMotionGivesZeroForce) {
    const auto pc = GetParam();
    const int n = pc.dim == 2 ? 20 : 12;
    const double dx = 1e-3;
    Model m = build_model(test::scene_from(test::block_scene(pc.dim, n, n, n, dx, pc.m)));
    // A finite rotation (0.3 rad about z) plus a translation: exact rigid motion, every bond
    // keeps its length, so every force is zero to round-off — surfaces included.
    const double a = 0.3, c = std::cos(a), s = std::sin(a);
    for (std::size_t i = 0; i < m.size(); ++i) {
        const auto x = m.lat.position(i);
        m.u[0][i] = (c - 1) * x[0] - s * x[1] + 1e-3;
        m.u[1][i] = s * x[0] + (c - 1) * x[1] - 2e-3;
    }
    lps::evaluate(m);
    const double scale = m.elastic.K * 1e-3 / dx; // a 0.1 % strain's force density
    for (std::size_t i = 0; i < m.size(); ++i) {
        EXPECT_NEAR(m.theta[i], 0.0, 1e-12);
        for (int d = 0; d < pc.dim; ++d)
            ASSERT_NEAR(m.f[d][i], 0.0, 1e-9 * scale) << "particle " << i;
    }
}

INSTANTIATE_TEST_SUITE_P(Dims, PatchTest,
                         ::testing::Values(PatchCase{2, 3.0}, PatchCase{2, 4.0},
                                           PatchCase{3, 3.0}, PatchCase{2, 3.0, "lammps"},
                                           PatchCase{2, 3.0, "isotropic"},
                                           PatchCase{2, 1.5, "isotropic"},
                                           PatchCase{3, 3.0, "isotropic"}),
                         [](const ::testing::TestParamInfo<PatchCase>& p) {
                             std::string pv = *p.param.partial_volume ? p.param.partial_volume
                                                                      : "default";
                             return fmt::format("dim{}_m{}_{}", p.param.dim,
                                                int(10 * p.param.m), pv);
                         });

TEST(Stencil, NeighbourCounts) {
    // docs/theory.md §1: 28 offsets in 2D and 122 in 3D for δ = 3 dx (and any δ in [3, √10) dx).
    Model m2 = build_model(test::scene_from(test::block_scene(2, 10, 10, 1, 1e-3, 3.0)));
    EXPECT_EQ(m2.stencil.offsets.size(), 28u);
    Model m3 = build_model(test::scene_from(
        test::block_scene(3, 10, 10, 7, 1e-3, 3.0001, "", "partial_volume = \"lammps\"")));
    EXPECT_EQ(m3.stencil.offsets.size(), 122u);
    for (std::size_t k = 0; k < m3.stencil.offsets.size(); ++k)
        EXPECT_EQ(m3.stencil.opposite[m3.stencil.opposite[k]], int(k));
}

TEST(Stencil, FourthMomentSetsTheDefault) {
    // The LPS deviatoric energy of a homogeneous strain is (α/2) Σ ω β V (ξ·ε_d·ξ)²/|ξ|² with
    // α = 15μ/m (3D) or 8μ/m (2D), m = Σ ω β V |ξ|²; the classical one is μ ε_d:ε_d. Their ratio
    // for a uniaxial strain along x (ε_d = diag(2/3, −1/3, −1/3) in 3D, diag(½, −½) in 2D)
    // measures the lattice's fourth-moment anisotropy (docs/theory.md §1), and it decides the
    // default partial volumes (docs/solver.md): lammps in 2D, isotropic in 3D.
    auto ratio = [](int dim, const char* pv) {
        Model m = build_model(test::scene_from(test::block_scene(
            dim, 10, 10, 7, 1e-3, 3.0, "", fmt::format("partial_volume = \"{}\"", pv))));
        double mw = 0, dev = 0;
        for (const auto& o : m.stencil.offsets) {
            const double L = o.length;
            mw += o.omega * o.beta * L * L;
            const double e = o.xi[0] * o.xi[0] / L - L / dim; // ξ·ε_d·ξ/|ξ| per unit ε
            dev += o.omega * o.beta * e * e;
        }
        const double alpha = (dim == 3 ? 15.0 : 8.0) / mw; // per unit μ
        const double classical = dim == 3 ? 2.0 / 3 : 0.5; // ε_d:ε_d per unit ε²
        return 0.5 * alpha * dev / classical;
    };
    EXPECT_NEAR(ratio(2, "lammps"), 0.9946, 5e-4);
    EXPECT_NEAR(ratio(2, "exact"), 1.0241, 5e-4);
    EXPECT_NEAR(ratio(3, "lammps"), 0.9117, 5e-4);
    EXPECT_NEAR(ratio(3, "exact"), 1.0102, 5e-4);
    EXPECT_NEAR(ratio(2, "isotropic"), 1.0, 1e-12);
    EXPECT_NEAR(ratio(3, "isotropic"), 1.0, 1e-12);
}

TEST(Stencil, IsotropicPartialVolumes) {
    // The isotropic rule changes only the factors of LAMMPS' linear rule within one spacing of
    // the horizon, keeps every factor in (0, 1] and (here) every bond, and makes the fourth
    // moment isotropic at every m from 1.5 to 6 in steps of 0.05, in 2D and 3D. At m = 1 the
    // four (six) nearest bonds carry no ξx²ξy² at all, so the rule is refused with the key named.
    const double dx = 1e-3;
    for (int dim : {2, 3})
        for (int step = 0; step <= 90; ++step) {
            const double mh = 1.5 + 0.05 * step;
            Lattice lat;
            lat.dim = dim;
            lat.dx = dx;
            const Stencil iso = make_stencil(lat, mh * dx, Influence::InverseLength,
                                             PartialVolume::Isotropic);
            const Stencil lin =
                make_stencil(lat, mh * dx, Influence::InverseLength, PartialVolume::Lammps);
            ASSERT_EQ(iso.offsets.size(), lin.offsets.size()) << dim << "D m " << mh;
            double A = 0, B = 0, Ayy = 0;
            for (std::size_t k = 0; k < iso.offsets.size(); ++k) {
                const Offset& o = iso.offsets[k];
                EXPECT_GT(o.beta, 0.0);
                EXPECT_LE(o.beta, 1.0);
                if (o.length <= (mh - 1) * dx * (1 - 1e-9)) EXPECT_EQ(o.beta, lin.offsets[k].beta);
                const double x2 = o.xi[0] * o.xi[0], y2 = o.xi[1] * o.xi[1];
                const double w = o.omega * o.beta / (o.length * o.length);
                A += w * x2 * x2, B += w * x2 * y2, Ayy += w * y2 * y2;
            }
            EXPECT_NEAR(A / (3 * B), 1.0, 1e-11) << dim << "D m " << mh;
            EXPECT_NEAR(Ayy / A, 1.0, 1e-12) << dim << "D m " << mh; // the symmetry is kept
        }
    for (int dim : {2, 3})
        try {
            build_model(test::scene_from(test::block_scene(
                dim, 10, 10, 7, 1e-3, 1.0, "", "partial_volume = \"isotropic\"")));
            ADD_FAILURE() << dim << "D m = 1 accepted";
        } catch (const SceneError& e) {
            EXPECT_EQ(e.key(), "material.partial_volume") << e.what();
        }
}

TEST(Stencil, ExactPartialVolumesTileTheBall) {
    // Every cell the ball |ξ| ≤ δ cuts, weighted by the fraction inside: with the particle's own
    // cell the weights sum to the ball's area πδ² (2D) or volume 4πδ³/3 (3D). The offsets: 44
    // (2D) and 250 (3D) at δ = 3 dx, counted independently by sampling each cell.
    for (int dim : {2, 3}) {
        Model m = build_model(test::scene_from(
            test::block_scene(dim, 10, 10, 7, 1e-3, 3.0, "", "partial_volume = \"exact\"")));
        double sum = 1; // the own cell
        for (const auto& o : m.stencil.offsets) {
            sum += o.beta;
            EXPECT_GT(o.beta, 0.0);
            EXPECT_LE(o.beta, 1.0);
        }
        const double ball = dim == 2 ? M_PI * 9 : 4.0 / 3 * M_PI * 27; // in cells
        EXPECT_NEAR(sum / ball, 1.0, 1e-3) << dim << "D";
        EXPECT_EQ(m.stencil.offsets.size(), dim == 2 ? 44u : 250u);
        for (std::size_t k = 0; k < m.stencil.offsets.size(); ++k)
            EXPECT_EQ(m.stencil.opposite[m.stencil.opposite[k]], int(k));
    }
}

TEST(Kernel, WeightedVolumeMatchesLatticeSum) {
    // Interior m_i = Σ ω x² β V over the stencil; with ω = 1/x and no partial volumes the
    // continuum value is 2πδ³/3 (docs/theory.md §1); the lattice sum approaches it within a few %.
    Model m = build_model(test::scene_from(test::block_scene(
        2, 30, 30, 1, 1e-3, 6.0, "", "partial_volume = \"none\"\nsurface_correction = \"none\"")));
    const std::size_t c = m.lat.index(15, 15, 0);
    double sum = 0;
    for (const auto& o : m.stencil.offsets)
        sum += o.omega * o.length * o.length * m.lat.volume;
    EXPECT_DOUBLE_EQ(m.mvol[c], sum);
    const double delta = 6e-3;
    EXPECT_NEAR(m.mvol[c] / (2 * M_PI * delta * delta * delta / 3), 1.0, 0.05);
}

TEST(Kernel, OneAndTwoThreadsAgree) {
    Model a = build_model(test::scene_from(test::block_scene(2, 40, 30, 1, 1e-3, 3.0)));
    uint64_t seed = 42;
    for (std::size_t i = 0; i < a.size(); ++i)
        for (int d = 0; d < 2; ++d) {
            seed = seed * 6364136223846793005ull + 1442695040888963407ull;
            a.u[d][i] = 1e-6 * (double(seed >> 11) / double(1ull << 53) - 0.5);
        }
    Model b = a;
    omp_set_num_threads(1);
    lps::evaluate(a);
    omp_set_num_threads(2);
    lps::evaluate(b);
    for (std::size_t i = 0; i < a.size(); ++i)
        for (int d = 0; d < 2; ++d)
            ASSERT_EQ(a.f[d][i], b.f[d][i]); // same summation order: bitwise
}

// ------------------------------------------------------------- position-aware dilatation

Model pa_block(int dim, bool position_aware, int n3 = 12) {
    const int n = dim == 2 ? 24 : n3;
    return build_model(test::scene_from(
        test::block_scene(dim, n, n, n, 1e-3, 3.0, "",
                          position_aware ? "dilatation = \"position_aware\"" : "", false)));
}

TEST(PositionAware, DilatationIsExactAtEveryParticleSurfacesIncluded) {
    // LPS's θ is 15–17 % off in the rows under a free surface (docs/solver.md); the
    // position-aware θ reproduces tr ε at every particle, corners included.
    for (int dim : {2, 3}) {
        Model lps_m = pa_block(dim, false), pa_m = pa_block(dim, true);
        const Strain s{{{1.0e-6, 0.4e-6, 0.3e-6},
                        {0.4e-6, -0.5e-6, 0.2e-6},
                        {0.3e-6, 0.2e-6, dim == 3 ? 0.7e-6 : 0.0}}};
        const double tr = 1.0e-6 - 0.5e-6 + (dim == 3 ? 0.7e-6 : 0.0);
        double worst_lps = 0, worst_pa = 0;
        for (Model* m : {&lps_m, &pa_m}) {
            impose(*m, s);
            lps::evaluate(*m);
            for (std::size_t i = 0; i < m->size(); ++i) {
                const double err = std::abs(m->theta[i] / tr - 1);
                (m == &pa_m ? worst_pa : worst_lps) =
                    std::max(m == &pa_m ? worst_pa : worst_lps, err);
            }
        }
        EXPECT_LT(worst_pa, 1e-5) << dim << "D";  // the bond stretch's O(ε) nonlinearity
        EXPECT_GT(worst_lps, 0.05) << dim << "D"; // what it corrects
        std::printf("%dD worst |θ/tr ε − 1| over all particles: LPS %.3f, position-aware %.1e\n",
                    dim, worst_lps, worst_pa);
    }
}

TEST(PositionAware, BulkParticlesAreLps) {
    // A full family has A = (d/m) I: θ and the force equal LPS's in the interior.
    for (int dim : {2, 3}) {
        Model a = pa_block(dim, false, 18), b = pa_block(dim, true, 18);
        for (Model* m : {&a, &b}) {
            for (std::size_t i = 0; i < m->size(); ++i) {
                const auto x = m->lat.position(i);
                m->u[0][i] = 1e-6 * std::sin(300 * x[0] + 100 * x[1]);
                m->u[1][i] = 1e-6 * std::cos(200 * x[0] - 150 * x[1]);
                if (dim == 3) m->u[2][i] = 1e-6 * std::sin(250 * x[2] + 50 * x[0]);
            }
            lps::evaluate(*m);
        }
        // Interior: the particle's partners (and theirs) have full families: 2δ from surfaces.
        const double margin = 2 * 3e-3 + 1e-3;
        int checked = 0;
        double fscale = 0;
        for (std::size_t i = 0; i < a.size(); ++i)
            fscale = std::max(fscale, std::abs(a.f[0][i]));
        for (std::size_t i = 0; i < a.size(); ++i) {
            if (!interior(a, i, margin)) continue;
            ++checked;
            EXPECT_NEAR(b.theta[i], a.theta[i], 1e-9 * std::abs(a.theta[i]) + 1e-20);
            for (int c = 0; c < dim; ++c)
                EXPECT_NEAR(b.f[c][i], a.f[c][i], 1e-9 * fscale);
        }
        EXPECT_GT(checked, 8);
    }
}

class PositionAwareForces : public ::testing::TestWithParam<const char*> {};

TEST_P(PositionAwareForces, AreTheEnergyGradient) {
    // f_i V = −∂E/∂u_i with E = Σ W_i V: the force state is derived from the energy, so a
    // central difference of the total strain energy gives the force (here at surface particles,
    // where the position-aware terms differ from LPS).
    Model m = build_model(test::scene_from(test::block_scene(2, 24, 24, 1, 1e-3, 3.0, "", GetParam())));
    for (std::size_t i = 0; i < m.size(); ++i) {
        const auto x = m.lat.position(i);
        m.u[0][i] = 1e-5 * std::sin(200 * x[0] + 70 * x[1]);
        m.u[1][i] = 1e-5 * std::cos(90 * x[0] - 160 * x[1]);
    }
    lps::evaluate(m);
    const Field f0 = m.f[0], f1 = m.f[1];
    const double V = m.lat.volume, h = 1e-9;
    for (std::size_t i : {m.lat.index(0, 0, 0), m.lat.index(1, 5, 0), m.lat.index(12, 0, 0),
                          m.lat.index(12, 12, 0)}) {
        for (int c = 0; c < 2; ++c) {
            const double u0 = m.u[c][i];
            m.u[c][i] = u0 + h;
            lps::evaluate(m);
            const double Ep = lps::total_strain_energy(m);
            m.u[c][i] = u0 - h;
            lps::evaluate(m);
            const double Em = lps::total_strain_energy(m);
            m.u[c][i] = u0;
            const double f = (c == 0 ? f0 : f1)[i] * V, g = -(Ep - Em) / (2 * h);
            EXPECT_NEAR(f, g, 1e-5 * std::abs(f) + 1e-12) << "particle " << i << " comp " << c;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Variants, PositionAwareForces,
                         ::testing::Values("dilatation = \"position_aware\"",
                                           "dilatation = \"position_aware\"\n"
                                           "deviatoric = \"position_aware\""),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                             return std::string(p.index == 0 ? "Dilatation"
                                                             : "DilatationAndDeviatoric");
                         });

// ------------------------------------------------------------- position-aware deviatoric part

TEST(PositionAwareDeviatoric, EnergyIsClassicalAtEveryParticleSurfacesIncluded) {
    // With the isotropic partial volumes the bulk's energy of a homogeneous strain is classical
    // (patch test); the position-aware deviatoric weights give every particle, corners
    // included, the bulk's deviatoric energy, and the position-aware θ its dilatational one.
    // Without them the rows under a surface are far off (LPS normalises by its own m_i).
    auto worst = [](const char* mat) {
        Model m = build_model(test::scene_from(test::block_scene(2, 24, 24, 1, 1e-3, 3.0, "", mat)));
        const Strain s{{{1.0e-6, 0.4e-6, 0}, {0.4e-6, -0.5e-6, 0}, {0, 0, 0}}};
        impose(m, s);
        lps::evaluate(m);
        Field W;
        lps::strain_energy(m, W);
        double sc[3][3], Wc;
        classical(m, s, sc, Wc);
        double w = 0;
        for (std::size_t i = 0; i < m.size(); ++i)
            w = std::max(w, std::abs(W[i] / Wc - 1));
        return w;
    };
    const double dev = worst("partial_volume = \"isotropic\"\ndilatation = \"position_aware\"\n"
                             "deviatoric = \"position_aware\"");
    const double dil = worst("partial_volume = \"isotropic\"\ndilatation = \"position_aware\"");
    std::printf("worst |W_i/W_classical − 1| over all particles: position-aware θ %.3f, and "
                "deviatoric %.1e\n",
                dil, dev);
    EXPECT_LT(dev, 1e-5);
    EXPECT_GT(dil, 0.05);
}

TEST(PositionAwareDeviatoric, BulkParticlesAreUnchanged) {
    // A full family has H = (1, 0, 0): θ and the force equal the position-aware dilatation's.
    auto block = [](const char* mat) {
        Model m = build_model(test::scene_from(test::block_scene(2, 24, 24, 1, 1e-3, 3.0, "", mat)));
        for (std::size_t i = 0; i < m.size(); ++i) {
            const auto x = m.lat.position(i);
            m.u[0][i] = 1e-6 * std::sin(300 * x[0] + 100 * x[1]);
            m.u[1][i] = 1e-6 * std::cos(200 * x[0] - 150 * x[1]);
        }
        lps::evaluate(m);
        return m;
    };
    const Model a = block("dilatation = \"position_aware\"");
    const Model b = block("dilatation = \"position_aware\"\ndeviatoric = \"position_aware\"");
    double fscale = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        fscale = std::max(fscale, std::abs(a.f[0][i]));
    int checked = 0, differ = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const bool in = interior(a, i, 2 * 3e-3 + 1e-3);
        if (in) {
            ++checked;
            EXPECT_NEAR(b.pa->H[0][i], 1.0, 1e-12);
            EXPECT_NEAR(b.pa->H[1][i], 0.0, 1e-12);
            EXPECT_NEAR(b.pa->H[2][i], 0.0, 1e-12);
            for (int c = 0; c < 2; ++c)
                EXPECT_NEAR(b.f[c][i], a.f[c][i], 1e-9 * fscale);
        } else {
            differ += std::abs(b.f[0][i] - a.f[0][i]) > 1e-6 * fscale;
        }
    }
    EXPECT_GT(checked, 8);
    EXPECT_GT(differ, 8); // and the surface rows do change
}

TEST(PositionAwareDeviatoric, EveryBondWeightIsPositive) {
    // The fitted weights h_ik = Σ H_c b_c must stay positive on every intact bond (else the
    // energy is indefinite for some motion): the fit itself gives that on every family here,
    // with no fallback to h = 1 (which is what keeps it positive otherwise). Checked on strips down to seven rows (the fewest a scene allows at m = 3: δ < half a side) and a notched plate.
    const std::string mat = "partial_volume = \"isotropic\"\ndilatation = \"position_aware\"\n"
                            "deviatoric = \"position_aware\"";
    // The notch goes in the geometry table, which block_scene writes first.
    const std::string notch = R"(
[[geometry.notch]]
name = "notch"
start = [0.0, 0.012]
end = [0.012, 0.012]
tips = "end"
mode = "delete_and_cut"
)";
    for (auto [ny, extra] : {std::pair{7, ""}, std::pair{8, ""}, std::pair{10, ""},
                             std::pair{14, ""}, std::pair{24, notch.c_str()}}) {
        Model m = build_model(
            test::scene_from(test::block_scene(2, 24, ny, 1, 1e-3, 3.0, extra, mat)));
        const std::size_t N = m.size();
        double hmin = 1e300;
        for (std::size_t i = 0; i < N; ++i)
            for (std::size_t k = 0; k < m.stencil.offsets.size(); ++k) {
                if (!m.bond[k * N + i]) continue;
                const auto b = lps::deviatoric_basis(m.stencil.offsets[k]);
                hmin = std::min(hmin, m.pa->H[0][i] * b[0] + m.pa->H[1][i] * b[1] +
                                          m.pa->H[2][i] * b[2]);
            }
        std::printf("24 x %d%s: smallest bond weight %.3f, %ld families keep h = 1\n", ny,
                    *extra ? " notched" : "", hmin, m.pa->deviatoric_fallbacks);
        EXPECT_GT(hmin, 0.0) << ny;
        EXPECT_EQ(m.pa->deviatoric_fallbacks, 0) << ny; // the fit itself gives positive weights
    }
}

TEST(PositionAwareDeviatoric, RefusedWhereItCannotHold) {
    for (auto [dim, mat] : {std::pair{2, "deviatoric = \"position_aware\""},
                            std::pair{3, "dilatation = \"position_aware\"\n"
                                         "deviatoric = \"position_aware\""}})
        try {
            test::scene_from(test::block_scene(dim, 10, 10, 7, 1e-3, 3.0, "", mat));
            ADD_FAILURE() << dim << "D accepted";
        } catch (const SceneError& e) {
            EXPECT_EQ(e.key(), "material.deviatoric") << e.what();
        }
}

// ------------------------------------------------------------- the kernel against the formulas

/// θ, f and the bond states from the formulas (docs/theory.md §1), one particle and one bond at a
/// time (lps::bond_state, exact sqrt and division): what the kernel's vectorised row loops
/// (chunks of a row, masked dead bonds and row ends, the corrected reciprocal square root)
/// must reproduce. Breaks bonds with e > s0 |ξ| (s0 = min of the two ends) first.
struct PlainLps {
    Field theta;
    VecField f;
    std::vector<uint8_t> bond;
    long broken = 0;
};
PlainLps plain_lps(const Model& m) {
    const std::size_t N = m.size(), K = m.stencil.offsets.size();
    const double V = m.lat.volume, d = m.lps.theta_norm;
    PlainLps r;
    r.bond = m.bond;
    r.theta.assign(N, 0.0);
    for (auto& c : r.f)
        c.assign(N, 0.0);
    Field P(N, 0.0);
    for (std::size_t i = 0; i < N; ++i) {
        double sum = 0;
        for (std::size_t k = 0; k < K; ++k) {
            if (!r.bond[k * N + i]) continue;
            const Offset& o = m.stencil.offsets[k];
            std::size_t j = 0;
            partner(m.lat, i, o, j);
            const lps::BondState b = lps::bond_state(m, o, i, j);
            if (m.fracture && !(b.e <= std::min(m.s0[i], m.s0[j]) * o.length)) {
                r.bond[k * N + i] = 0;
                ++r.broken;
                continue;
            }
            sum += o.omega * o.length * o.beta * V * b.e;
        }
        r.theta[i] = m.mvol[i] > 0 ? d * sum / m.mvol[i] : 0.0;
        P[i] = r.theta[i] * (m.coef_dil[i] - m.coef_dev[i] / d);
    }
    for (std::size_t i = 0; i < N; ++i)
        for (std::size_t k = 0; k < K; ++k) {
            if (!r.bond[k * N + i]) continue;
            const Offset& o = m.stencil.offsets[k];
            std::size_t j = 0;
            partner(m.lat, i, o, j);
            const lps::BondState b = lps::bond_state(m, o, i, j);
            const double t = (P[i] + P[j]) * o.length + (m.coef_dev[i] + m.coef_dev[j]) * b.e;
            for (int a = 0; a < 3; ++a)
                r.f[a][i] += o.omega * o.beta * V * t / b.y * b.yv[a];
        }
    return r;
}

struct KernelCase {
    const char* name;
    int dim, nx, ny, nz;
    bool periodic, linear, fracture;
};

class KernelAgainstFormulas : public ::testing::TestWithParam<KernelCase> {};

TEST_P(KernelAgainstFormulas, ThetaForcesAndBrokenBonds) {
    const KernelCase c = GetParam();
    // Rows whose length is not a multiple of the vector width, a notch (deleted particles and
    // cut bonds), a surface correction (per-particle B), and random displacements of 2e-3 dx
    // (with fracture: s0 = 1e-3, so that some bonds break).
    const std::string notch =
        c.dim == 2
            ? "[[geometry.notch]]\nname = \"n\"\nstart = [0.0, 0.0115]\nend = [0.009, 0.0115]\n"
            : "";
    const std::string fr =
        c.fracture ? "[fracture]\nenabled = true\ncritical_stretch = \"given\"\ns0 = 1e-3\n" : "";
    const std::string mat = std::string("surface_correction = \"volume\"\n") +
                            (c.linear ? "kinematics = \"linear\"\n" : "");
    Model m = build_model(test::scene_from(
        test::block_scene(c.dim, c.nx, c.ny, c.nz, 1e-3, 3.0, notch + fr, mat, c.periodic)));
    ASSERT_EQ(m.linear_kinematics, c.linear);
    uint64_t seed = 7;
    for (std::size_t i = 0; i < m.size(); ++i)
        for (int d = 0; d < c.dim; ++d) {
            seed = seed * 6364136223846793005ull + 1442695040888963407ull;
            m.u[d][i] = 2e-6 * (double(seed >> 11) / double(1ull << 53) - 0.5);
        }
    const PlainLps ref = plain_lps(m);
    const long broken = lps::evaluate(m);
    if (c.fracture) {
        EXPECT_GT(ref.broken, 0);
    }
    EXPECT_EQ(broken, ref.broken);
    EXPECT_EQ(m.bond, ref.bond);
    double tmax = 0, fmax = 0;
    for (std::size_t i = 0; i < m.size(); ++i) {
        tmax = std::max(tmax, std::abs(ref.theta[i]));
        for (int a = 0; a < 3; ++a)
            fmax = std::max(fmax, std::abs(ref.f[a][i]));
    }
    ASSERT_GT(fmax, 0.0);
    for (std::size_t i = 0; i < m.size(); ++i) {
        ASSERT_NEAR(m.theta[i], ref.theta[i], 1e-12 * tmax) << "particle " << i;
        for (int a = 0; a < 3; ++a)
            ASSERT_NEAR(m.f[a][i], ref.f[a][i], 1e-11 * fmax) << "particle " << i << " comp " << a;
    }
}

INSTANTIATE_TEST_SUITE_P(
    Lattices, KernelAgainstFormulas,
    ::testing::Values(KernelCase{"square_37x23", 2, 37, 23, 1, false, false, false},
                      KernelCase{"square_37x23_linear", 2, 37, 23, 1, false, true, false},
                      KernelCase{"square_37x23_fracture", 2, 37, 23, 1, false, false, true},
                      KernelCase{"square_37x23_linear_fracture", 2, 37, 23, 1, false, true, true},
                      KernelCase{"slab_13x11x7_periodic", 3, 13, 11, 7, true, false, false},
                      KernelCase{"slab_13x11x7_periodic_fracture", 3, 13, 11, 7, true, false, true},
                      KernelCase{"cube_11x9x8", 3, 11, 9, 8, false, false, false},
                      KernelCase{"cube_11x9x8_linear", 3, 11, 9, 8, false, true, false}),
    [](const ::testing::TestParamInfo<KernelCase>& p) { return std::string(p.param.name); });

TEST(Kernel, FastPathIsTheOneTheBuildTargets) {
    // The LPS form runs the row loops of the widest instruction set the compiler targets; the
    // position-aware forms always run the span loops. (A build that silently lost its fast path
    // would still pass every accuracy test, only slower.)
    Model lps = build_model(test::scene_from(test::block_scene(2, 12, 10, 1, 1e-3, 3.0)));
    Model pa = build_model(test::scene_from(
        test::block_scene(2, 12, 10, 1, 1e-3, 3.0, "", "dilatation = \"position_aware\"\n")));
#if defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512VL__) && defined(__AVX512DQ__)
    EXPECT_STREQ(lps::kernel_path(lps), "AVX-512 rows");
#elif defined(__AVX2__) && defined(__FMA__)
    EXPECT_STREQ(lps::kernel_path(lps), "AVX2 rows");
#else
    EXPECT_STREQ(lps::kernel_path(lps), "span loops");
#endif
    EXPECT_STREQ(lps::kernel_path(pa), "span loops");
}

TEST(Kernel, OneAndTwoThreadsAgreeWithFracture) {
    // Bond breaking, both kinematics, 3D periodic: the bond states, θ and f bit for bit.
    for (bool linear : {false, true}) {
        Model a = build_model(test::scene_from(test::block_scene(
            3, 21, 17, 7, 1e-3, 3.0,
            "[fracture]\nenabled = true\ncritical_stretch = \"given\"\ns0 = 1e-3\n",
            linear ? "kinematics = \"linear\"" : "")));
        uint64_t seed = 3;
        for (std::size_t i = 0; i < a.size(); ++i)
            for (int d = 0; d < 3; ++d) {
                seed = seed * 6364136223846793005ull + 1442695040888963407ull;
                a.u[d][i] = 2e-6 * (double(seed >> 11) / double(1ull << 53) - 0.5);
            }
        Model b = a;
        omp_set_num_threads(1);
        const long ba = lps::evaluate(a);
        omp_set_num_threads(2);
        const long bb = lps::evaluate(b);
        EXPECT_GT(ba, 0);
        EXPECT_EQ(ba, bb);
        EXPECT_EQ(a.bond, b.bond);
        for (std::size_t i = 0; i < a.size(); ++i) {
            ASSERT_EQ(a.theta[i], b.theta[i]);
            for (int d = 0; d < 3; ++d)
                ASSERT_EQ(a.f[d][i], b.f[d][i]);
        }
    }
}

// ------------------------------------------------------------- linear kinematics

Model kin_block(int dim, bool linear, const std::string& extra = "") {
    const int n = dim == 2 ? 24 : 12;
    return build_model(test::scene_from(test::block_scene(
        dim, n, n, n, 1e-3, 3.0, "", (linear ? "kinematics = \"linear\"\n" : "") + extra, false)));
}

/// A smooth, non-homogeneous displacement of amplitude a (m).
void wavy(Model& m, double a) {
    for (std::size_t i = 0; i < m.size(); ++i) {
        const auto x = m.lat.position(i);
        m.u[0][i] = a * std::sin(300 * x[0] + 100 * x[1] + 50 * x[2]);
        m.u[1][i] = a * std::cos(200 * x[0] - 150 * x[1]);
        m.u[2][i] = m.dim() == 3 ? a * std::sin(250 * x[2] + 50 * x[0]) : 0.0;
    }
}

TEST(LinearKinematics, ResponseIsExactlyLinear) {
    // f(u1 + α u2) = f(u1) + α f(u2) and the same for θ, to round-off, at every particle
    // (surfaces included), at displacements of 1 % strain where the nonlinear stretch is
    // visibly not linear.
    for (int dim : {2, 3}) {
        for (bool linear : {true, false}) {
            Model m1 = kin_block(dim, linear), m2 = m1, m12 = m1;
            wavy(m1, 1e-5);
            for (std::size_t i = 0; i < m2.size(); ++i) {
                const auto x = m2.lat.position(i);
                m2.u[0][i] = 2e-5 * std::cos(170 * x[1] + 60 * x[2]);
                m2.u[1][i] = 1e-5 * std::sin(220 * x[0] + 90 * x[1]);
                m2.u[2][i] = dim == 3 ? 1e-5 * std::cos(130 * x[0] + 210 * x[2]) : 0.0;
            }
            const double alpha = 0.37;
            for (int a = 0; a < 3; ++a)
                for (std::size_t i = 0; i < m12.size(); ++i)
                    m12.u[a][i] = m1.u[a][i] + alpha * m2.u[a][i];
            for (Model* m : {&m1, &m2, &m12})
                lps::evaluate(*m);
            double fmax = 0, tmax = 0, worst_f = 0, worst_t = 0;
            for (std::size_t i = 0; i < m1.size(); ++i) {
                tmax = std::max(tmax, std::abs(m12.theta[i]));
                worst_t =
                    std::max(worst_t, std::abs(m12.theta[i] - m1.theta[i] - alpha * m2.theta[i]));
                for (int a = 0; a < dim; ++a) {
                    fmax = std::max(fmax, std::abs(m12.f[a][i]));
                    worst_f =
                        std::max(worst_f, std::abs(m12.f[a][i] - m1.f[a][i] - alpha * m2.f[a][i]));
                }
            }
            std::printf("%dD %s: superposition error θ %.2e, f %.2e (relative to the largest)\n",
                        dim, linear ? "linear" : "nonlinear", worst_t / tmax, worst_f / fmax);
            if (linear) {
                EXPECT_LT(worst_t, 1e-12 * tmax) << dim << "D";
                EXPECT_LT(worst_f, 1e-11 * fmax) << dim << "D";
            } else { // what the option changes: the nonlinear stretch is not additive
                EXPECT_GT(worst_f, 1e-4 * fmax) << dim << "D";
            }
        }
    }
}

TEST(LinearKinematics, InfinitesimalRotationIsStressFree) {
    // u = W x + c with W antisymmetric: ξ·Wξ = 0, so e = 0 on every bond and θ = 0, f = 0
    // everywhere to round-off (the linear theory's rigid motions); the nonlinear stretch sees
    // the bonds lengthen by O(|W|²) and pushes back.
    for (int dim : {2, 3}) {
        for (bool linear : {true, false}) {
            Model m = kin_block(dim, linear);
            const double w[3] = {2e-3, -1e-3, 3e-3}; // rotation vector (2D: w_z only)
            for (std::size_t i = 0; i < m.size(); ++i) {
                const auto x = m.lat.position(i);
                const double wx = dim == 3 ? w[0] : 0.0, wy = dim == 3 ? w[1] : 0.0, wz = w[2];
                m.u[0][i] = wy * x[2] - wz * x[1] + 1e-4;
                m.u[1][i] = wz * x[0] - wx * x[2] - 2e-4;
                m.u[2][i] = dim == 3 ? wx * x[1] - wy * x[0] + 5e-5 : 0.0;
            }
            lps::evaluate(m);
            const double scale = m.elastic.K * 1e-3 / 1e-3; // a 0.1 % strain's force density
            double worst = 0, worst_t = 0;
            for (std::size_t i = 0; i < m.size(); ++i) {
                worst_t = std::max(worst_t, std::abs(m.theta[i]));
                for (int a = 0; a < dim; ++a)
                    worst = std::max(worst, std::abs(m.f[a][i]));
            }
            std::printf("%dD %s: rotation of 3.7e-3 rad: max |θ| %.2e, max |f| %.2e of a 0.1 %% "
                        "strain's\n",
                        dim, linear ? "linear" : "nonlinear", worst_t, worst / scale);
            if (linear) {
                EXPECT_LT(worst_t, 1e-13) << dim << "D";
                EXPECT_LT(worst, 1e-10 * scale) << dim << "D";
            } else {
                EXPECT_GT(worst_t, 1e-7) << dim << "D"; // ½|W|² ≈ 7e-6 of stretch
            }
        }
    }
}

TEST(LinearKinematics, MatchesTheNonlinearStretchToSecondOrder) {
    // The two kinematics differ by O(η²): halving the displacement quarters the difference of
    // θ and of f, while θ and f themselves halve. Interior and surface particles alike.
    for (int dim : {2, 3}) {
        double diff[2] = {0, 0}, size[2] = {0, 0};
        for (int s = 0; s < 2; ++s) {
            const double a = s == 0 ? 2e-6 : 1e-6;
            Model lin = kin_block(dim, true), nl = kin_block(dim, false);
            wavy(lin, a);
            wavy(nl, a);
            lps::evaluate(lin);
            lps::evaluate(nl);
            for (std::size_t i = 0; i < lin.size(); ++i)
                for (int c = 0; c < dim; ++c) {
                    diff[s] = std::max(diff[s], std::abs(lin.f[c][i] - nl.f[c][i]));
                    size[s] = std::max(size[s], std::abs(nl.f[c][i]));
                }
        }
        const double order = std::log2(diff[0] / diff[1]);
        std::printf("%dD: |f_lin − f_nl| / |f| = %.2e at 2 µm, %.2e at 1 µm: order %.3f\n", dim,
                    diff[0] / size[0], diff[1] / size[1], order);
        EXPECT_NEAR(std::log2(size[0] / size[1]), 1.0, 1e-3) << dim << "D";
        EXPECT_NEAR(order, 2.0, 0.05) << dim << "D";
        EXPECT_LT(diff[0], 1e-2 * size[0]) << dim << "D";
    }
}

TEST(LinearKinematics, ThetaOfAHomogeneousStrainIsItsTraceAtAnyMagnitude) {
    // Bulk particles: θ = tr ε exactly for the linear extension (the lattice's second moment is
    // isotropic), also at a 5 % strain, where the nonlinear stretch is off by O(ε).
    for (int dim : {2, 3}) {
        for (bool linear : {true, false}) {
            Model m = kin_block(dim, linear);
            const Strain s{
                {{5e-2, 2e-2, 1e-2}, {2e-2, -3e-2, 1.5e-2}, {1e-2, 1.5e-2, dim == 3 ? 4e-2 : 0.0}}};
            impose(m, s);
            lps::evaluate(m);
            const double tr = 5e-2 - 3e-2 + (dim == 3 ? 4e-2 : 0.0);
            const double margin = 3e-3 + 1e-3;
            double worst = 0;
            for (std::size_t i = 0; i < m.size(); ++i)
                if (interior(m, i, margin)) worst = std::max(worst, std::abs(m.theta[i] / tr - 1));
            std::printf("%dD %s: worst |θ/tr ε − 1| at 5 %% strain %.2e\n", dim,
                        linear ? "linear" : "nonlinear", worst);
            if (linear) {
                EXPECT_LT(worst, 1e-12) << dim << "D";
            } else {
                EXPECT_GT(worst, 1e-3) << dim << "D";
            }
        }
    }
}

class LinearKinematicsForces : public ::testing::TestWithParam<int> {};

TEST_P(LinearKinematicsForces, AreTheEnergyGradient) {
    // f_i V = −∂E/∂u_i with E = Σ W_i V, W from the linear extension: E is a quadratic form in
    // u, so the central difference is exact up to round-off (surface and corner particles
    // included, with the surface correction's per-particle B).
    const int dim = GetParam();
    Model m = kin_block(dim, true, "surface_correction = \"volume\"\n");
    wavy(m, 1e-5);
    lps::evaluate(m);
    const VecField f0 = m.f;
    const double V = m.lat.volume, h = 1e-8;
    const int n = m.lat.nx;
    const std::size_t sites[] = {m.lat.index(0, 0, 0), m.lat.index(1, 5, dim == 3 ? 2 : 0),
                                 m.lat.index(n / 2, 0, 0),
                                 m.lat.index(n / 2, n / 2, dim == 3 ? n / 2 : 0)};
    for (std::size_t i : sites)
        for (int c = 0; c < dim; ++c) {
            const double u0 = m.u[c][i];
            m.u[c][i] = u0 + h;
            lps::evaluate(m);
            const double Ep = lps::total_strain_energy(m);
            m.u[c][i] = u0 - h;
            lps::evaluate(m);
            const double Em = lps::total_strain_energy(m);
            m.u[c][i] = u0;
            const double f = f0[c][i] * V, g = -(Ep - Em) / (2 * h);
            EXPECT_NEAR(f, g, 1e-6 * std::abs(f) + 1e-9) << "particle " << i << " comp " << c;
        }
}

INSTANTIATE_TEST_SUITE_P(Dims, LinearKinematicsForces, ::testing::Values(2, 3),
                         [](const ::testing::TestParamInfo<int>& p) {
                             return std::to_string(p.param) + "D";
                         });

} // namespace
} // namespace perisif
