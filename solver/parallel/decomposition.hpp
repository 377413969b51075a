#pragma once
// The lattice cut into slabs along y, one per rank (x and the periodic z of the 3D slab stay
// whole, so every row keeps the kernel's contiguous span loops). A rank holds its own rows and,
// on each side, the `halo` rows its bonds reach (the stencil's largest |Δj|); per step the halo
// rows receive u before the dilatation pass and the dilatation pass's per-particle results
// before the force pass (lps::evaluate). Each own particle's sums are the serial code's sums in
// the same stencil order over the same numbers, so the state is bitwise that of one rank,
// however the lattice is cut.
//
// Set-up, the stable step, the J-integral, the tip tracker and the output run on rank 0 from a
// whole-lattice model that the ranks' own rows are gathered into when a record, field frame
// or checkpoint is due (docs/parallel.md: what that costs, and what it limits).
#include <memory>
#include <vector>

#include "integrate/integrate.hpp"
#include "loads/loads.hpp"
#include "lps/model.hpp"
#include "parallel/comm.hpp"

namespace perisif::par {

/// One rank's rows (global y indices).
struct Slab {
    int y_begin = 0, y_end = 0; ///< own rows
    int first = 0, last = 0;    ///< rows held: the own rows and the halo, clipped to the lattice
};

/// ny split as evenly as possible in rank order (the first ny mod ranks own one row more).
/// Throws SceneError (discretization.dx) when a rank would own fewer rows than the halo: its
/// halo would then reach past its neighbour.
std::vector<Slab> slabs(const Model& whole, const Scene& scene, int ranks);
/// The stencil's reach in rows: max |Δj| over the offsets.
int halo_rows(const Model& whole);

/// One rank's part of a run: its slab of the model, loads and absorbing layers, the halo
/// exchange with its neighbours, and the gather of its own rows to rank 0.
class Decomposition {
public:
    Decomposition(const Model& whole, const Scene& scene, const LoadSet& loads,
                  const Damping& damping, const Comm& comm);
    Model& local() { return local_; }
    const LoadSet& loads() const { return loads_; }
    const Damping& damping() const { return damping_; }
    const Slab& slab() const { return slabs_[comm_.rank()]; }
    const std::vector<Slab>& slabs() const { return slabs_; }

    /// The whole state on rank 0: the bond states, and u, v, f, b, θ and the force
    /// coefficients of every row (collectives: every rank calls them).
    void gather(Model& whole) {
        gather_bonds(whole);
        gather_rows(whole, 0, whole.lat.ny);
    }
    /// The bond states on rank 0 (the bonds broken since the last gather: one index each), the
    /// bonds broken so far, the time and the step.
    void gather_bonds(Model& whole);
    /// u, v, f, b, θ and the force coefficients of the rows y0 <= y < y1 on rank 0.
    void gather_rows(Model& whole, int y0, int y1);
    /// Σ f_i over the own particles, added over the ranks (a collective; every rank gets it).
    double sum_own(const Field& f) const;
    /// The smallest whole-lattice index among the own particles with a non-finite velocity,
    /// over all ranks (−1: none; a collective).
    long first_nonfinite() const;

    /// Bytes a rank sends per step in the halo exchange (both sides), and its messages.
    std::size_t halo_bytes_per_step() const;
    int halo_messages_per_step() const;
    /// Seconds this rank spent in the halo exchange (packing, messages, waiting for the
    /// neighbours: load imbalance shows here).
    double halo_seconds() const { return *halo_seconds_; }

private:
    const Comm& comm_;
    std::vector<Slab> slabs_;
    Model local_;
    LoadSet loads_;
    Damping damping_;
    std::vector<uint8_t> send_, recv_; ///< the gather's buffers
    /// The own particles' bond states as rank 0 last received them (K blocks of the own rows).
    std::vector<uint8_t> bonds_sent_;
    std::shared_ptr<double> halo_seconds_ = std::make_shared<double>(0.0);
    std::size_t layer_ = 0; ///< whole-lattice particles per z layer (nx·ny)
    /// Whole-lattice index of local particle i.
    std::size_t global_index(std::size_t i) const;
};

} // namespace perisif::par
