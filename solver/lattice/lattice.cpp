#include "lattice/lattice.hpp"

#include <cmath>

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
                if (pv == PartialVolume::Lammps && len > delta - 0.5 * dx)
                    o.beta = std::min(1.0, (delta + 0.5 * dx - len) / dx);
                if (pv == PartialVolume::Exact) {
                    o.beta = cell_fraction_inside(lat.dim, o.xi, dx, delta * (1 + 1e-10));
                    if (o.beta == 0) continue;
                }
                st.offsets.push_back(o);
            }
    st.opposite.resize(st.offsets.size());
    for (std::size_t a = 0; a < st.offsets.size(); ++a)
        for (std::size_t b = 0; b < st.offsets.size(); ++b)
            if (st.offsets[a].di == -st.offsets[b].di && st.offsets[a].dj == -st.offsets[b].dj &&
                st.offsets[a].dk == -st.offsets[b].dk)
                st.opposite[a] = int(b);
    return st;
}

} // namespace perisif
