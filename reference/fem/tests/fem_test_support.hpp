#pragma once
// Shared by the FEM tests: the scene files (one definition of each case, shared with the
// peridynamic runs) and running the programs as a user would.
#include "scene/scene.hpp"

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace perisif::fem::testing {

inline std::string scene_path(const std::string& name) {
    return std::string(PERISIF_SOURCE_DIR) + "/verification/scenes/" + name;
}

inline Scene scene(const std::string& name, const std::vector<Override>& overrides = {}) {
    return load_scene(scene_path(name), overrides);
}

/// Run a program; returns its exit status, stdout+stderr in `log`. The log file is named by
/// this process's id and a count: ctest runs the tests as concurrent processes, and a name that
/// is the same in two of them (the unseeded std::rand()'s, say) lets one test read or remove
/// the other's log.
inline int run(const std::string& command, std::string* log = nullptr) {
    static int count = 0;
    const std::filesystem::path out =
        std::filesystem::temp_directory_path() /
        ("perisif_fem_test_" + std::to_string(::getpid()) + "_" + std::to_string(count++) + ".log");
    const int rc = std::system((command + " > " + out.string() + " 2>&1").c_str());
    if (log) {
        std::ifstream in(out);
        log->assign(std::istreambuf_iterator<char>(in), {});
    }
    std::filesystem::remove(out);
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

inline nlohmann::json read_json(const std::filesystem::path& file) {
    std::ifstream in(file);
    return nlohmann::json::parse(in);
}

} // namespace perisif::fem::testing
