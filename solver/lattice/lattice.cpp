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

Stencil make_stencil(const Lattice& lat, double delta, Influence influence, PartialVolume pv) {
    Stencil st;
    const double dx = lat.dx;
    const int r = int(std::ceil(delta / dx + 1e-9));
    const int rz = lat.dim == 3 ? r : 0;
    // A relative tolerance so that δ = 3dx includes the offsets at exactly 3dx (28 in 2D, 122 in
    // 3D; physics.md §1).
    const double cutoff = delta * (1 + 1e-10);
    for (int k = -rz; k <= rz; ++k)
        for (int j = -r; j <= r; ++j)
            for (int i = -r; i <= r; ++i) {
                if (i == 0 && j == 0 && k == 0) continue;
                const double len = dx * std::sqrt(double(i * i + j * j + k * k));
                if (len > cutoff) continue;
                Offset o{i, j, k, {i * dx, j * dx, k * dx}, len, 1.0, 1.0};
                o.omega = influence == Influence::InverseLength ? 1.0 / len : 1.0;
                if (pv == PartialVolume::Lammps && len > delta - 0.5 * dx)
                    o.beta = std::min(1.0, (delta + 0.5 * dx - len) / dx);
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
