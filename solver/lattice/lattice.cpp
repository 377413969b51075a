#include "lattice/lattice.hpp"

#include <cmath>
#include <stdexcept>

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

/// The isotropic rule: LAMMPS' linear factors, then the least change (in the sum of squares) of
/// the factors on the horizon shell (|ξ| > δ − dx/2, where the linear rule already guesses) that
/// makes the stencil's fourth moment isotropic, Σ ω β ξ_x⁴/|ξ|² = 3 Σ ω β ξ_x² ξ_y²/|ξ|². With
/// the square or cubic lattice's symmetry that one condition makes Σ ω β ξ⊗ξ⊗ξ⊗ξ/|ξ|² a multiple
/// of the isotropic tensor, so the bulk LPS energy of every homogeneous strain is the classical
/// one (physics.md §1; the linear rule leaves −0.5 % in 2D and −8.8 % in 3D for a uniaxial
/// strain along an axis). The idea of fixing quadrature weights by the moments they must
/// reproduce is Trask, You, Yu & Parks (2019, CMAME 343), here with one constraint and no new
/// bonds. The correction is Δβ_k = λ c_k with c_k = ω (ξ_x⁴ − 3 ξ_x² ξ_y²)/|ξ|², which keeps the
/// lattice's symmetry: c_k = ω (ā − 3 b̄)/|ξ|², with ā and b̄ the means of ξ_a⁴ over the axes and
/// of ξ_a² ξ_b² over the axis pairs, invariant under the lattice's symmetries (so equal on
/// offsets that the symmetry maps onto each other; ξ_x⁴ − 3 ξ_x² ξ_y² itself is not).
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
    double g = 0, cc = 0;
    for (const auto& o : st.offsets) {
        g += c(o) * o.beta;
        if (o.length > delta - 0.5 * dx) cc += c(o) * c(o);
    }
    if (cc == 0) {
        if (std::abs(g) > 1e-12)
            throw std::domain_error("no horizon-shell bond to make the fourth moment isotropic");
        return;
    }
    const double lambda = -g / cc;
    for (auto& o : st.offsets)
        if (o.length > delta - 0.5 * dx) {
            o.beta += lambda * c(o);
            if (!(o.beta > 0 && o.beta <= 1))
                throw std::domain_error(fmt::format(
                    "an isotropic fourth moment needs a partial-volume factor {:.3f} outside "
                    "(0, 1] on offset ({}, {}, {}) at this δ/dx",
                    o.beta, o.di, o.dj, o.dk));
        }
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
    // 3D; physics.md §1).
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
