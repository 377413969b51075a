#pragma once
// result.json and friends: atomic JSON writes and the provenance block every result carries.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace perisif::io {

// Writes json.dump(indent) + '\n' to path + ".tmp" and renames it over `path`. NaN/Inf are
// written as null (JSON has no NaN); invalid UTF-8 in strings is replaced, not fatal.
// Throws std::runtime_error naming `path`.
void write_json_atomic(const std::filesystem::path& path, const nlohmann::json& json,
                       int indent = 2);

// Parses a JSON file; throws std::runtime_error naming `path` if missing or malformed.
nlohmann::json read_json(const std::filesystem::path& path);

// Where and how a result was produced. The build fields come from the caller (the generated
// build_info.hpp) because this module does not include other project headers.
/// The build that wrote a result: commit, results fingerprint (cmake/build_info.cmake), build
/// type and compiler. Programs fill it from their generated build_info.hpp.
struct BuildStamp {
    std::string git_commit, results_fingerprint, build_type, compiler;
};

struct Provenance {
    std::string git_commit;
    std::string results_fingerprint; ///< a run is reused only by a build with the same one
    std::string build_type;
    std::string compiler;
    std::string hostname;
    std::string date_utc; // ISO 8601, e.g. 2024-05-01T12:34:56Z
    std::string cpu_model;
    int threads = 0;

    static Provenance collect(int threads, const BuildStamp& build);
};

void to_json(nlohmann::json& j, const Provenance& p);
void from_json(const nlohmann::json& j, Provenance& p);

// Helpers used by collect(), exposed for tests and other writers.
std::string utc_now_iso8601();
std::string cpu_model_name(); // "model name" of /proc/cpuinfo, "unknown" if absent
std::string host_name();      // gethostname, "unknown" on failure

} // namespace perisif::io
