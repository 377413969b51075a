#pragma once
// `perisif post`: another code's particle states (LAMMPS text dumps, or the exchange format of
// docs/exchange-format.md) put on the scene's lattice and bonds and run through the same
// post-processing as `perisif run` — forces, energies, the J-integral and K_I, K_II per contour,
// the fields — into a run directory of the same layout, so that the campaign's checks and the
// report read it as they read a perisif run.
#include <filesystem>
#include <string>
#include <vector>

#include "simulation/run.hpp"
#include "io/particle_frames.hpp"
#include "lps/model.hpp"
#include "scene/scene.hpp"

namespace perisif {

struct PostOptions {
    std::filesystem::path scene_file;
    std::vector<Override> overrides;
    std::vector<std::filesystem::path> lammps_dumps; ///< LAMMPS text dumps, or
    std::vector<std::filesystem::path> field_files;  ///< .vtu files / .pvd collections
    std::filesystem::path lammps_log; ///< optional: the run's LAMMPS log (version, loop time)
    std::string code;                 ///< the producing code's name (default: LAMMPS or "other")
    std::filesystem::path out_dir;    ///< empty: runs/<scene name>-post
    int threads = 0;
    bool quiet = false;
    bool force = false;
};

/// The lattice site of each particle of a frame, from its reference position (within 1e-6 dx
/// of a site; z taken modulo the periodic thickness). DataFileError, naming the file and line,
/// for a particle off the lattice, outside the body, on a site the notches delete or repeated,
/// and for a frame that misses any of the model's particles (another scene).
std::vector<std::size_t> frame_sites(const io::ParticleFrame& f, const Model& m,
                                     const Scene& scene);

/// Reads every frame, in time order, and writes the run directory. Bad input — the scene, a
/// dump (missing column, truncated, a particle off the lattice or missing, a repeated
/// timestep), the output directory — throws SceneError, io::DataFileError or io::RunDirError
/// (exit status 2); nothing is committed then.
RunSummary post_process(const PostOptions& options);

} // namespace perisif
