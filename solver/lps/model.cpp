#include "lps/model.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "fracture/fracture.hpp"
#include "loads/loads.hpp"
#include "lps/kernel.hpp"

namespace perisif {

std::size_t Model::bond_count() const {
    std::size_t n = 0;
    for (uint8_t b : bond)
        n += b;
    return n;
}

namespace {

/// The surface correction factor g_i on the deviatoric stiffness (docs/theory.md §3):
/// bond_count: n_bulk / n_i (the paper's bond-count ratio, applied as a stiffening);
/// volume: V_H,bulk / V_H,i with V_H = Σ β V over the family (Le & Bobaru 2018's volume ratio,
/// per particle so that the state-based force stays momentum conserving).
void surface_factors(Model& m, SurfaceCorrection kind) {
    const std::size_t N = m.size();
    m.surface_factor.assign(N, 1.0);
    if (kind == SurfaceCorrection::None) return;
    double bulk_count = double(m.stencil.offsets.size()), bulk_vol = 0;
    for (const auto& o : m.stencil.offsets)
        bulk_vol += o.beta;
    for (std::size_t i = 0; i < N; ++i) {
        if (!m.exists[i]) continue;
        double n = 0, vol = 0;
        for (std::size_t k = 0; k < m.stencil.offsets.size(); ++k) {
            const uint8_t b = m.bond[k * N + i];
            n += b;
            vol += b * m.stencil.offsets[k].beta;
        }
        if (n == 0) continue;
        m.surface_factor[i] =
            kind == SurfaceCorrection::BondCount ? bulk_count / n : bulk_vol / vol;
    }
}

/// The position-aware tensors A_i (model.hpp) from each particle's reference family: the
/// conditions Σ_k ω β V (Σ_c A_c q_c) ξ_a ξ_b = δ_ab for the independent pairs (a, b) are an
/// n × n system (n = 3 in 2D, 6 in 3D) in the components of A. A family too poor to fix A
/// (a singular system) keeps A = (d/m) I, i.e. LPS.
void position_aware_tensors(Model& m) {
    const std::size_t N = m.size(), K = m.stencil.offsets.size();
    const int D = m.dim();
    // Independent components: (a, b) pairs and their slot in the 6-array; q_c = ξ_a ξ_b (×2 off
    // the diagonal) / |ξ|².
    const std::vector<std::array<int, 3>> comps =
        D == 3 ? std::vector<std::array<int, 3>>{{0, 0, 0}, {1, 1, 1}, {2, 2, 2},
                                                 {0, 1, 3}, {1, 2, 4}, {0, 2, 5}}
               : std::vector<std::array<int, 3>>{{0, 0, 0}, {1, 1, 1}, {0, 1, 3}};
    const int n = int(comps.size());
    for (auto& a : m.pa->A)
        a.assign(N, 0.0);
    for (auto* f : {&m.pa->T, &m.pa->G})
        for (auto& a : *f)
            a.assign(N, 0.0);
    const double V = m.lat.volume;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < N; ++i) {
        if (!m.exists[i] || m.mvol[i] <= 0) continue;
        Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
        for (std::size_t k = 0; k < K; ++k) {
            if (!m.bond[k * N + i]) continue;
            const Offset& o = m.stencil.offsets[k];
            const double w = o.omega * o.beta * V / (o.length * o.length);
            for (int r = 0; r < n; ++r)
                for (int c = 0; c < n; ++c) {
                    const double qc = o.xi[comps[c][0]] * o.xi[comps[c][1]] *
                                      (comps[c][0] == comps[c][1] ? 1 : 2);
                    M(r, c) += w * o.xi[comps[r][0]] * o.xi[comps[r][1]] * qc;
                }
        }
        Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
        for (int r = 0; r < n; ++r)
            rhs(r) = comps[r][0] == comps[r][1] ? 1.0 : 0.0;
        const Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
        if (lu.rank() == n) {
            const Eigen::VectorXd a = lu.solve(rhs);
            for (int c = 0; c < n; ++c)
                m.pa->A[comps[c][2]][i] = a(c);
        } else {
            for (int c = 0; c < D; ++c)
                m.pa->A[c][i] = D / m.mvol[i];
        }
    }
}

/// The position-aware deviatoric weights H_i (model.hpp), 2D: with g_1 = (ξx² − ξy²)/|ξ|² and
/// g_2 = 2ξxξy/|ξ|², a deviatoric strain [[a, b], [b, −a]] stretches a bond by |ξ|(a g_1 + b g_2),
/// so particle i's deviatoric energy is (B_i/2)(a, b) D_i (a, b)ᵀ with D_pq = Σ ω h β V |ξ|² g_p
/// g_q. H_i solves B_i D_i = B_bulk D_bulk: three equations (pq = 11, 22, 12) in H_0, H_c4,
/// H_s4 (harmonics 0 and 4 of the weight set the three entries of D; harmonic 2 would not
/// enter on a square-symmetric family). Also the reference moments R_c. A singular system (too
/// poor a family) keeps H = (1, 0, 0). Needs B_i = coef_dev.
void position_aware_deviatoric(Model& m) {
    const std::size_t N = m.size(), K = m.stencil.offsets.size();
    const double V = m.lat.volume;
    for (auto* f : {&m.pa->H, &m.pa->R, &m.pa->E, &m.pa->U})
        for (auto& a : *f)
            a.assign(N, 0.0);
    auto g = [](const Offset& o, int p) {
        const double x2 = o.length * o.length;
        return p == 0 ? (o.xi[0] * o.xi[0] - o.xi[1] * o.xi[1]) / x2 : 2 * o.xi[0] * o.xi[1] / x2;
    };
    const int pq[3][2] = {{0, 0}, {1, 1}, {0, 1}};
    // The bulk's D (h = 1 over the whole stencil) and B = c_dev/m_bulk.
    double Db[3] = {0, 0, 0}, mb = 0;
    for (const auto& o : m.stencil.offsets) {
        const double w = o.omega * o.beta * V * o.length * o.length;
        mb += w;
        for (int r = 0; r < 3; ++r)
            Db[r] += w * g(o, pq[r][0]) * g(o, pq[r][1]);
    }
    const double Bb = m.lps.c_dev / mb;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < N; ++i) {
        if (!m.exists[i] || m.mvol[i] <= 0) continue;
        Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
        for (std::size_t k = 0; k < K; ++k) {
            if (!m.bond[k * N + i]) continue;
            const Offset& o = m.stencil.offsets[k];
            const double w = o.omega * o.beta * V * o.length * o.length;
            const auto b = lps::deviatoric_basis(o);
            for (int c = 0; c < 3; ++c) {
                m.pa->R[c][i] += w * b[c];
                for (int r = 0; r < 3; ++r)
                    M(r, c) += w * b[c] * g(o, pq[r][0]) * g(o, pq[r][1]);
            }
        }
        const double Bi = m.coef_dev[i];
        const Eigen::Vector3d rhs(Bb / Bi * Db[0], Bb / Bi * Db[1], Bb / Bi * Db[2]);
        const Eigen::FullPivLU<Eigen::Matrix3d> lu(M);
        Eigen::Vector3d h(1.0, 0.0, 0.0);
        if (lu.rank() < 3) {
#pragma omp atomic
            ++m.pa->deviatoric_fallbacks;
        } else {
            // A weight h_ik ≤ 0 on an intact bond would make the energy indefinite for some
            // non-homogeneous motion: such a family keeps h = 1 (counted in the model).
            const Eigen::Vector3d fit = lu.solve(rhs);
            bool positive = true;
            for (std::size_t k = 0; k < K; ++k) {
                if (!m.bond[k * N + i]) continue;
                const auto b = lps::deviatoric_basis(m.stencil.offsets[k]);
                positive = positive && fit(0) * b[0] + fit(1) * b[1] + fit(2) * b[2] > 0;
            }
            if (positive)
                h = fit;
            else
#pragma omp atomic
                ++m.pa->deviatoric_fallbacks;
        }
        for (int c = 0; c < 3; ++c) {
            m.pa->H[c][i] = h(c);
            m.pa->E[c][i] = Bi * h(c);
        }
    }
}

} // namespace

Model build_model(const Scene& scene) {
    Model m;
    m.lat = make_lattice(scene);
    const auto& disc = scene.discretization;
    try {
        m.stencil = make_stencil(m.lat, disc.delta, scene.material.influence,
                                 scene.material.partial_volume);
    } catch (const std::domain_error& e) {
        throw SceneError(scene.file, 0, "material.partial_volume", e.what());
    }
    m.elastic = elastic_constants(scene.material, disc);
    m.rho = scene.material.rho;
    m.plane_strain = disc.dimension == 3 || disc.plane == Discretization::Plane::Strain;
    if (disc.dimension == 3) {
        m.lps = {3 * m.elastic.K, 15 * m.elastic.mu, 3.0, m.elastic.K};
    } else {
        m.lps = {2 * m.elastic.kappa2d, 8 * m.elastic.mu, 2.0, m.elastic.kappa2d};
    }

    const std::size_t N = m.size(), K = m.stencil.offsets.size();
    m.exists.assign(N, 1);
    for (auto* f : {&m.u, &m.v, &m.f, &m.b})
        for (auto& c : *f)
            c.assign(N, 0.0);
    m.mvol.assign(N, 0.0);
    m.theta.assign(N, 0.0);
    m.coef_force.assign(N, 0.0);
    m.bond.assign(K * N, 0);
    for (std::size_t k = 0; k < K; ++k)
        for (std::size_t i = 0; i < N; ++i) {
            std::size_t j;
            m.bond[k * N + i] = partner(m.lat, i, m.stencil.offsets[k], j) ? 1 : 0;
        }

    for (const auto& n : scene.geometry.notches)
        fracture::apply_notch(m, n);

    m.bonds0 = fracture::intact_bonds(m);
    for (std::size_t i = 0; i < N; ++i)
        if (m.exists[i] && m.bonds0[i] == 0)
            throw SceneError(scene.file, 0, "discretization.dx",
                             fmt::format("particle {} has no bond left after the notches", i));

    lps::weighted_volume(m);
    surface_factors(m, scene.material.surface_correction);
    m.coef_dil.assign(N, 0.0);
    m.coef_dev.assign(N, 0.0);
    for (std::size_t i = 0; i < N; ++i)
        if (m.mvol[i] > 0) {
            m.coef_dil[i] = m.lps.c_dil / m.mvol[i];
            m.coef_dev[i] = m.surface_factor[i] * m.lps.c_dev / m.mvol[i];
        }
    m.linear_kinematics = scene.material.linear_kinematics;
    if (m.linear_kinematics && scene.material.position_aware) // the scene refuses it already
        throw std::invalid_argument("linear kinematics needs the LPS dilatation");
    // The scene refuses these combinations already; the kernel relies on them.
    if (scene.material.position_aware_deviatoric &&
        (!scene.material.position_aware || m.dim() != 2))
        throw std::invalid_argument(
            "the position-aware deviatoric part needs 2D and the position-aware dilatation");
    if (scene.material.position_aware) {
        m.pa.emplace();
        m.pa->deviatoric = scene.material.position_aware_deviatoric;
        position_aware_tensors(m);
        if (m.pa->deviatoric) position_aware_deviatoric(m);
    }

    // Critical stretch: bulk value, weakened ahead of every notch tip, infinite in no-fail sets.
    m.fracture = scene.fracture.enabled;
    const double inf = std::numeric_limits<double>::infinity();
    m.s0.assign(N, inf);
    if (m.fracture) {
        const double s0 = fracture::critical_stretch(scene);
        m.s0.assign(N, s0);
        if (scene.fracture.tip_weakening != 1.0)
            for (const auto& n : scene.geometry.notches)
                for (bool at_end : {false, true}) {
                    if (at_end ? !n.tip_at_end : !n.tip_at_start) continue;
                    for (std::size_t p : fracture::particles_ahead_of_tip(m, n, at_end))
                        m.s0[p] = s0 * scene.fracture.tip_weakening;
                }
        for (const auto& name : scene.fracture.no_fail_sets)
            for (std::size_t p : select_set(m, scene, *scene.find_set(name)))
                m.s0[p] = inf;
    }
    return m;
}

} // namespace perisif
