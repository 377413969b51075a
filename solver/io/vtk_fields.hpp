#pragma once
// Particle fields for ParaView: one .vtu per output frame (written by VTK's XML writer: one
// VTK_VERTEX cell per particle, appended raw binary, zlib compressed, 64-bit headers) and a .pvd
// collection indexing the frames by time.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace perisif::io {

struct FieldFrame {
    struct Scalar {
        std::string name;
        std::vector<double> v;
    };
    struct Vector {
        std::string name;
        std::vector<std::array<double, 3>> v;
    };
    // Symmetric tensor stored as xx yy zz xy yz xz; written as a full 3x3 (9-component,
    // row-major) array, which ParaView recognises as a tensor.
    struct Tensor {
        std::string name;
        std::vector<std::array<double, 6>> v;
    };
    std::vector<std::array<double, 3>> points;
    std::vector<Scalar> scalars;
    std::vector<Vector> vectors;
    std::vector<Tensor> tensors;
    double time = 0.0;
};

// Writes the frame (point data arrays, plus field data "TIME" and "TimeValue", the name VTK
// readers take the time from). Written to path + ".tmp" and renamed, so ParaView never opens a
// half-written frame. std::invalid_argument for a field whose length differs from the number of
// points or for empty/duplicate names; std::runtime_error naming the path if it cannot be written.
void write_vtu(const std::filesystem::path& path, const FieldFrame& frame);

// The index of a frame written as pieces (one .vtu each, paths relative to the .pvtu: one per
// MPI rank), which ParaView opens as one dataset; `layout` names the pieces' arrays (written
// atomically).
void write_pvtu(const std::filesystem::path& path, const FieldFrame& layout,
                const std::vector<std::string>& pieces);

// Reads a .vtu back (for tests and tools), or a .pvtu as its pieces' points and arrays
// concatenated in order: 1-component arrays become scalars, 3 vectors,
// 9 (or VTK's 6-component symmetric) tensors; time from "TIME" (else "TimeValue", else 0).
// std::runtime_error naming the path on failure.
FieldFrame read_vtu(const std::filesystem::path& path);

struct PvdEntry {
    double time;
    std::string file; // relative to the .pvd
};

// The ParaView collection file (a small XML index), written atomically so that it can be
// rewritten after every frame while ParaView watches it.
void write_pvd(const std::filesystem::path& path, const std::vector<PvdEntry>& entries);

} // namespace perisif::io
