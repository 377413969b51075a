#include "fracture/fracture.hpp"

#include <cmath>
#include <numbers>

namespace perisif::fracture {

namespace {
double rule_stretch(const Scene& scene) {
    const Elastic c = elastic_constants(scene.material, scene.discretization);
    const double G = scene.material.G_c, delta = scene.discretization.delta;
    constexpr double pi = std::numbers::pi;
    switch (scene.fracture.rule) {
    case StretchRule::Paper:
        return std::sqrt(5 * G / (9 * c.K * delta));
    case StretchRule::BondBased2D:
        return std::sqrt(pi * G / (3 * c.kappa2d * delta));
    case StretchRule::OSB2D:
        return std::sqrt(
            G / (((6 / pi) * c.mu + (16 / (9 * pi * pi)) * (c.kappa2d - 2 * c.mu)) * delta));
    case StretchRule::OSB3D:
        return std::sqrt(G / ((3 * c.mu + std::pow(0.75, 4) * (c.K - 5 * c.mu / 3)) * delta));
    case StretchRule::Given:
        return scene.fracture.s0;
    }
    return 0;
}
} // namespace

double critical_stretch(const Scene& scene) {
    return scene.fracture.stretch_scale * rule_stretch(scene);
}

namespace {
double orient(const double a[2], const double b[2], const double c[2]) {
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}
} // namespace

bool crosses(const Notch& n, const double p_in[2], const double q_in[2]) {
    // Evaluate the bond in a canonical order so that i→j and j→i give the same answer bit for
    // bit (the cut must be symmetric).
    const bool swap = p_in[0] > q_in[0] || (p_in[0] == q_in[0] && p_in[1] > q_in[1]);
    const double* p = swap ? q_in : p_in;
    const double* q = swap ? p_in : q_in;
    const double a[2] = {n.start[0], n.start[1]}, b[2] = {n.end[0], n.end[1]};
    // The bond's ends lie strictly on opposite sides of the notch line...
    const double d1 = orient(a, b, p), d2 = orient(a, b, q);
    if (!((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0))) return false;
    // ...and it crosses the line within the closed segment (a bond through the tip is cut).
    const double t = d1 / (d1 - d2);
    const double X[2] = {p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])};
    const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
    const double s = ((X[0] - a[0]) * (b[0] - a[0]) + (X[1] - a[1]) * (b[1] - a[1])) / len;
    const double tol = 1e-9 * len;
    return s >= -tol && s <= len + tol;
}

NotchStats apply_notch(Model& m, const Notch& n) {
    NotchStats st;
    const std::size_t N = m.size(), K = m.stencil.offsets.size();
    const double tx = n.end[0] - n.start[0], ty = n.end[1] - n.start[1];
    const double len = std::hypot(tx, ty);
    if (n.mode == Notch::Mode::DeleteAndCut) {
        // Particles on the notch plane: within half a spacing of the segment (the paper's way;
        // with the notch between lattice rows nothing is deleted).
        for (std::size_t i = 0; i < N; ++i) {
            if (!m.exists[i]) continue;
            const auto x = m.lat.position(i);
            const double s = ((x[0] - n.start[0]) * tx + (x[1] - n.start[1]) * ty) / len;
            const double dist = std::abs((x[0] - n.start[0]) * ty - (x[1] - n.start[1]) * tx) / len;
            if (s >= -1e-12 * len && s <= len * (1 + 1e-12) && dist < 0.5 * m.lat.dx * (1 - 1e-9)) {
                m.exists[i] = 0;
                ++st.deleted;
            }
        }
    }
    for (std::size_t k = 0; k < K; ++k) {
        const Offset& o = m.stencil.offsets[k];
        for (std::size_t i = 0; i < N; ++i) {
            uint8_t& b = m.bond[k * N + i];
            if (!b) continue;
            std::size_t j = 0;
            partner(m.lat, i, o, j); // intact reference bonds always have a partner
            if (!m.exists[i] || !m.exists[j]) {
                b = 0;
                continue;
            }
            const auto x = m.lat.position(i);
            const double p[2] = {x[0], x[1]}, q[2] = {x[0] + o.xi[0], x[1] + o.xi[1]};
            if (crosses(n, p, q)) {
                b = 0;
                ++st.bonds_cut;
            }
        }
    }
    return st;
}

std::vector<int> intact_bonds(const Model& m) {
    const std::size_t N = m.size(), K = m.stencil.offsets.size();
    std::vector<int> intact(N, 0);
    for (std::size_t k = 0; k < K; ++k)
        for (std::size_t i = 0; i < N; ++i)
            intact[i] += m.bond[k * N + i];
    return intact;
}

void damage(const Model& m, Field& phi) {
    const std::vector<int> intact = intact_bonds(m);
    phi.assign(m.size(), 0.0);
    for (std::size_t i = 0; i < m.size(); ++i)
        phi[i] = m.bonds0[i] > 0 ? 1.0 - double(intact[i]) / m.bonds0[i] : 0.0;
}

std::vector<std::size_t> particles_ahead_of_tip(const Model& m, const Notch& n, bool at_end) {
    const double tx = n.end[0] - n.start[0], ty = n.end[1] - n.start[1];
    const double len = std::hypot(tx, ty);
    const double sgn = at_end ? 1.0 : -1.0;
    const auto& tip = at_end ? n.end : n.start;
    const double px = tip[0] + sgn * 0.5 * m.lat.dx * tx / len,
                 py = tip[1] + sgn * 0.5 * m.lat.dx * ty / len;
    double best = std::numeric_limits<double>::infinity();
    std::vector<double> d2(m.size());
    for (std::size_t i = 0; i < m.size(); ++i) {
        const auto x = m.lat.position(i);
        d2[i] = m.exists[i] ? (x[0] - px) * (x[0] - px) + (x[1] - py) * (x[1] - py)
                            : std::numeric_limits<double>::infinity();
        best = std::min(best, d2[i]);
    }
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < m.size(); ++i)
        if (d2[i] <= best * (1 + 1e-9) + 1e-30) out.push_back(i);
    return out;
}

} // namespace perisif::fracture
