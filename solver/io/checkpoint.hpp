#pragma once
// The checkpoint of a run: everything it needs to continue bit for bit. The model's derived
// fields (forces, dilatation) are not stored: they are recomputed from u and the bond states,
// deterministically.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "io/history.hpp"
#include "io/vtk_fields.hpp"

namespace perisif::io {

struct Checkpoint {
    long steps_done = 0, step = 0, bonds_broken = 0;
    double time = 0, work = 0, absorbed = 0, initial_energy = 0, dt = 0, dt_limit = 0;
    std::array<std::vector<double>, 3> u, v; ///< displacement and velocity, x, y, z
    std::vector<uint8_t> bond;               ///< bond states
    std::vector<double> jstate;              ///< the J-integral's tip tracker
    std::vector<PvdEntry> frames;            ///< the field frames written so far
    std::string load_steps_json = "[]";      ///< the quasi-static load steps so far
};

/// Writes the checkpoint and the history so far into one HDF5 file (atomically).
void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c, const History& h);

/// Reads a checkpoint; its history rows are appended to `h`.
Checkpoint read_checkpoint(const std::filesystem::path& path, History& h);

} // namespace perisif::io
