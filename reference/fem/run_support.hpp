#pragma once
// What the FEM programs share around the solve: the command line, scene loading, caching by
// scene hash, provenance, and writing the run directory. One place, so that no main() repeats
// the try/catch and the exit-status rules:
//   0  done (or already up to date), 1  a failure while computing, 2  bad input (the scene, a
//   --set override, the command line or an unusable --out), with the message on stderr.
//
// A run directory has the layout of the peridynamic runs (solver/io/run_dir.hpp): it is written
// as DIR.partial-<pid> and renamed to DIR only when complete, so a failed or interrupted run never
// replaces an earlier result; it holds result.json (status "completed", "provenance" from
// io::Provenance::collect), scene.resolved.toml, history.h5 and fields/.
#include "fem_problem.hpp"
#include "scene/scene.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>

namespace perisif::fem {

/// The layout of the FEM result.json (bumped when keys are renamed or moved, for its readers). It
/// is not what decides reuse: the scene hash includes the build's results fingerprint, which
/// changes with every source that can change a number (cmake/build_info.cmake).
inline constexpr int results_format = 3;

/// A validated run: calling it solves and returns the case's results (result.json body); it may
/// write fields and history.h5 into RunOutput::dir.
using PreparedRun = std::function<nlohmann::json(const RunOutput&)>;

/// The prepared run of every program: fields only where both the command line and the scene
/// allow them, `solve(RunOutput)` → a StaticResult or DynamicResult, its history.h5 beside
/// result.json, and `to_json(result)` as the result.json body.
template <class Solve, class ToJson>
PreparedRun solved_run(bool scene_fields, Solve solve, ToJson to_json) {
    return [=](const RunOutput& out) {
        RunOutput o = out;
        o.write_fields = o.write_fields && scene_fields;
        const auto r = solve(o);
        if (!o.dir.empty()) write_history(o.dir / "history.h5", r);
        return to_json(r);
    };
}

struct Program {
    std::string name;    ///< e.g. "perisif_fem_edge_crack"
    std::string summary; ///< one line for --help
    /// Reads the scene into the program's problem (throws SceneError on bad input).
    std::function<PreparedRun(const Scene&)> prepare;
};

int program_main(int argc, char** argv, const Program& program);

/// FNV-1a (64 bit) of the program name, the build's results fingerprint and the resolved scene
/// (every default filled in, overrides applied, [fem] included), as 16 hex digits. A run is
/// reused (up to date in --out, or from --cache) only when its result.json carries this hash.
std::string scene_hash(const std::string& program, const std::string& results_fingerprint,
                       const Scene& scene);

} // namespace perisif::fem
