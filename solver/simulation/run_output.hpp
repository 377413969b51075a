#pragma once
// What a run directory holds besides result.json's own fields: the field frames (fields.pvd +
// fields/*.vtu), the history's columns and rows (history.h5), the J summary of result.json and
// final_state.h5. Shared by `perisif run` (run.cpp) and `perisif post` (post.cpp), so that a
// run directory rebuilt from another code's output has exactly the layout of a perisif run.
#include <array>
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "integrate/integrate.hpp"
#include "io/history.hpp"
#include "io/run_dir.hpp"
#include "io/vtk_fields.hpp"
#include "jintegral/jintegral.hpp"
#include "lps/model.hpp"

namespace perisif {

/// One field frame of the fields the scene asks for (deleted particles left out; of a slab of a
/// decomposed model, its own rows only); the hoop stress is taken about `tip`.
io::FieldFrame make_frame(const Model& m, const Scene& scene, const std::array<double, 2>& tip);

/// Writes fields/frame_NNNNN.vtu and refreshes fields.pvd.
struct FieldWriter {
    const io::RunDirectory& dir;
    std::vector<io::PvdEntry> entries;
    void write(const Model& m, const Scene& scene, const std::array<double, 2>& tip);
};

/// The history's columns and one row of them.
struct HistoryRecorder {
    io::History h;
    std::size_t n_contours = 0;
    explicit HistoryRecorder(const Scene& scene);
    /// step, time, load factor, the energies and the broken-bond count of the row in progress.
    void record_state(const Model& m, double load_factor, const Energies& en);
    void record_j(const jint::Evaluation& e);
};

/// result.json's "model" block: lattice, horizon, particles, offsets and bonds (initial and now).
nlohmann::json model_json(const Model& m, const Scene& scene);

/// result.json's "jintegral" block: the last evaluation's tip and contours.
nlohmann::json j_summary(const std::vector<jint::Evaluation>& hist, const Scene& scene);

/// Positions, displacement and damage of every existing particle (final_state.h5: for damage
/// maps and crack paths in the report, without parsing the .vtu).
void write_final_state(const Model& m, const std::filesystem::path& path);

} // namespace perisif
