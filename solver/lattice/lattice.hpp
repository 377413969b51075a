#pragma once
// The regular lattice and its bond stencil. Particles sit at cell centres
// x = origin + (i + ½)·dx, so their volumes dx^d tile the box exactly and an edge traction's
// total force is exact. A bond is (particle i, stencil offset k); its partner is i + shift(k)
// and there is no partner list: missing neighbours (outside the body, deleted) are dead bonds.
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "scene/scene.hpp"

namespace perisif {

/// One stencil offset with its pre-folded constants (all |ξ| ≤ δ).
struct Offset {
    int di, dj, dk; ///< lattice offset
    double xi[3];   ///< reference bond vector ξ, m
    double length;  ///< |ξ|, m
    double omega;   ///< influence ω(|ξ|)
    double beta;    ///< partial-volume factor at the horizon edge
};

struct Lattice {
    int dim = 2;
    int nx = 0, ny = 0, nz = 1; ///< particles per direction
    double dx = 0;
    Vec3 origin{};
    bool periodic_z = false;
    double volume = 0; ///< dx^d (2D: per unit thickness)
    /// The whole lattice's row index of row 0: a slab of a decomposed lattice
    /// (parallel/decomposition.hpp) keeps the whole lattice's origin, so that its positions are
    /// those of the whole lattice bit for bit.
    int row_offset = 0;

    std::size_t size() const { return std::size_t(nx) * ny * nz; }
    std::size_t index(int i, int j, int k) const {
        return i + std::size_t(nx) * (j + std::size_t(ny) * k);
    }
    std::array<double, 3> position(std::size_t p) const {
        const int i = int(p % nx), j = int((p / nx) % ny), k = int(p / (std::size_t(nx) * ny));
        return {origin[0] + (i + 0.5) * dx, origin[1] + (j + row_offset + 0.5) * dx,
                dim == 3 ? origin[2] + (k + 0.5) * dx : 0.0};
    }
};

/// The partner of particle p across offset o, if it lies in the lattice (z wraps when periodic).
inline bool partner(const Lattice& lat, std::size_t p, const Offset& o, std::size_t& q) {
    const int i = int(p % lat.nx) + o.di, j = int((p / lat.nx) % lat.ny) + o.dj;
    int k = int(p / (std::size_t(lat.nx) * lat.ny)) + o.dk;
    if (i < 0 || i >= lat.nx || j < 0 || j >= lat.ny) return false;
    if (k < 0 || k >= lat.nz) {
        if (!lat.periodic_z) return false;
        k = (k + lat.nz) % lat.nz;
    }
    q = lat.index(i, j, k);
    return true;
}

struct Stencil {
    std::vector<Offset> offsets;
    /// opposite[k]: the offset −k (the same bond seen from the partner).
    std::vector<int> opposite;
    /// How many rows (y) a bond reaches: max |Δj| over the offsets.
    int row_reach() const {
        int h = 0;
        for (const Offset& o : offsets)
            h = std::max(h, o.dj < 0 ? -o.dj : o.dj);
        return h;
    }
};

Lattice make_lattice(const Scene& scene);
/// All offsets with 0 < |ξ| ≤ δ, with ω and the partial-volume factor β (LAMMPS' linear rule,
/// docs/theory.md §3: β = 1 for |ξ| ≤ δ − dx/2, (δ + dx/2 − |ξ|)/dx above); with Exact, every
/// offset whose cell the ball cuts, β the fraction of the cell inside it.
Stencil make_stencil(const Lattice& lat, double delta, Influence influence, PartialVolume pv);

} // namespace perisif
