#include "lattice/lattice.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

namespace perisif {

Lattice make_lattice(const Scene& scene) {
    const auto& d = scene.discretization;
    const auto& g = scene.geometry;
    Lattice lat;
    lat.dim = d.dimension;
    lat.dx = d.dx;
    lat.origin = g.origin;
    // The number of cells is the nearest integer to L/dx; the body is then [origin, origin+n·dx],
    // which differs from the scene's size by less than dx/2 (written into result.json).
    lat.nx = std::max(1L, std::lround(g.size[0] / d.dx));
    lat.ny = std::max(1L, std::lround(g.size[1] / d.dx));
    lat.nz = d.dimension == 3 ? d.layers_z : 1;
    lat.periodic_z = d.dimension == 3 && d.periodic_z;
    lat.volume = std::pow(d.dx, d.dimension);
    return lat;
}

namespace {

/// The fraction of the cell of side dx centred at ξ that lies inside the ball |x| ≤ δ, by the
/// midpoint rule on n^dim sub-cells (n = 64 in 2D, 32 in 3D: the fraction to about 1e-3 of a
/// cell, far below the quadrature error of the lattice itself).
double cell_fraction_inside(int dim, const double* xi, double dx, double delta) {
    const int n = dim == 3 ? 32 : 64;
    const double h = dx / n, d2 = delta * delta;
    long inside = 0;
    for (int c = 0; c < (dim == 3 ? n : 1); ++c)
        for (int b = 0; b < n; ++b)
            for (int a = 0; a < n; ++a) {
                const double x = xi[0] + (a + 0.5) * h - 0.5 * dx;
                const double y = xi[1] + (b + 0.5) * h - 0.5 * dx;
                const double z = dim == 3 ? xi[2] + (c + 0.5) * h - 0.5 * dx : 0.0;
                inside += x * x + y * y + z * z <= d2;
            }
    return double(inside) / std::pow(double(n), dim);
}

/// The isotropic rule: LAMMPS' linear factors, then a least-squares change of the factors of the
/// offsets within one spacing of the horizon (|ξ| > δ − dx, where the linear rule guesses) that
/// makes the stencil's fourth moment isotropic, Σ ω β ξ_x⁴/|ξ|² = 3 Σ ω β ξ_x² ξ_y²/|ξ|². With
/// the square or cubic lattice's symmetry that one condition makes Σ ω β ξ⊗ξ⊗ξ⊗ξ/|ξ|² a multiple
/// of the isotropic tensor, so the bulk LPS energy of every homogeneous strain is the classical
/// one (docs/theory.md §1; the linear rule leaves −0.5 % in 2D and −8.8 % in 3D for a uniaxial
/// strain along an axis). The idea of fixing quadrature weights by the moments they must
/// reproduce is Trask, You, Yu & Parks (2019, CMAME 343), here with one constraint and no new
/// bonds. The change is Δβ_k = λ c_k on the free offsets, c_k = ω (ā − 3 b̄)/|ξ|², with ā and b̄
/// the means of ξ_a⁴ over the axes and of ξ_a² ξ_b² over the axis pairs: invariant under the
/// lattice's symmetries, so offsets that the symmetry maps onto each other move together
/// (ξ_x⁴ − 3 ξ_x² ξ_y² itself is not). Factors that would leave [0, 1] are held at the bound and
/// the rest solved again (an active set); offsets left at 0 are dropped.
void make_fourth_moment_isotropic(Stencil& st, int dim, double delta, double dx) {
    auto c = [&](const Offset& o) {
        double q[3];
        for (int a = 0; a < 3; ++a)
            q[a] = o.xi[a] * o.xi[a] / (dx * dx);
        const double L2 = o.length * o.length / (dx * dx);
        const double mean4 = dim == 3 ? (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]) / 3
                                      : (q[0] * q[0] + q[1] * q[1]) / 2;
        const double mean22 =
            dim == 3 ? (q[0] * q[1] + q[1] * q[2] + q[0] * q[2]) / 3 : q[0] * q[1];
        return o.omega * dx * (mean4 - 3 * mean22) / L2; // ω·dx: dimensionless for 1/|ξ|
    };
    const std::size_t K = st.offsets.size();
    std::vector<double> ck(K);
    std::vector<char> free(K);
    double scale = 0;
    for (std::size_t k = 0; k < K; ++k) {
        ck[k] = c(st.offsets[k]);
        free[k] = st.offsets[k].length > (delta - dx) * (1 + 1e-9);
        scale += std::abs(ck[k]) * st.offsets[k].beta;
    }
    for (std::size_t pass = 0; pass <= K; ++pass) {
        double g = 0, cc = 0;
        for (std::size_t k = 0; k < K; ++k) {
            g += ck[k] * st.offsets[k].beta;
            if (free[k]) cc += ck[k] * ck[k];
        }
        if (std::abs(g) <= 1e-13 * scale) break;
        if (cc == 0)
            throw std::domain_error(
                "no partial-volume factors within [0, 1] make the fourth moment isotropic at "
                "this δ/dx");
        const double lambda = -g / cc;
        bool clamped = false;
        for (std::size_t k = 0; k < K; ++k)
            if (free[k]) {
                const double b = st.offsets[k].beta + lambda * ck[k];
                if (b > 1 || b < 0) clamped = true;
            }
        for (std::size_t k = 0; k < K; ++k) {
            if (!free[k]) continue;
            const double b = st.offsets[k].beta + lambda * ck[k];
            if (!clamped) {
                st.offsets[k].beta = b;
            } else if (b > 1 || b < 0) {
                st.offsets[k].beta = std::clamp(b, 0.0, 1.0);
                free[k] = 0;
            }
        }
    }
    double g = 0;
    for (std::size_t k = 0; k < K; ++k)
        g += ck[k] * st.offsets[k].beta;
    if (std::abs(g) > 1e-12 * scale)
        throw std::domain_error("the isotropic partial volumes did not converge at this δ/dx");
    std::erase_if(st.offsets, [](const Offset& o) { return o.beta <= 0; });
    if (st.offsets.empty())
        throw std::domain_error("an isotropic fourth moment leaves no bond at this δ/dx (the "
                                "nearest bonds alone carry no ξx²ξy²)");
}

} // namespace

Stencil make_stencil(const Lattice& lat, double delta, Influence influence, PartialVolume pv) {
    Stencil st;
    const double dx = lat.dx;
    // Exact partial volumes take every cell the ball cuts: centres up to δ + (√dim/2) dx.
    const double reach = pv == PartialVolume::Exact ? delta + 0.5 * std::sqrt(lat.dim) * dx : delta;
    const int r = int(std::ceil(reach / dx + 1e-9));
    const int rz = lat.dim == 3 ? r : 0;
    // A relative tolerance so that δ = 3dx includes the offsets at exactly 3dx (28 in 2D, 122 in
    // 3D; docs/theory.md §1).
    const double cutoff = delta * (1 + 1e-10);
    for (int k = -rz; k <= rz; ++k)
        for (int j = -r; j <= r; ++j)
            for (int i = -r; i <= r; ++i) {
                if (i == 0 && j == 0 && k == 0) continue;
                const double len = dx * std::sqrt(double(i * i + j * j + k * k));
                if (len > (pv == PartialVolume::Exact ? reach * (1 + 1e-10) : cutoff)) continue;
                Offset o{i, j, k, {i * dx, j * dx, k * dx}, len, 1.0, 1.0};
                o.omega = influence == Influence::InverseLength ? 1.0 / len : 1.0;
                if ((pv == PartialVolume::Lammps || pv == PartialVolume::Isotropic) &&
                    len > delta - 0.5 * dx)
                    o.beta = std::min(1.0, (delta + 0.5 * dx - len) / dx);
                if (pv == PartialVolume::Exact) {
                    o.beta = cell_fraction_inside(lat.dim, o.xi, dx, delta * (1 + 1e-10));
                    if (o.beta == 0) continue;
                }
                st.offsets.push_back(o);
            }
    if (pv == PartialVolume::Isotropic) make_fourth_moment_isotropic(st, lat.dim, delta, dx);
    st.opposite.resize(st.offsets.size());
    for (std::size_t a = 0; a < st.offsets.size(); ++a)
        for (std::size_t b = 0; b < st.offsets.size(); ++b)
            if (st.offsets[a].di == -st.offsets[b].di && st.offsets[a].dj == -st.offsets[b].dj &&
                st.offsets[a].dk == -st.offsets[b].dk)
                st.opposite[a] = int(b);
    return st;
}

} // namespace perisif
