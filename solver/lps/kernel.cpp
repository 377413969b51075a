// The LPS hot loops (see kernel.hpp). The per-bond maths, once:
//   η = u_j − u_i, y = |ξ + η|, e = y − |ξ|, e^d_i = e − θ_i |ξ| / d,
//   t_ij = ω (A_i |ξ| + B_i e^d_i), A_i = c_dil θ_i / m_i, B_i = g_i c_dev / m_i,
//   f_i += (t_ij + t_ji) (ξ + η)/y · β V.
#include "lps/kernel.hpp"

#include <cmath>

namespace perisif::lps {
namespace {

/// Where the partners of one row lie for one offset: j = i + shift for ix in [lo, hi).
struct RowSpan {
    std::ptrdiff_t shift;
    int lo, hi;
};

inline bool row_span(const Lattice& lat, const Offset& o, int iy, int iz, RowSpan& s) {
    const int jy = iy + o.dj;
    if (jy < 0 || jy >= lat.ny) return false;
    int jz = iz + o.dk;
    if (jz < 0 || jz >= lat.nz) {
        if (!lat.periodic_z) return false;
        jz = (jz + lat.nz) % lat.nz;
    }
    s.shift = (std::ptrdiff_t(jy - iy) + std::ptrdiff_t(lat.ny) * (jz - iz)) * lat.nx + o.di;
    s.lo = std::max(0, -o.di);
    s.hi = std::min(lat.nx, lat.nx - o.di);
    return s.lo < s.hi;
}

inline int rows(const Lattice& lat) { return lat.ny * lat.nz; }

} // namespace

void weighted_volume(Model& m) {
    const Lattice& lat = m.lat;
    const std::size_t N = m.size();
    const double V = lat.volume;
#pragma omp parallel for schedule(static)
    for (int r = 0; r < rows(lat); ++r) {
        const int iy = r % lat.ny, iz = r / lat.ny;
        const std::size_t row = std::size_t(r) * lat.nx;
        double* mv = m.mvol.data() + row;
        for (int ix = 0; ix < lat.nx; ++ix) mv[ix] = 0;
        for (std::size_t k = 0; k < m.stencil.offsets.size(); ++k) {
            const Offset& o = m.stencil.offsets[k];
            RowSpan s;
            if (!row_span(lat, o, iy, iz, s)) continue;
            const uint8_t* bk = m.bond.data() + k * N + row;
            const double w = o.omega * o.length * o.length * o.beta * V;
            for (int ix = s.lo; ix < s.hi; ++ix) mv[ix] += w * bk[ix];
        }
    }
}

template <int D>
static long bonds_and_dilatation_d(Model& m) {
    const Lattice& lat = m.lat;
    const std::size_t N = m.size();
    const double V = lat.volume;
    const double dnorm = m.lps.theta_norm;
    long broken = 0;
    const bool fracture = m.fracture;
#pragma omp parallel for schedule(static) reduction(+ : broken)
    for (int r = 0; r < rows(lat); ++r) {
        const int iy = r % lat.ny, iz = r / lat.ny;
        const std::size_t row = std::size_t(r) * lat.nx;
        double* th = m.theta.data() + row;
        for (int ix = 0; ix < lat.nx; ++ix) th[ix] = 0;
        const double* ux = m.u[0].data();
        const double* uy = m.u[1].data();
        const double* uz = m.u[2].data();
        const double* s0 = m.s0.data();
        for (std::size_t k = 0; k < m.stencil.offsets.size(); ++k) {
            const Offset& o = m.stencil.offsets[k];
            RowSpan s;
            if (!row_span(lat, o, iy, iz, s)) continue;
            uint8_t* bk = m.bond.data() + k * N + row;
            const double x = o.length, x2 = x * x;
            const double w = o.omega * x * o.beta * V;
            long row_broken = 0;
            for (int ix = s.lo; ix < s.hi; ++ix) {
                const std::size_t i = row + ix;
                const std::size_t j = std::size_t(std::ptrdiff_t(i) + s.shift);
                const double yx = o.xi[0] + ux[j] - ux[i];
                const double yy = o.xi[1] + uy[j] - uy[i];
                const double yz = D == 3 ? o.xi[2] + uz[j] - uz[i] : 0.0;
                const double y2 = yx * yx + yy * yy + (D == 3 ? yz * yz : 0.0);
                uint8_t alive = bk[ix];
                if (fracture) {
                    // Both ends see the same y² bit for bit (ξ and η flip sign exactly), and
                    // the threshold uses min(s0_i, s0_j): the pair breaks on both sides at once.
                    const double sc = std::min(s0[i], s0[j]);
                    const uint8_t keep = y2 <= (1 + sc) * (1 + sc) * x2;
                    row_broken += alive & (keep ^ 1);
                    alive &= keep;
                    bk[ix] = alive;
                }
                th[ix] += alive ? w * (std::sqrt(y2) - x) : 0.0;
            }
            broken += row_broken;
        }
        const double* mv = m.mvol.data() + row;
        for (int ix = 0; ix < lat.nx; ++ix) th[ix] = mv[ix] > 0 ? dnorm * th[ix] / mv[ix] : 0.0;
    }
    m.bonds_broken += broken;
    return broken;
}

long bonds_and_dilatation(Model& m) {
    return m.dim() == 3 ? bonds_and_dilatation_d<3>(m) : bonds_and_dilatation_d<2>(m);
}

template <int D>
static void internal_force_d(Model& m) {
    const Lattice& lat = m.lat;
    const std::size_t N = m.size();
    const double V = lat.volume;
    const double inv_d = 1.0 / m.lps.theta_norm;
    const double* ux = m.u[0].data();
    const double* uy = m.u[1].data();
    const double* uz = m.u[2].data();
    const double* th = m.theta.data();
    const double* cdil = m.coef_dil.data();
    const double* cdev = m.coef_dev.data();
#pragma omp parallel for schedule(static)
    for (int r = 0; r < rows(lat); ++r) {
        const int iy = r % lat.ny, iz = r / lat.ny;
        const std::size_t row = std::size_t(r) * lat.nx;
        double* fx = m.f[0].data() + row;
        double* fy = m.f[1].data() + row;
        double* fz = m.f[2].data() + row;
        for (int ix = 0; ix < lat.nx; ++ix) fx[ix] = fy[ix] = fz[ix] = 0;
        for (std::size_t k = 0; k < m.stencil.offsets.size(); ++k) {
            const Offset& o = m.stencil.offsets[k];
            RowSpan s;
            if (!row_span(lat, o, iy, iz, s)) continue;
            const uint8_t* bk = m.bond.data() + k * N + row;
            const double x = o.length;
            const double wbv = o.omega * o.beta * V;
            const double xd = x * inv_d;
            for (int ix = s.lo; ix < s.hi; ++ix) {
                const std::size_t i = row + ix;
                const std::size_t j = std::size_t(std::ptrdiff_t(i) + s.shift);
                const double yx = o.xi[0] + ux[j] - ux[i];
                const double yy = o.xi[1] + uy[j] - uy[i];
                const double yz = D == 3 ? o.xi[2] + uz[j] - uz[i] : 0.0;
                const double y = std::sqrt(yx * yx + yy * yy + (D == 3 ? yz * yz : 0.0));
                const double e = y - x;
                // t_ij + t_ji with each end's own θ, m and surface factor.
                const double ti = cdil[i] * th[i] * x + cdev[i] * (e - th[i] * xd);
                const double tj = cdil[j] * th[j] * x + cdev[j] * (e - th[j] * xd);
                const double F = bk[ix] ? wbv * (ti + tj) / y : 0.0;
                fx[ix] += F * yx;
                fy[ix] += F * yy;
                if constexpr (D == 3) fz[ix] += F * yz;
            }
        }
    }
}

void internal_force(Model& m) {
    if (m.dim() == 3) internal_force_d<3>(m);
    else internal_force_d<2>(m);
}

/// Walks every intact bond of every particle with its deformed geometry; used by the
/// (not hot) post-processing passes below. fn(i, offset, y-vector, y, e).
template <class Fn>
static void for_each_bond(const Model& m, Fn&& fn) {
    const Lattice& lat = m.lat;
    const std::size_t N = m.size();
#pragma omp parallel for schedule(static)
    for (int r = 0; r < rows(lat); ++r) {
        const int iy = r % lat.ny, iz = r / lat.ny;
        const std::size_t row = std::size_t(r) * lat.nx;
        for (std::size_t k = 0; k < m.stencil.offsets.size(); ++k) {
            const Offset& o = m.stencil.offsets[k];
            RowSpan s;
            if (!row_span(lat, o, iy, iz, s)) continue;
            const uint8_t* bk = m.bond.data() + k * N + row;
            for (int ix = s.lo; ix < s.hi; ++ix) {
                if (!bk[ix]) continue;
                const std::size_t i = row + ix;
                const std::size_t j = std::size_t(std::ptrdiff_t(i) + s.shift);
                const double yv[3] = {o.xi[0] + m.u[0][j] - m.u[0][i], o.xi[1] + m.u[1][j] - m.u[1][i],
                                      o.xi[2] + m.u[2][j] - m.u[2][i]};
                const double y = std::sqrt(yv[0] * yv[0] + yv[1] * yv[1] + yv[2] * yv[2]);
                fn(i, o, yv, y, y - o.length);
            }
        }
    }
}

void strain_energy(const Model& m, Field& W) {
    const std::size_t N = m.size();
    W.assign(N, 0.0);
    const double V = m.lat.volume;
    const double inv_d = 1.0 / m.lps.theta_norm;
    // Each particle's sum is written by the thread that owns its row only.
    for_each_bond(m, [&](std::size_t i, const Offset& o, const double*, double, double e) {
        const double ed = e - m.theta[i] * o.length * inv_d;
        W[i] += 0.5 * m.coef_dev[i] * o.omega * ed * ed * o.beta * V;
    });
    for (std::size_t i = 0; i < N; ++i)
        if (m.exists[i]) W[i] += 0.5 * m.lps.bulk * m.theta[i] * m.theta[i];
}

void partial_stress(const Model& m, std::array<Field, 6>& sigma) {
    const std::size_t N = m.size();
    for (auto& c : sigma) c.assign(N, 0.0);
    const double V = m.lat.volume;
    const double inv_d = 1.0 / m.lps.theta_norm;
    for_each_bond(m, [&](std::size_t i, const Offset& o, const double* yv, double y, double e) {
        const double t = o.omega * (m.coef_dil[i] * m.theta[i] * o.length +
                                    m.coef_dev[i] * (e - m.theta[i] * o.length * inv_d));
        const double s = t * o.beta * V / y; // t M ⊗ ξ β V with M = y-vector / y
        sigma[0][i] += s * yv[0] * o.xi[0];
        sigma[1][i] += s * yv[1] * o.xi[1];
        sigma[2][i] += s * yv[2] * o.xi[2];
        sigma[3][i] += s * yv[0] * o.xi[1];
        sigma[4][i] += s * yv[1] * o.xi[2];
        sigma[5][i] += s * yv[0] * o.xi[2];
    });
    if (m.dim() == 2 && m.plane_strain) // σ_zz = λ θ (physics.md §1); plane stress leaves 0
        for (std::size_t i = 0; i < N; ++i) sigma[2][i] = m.elastic.lambda * m.theta[i];
}

double total_strain_energy(const Model& m) {
    Field W;
    strain_energy(m, W);
    double s = 0;
    for (std::size_t i = 0; i < W.size(); ++i) s += W[i];
    return s * m.lat.volume;
}

double total_kinetic_energy(const Model& m) {
    double s = 0;
    for (int c = 0; c < m.dim(); ++c)
        for (double vi : m.v[c]) s += vi * vi;
    return 0.5 * m.rho * s * m.lat.volume;
}

} // namespace perisif::lps
