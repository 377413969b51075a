#pragma once
// What the two FEM programs share around the solve: the command line, scene loading, caching by
// scene hash, provenance, and writing result.json. One place, so that no main() repeats the
// try/catch and the exit-status rules:
//   0  done (or already up to date), 1  a failure while computing, 2  bad input (the scene, a
//   --set override or the command line), with the SceneError message on stderr.
#include "fem_problem.hpp"
#include "scene/scene.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>

namespace perisif::fem {

/// Bumped whenever a change to the FEM code changes its numbers: part of the scene hash, so
/// cached results of older code are not reused.
inline constexpr const char* fem_version = "2";

/// A validated run: calling it solves and returns the case's results (result.json body); it may
/// write fields and history.h5 into RunOutput::dir.
using PreparedRun = std::function<nlohmann::json(const RunOutput&)>;

struct Program {
    std::string name;    ///< e.g. "perisif_fem_edge_crack"
    std::string summary; ///< one line for --help
    /// Reads the scene into the program's problem (throws SceneError on bad input).
    std::function<PreparedRun(const Scene&)> prepare;
};

int program_main(int argc, char** argv, const Program& program);

/// FNV-1a (64 bit) of program name, fem_version and the resolved scene (every default filled in,
/// overrides applied, [fem] included), as 16 hex digits.
std::string scene_hash(const std::string& program, const Scene& scene);

} // namespace perisif::fem
