#include "lps/model.hpp"

#include <cmath>
#include <limits>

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

/// The surface correction factor g_i on the deviatoric stiffness (physics.md §3):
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

} // namespace

Model build_model(const Scene& scene) {
    Model m;
    m.lat = make_lattice(scene);
    const auto& disc = scene.discretization;
    m.stencil =
        make_stencil(m.lat, disc.delta, scene.material.influence, scene.material.partial_volume);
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
