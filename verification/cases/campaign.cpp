#include "verification/cases/campaign.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <omp.h>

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
    bool interrupted = false; ///< SIGINT/SIGTERM: the run's result.json, or its child's death
    double seconds = 0;
    std::string error;
};

/// A run's child process: the run's own program, or /bin/sh running the launcher's command line.
/// It leads its own process group, so that only the campaign decides which signal reaches it
/// (a Ctrl-C at the terminal reaches the campaign, which forwards it once to every group).
struct Child {
    std::size_t index = 0; ///< into the campaign's run list
    pid_t group = -1;      ///< the direct child's pid, which is also its process group
    int status = 0;        ///< the direct child's wait status, once reaped
    std::chrono::steady_clock::time_point t0;
};

/// Starts argv[0] (an absolute path) with stdout and stderr in `log` and stdin from /dev/null.
pid_t spawn(const std::vector<std::string>& argv, const fs::path& log) {
    // Everything the child needs is prepared before fork(): after it, only async-signal-safe
    // calls until exec.
    std::vector<char*> args;
    for (const auto& a : argv)
        args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const std::string log_file = log.string();
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error(fmt::format("fork: {}", std::strerror(errno)));
    if (pid == 0) {
        setpgid(0, 0);
        const int out = open(log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        const int in = open("/dev/null", O_RDONLY | O_CLOEXEC);
        if (out >= 0) {
            dup2(out, STDOUT_FILENO);
            dup2(out, STDERR_FILENO);
        }
        if (in >= 0) dup2(in, STDIN_FILENO);
        execv(args[0], args.data());
        const char msg[] = "perisif campaign: cannot execute the run's command\n";
        [[maybe_unused]] const auto n = write(STDERR_FILENO, msg, sizeof msg - 1);
        _exit(127);
    }
    setpgid(pid, pid); // also here, so that the group exists before a signal is forwarded to it
    return pid;
}

/// True once every process of the child's group is gone (the direct child and, the campaign
/// being their subreaper, whatever a launcher's shell left running when it exited): an
/// interrupted run has then written its result.json.
bool child_finished(Child& c) {
    for (;;) {
        int st = 0;
        const pid_t w = waitpid(-c.group, &st, WNOHANG);
        if (w > 0) {
            if (w == c.group) c.status = st;
            continue;
        }
        if (w == 0) return false;
        if (errno == EINTR) continue;
        return true; // ECHILD: none left
    }
}

/// SIGINT/SIGTERM received while the campaign runs: counted here, forwarded to every running
/// child's process group by the scheduling loop.
std::atomic<int> g_signals{0};
std::atomic<int> g_last_signal{0};
extern "C" void on_campaign_signal(int sig) {
    g_last_signal = sig;
    ++g_signals;
}

/// The campaign's signal handlers and child subreaping, for the duration of run_campaign().
struct CampaignProcess {
    CampaignProcess() {
        g_signals = 0;
        struct sigaction sa {};
        sa.sa_handler = on_campaign_signal;
        sigemptyset(&sa.sa_mask);
        sigaction(SIGINT, &sa, &old_int);
        sigaction(SIGTERM, &sa, &old_term);
        prctl(PR_SET_CHILD_SUBREAPER, 1);
    }
    ~CampaignProcess() {
        prctl(PR_SET_CHILD_SUBREAPER, 0);
        sigaction(SIGINT, &old_int, nullptr);
        sigaction(SIGTERM, &old_term, nullptr);
    }
    CampaignProcess(const CampaignProcess&) = delete;
    CampaignProcess& operator=(const CampaignProcess&) = delete;
    struct sigaction old_int {}, old_term {};
};

/// The argv of a PD or deal.II run (each with `threads` threads).
std::vector<std::string> run_command(const RunSpec& spec, const fs::path& dir,
                                     const CampaignOptions& opt, int threads) {
    const std::string scene_file = (scenes_dir() / spec.scene).string();
    std::vector<std::string> argv;
    if (spec.method == RunSpec::Method::PD) {
        if (opt.program.empty())
            throw std::runtime_error("no perisif program to run the PD runs with");
        argv = {opt.program.string(), "run", scene_file};
        for (const auto& o : spec.overrides)
            argv.insert(argv.end(), {"--set", o.key + "=" + o.value});
        argv.insert(argv.end(), {"--out", dir.string(), "--threads", std::to_string(threads),
                                 "--quiet", "--force"});
        return argv;
    }
    const char* exe = fem_program(spec.method);
    if (!exe)
        throw std::runtime_error(
            "this build has no deal.II reference programs (PERISIF_WITH_DEALII=OFF)");
    argv = {exe, "--scene", scene_file, "--out", dir.string()};
    for (const auto& o : spec.overrides)
        argv.insert(argv.end(), {"--set", o.key + "=" + o.value});
    argv.insert(argv.end(), {"--threads", std::to_string(threads)});
    return argv;
}

/// Reads a finished run's result.json into the outcome (every method).
void read_outcome(Executed& ex) {
    const fs::path& dir = ex.outcome.dir;
    if (!fs::exists(dir / "result.json")) return;
    ex.outcome.result = io::read_json(dir / "result.json");
    const std::string st = ex.outcome.result.value("status", "");
    if (st == "interrupted") ex.interrupted = true;
    ex.outcome.ok = ex.error.empty() && (st == "completed" || st == "ok");
}

/// A run's child has ended with wait status `status`. `signalled`: the campaign forwarded a
/// SIGINT/SIGTERM to it, so a run that did not complete counts as interrupted (however its
/// launcher reports the signal: a shell's 128 + n, a death by the signal, an interrupted
/// result.json).
Executed finish_run(const RunSpec& spec, const fs::path& dir, const std::string& program,
                    int status, bool signalled) {
    Executed ex;
    ex.outcome.dir = dir;
    const std::string log = dir.string() + ".log";
    if (WIFSIGNALED(status)) {
        if (WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGTERM) ex.interrupted = true;
        ex.error = fmt::format("{} killed by signal {} (log: {})", program, WTERMSIG(status), log);
    } else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        // The log's last line is the program's own message (a scene error, a refused --out).
        std::string last;
        std::ifstream in(log);
        for (std::string line; std::getline(in, line);)
            if (!line.empty()) last = line;
        ex.error = fmt::format("{} exited with status {}{} (log: {})", program,
                               WEXITSTATUS(status), last.empty() ? "" : ": " + last, log);
    }
    try {
        if (fs::exists(dir / "result.json")) {
            const auto r = io::read_json(dir / "result.json");
            // A PD run that failed numerically says why in its result.json.
            if (spec.method == RunSpec::Method::PD && !ex.error.empty() &&
                r.value("status", "") == "failed" && r.contains("failure"))
                ex.error = r["failure"].get<std::string>();
        }
        read_outcome(ex);
    } catch (const std::exception& e) {
        ex.error = e.what();
    }
    // Exit status 0 or 1 (completed; failed or interrupted with its result.json written): the
    // result.json is this run's. Otherwise (bad input, a launcher's failure) it is an earlier
    // campaign's, whose "interrupted" must not stop this one.
    if (!(WIFEXITED(status) && WEXITSTATUS(status) <= 1))
        ex.interrupted = WIFSIGNALED(status) &&
                         (WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGTERM);
    if (signalled && !ex.outcome.ok) ex.interrupted = true;
    return ex;
}

/// What the campaign does with a run before any child: a PD run already done is skipped, a
/// Computed run is evaluated here (cheap and deterministic: always recomputed, written
/// atomically); otherwise `argv` is the command to start.
struct Prepared {
    std::optional<Executed> done;
    std::vector<std::string> argv;
};

Prepared prepare_run(const RunSpec& spec, const fs::path& dir, const CampaignOptions& opt,
                     int threads) {
    Prepared p;
    const auto t0 = std::chrono::steady_clock::now();
    Executed ex;
    ex.outcome.dir = dir;
    try {
        if (spec.method == RunSpec::Method::Computed && !opt.no_run) {
            fs::create_directories(dir);
            nlohmann::json r = spec.compute();
            r["status"] = "completed";
            r["wall_time_s"] =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            io::write_json_atomic(dir / "result.json", r);
            read_outcome(ex);
        } else if (opt.no_run) {
            ex.skipped = fs::exists(dir / "result.json");
            if (!ex.skipped) ex.error = "not run (--no-run)";
            read_outcome(ex);
        } else if (spec.method == RunSpec::Method::PD &&
                   pd_done(dir, load_scene(scenes_dir() / spec.scene, spec.overrides))) {
            ex.skipped = true;
            read_outcome(ex);
        } else {
            const std::vector<std::string> argv = run_command(spec, dir, opt, threads);
            fs::create_directories(dir.parent_path());
            if (opt.launcher.empty()) {
                p.argv = argv;
            } else {
                // Several ranks for a dynamic PD run only: a quasi-static run refuses them.
                const bool dynamic =
                    spec.method == RunSpec::Method::PD &&
                    load_scene(scenes_dir() / spec.scene, spec.overrides).solver.mode ==
                        Solver::Mode::Dynamic;
                const LaunchedRun run{argv, dynamic ? opt.ranks : 1, threads, spec.name, dir};
                p.argv = {"/bin/sh", "-c", expand_launcher(opt.launcher, run)};
            }
            return p;
        }
    } catch (const std::exception& e) {
        ex.error = e.what();
    }
    ex.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    p.done = std::move(ex);
    return p;
}

/// One campaign run in the order the cases define it.
struct PlannedRun {
    std::size_t case_index = 0; ///< into cases()
    RunSpec spec;
    fs::path dir;
};

/// Runs every planned run, up to opt.jobs at once, and returns their outcomes in plan order.
/// A signal to the campaign is forwarded to every running run and starts no further run; so
/// does a run that ends interrupted. `stopped` tells whether either happened.
std::vector<Executed> execute_all(const std::vector<PlannedRun>& plan, const CampaignOptions& opt,
                                  int threads, bool& stopped) {
    const std::string level = level_name(opt.level);
    const std::size_t jobs = std::size_t(std::max(1, opt.jobs));
    std::vector<Executed> results(plan.size());
    std::vector<Child> running;
    std::size_t next = 0, finished = 0;
    int forwarded = 0;
    stopped = false;
    const auto finish = [&](std::size_t i, Executed ex) {
        ++finished;
        if (!opt.quiet)
            fmt::print(stderr, "campaign {} [{}/{}]: {} / {} ... {} ({:.1f} s){}\n", level,
                       finished, plan.size(), cases()[plan[i].case_index].name, plan[i].spec.name,
                       ex.skipped ? "up to date"
                       : ex.interrupted ? "interrupted"
                       : ex.outcome.ok  ? "done"
                                        : "FAILED",
                       ex.seconds, ex.error.empty() ? "" : ": " + ex.error);
        if (ex.interrupted) stopped = true;
        results[i] = std::move(ex);
    };
    for (;;) {
        if (const int received = g_signals.load(); received > forwarded) {
            for (const Child& c : running)
                kill(-c.group, g_last_signal.load());
            forwarded = received;
            stopped = true;
        }
        while (!stopped && next < plan.size() && running.size() < jobs) {
            const std::size_t i = next++;
            const PlannedRun& pr = plan[i];
            Prepared p = prepare_run(pr.spec, pr.dir, opt, threads);
            if (p.done) {
                finish(i, std::move(*p.done));
                continue;
            }
            Child c;
            c.index = i;
            c.t0 = std::chrono::steady_clock::now();
            try {
                c.group = spawn(p.argv, pr.dir.string() + ".log");
            } catch (const std::exception& e) {
                Executed ex;
                ex.outcome.dir = pr.dir;
                ex.error = e.what();
                finish(i, std::move(ex));
                continue;
            }
            running.push_back(c);
        }
        if (running.empty() && (stopped || next == plan.size())) break;
        bool any = false;
        for (auto it = running.begin(); it != running.end();) {
            if (!child_finished(*it)) {
                ++it;
                continue;
            }
            const PlannedRun& pr = plan[it->index];
            const std::string program =
                (pr.spec.method == RunSpec::Method::PD
                     ? std::string("perisif run")
                     : fs::path(fem_program(pr.spec.method)).filename().string()) +
                (opt.launcher.empty() ? "" : " (under the launcher)");
            Executed ex = finish_run(pr.spec, pr.dir, program, it->status, forwarded > 0);
            ex.seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - it->t0).count();
            finish(it->index, std::move(ex));
            it = running.erase(it);
            any = true;
        }
        if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (g_signals.load() > 0) stopped = true;
    return results;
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
        for (const auto& [key, value] : p.options)
            options[key] = value;
        variant = {{"dx", spec.dx}, {"m", spec.m}, {"options", options}};
    }
    const nlohmann::json res = r != runs.end() && r->second.result.is_object()
                                   ? r->second.result
                                   : nlohmann::json::object();
    // A PD result's "model" is its discretisation; a deal.II result may name its model in words.
    if (res.contains("model") && res["model"].is_object()) {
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
    j["is_reference"] = p.is_reference;
    return j;
}

} // namespace

namespace {

/// The {word} placeholders of a launcher template: `word` of lower-case letters or '_', the
/// brace not preceded by '$' (a shell's ${VAR} is the shell's). Calls f(position, length, word).
template <class F>
void for_each_placeholder(const std::string& t, F f) {
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (t[i] != '{' || (i > 0 && t[i - 1] == '$')) continue;
        std::size_t j = i + 1;
        while (j < t.size() && (std::islower(static_cast<unsigned char>(t[j])) || t[j] == '_'))
            ++j;
        if (j == i + 1 || j >= t.size() || t[j] != '}') continue;
        f(i, j + 1 - i, t.substr(i + 1, j - i - 1));
        i = j;
    }
}

constexpr std::array<std::string_view, 5> kPlaceholders = {"command", "ranks", "threads", "name",
                                                           "dir"};

} // namespace

std::string launcher_problem(const std::string& launcher) {
    std::string unknown;
    bool has_command = false;
    for_each_placeholder(launcher, [&](std::size_t, std::size_t, const std::string& w) {
        if (w == "command") has_command = true;
        if (std::find(kPlaceholders.begin(), kPlaceholders.end(), w) == kPlaceholders.end() &&
            unknown.empty())
            unknown = w;
    });
    if (!unknown.empty())
        return fmt::format("unknown placeholder {{{}}} in '{}' (expected {{command}}, {{ranks}}, "
                           "{{threads}}, {{name}}, {{dir}})",
                           unknown, launcher);
    if (!has_command)
        return fmt::format("the template '{}' has no {{command}}: expected a command line with "
                           "{{command}} where each run's command goes, e.g. 'srun -n {{ranks}} -c "
                           "{{threads}} --job-name {{name}} {{command}}'",
                           launcher);
    return "";
}

std::string expand_launcher(const std::string& launcher, const LaunchedRun& run) {
    if (const std::string problem = launcher_problem(launcher); !problem.empty())
        throw std::invalid_argument("--launcher: " + problem);
    std::string command;
    for (const auto& word : run.command)
        command += (command.empty() ? "" : " ") + shell_quote(word);
    std::string out;
    std::size_t from = 0;
    for_each_placeholder(launcher, [&](std::size_t at, std::size_t length, const std::string& w) {
        out += launcher.substr(from, at - from);
        from = at + length;
        if (w == "command") out += command;
        else if (w == "ranks") out += std::to_string(run.ranks);
        else if (w == "threads") out += std::to_string(run.threads);
        else if (w == "name") out += shell_quote(run.name);
        else if (w == "dir") out += shell_quote(run.dir.string());
    });
    return out + launcher.substr(from);
}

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

namespace {
nlohmann::json pd_overrides_json(const std::vector<Override>& overrides) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& o : overrides)
        j.push_back(o.key + "=" + o.value);
    return j;
}
} // namespace

namespace {

/// The campaign's runs in case order, with each run's spec by name.
struct Plan {
    std::vector<PlannedRun> runs;
    std::map<std::string, RunSpec> spec_by_name;
};

/// Whether the campaign runs case `c`: selected by --case (or none given) and defined for the
/// level.
bool selected(const Case& c, const CampaignOptions& opt) {
    return (opt.only.empty() || std::find(opt.only.begin(), opt.only.end(), c.name) != opt.only.end()) &&
           std::find(c.levels.begin(), c.levels.end(), opt.level) != c.levels.end();
}

/// Every selected case's runs, in case order. One registry of runs: a name shared by several
/// cases (the deal.II references, the base rate runs) must mean one spec and runs once; a
/// second, different spec under the same name is a bug.
Plan plan_runs(const CampaignOptions& opt, const fs::path& out) {
    const std::string level = level_name(opt.level);
    std::map<std::string, std::string> spec_of;
    const auto signature = [](const RunSpec& r) {
        std::string s = fmt::format("{}|{}", int(r.method), r.scene);
        for (const auto& o : r.overrides)
            s += "|" + o.key + "=" + o.value;
        return s;
    };
    Plan plan;
    for (std::size_t ci = 0; ci < cases().size(); ++ci) {
        const Case& c = cases()[ci];
        if (!selected(c, opt)) continue;
        for (const RunSpec& spec : c.runs(opt.level)) {
            if (const auto it = spec_of.find(spec.name); it != spec_of.end()) {
                if (it->second != signature(spec))
                    throw std::logic_error(fmt::format(
                        "campaign {}: case {} defines run {} differently from an earlier case ({} "
                        "against {})",
                        level, c.name, spec.name, signature(spec), it->second));
                continue;
            }
            spec_of[spec.name] = signature(spec);
            RunSpec s = spec;
            if (s.method == RunSpec::Method::PD)
                s.overrides.insert(s.overrides.end(), opt.pd_overrides.begin(),
                                   opt.pd_overrides.end());
            plan.spec_by_name[s.name] = s;
            plan.runs.push_back({ci, s, fs::absolute(out / "runs" / s.name)});
        }
    }
    return plan;
}

/// What the finished runs give: their outcomes by name, the summary's run list, the checks and
/// the study tables.
struct Verdicts {
    Runs runs;
    nlohmann::json run_list = nlohmann::json::array();
    std::vector<std::string> other_builds; ///< completed runs of another results fingerprint
    std::vector<Check> checks;
    nlohmann::json studies = nlohmann::json::array();
};

/// The summary's entry of one run.
nlohmann::json run_entry(const RunSpec& spec, const Case& c, const Executed& ex, int threads) {
    const nlohmann::json r = ex.outcome.result.is_object() ? ex.outcome.result : nlohmann::json::object();
    const bool pd = spec.method == RunSpec::Method::PD;
    const char* method = pd                                         ? "pd"
                         : spec.method == RunSpec::Method::Computed ? "computed"
                                                                    : "fem";
    nlohmann::json size = nullptr;
    if (pd && r.contains("model"))
        size = r["model"]["particles"];
    else if (!pd && r.contains("final") && r["final"].is_object())
        size = r["final"].value("n_dofs", 0);
    return {{"name", spec.name},
            {"case", c.name},
            {"method", method},
            {"dir", "runs/" + spec.name},
            {"dx", spec.dx},
            {"m", spec.m},
            {"size", size},
            {"wall_time_s", r.value("wall_time_s", ex.seconds)},
            {"threads", r.value("threads", threads)},
            {"ok", ex.outcome.ok},
            {"failure", ex.error}};
}

/// The checks case by case, as the runs were defined: a case's checks see its own runs and
/// those of the cases before it.
Verdicts judge(const Plan& plan, const std::vector<Executed>& executed, const CampaignOptions& opt,
               const fs::path& out, int threads) {
    Verdicts v;
    std::size_t p = 0;
    for (std::size_t ci = 0; ci < cases().size(); ++ci) {
        const Case& c = cases()[ci];
        if (!selected(c, opt)) continue;
        for (; p < plan.runs.size() && plan.runs[p].case_index == ci; ++p) {
            const RunSpec& spec = plan.runs[p].spec;
            const Executed& ex = executed[p];
            RunOutcome outcome = ex.outcome;
            outcome.dir = out / "runs" / spec.name;
            v.runs[spec.name] = outcome;
            v.run_list.push_back(run_entry(spec, c, ex, threads));
            // A run not written by this build (only --no-run takes one): its verdicts are that
            // build's, and the summary says so.
            const nlohmann::json& r = ex.outcome.result;
            const std::string fp =
                r.is_object() && r.contains("provenance") && r["provenance"].is_object()
                    ? r["provenance"].value("results_fingerprint", "")
                    : "";
            if (ex.outcome.ok && spec.method != RunSpec::Method::Computed &&
                fp != build_info::results_fingerprint)
                v.other_builds.push_back(spec.name);
        }
        for (Check& ch : c.checks(v.runs, opt.level)) {
            ch.case_name = c.name;
            ch.id = c.name + "." + ch.id;
            v.checks.push_back(std::move(ch));
        }
        if (c.tables)
            for (const StudyTable& t : c.tables(v.runs, opt.level)) {
                nlohmann::json j = to_json(t);
                j["case"] = c.name;
                v.studies.push_back(std::move(j));
            }
    }
    // Each run's error for the accuracy-against-cost chart: the relative error of its primary
    // check.
    for (auto& entry : v.run_list)
        for (const Check& c : v.checks)
            if (c.primary && c.run == entry["name"] && std::isfinite(c.value) &&
                std::isfinite(c.reference.value) && c.reference.value != 0)
                entry["rel_error"] = c.tolerance.kind == Tolerance::Kind::AtMost
                                         ? c.value
                                         : std::abs(c.value - c.reference.value) /
                                               std::abs(c.reference.value);
    return v;
}

/// The accuracy-against-cost points, once every run is done: a case may chart runs that a later
/// case defines (the 3D slab runs of the model-equivalence study).
nlohmann::json cost_points_json(const Plan& plan, const Runs& runs, const CampaignOptions& opt) {
    nlohmann::json out = nlohmann::json::array();
    for (const Case& c : cases())
        if (c.cost_points && selected(c, opt))
            for (const CostPoint& p : c.cost_points(runs, opt.level))
                out.push_back(cost_point_json(p, plan.spec_by_name, runs));
    return out;
}

/// The checks as summary.json lists them, with the counts of those that pass and that count.
struct CheckCounts {
    nlohmann::json list = nlohmann::json::array();
    std::size_t passed = 0, counted = 0;
};
CheckCounts checks_json(const std::vector<Check>& checks, const std::string& level) {
    CheckCounts out;
    std::set<std::string> ids;
    for (const Check& c : checks) {
        if (!ids.insert(c.id).second)
            throw std::logic_error(fmt::format("campaign {}: two checks share the id {}", level, c.id));
        out.list.push_back(to_json(c));
        out.counted += c.counted();
        out.passed += c.counted() && c.pass;
    }
    return out;
}

/// The verdicts on stderr, one line per check.
void print_verdicts(const Verdicts& v, const CheckCounts& n, const std::string& level, double wall) {
    if (!v.other_builds.empty())
        fmt::print(stderr,
                   "\ncampaign {}: {} of its runs were written by another build (results "
                   "fingerprint): their checks are that build's, not this one's\n",
                   level, v.other_builds.size());
    fmt::print(stderr, "\ncampaign {}: {} of {} checks pass, {} reported ({:.0f} s)\n", level,
               n.passed, n.counted, v.checks.size() - n.counted, wall);
    for (const Check& c : v.checks)
        fmt::print(stderr, "  {} {:<11} {:<56} value {:<12.5g} reference {:<12.5g} ({})\n",
                   c.verdict(), kind_name(c.kind), c.id, c.value, c.reference.value,
                   c.reference.source);
}

} // namespace

int run_campaign(const CampaignOptions& opt) {
    if (const std::string problem = launcher_problem(opt.launcher);
        !opt.launcher.empty() && !problem.empty())
        throw std::invalid_argument("--launcher: " + problem);
    const auto t0 = std::chrono::steady_clock::now();
    const std::string level = level_name(opt.level);
    const fs::path out = opt.out.empty() ? fs::path("runs") / ("campaign-" + level) : opt.out;
    if (opt.threads > 0) omp_set_num_threads(opt.threads);
    // Every run gets this many threads, whatever opt.jobs is: a run's result never depends on
    // how many others run beside it.
    const int threads = omp_get_max_threads();
    const Plan plan = plan_runs(opt, out);
    // --set overrides name scene keys: a bad one is a scene error (exit 2) before anything is
    // written, not a failure of every PD run.
    if (!opt.pd_overrides.empty())
        for (const PlannedRun& pr : plan.runs)
            if (pr.spec.method == RunSpec::Method::PD) {
                (void)load_scene(scenes_dir() / pr.spec.scene, pr.spec.overrides);
                break;
            }
    // No verdict of an earlier campaign may survive this one: the summary and the report are
    // written anew or not at all.
    fs::remove(out / "summary.json");
    fs::remove_all(out / "report");
    fs::create_directories(out / "runs");

    std::vector<Executed> executed;
    {
        const CampaignProcess process;
        bool stopped = false;
        executed = execute_all(plan.runs, opt, threads, stopped);
        // An interrupted run (SIGINT/SIGTERM) stops the campaign: the same command resumes it,
        // skipping the completed runs.
        if (stopped) {
            std::vector<std::string> names;
            for (std::size_t i = 0; i < plan.runs.size(); ++i)
                if (executed[i].interrupted) names.push_back(plan.runs[i].spec.name);
            fmt::print(stderr,
                       "campaign {}: interrupted{}; run the same command again to resume "
                       "(completed runs are kept and skipped)\n",
                       level, names.empty() ? "" : " during " + fmt::format("{}", fmt::join(names, ", ")));
            return 130;
        }
    }

    const Verdicts v = judge(plan, executed, opt, out, threads);
    nlohmann::json cost_json = cost_points_json(plan, v.runs, opt);
    const CheckCounts n = checks_json(v.checks, level);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const io::Provenance prov = io::Provenance::collect(omp_get_max_threads(), io::this_build());
    nlohmann::json summary = {
        {"campaign", level},         {"git_commit", prov.git_commit},
        {"results_fingerprint", prov.results_fingerprint},
        {"date_utc", prov.date_utc}, {"machine", prov.cpu_model + " (" + prov.hostname + ")"},
        {"threads", prov.threads},   {"wall_time_s", wall},
        {"checks", n.list},          {"runs", v.run_list},
        {"studies", v.studies},      {"accuracy_cost", std::move(cost_json)},
        {"pd_overrides", pd_overrides_json(opt.pd_overrides)},
        {"no_run", opt.no_run},      {"runs_of_other_builds", v.other_builds},
        {"passed", n.passed},
        {"total", n.counted},        {"reported", v.checks.size() - n.counted}};
    io::write_json_atomic(out / "summary.json", summary);

    print_verdicts(v, n, level, wall);
    if (opt.report) {
        if (make_report(out / "report", {out}) == 0)
            fmt::print(stderr, "report: {}\n", (out / "report" / "index.html").string());
        else
            fmt::print(stderr, "report: the generator failed (summary.json is complete)\n");
    }
    // The plain closing line (also read by CI's log reader).
    fmt::print("{} passed, {} failed\n", n.passed, n.counted - n.passed);
    return n.passed == n.counted && n.counted > 0 ? 0 : 1;
}

} // namespace perisif::verification
