#include "verification/cases/campaign.hpp"

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <sys/wait.h>

#include <fmt/format.h>
#include <omp.h>

#include "simulation/run.hpp"
#include "io/json_result.hpp"
#include "io/this_build.hpp"
#include "perisif/build_info.hpp"

namespace fs = std::filesystem;

namespace perisif::verification {

const char* level_name(Level level) {
    switch (level) {
    case Level::Quick:
        return "quick";
    case Level::Full:
        return "full";
    case Level::Stability:
        return "stability";
    }
    return "?";
}

const io::History& RunOutcome::history() const {
    if (!history_) history_ = io::History::read_h5(dir / "history.h5");
    return *history_;
}

const Scene& RunOutcome::scene() const {
    if (!scene_) {
        // PD runs and the deal.II references both write the resolved scene; older deal.II run
        // directories named it scene.toml.
        fs::path f = dir / "scene.resolved.toml";
        if (!fs::exists(f)) f = dir / "scene.toml";
        std::ifstream in(f);
        if (!in) throw std::runtime_error("no resolved scene in " + dir.string());
        std::stringstream ss;
        ss << in.rdbuf();
        scene_ = parse_scene(ss.str(), f.string());
    }
    return *scene_;
}

namespace {

fs::path scenes_dir() {
    return fs::path(build_info::source_dir) / "verification" / "scenes";
}

std::string read_text(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

/// A PD run is done when its directory holds a completed result of the same resolved scene,
/// written by a build with this build's results fingerprint (any change to the solver, committed
/// or not, reruns it).
bool pd_done(const fs::path& dir, const Scene& scene) {
    if (!fs::exists(dir / "result.json") || !fs::exists(dir / "scene.resolved.toml")) return false;
    try {
        const auto r = io::read_json(dir / "result.json");
        return r.value("status", "") == "completed" &&
               r.contains("provenance") &&
               r["provenance"].value("results_fingerprint", "") ==
                   build_info::results_fingerprint &&
               read_text(dir / "scene.resolved.toml") == scene.resolved_toml;
    } catch (const std::exception&) {
        return false;
    }
}

std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s)
        q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

const char* fem_program(RunSpec::Method m) {
#ifdef PERISIF_FEM_EDGE_CRACK
    if (m == RunSpec::Method::FemEdgeCrack) return PERISIF_FEM_EDGE_CRACK;
#endif
#ifdef PERISIF_FEM_KALTHOFF
    if (m == RunSpec::Method::FemKalthoff) return PERISIF_FEM_KALTHOFF;
#endif
#ifdef PERISIF_FEM_PRESSURIZED
    if (m == RunSpec::Method::FemPressurized) return PERISIF_FEM_PRESSURIZED;
    if (m == RunSpec::Method::FemPressurizedRamps) return PERISIF_FEM_PRESSURIZED_RAMPS;
#endif
    return nullptr;
}

struct Executed {
    RunOutcome outcome;
    bool skipped = false;
    bool interrupted = false; ///< SIGINT/SIGTERM: the run's result.json, or the FEM child's death
    double seconds = 0;
    std::string error;
};

Executed execute(const RunSpec& spec, const fs::path& dir, const CampaignOptions& opt) {
    Executed ex;
    ex.outcome.dir = dir;
    const auto t0 = std::chrono::steady_clock::now();
    const fs::path scene_file = scenes_dir() / spec.scene;
    try {
        if (spec.method == RunSpec::Method::PD) {
            const Scene scene = load_scene(scene_file, spec.overrides);
            if (pd_done(dir, scene)) {
                ex.skipped = true;
            } else {
                RunOptions ro;
                ro.scene_file = scene_file;
                ro.overrides = spec.overrides;
                ro.out_dir = dir;
                ro.threads = opt.threads;
                ro.quiet = true;
                ro.force = true;
                const RunSummary s = run_scene(ro);
                if (!s.ok) ex.error = s.failure;
            }
        } else if (spec.method == RunSpec::Method::Computed) {
            // Cheap and deterministic: always recomputed, written atomically.
            fs::create_directories(dir);
            nlohmann::json r = spec.compute();
            r["status"] = "completed";
            r["wall_time_s"] =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            io::write_json_atomic(dir / "result.json", r);
        } else {
            const char* exe = fem_program(spec.method);
            if (!exe)
                throw std::runtime_error(
                    "this build has no deal.II reference programs (PERISIF_WITH_DEALII=OFF)");
            std::string cmd = shell_quote(exe) + " --scene " + shell_quote(scene_file.string()) +
                              " --out " + shell_quote(dir.string());
            for (const auto& o : spec.overrides)
                cmd += " --set " + shell_quote(o.key + "=" + o.value);
            cmd += " > " + shell_quote((dir.string() + ".log")) + " 2>&1";
            fs::create_directories(dir.parent_path());
            const int rc = std::system(cmd.c_str());
            // std::system ignores SIGINT in the caller: a Ctrl-C reaches the child only.
            if (WIFSIGNALED(rc) && (WTERMSIG(rc) == SIGINT || WTERMSIG(rc) == SIGTERM))
                ex.interrupted = true;
            if (WIFSIGNALED(rc))
                ex.error = fmt::format("{} killed by signal {} (log: {}.log)", exe, WTERMSIG(rc),
                                       dir.string());
            else if (!WIFEXITED(rc) || WEXITSTATUS(rc) != 0)
                ex.error = fmt::format("{} exited with status {} (log: {}.log)", exe,
                                       WEXITSTATUS(rc), dir.string());
        }
        if (fs::exists(dir / "result.json")) {
            ex.outcome.result = io::read_json(dir / "result.json");
            const std::string st = ex.outcome.result.value("status", "");
            ex.outcome.ok = ex.error.empty() && (st == "completed" || st == "ok");
        }
    } catch (const std::exception& e) {
        ex.error = e.what();
    }
    ex.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return ex;
}

nlohmann::json to_json(const StudyTable& t) {
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& r : t.rows) {
        nlohmann::json values = nlohmann::json::array();
        for (double v : r.values)
            values.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr));
        rows.push_back(
            {{"parameter", r.parameter}, {"values", values}, {"works", r.works}, {"note", r.note}});
    }
    return {{"name", t.name},           {"title", t.title},     {"method", t.method},
            {"parameter", t.parameter}, {"columns", t.columns}, {"rows", rows},
            {"criterion", t.criterion}};
}

nlohmann::json number_or_null(double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

/// A cost point with the run's variant and cost (the point's own for a deal.II level).
nlohmann::json cost_point_json(const CostPoint& p, const std::map<std::string, RunSpec>& specs,
                               const Runs& runs) {
    nlohmann::json j = {{"quantity", p.quantity},
                        {"run", p.run},
                        {"family", p.family},
                        {"level", p.level},
                        {"error", number_or_null(p.error)},
                        {"reference", number_or_null(p.reference.value)},
                        {"reference_source", p.reference.source},
                        {"reference_error", number_or_null(p.reference_error)}};
    const auto s = specs.find(p.run);
    const auto r = runs.find(p.run);
    nlohmann::json variant = nlohmann::json::object();
    if (s != specs.end()) {
        const RunSpec& spec = s->second;
        j["method"] = spec.method == RunSpec::Method::PD ? "pd" : "fem";
        nlohmann::json options = nlohmann::json::object();
        for (const auto& o : spec.overrides)
            if (o.key != "discretization.dx" && o.key != "discretization.m") options[o.key] = o.value;
        variant = {{"dx", spec.dx}, {"m", spec.m}, {"options", options}};
    }
    const nlohmann::json res = r != runs.end() && r->second.result.is_object()
                                   ? r->second.result
                                   : nlohmann::json::object();
    if (res.contains("model")) {
        variant["dimension"] = res["model"].value("dimension", 2);
        j["particles"] = res["model"].value("particles", 0);
        j["bonds"] = res["model"].value("bonds", 0.0);
        j["steps"] = res.value("steps", 0);
    } else {
        variant["dimension"] = 2;
    }
    j["variant"] = variant;
    j["threads"] = res.value("threads", res.contains("provenance")
                                            ? res["provenance"].value("threads", 0)
                                            : 0);
    j["wall_time_s"] = number_or_null(std::isfinite(p.wall_time_s) ? p.wall_time_s
                                                                   : res.value("wall_time_s", NAN));
    if (std::isfinite(p.size)) j["dofs"] = p.size;
    return j;
}

} // namespace

int make_report(const fs::path& out, const std::vector<fs::path>& inputs) {
    const fs::path script = fs::path(build_info::source_dir) / "reports" / "perisif_report.py";
    if (!fs::exists(script)) {
        fmt::print(stderr, "perisif: report generator {} not found\n", script.string());
        return 1;
    }
    std::string cmd = "/usr/bin/python3 " + shell_quote(script.string()) +
                      " --check --quiet --out " + shell_quote(out.string());
    for (const auto& i : inputs)
        cmd += " " + shell_quote(i.string());
    const int rc = std::system(cmd.c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : 1;
}

int run_campaign(const CampaignOptions& opt) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::string level = level_name(opt.level);
    const fs::path out = opt.out.empty() ? fs::path("runs") / ("campaign-" + level) : opt.out;
    fs::create_directories(out / "runs");
    if (opt.threads > 0) omp_set_num_threads(opt.threads);
    // No verdict of an earlier campaign may survive this one: the summary and the report are
    // written anew or not at all.
    fs::remove(out / "summary.json");
    fs::remove_all(out / "report");

    Runs runs;
    // One registry of runs: a name shared by several cases (the deal.II references, the base
    // rate runs) must mean one spec; a second, different spec under the same name is a bug.
    std::map<std::string, std::string> spec_of;
    const auto signature = [](const RunSpec& r) {
        std::string s = fmt::format("{}|{}", int(r.method), r.scene);
        for (const auto& o : r.overrides)
            s += "|" + o.key + "=" + o.value;
        return s;
    };
    nlohmann::json run_list = nlohmann::json::array();
    std::vector<Check> checks;
    nlohmann::json studies = nlohmann::json::array();
    std::vector<CostPoint> points;
    std::map<std::string, RunSpec> spec_by_name;
    for (const Case& c : cases()) {
        if (!opt.only.empty() &&
            std::find(opt.only.begin(), opt.only.end(), c.name) == opt.only.end())
            continue;
        if (std::find(c.levels.begin(), c.levels.end(), opt.level) == c.levels.end()) continue;
        for (const RunSpec& spec : c.runs(opt.level)) {
            // A run shared by several cases (the deal.II references) runs once per campaign.
            if (const auto it = spec_of.find(spec.name); it != spec_of.end()) {
                if (it->second != signature(spec))
                    throw std::logic_error(fmt::format(
                        "campaign {}: case {} defines run {} differently from an earlier case ({} "
                        "against {})",
                        level, c.name, spec.name, signature(spec), it->second));
                continue;
            }
            spec_of[spec.name] = signature(spec);
            spec_by_name[spec.name] = spec;
            if (!opt.quiet)
                fmt::print(stderr, "campaign {}: {} / {} ...", level, c.name, spec.name);
            const Executed ex = execute(spec, out / "runs" / spec.name, opt);
            if (!opt.quiet)
                fmt::print(stderr, " {} ({:.1f} s){}\n",
                           ex.skipped ? "up to date" : (ex.outcome.ok ? "done" : "FAILED"),
                           ex.seconds, ex.error.empty() ? "" : ": " + ex.error);
            // An interrupted run (SIGINT/SIGTERM) stops the campaign: the same command resumes
            // it, skipping the completed runs.
            if (ex.interrupted || (ex.outcome.result.is_object() &&
                                   ex.outcome.result.value("status", "") == "interrupted")) {
                fmt::print(stderr,
                           "campaign {}: interrupted during {}; run the same command again to "
                           "resume (completed runs are kept and skipped)\n",
                           level, spec.name);
                return 130;
            }
            runs[spec.name] = ex.outcome;
            const nlohmann::json r =
                ex.outcome.result.is_object() ? ex.outcome.result : nlohmann::json::object();
            const bool pd = spec.method == RunSpec::Method::PD;
            const char* method = pd                                         ? "pd"
                                 : spec.method == RunSpec::Method::Computed ? "computed"
                                                                            : "fem";
            nlohmann::json size = nullptr;
            if (pd && r.contains("model"))
                size = r["model"]["particles"];
            else if (!pd && r.contains("final") && r["final"].is_object())
                size = r["final"].value("n_dofs", 0);
            run_list.push_back({{"name", spec.name},
                                {"case", c.name},
                                {"method", method},
                                {"dir", "runs/" + spec.name},
                                {"dx", spec.dx},
                                {"m", spec.m},
                                {"size", size},
                                {"wall_time_s", r.value("wall_time_s", ex.seconds)},
                                {"threads", r.value("threads", omp_get_max_threads())},
                                {"ok", ex.outcome.ok},
                                {"failure", ex.error}});
        }
        for (Check& ch : c.checks(runs, opt.level)) {
            ch.case_name = c.name;
            ch.id = c.name + "." + ch.id;
            checks.push_back(std::move(ch));
        }
        if (c.tables)
            for (const StudyTable& t : c.tables(runs, opt.level)) {
                nlohmann::json j = to_json(t);
                j["case"] = c.name;
                studies.push_back(std::move(j));
            }
    }
    // Each run's error for the accuracy-against-cost chart: the relative error of its primary
    // check.
    for (auto& entry : run_list)
        for (const Check& c : checks)
            if (c.primary && c.run == entry["name"] && std::isfinite(c.value) &&
                std::isfinite(c.reference.value) && c.reference.value != 0)
                entry["rel_error"] = c.tolerance.kind == Tolerance::Kind::AtMost
                                         ? c.value
                                         : std::abs(c.value - c.reference.value) /
                                               std::abs(c.reference.value);

    // The cost points once every run is done: a case may chart runs that a later case defines
    // (the 3D slab runs of the model-equivalence study).
    for (const Case& c : cases())
        if (c.cost_points &&
            (opt.only.empty() || std::find(opt.only.begin(), opt.only.end(), c.name) != opt.only.end()) &&
            std::find(c.levels.begin(), c.levels.end(), opt.level) != c.levels.end())
            for (CostPoint& p : c.cost_points(runs, opt.level))
                points.push_back(std::move(p));
    nlohmann::json cost_json = nlohmann::json::array();
    for (const CostPoint& p : points)
        cost_json.push_back(cost_point_json(p, spec_by_name, runs));

    nlohmann::json checks_json = nlohmann::json::array();
    std::size_t passed = 0, counted = 0;
    std::set<std::string> ids;
    for (const Check& c : checks) {
        if (!ids.insert(c.id).second)
            throw std::logic_error(fmt::format("campaign {}: two checks share the id {}", level, c.id));
        checks_json.push_back(to_json(c));
        counted += c.counted();
        passed += c.counted() && c.pass;
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const io::Provenance prov = io::Provenance::collect(omp_get_max_threads(), io::this_build());
    nlohmann::json summary = {
        {"campaign", level},         {"git_commit", prov.git_commit},
        {"results_fingerprint", prov.results_fingerprint},
        {"date_utc", prov.date_utc}, {"machine", prov.cpu_model + " (" + prov.hostname + ")"},
        {"threads", prov.threads},   {"wall_time_s", wall},
        {"checks", checks_json},     {"runs", run_list},
        {"studies", studies},        {"accuracy_cost", cost_json},
        {"passed", passed},
        {"total", counted},          {"reported", checks.size() - counted}};
    io::write_json_atomic(out / "summary.json", summary);

    fmt::print(stderr, "\ncampaign {}: {} of {} checks pass, {} reported ({:.0f} s)\n", level,
               passed, counted, checks.size() - counted, wall);
    for (const Check& c : checks)
        fmt::print(stderr, "  {} {:<11} {:<56} value {:<12.5g} reference {:<12.5g} ({})\n",
                   c.verdict(), kind_name(c.kind), c.id, c.value, c.reference.value,
                   c.reference.source);
    if (opt.report) {
        if (make_report(out / "report", {out}) == 0)
            fmt::print(stderr, "report: {}\n", (out / "report" / "index.html").string());
        else
            fmt::print(stderr, "report: the generator failed (summary.json is complete)\n");
    }
    // The plain closing line (also read by CI's log reader).
    fmt::print("{} passed, {} failed\n", passed, counted - passed);
    return passed == counted && counted > 0 ? 0 : 1;
}

} // namespace perisif::verification
