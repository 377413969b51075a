#pragma once
// One run of a scene: model set-up, the time or load loop, J-integral evaluations, the history,
// fields and result.json, all written into a run directory that appears only when complete.
// Used by `perisif run`, by the campaigns and by the tests, so that all run the same code.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene/scene.hpp"

namespace perisif {

struct RunOptions {
    std::filesystem::path scene_file;
    std::vector<Override> overrides;
    std::filesystem::path out_dir; ///< empty: runs/<scene name>
    int threads = 0;               ///< 0: OpenMP's default
    bool quiet = false;
    bool force = false; ///< replace an existing completed run directory
    /// Continue the interrupted run in this directory from its checkpoint.h5 (the scene is its
    /// scene.resolved.toml; scene_file and overrides are not used).
    std::filesystem::path restart;
    /// Test hook: behave as if interrupted by a signal after this step (0: never).
    long stop_after_step = 0;
};

/// What a run returns to its caller (the same numbers are in result.json).
struct RunSummary {
    std::filesystem::path dir;
    bool ok = false;       ///< completed without a numerical failure
    std::string failure;   ///< why not, when !ok
    nlohmann::json result; ///< the content of result.json
};

/// Runs a scene. Bad input (scene, geometry, output directory) throws SceneError or
/// io::RunDirError before anything is written; a numerical failure returns ok = false with a
/// result.json that says so.
RunSummary run_scene(const RunOptions& options);

} // namespace perisif
