// Command line, caching and provenance of the FEM programs (see run_support.hpp).
#include "run_support.hpp"

#include "io/atomic_file.hpp"
#include "io/json_result.hpp"
#include "io/run_dir.hpp"
#include "io/this_build.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>

namespace perisif::fem {

namespace fs = std::filesystem;
using nlohmann::json;

std::string scene_hash(const std::string& program, const std::string& results_fingerprint,
                       const Scene& scene) {
    std::uint64_t h = 14695981039346656037ull;
    auto feed = [&h](const std::string& s) {
        for (const unsigned char c : s) {
            h ^= c;
            h *= 1099511628211ull;
        }
        h ^= 0xff; // separator
        h *= 1099511628211ull;
    };
    feed(program);
    feed(results_fingerprint);
    feed(scene.resolved_toml);
    return fmt::format("{:016x}", h);
}

namespace {

/// result.json of an earlier run in `dir`, if it is complete and was made from the same scene by
/// a build of the same results fingerprint (both in the hash).
bool up_to_date(const fs::path& dir, const std::string& hash) {
    std::ifstream in(dir / "result.json");
    if (!in || fs::exists(dir / io::RunDirectory::failed_marker)) return false;
    try {
        const json j = json::parse(in);
        return j.value("status", "") == "completed" && j.value("scene_hash", "") == hash;
    } catch (const std::exception&) {
        return false;
    }
}

/// Copy a complete run directory to `to`, through a partial directory and a rename.
void copy_run(const fs::path& from, const fs::path& to) {
    io::RunDirectory dir(to, true);
    fs::copy(from, dir.path(), fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    dir.commit();
}

} // namespace

int program_main(int argc, char** argv, const Program& program) {
    CLI::App app(program.summary, program.name);
    std::string scene_file, out_dir, cache_dir;
    std::vector<std::string> sets;
    bool force = false, quiet = false, no_fields = false;
    unsigned threads = 0;
    app.add_option("--scene", scene_file, "scene file (TOML)")->required();
    app.add_option("--set", sets, "override a scene key: section.key=value (repeatable)");
    app.add_option("--out", out_dir, "output directory")->required();
    app.add_option(
        "--cache", cache_dir,
        "results cache: reuse CACHE/<program>-<scene hash>/ if present, store there after a run");
    app.add_flag("--force", force,
                 "recompute even when --out or the cache holds this scene's result");
    app.add_option("--threads", threads, "worker threads (0: all cores)");
    app.add_flag("--no-fields", no_fields, "skip the .vtu field output");
    app.add_flag("--quiet", quiet, "no progress tables (the one-line status is always printed)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        return rc == 0 ? 0 : 2;
    }

    const auto t0 = std::chrono::steady_clock::now();
    try {
        std::vector<Override> overrides;
        for (const auto& s : sets) {
            const auto eq = s.find('=');
            if (eq == std::string::npos || eq == 0)
                throw SceneError(scene_file, 0, s, "--set expects section.key=value");
            overrides.push_back({s.substr(0, eq), s.substr(eq + 1)});
        }
        const Scene scene = load_scene(scene_file, overrides);
        const PreparedRun run = program.prepare(scene);
        const io::BuildStamp build = io::this_build();
        const std::string hash = scene_hash(program.name, build.results_fingerprint, scene);
        const fs::path out(out_dir);
        const fs::path cached =
            cache_dir.empty() ? fs::path{} : fs::path(cache_dir) / (program.name + "-" + hash);

        if (!force && up_to_date(out, hash)) {
            std::printf("%s: up to date (%s, scene hash %s)\n", program.name.c_str(),
                        (out / "result.json").c_str(), hash.c_str());
            return 0;
        }
        if (!force && !cached.empty() && up_to_date(cached, hash)) {
            copy_run(cached, out);
            std::printf("%s: taken from the cache %s\n", program.name.c_str(), cached.c_str());
            return 0;
        }

        // An earlier result in --out is of another scene or another build: replaced, but only
        // once this run is complete.
        io::RunDirectory dir(out, true);
        io::write_file_atomic(dir.file("scene.resolved.toml"), scene.resolved_toml);
        if (threads > 0) set_thread_limit(threads);
        RunOutput output{dir.path(), !no_fields, !quiet};
        json result = run(output);

        json j;
        j["program"] = program.name;
        j["status"] = "completed";
        j["results_format"] = results_format;
        j["scene"] = scene.info.name;
        j["scene_file"] = scene.file;
        j["scene_hash"] = hash;
        j["overrides"] = sets;
        j["provenance"] = io::Provenance::collect(static_cast<int>(n_threads()), build);
        j["wall_time_s"] =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        j["history"] = "history.h5";
        j.update(result);
        io::write_json_atomic(dir.file("result.json"), j);
        dir.commit();
        if (!cached.empty()) copy_run(out, cached);
        std::printf("%s: wrote %s\n", program.name.c_str(), (out / "result.json").c_str());
        return 0;
    } catch (const SceneError& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 2;
    } catch (const io::RunDirError& e) {
        std::fprintf(stderr, "%s: %s\n", program.name.c_str(), e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: error: %s\n", program.name.c_str(), e.what());
        return 1;
    }
}

} // namespace perisif::fem
