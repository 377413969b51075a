#include "io/json_result.hpp"

#include "io/atomic_file.hpp"

#include <array>
#include <ctime>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

#include <fmt/format.h>
#include <fmt/std.h>

namespace perisif::io {

void write_json_atomic(const std::filesystem::path& path, const nlohmann::json& json, int indent) {
    auto text = json.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
    text += '\n';
    write_file_atomic(path, text);
}

nlohmann::json read_json(const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(fmt::format("cannot read {}", path));
    try {
        return nlohmann::json::parse(in);
    } catch (const nlohmann::json::parse_error& e) {
        throw std::runtime_error(fmt::format("cannot parse {}: {}", path, e.what()));
    }
}

std::string utc_now_iso8601() {
    const std::time_t now = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&now, &tm);
    std::array<char, 32> buf{};
    std::strftime(buf.data(), buf.size(), "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf.data();
}

std::string cpu_model_name() {
    std::ifstream in("/proc/cpuinfo");
    for (std::string line; std::getline(in, line);) {
        if (!line.starts_with("model name")) continue;
        const auto colon = line.find(':');
        if (colon == std::string::npos) continue;
        const auto start = line.find_first_not_of(" \t", colon + 1);
        if (start == std::string::npos) continue;
        return line.substr(start);
    }
    return "unknown"; // e.g. aarch64, whose cpuinfo has no model name
}

std::string host_name() {
    std::array<char, 256> buf{};
    if (gethostname(buf.data(), buf.size() - 1) != 0) return "unknown";
    return buf.data();
}

Provenance Provenance::collect(int threads, const BuildStamp& build) {
    Provenance p;
    p.git_commit = build.git_commit;
    p.results_fingerprint = build.results_fingerprint;
    p.build_type = build.build_type;
    p.compiler = build.compiler;
    p.hostname = host_name();
    p.date_utc = utc_now_iso8601();
    p.cpu_model = cpu_model_name();
    p.threads = threads;
    return p;
}

void to_json(nlohmann::json& j, const Provenance& p) {
    j = nlohmann::json{{"git_commit", p.git_commit},
                       {"results_fingerprint", p.results_fingerprint},
                       {"build_type", p.build_type},
                       {"compiler", p.compiler},     {"hostname", p.hostname},
                       {"date_utc", p.date_utc},     {"cpu_model", p.cpu_model},
                       {"threads", p.threads}};
}

void from_json(const nlohmann::json& j, Provenance& p) {
    j.at("git_commit").get_to(p.git_commit);
    p.results_fingerprint = j.value("results_fingerprint", "");
    j.at("build_type").get_to(p.build_type);
    j.at("compiler").get_to(p.compiler);
    j.at("hostname").get_to(p.hostname);
    j.at("date_utc").get_to(p.date_utc);
    j.at("cpu_model").get_to(p.cpu_model);
    j.at("threads").get_to(p.threads);
}

} // namespace perisif::io
