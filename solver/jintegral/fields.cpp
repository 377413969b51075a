// Particle fields for the J-integral (physics.md §5), evaluated on a window of sites only.
// One pass over the intact bonds of each site forms, with the kernel's own per-bond maths
// (lps/kernel.cpp: t_ij = ω (D_ij x + B_ij e^d), D_ij = lps::dilatational_coefficient (c_dil θ_i /
// m_i for LPS), B_ij = lps::deviatoric_coefficient (g_i c_dev / m_i, times h_ij with the
// position-aware deviatoric part)):
//   σ_i  = Σ t_ij M ⊗ ξ β V                     (partial stress, = lps::partial_stress)
//   W_i  = (bulk/2) θ² + ½ Σ B_ij ω (e^d)² β V   (= lps::strain_energy)
//   K_i  = Σ ω ξ⊗ξ β V,  ∇u_i = (Σ ω η⊗ξ β V) K_i⁻¹,  ∇u̇_i likewise with u̇_j − u̇_i
// The in-plane 2×2 blocks are solved: exact for a field that does not vary along z.
#include <algorithm>
#include <cmath>

#include "jintegral/jintegral.hpp"
#include "lps/kernel.hpp"

namespace perisif::jint {

Window whole_lattice(const Lattice& lat) {
    return {0, lat.nx, 0, lat.ny, 0, lat.nz};
}

int evaluation_layer(const Lattice& lat) {
    return lat.dim == 3 ? lat.nz / 2 : 0;
}

Window window_around(const Lattice& lat, Vec2 c, double half_side, int layer) {
    // Site i sits at origin + (i + ½) dx.
    auto lo = [&](double x, double o, int n) {
        return std::clamp(int(std::ceil((x - o) / lat.dx - 0.5 - 1e-9)), 0, n);
    };
    auto hi = [&](double x, double o, int n) {
        return std::clamp(int(std::floor((x - o) / lat.dx - 0.5 + 1e-9)) + 1, 0, n);
    };
    Window w;
    w.i0 = lo(c[0] - half_side, lat.origin[0], lat.nx);
    w.i1 = hi(c[0] + half_side, lat.origin[0], lat.nx);
    w.j0 = lo(c[1] - half_side, lat.origin[1], lat.ny);
    w.j1 = hi(c[1] + half_side, lat.origin[1], lat.ny);
    w.k0 = layer;
    w.k1 = layer + 1;
    if (w.i1 < w.i0) w.i1 = w.i0;
    if (w.j1 < w.j0) w.j1 = w.j0;
    return w;
}

namespace {

/// Sums of one site's bond pass.
struct BondSums {
    double sigma[6] = {0, 0, 0, 0, 0, 0};
    double W_dev = 0;
    double K[3] = {0, 0, 0};                           ///< shape tensor xx, xy, yy (symmetric)
    double Nu[4] = {0, 0, 0, 0}, Nv[4] = {0, 0, 0, 0}; ///< Σ ω η⊗ξ β V: xx, xy, yx, yy
    int intact = 0;
};

BondSums bond_pass(const Model& m, std::size_t i) {
    BondSums s;
    const std::size_t N = m.size();
    const double V = m.lat.volume, inv_d = 1.0 / m.lps.theta_norm;
    const double th = m.theta[i];
    for (std::size_t k = 0; k < m.stencil.offsets.size(); ++k) {
        if (!m.bond[k * N + i]) continue;
        const Offset& o = m.stencil.offsets[k];
        std::size_t j = 0;
        partner(m.lat, i, o, j); // an intact bond always has its partner
        // The kernel's bond state (ξ + (u_j − u_i): e = y − |ξ| amplifies any other rounding
        // by |ξ|/e), or its linear-kinematics form.
        const lps::BondState bs = lps::bond_state(m, o, i, j);
        const double* yv = bs.yv;
        const double eta[2] = {m.u[0][j] - m.u[0][i], m.u[1][j] - m.u[1][i]};
        const double y = bs.y;
        const double e = bs.e, ed = e - th * o.length * inv_d;
        const double cdev = lps::deviatoric_coefficient(m, i, o);
        const double t = o.omega * (lps::dilatational_coefficient(m, i, o) * o.length + cdev * ed);
        const double st = t * o.beta * V / y;
        s.sigma[0] += st * yv[0] * o.xi[0];
        s.sigma[1] += st * yv[1] * o.xi[1];
        s.sigma[2] += st * yv[2] * o.xi[2];
        s.sigma[3] += st * yv[0] * o.xi[1];
        s.sigma[4] += st * yv[1] * o.xi[2];
        s.sigma[5] += st * yv[0] * o.xi[2];
        s.W_dev += 0.5 * cdev * o.omega * ed * ed * o.beta * V;
        const double wv = o.omega * o.beta * V;
        s.K[0] += wv * o.xi[0] * o.xi[0];
        s.K[1] += wv * o.xi[0] * o.xi[1];
        s.K[2] += wv * o.xi[1] * o.xi[1];
        const double dv[2] = {m.v[0][j] - m.v[0][i], m.v[1][j] - m.v[1][i]};
        for (int a = 0; a < 2; ++a)
            for (int b = 0; b < 2; ++b) {
                s.Nu[2 * a + b] += wv * eta[a] * o.xi[b];
                s.Nv[2 * a + b] += wv * dv[a] * o.xi[b];
            }
        ++s.intact;
    }
    return s;
}

/// G = N K⁻¹ for the 2×2 blocks (K symmetric); zero when K is singular (a lone particle).
void solve_gradient(const double N[4], const double K[3], double G[4]) {
    const double det = K[0] * K[2] - K[1] * K[1];
    const double scale = K[0] * K[2];
    if (!(std::abs(det) > 1e-12 * scale)) {
        for (int a = 0; a < 4; ++a)
            G[a] = 0;
        return;
    }
    const double inv[3] = {K[2] / det, -K[1] / det, K[0] / det};
    for (int a = 0; a < 2; ++a) {
        G[2 * a + 0] = N[2 * a + 0] * inv[0] + N[2 * a + 1] * inv[1];
        G[2 * a + 1] = N[2 * a + 0] * inv[1] + N[2 * a + 1] * inv[2];
    }
}

} // namespace

ParticleFields compute_fields(const Model& m, const FieldOptions& opt) {
    return compute_fields(m, opt, whole_lattice(m.lat));
}

ParticleFields compute_fields(const Model& m, const FieldOptions& opt, const Window& w) {
    ParticleFields f;
    f.window = w;
    const std::size_t n = w.size();
    for (auto& c : f.stress)
        c.assign(n, 0.0);
    for (auto* group : {&f.grad_u, &f.grad_v})
        for (auto& c : *group)
            c.assign(n, 0.0);
    for (auto* c : {&f.W, &f.kinetic, &f.damage, &f.bond_ratio, &f.accel[0], &f.accel[1]})
        c->assign(n, 0.0);
    const double bulk_bonds = double(m.stencil.offsets.size());
    const int dim = m.dim();
    const int rows = (w.j1 - w.j0) * (w.k1 - w.k0);
#pragma omp parallel for schedule(dynamic, 4)
    for (int r = 0; r < rows; ++r) {
        const int j = w.j0 + r % (w.j1 - w.j0), k = w.k0 + r / (w.j1 - w.j0);
        for (int i = w.i0; i < w.i1; ++i) {
            const std::size_t p = m.lat.index(i, j, k), l = w.local(i, j, k);
            if (!m.exists[p]) continue;
            const BondSums s = bond_pass(m, p);
            const double ratio = s.intact / bulk_bonds;
            // The paper's compensation: the particle's elastic response scaled by its bond ratio.
            const double skin = opt.skin_correction ? ratio : 1.0;
            for (int c = 0; c < 6; ++c)
                f.stress[c][l] = skin * s.sigma[c];
            if (dim == 2) // σ_zz = λ θ in plane strain, 0 in plane stress (as lps::partial_stress)
                f.stress[2][l] = m.plane_strain ? skin * m.elastic.lambda * m.theta[p] : 0.0;
            f.W[l] = skin * (s.W_dev + 0.5 * m.lps.bulk * m.theta[p] * m.theta[p]);
            double G[4];
            solve_gradient(s.Nu, s.K, G);
            for (int c = 0; c < 4; ++c)
                f.grad_u[c][l] = G[c];
            solve_gradient(s.Nv, s.K, G);
            for (int c = 0; c < 4; ++c)
                f.grad_v[c][l] = G[c];
            double v2 = 0;
            for (int c = 0; c < dim; ++c)
                v2 += m.v[c][p] * m.v[c][p];
            f.kinetic[l] = 0.5 * m.rho * v2;
            for (int c = 0; c < 2; ++c)
                f.accel[c][l] = (m.f[c][p] + m.b[c][p]) / m.rho;
            f.damage[l] = m.bonds0[p] > 0 ? 1.0 - double(s.intact) / m.bonds0[p] : 0.0;
            f.bond_ratio[l] = ratio;
        }
    }
    return f;
}

} // namespace perisif::jint
