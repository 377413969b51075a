// perisif: the command-line program. Exit status 0 on success, 1 when a run fails numerically
// or a campaign check fails, 2 on bad input (scene, --set, output directory). Under an MPI
// launcher (`mpirun -np N perisif run SCENE`) every rank runs the same command; rank 0 alone
// reports, and all ranks exit with the same status.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "simulation/post.hpp"
#include "simulation/run.hpp"
#include "io/particle_frames.hpp"
#include "io/run_dir.hpp"
#include "parallel/comm.hpp"
#include "perisif/build_info.hpp"
#include "verification/cases/campaign.hpp"

namespace {

std::vector<perisif::Override> parse_overrides(const std::vector<std::string>& sets) {
    std::vector<perisif::Override> out;
    for (const auto& s : sets) {
        const auto eq = s.find('=');
        if (eq == std::string::npos || eq == 0)
            throw perisif::SceneError("--set", 0, s, "expected section.key=value");
        out.push_back({s.substr(0, eq), s.substr(eq + 1)});
    }
    return out;
}

/// `perisif run SCENE`: one scene, its run directory.
struct RunCommand {
    CLI::App* cmd = nullptr;
    perisif::RunOptions ro;
    std::vector<std::string> sets;
    std::string scene, out, restart;

    explicit RunCommand(CLI::App& app) {
        cmd = app.add_subcommand("run", "Run one scene file and write its run directory");
        cmd->add_option("scene", scene, "Scene file (TOML; see docs/scene-format.md)");
        cmd->add_option("--restart", restart,
                        "Continue the interrupted run in DIR from its checkpoint.h5")
            ->excludes(cmd->get_option("scene"));
        cmd->add_option("--set", sets,
                        "Override a scene key, e.g. --set material.E=2.1e11 (repeatable)");
        cmd->add_option("--out", out,
                        "Run directory (default runs/<scene name>); written as DIR.partial-PID "
                        "and renamed when complete");
        cmd->add_option("--threads", ro.threads,
                        "OpenMP threads (default: OMP_NUM_THREADS or all cores)")
            ->check(CLI::Range(1, 1024));
        cmd->add_flag("--quiet", ro.quiet, "No progress output");
        // Test hook (hidden): behave as if interrupted after this step, writing the checkpoint.
        cmd->add_option("--stop-after-step", ro.stop_after_step)->group("");
        cmd->add_flag(
            "--force", ro.force,
            "Replace an existing completed run directory (only once the new run is complete)");
    }
    int execute(bool root) {
        if (scene.empty() && restart.empty())
            throw perisif::SceneError("(command line)", 0, "scene",
                                      "give a scene file or --restart DIR");
        ro.scene_file = scene;
        ro.out_dir = out;
        ro.restart = restart;
        ro.overrides = parse_overrides(sets);
        const perisif::RunSummary s = perisif::run_scene(ro);
        if (s.ok) return 0;
        if (root)
            fmt::print(stderr, "perisif: run failed: {} (result.json in {})\n", s.failure,
                       s.dir.string());
        return 1;
    }
};

/// `perisif campaign LEVEL`: every case's runs, checks, summary.json and the report.
struct CampaignCommand {
    CLI::App* cmd = nullptr;
    perisif::verification::CampaignOptions co;
    std::string level, out;
    std::vector<std::string> sets;
    bool no_report = false;

    explicit CampaignCommand(CLI::App& app) {
        cmd = app.add_subcommand("campaign",
                                 "Run a verification campaign: every case's runs (resumable: "
                                 "completed runs are skipped), checks, summary.json, report");
        cmd->add_option("level", level,
                        "quick (coarse, ≤ 10 min on 2 cores), full (the paper's studies) or "
                        "stability (where the methods fail)")
            ->required()
            ->check(CLI::IsMember({"quick", "full", "stability"}));
        cmd->add_option("--out", out, "Campaign directory (default runs/campaign-<level>)");
        cmd->add_option("--threads", co.threads,
                        "Threads of each run, PD and deal.II (default: OMP_NUM_THREADS or all "
                        "cores); --jobs N runs N such runs at once")
            ->check(CLI::Range(1, 1024));
        cmd->add_option("--jobs", co.jobs,
                        "Runs at once (default 1), each with --threads threads: give --threads = "
                        "cores / N")
            ->check(CLI::Range(1, 1024));
        cmd->add_option("--launcher", co.launcher,
                        "Hand every PD and deal.II run's command to this template, run by "
                        "/bin/sh, e.g. 'srun -n {ranks} -c {threads} --job-name {name} {command}' "
                        "(placeholders: {command} the run's command, shell-quoted; {ranks}; "
                        "{threads}; {name} the run's name; {dir} its directory)")
            ->check([](const std::string& t) { return perisif::verification::launcher_problem(t); });
        cmd->add_option("--ranks", co.ranks,
                        "MPI ranks of each dynamic PD run (default 1), through --launcher, whose "
                        "{ranks} it fills: e.g. --launcher 'mpirun -np {ranks} {command}' or "
                        "'srun -n {ranks} -c {threads} {command}'")
            ->check(CLI::Range(1, 65536));
        cmd->add_option("--case", co.only, "Only these cases (repeatable)");
        cmd->add_option("--set", sets,
                        "Override a scene key of every PD run, e.g. --set "
                        "material.kinematics=linear (repeatable; deal.II runs keep their scenes)");
        cmd->add_flag("--no-report", no_report, "Skip the HTML report");
        cmd->add_flag("--quiet", co.quiet, "Only the summary");
        cmd->add_flag("--no-run", co.no_run,
                      "Run nothing: write summary.json and the report from the run directories "
                      "as they stand, whatever build wrote them");
    }
    int execute(const char* argv0) {
        using perisif::verification::Level;
        co.level = level == "quick" ? Level::Quick : level == "full" ? Level::Full : Level::Stability;
        co.out = out;
        if (co.ranks > 1 && co.launcher.empty())
            throw perisif::SceneError("(command line)", 0, "--ranks",
                                      "several ranks per run need --launcher with {ranks}, e.g. "
                                      "--launcher 'mpirun -np {ranks} {command}'");
        // The PD runs are children running this very program, so that their results carry the
        // fingerprint the campaign compares on resume (and the campaign library never links the
        // program: it only knows its path). An absolute path: a launcher may start the run on
        // another node of a shared filesystem.
        std::error_code ec;
        co.program = std::filesystem::canonical("/proc/self/exe", ec);
        if (ec) co.program = std::filesystem::absolute(argv0);
        co.report = !no_report;
        co.pd_overrides = parse_overrides(sets);
        return perisif::verification::run_campaign(co);
    }
};

/// `perisif post`: another code's particle states through the J-integral on a scene's lattice.
struct PostCommand {
    CLI::App* cmd = nullptr;
    perisif::PostOptions po;
    std::vector<std::string> sets, dumps, fields;
    std::string scene, out, log;

    explicit PostCommand(CLI::App& app) {
        cmd = app.add_subcommand(
            "post", "Post-process another code's particle states (LAMMPS text dumps, or .vtu/.pvd "
                    "frames in the exchange format of docs/exchange-format.md) on a scene's "
                    "lattice and bonds: the J-integral, K_I, K_II and the fields, in a run "
                    "directory like `perisif run` writes");
        auto* lammps = cmd->add_option("--lammps", dumps,
                                       "LAMMPS text dumps (dump custom; any number of files and "
                                       "frames, taken by increasing timestep)");
        cmd->add_option("--fields", fields,
                        "Frames in the exchange format: .vtu files or a .pvd collection")
            ->excludes(lammps);
        cmd->add_option("--scene", scene, "The scene the frames were computed from")->required();
        cmd->add_option("--set", sets, "Override a scene key, as for run (repeatable)");
        cmd->add_option("--out", out, "Run directory (default runs/<scene name>-post)");
        cmd->add_option("--lammps-log", log,
                        "The LAMMPS log of the run (its version and loop time go into result.json)");
        cmd->add_option("--code", po.code, "Name of the code that wrote the frames (result.json)");
        cmd->add_option("--threads", po.threads, "OpenMP threads")->check(CLI::Range(1, 1024));
        cmd->add_flag("--quiet", po.quiet, "No progress output");
        cmd->add_flag("--force", po.force, "Replace an existing completed run directory");
    }
    int execute() {
        if (dumps.empty() && fields.empty())
            throw perisif::SceneError("(command line)", 0, "post",
                                      "give --lammps DUMP... or --fields FILE...");
        po.scene_file = scene;
        po.overrides = parse_overrides(sets);
        po.lammps_dumps.assign(dumps.begin(), dumps.end());
        po.field_files.assign(fields.begin(), fields.end());
        po.lammps_log = log;
        po.out_dir = out;
        perisif::post_process(po);
        return 0;
    }
};

/// `perisif report DIR...`: the HTML report again, from run or campaign directories.
struct ReportCommand {
    CLI::App* cmd = nullptr;
    std::vector<std::string> inputs;
    std::string out = "report";

    explicit ReportCommand(CLI::App& app) {
        cmd = app.add_subcommand("report",
                                 "Rebuild the HTML report from existing run or campaign directories");
        cmd->add_option("dirs", inputs, "Run or campaign directories")->required();
        cmd->add_option("--out", out, "Report directory (index.html + figures + summary.md)");
    }
    int execute() {
        std::vector<std::filesystem::path> in(inputs.begin(), inputs.end());
        return perisif::verification::make_report(out, in);
    }
};

/// The exit status of an error that escaped a command: 2 for bad input (reported here, by rank
/// 0), 3 for an internal error (every rank stopped).
int exit_status_of_error(bool root) {
    try {
        throw;
    } catch (const perisif::par::RootFailed&) {
        return 2; // rank 0 reported it
    } catch (const perisif::SceneError& e) {
        if (root) fmt::print(stderr, "perisif: error: {}\n", e.what());
        return 2;
    } catch (const perisif::io::DataFileError& e) {
        if (root) fmt::print(stderr, "perisif: error: {}\n", e.what());
        return 2;
    } catch (const perisif::io::RunDirError& e) {
        if (root) fmt::print(stderr, "perisif: error: {}\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        const auto& w = perisif::par::world();
        fmt::print(stderr, "perisif: internal error{}: {}\n",
                   w.distributed() ? fmt::format(" on rank {}", w.rank()) : "", e.what());
        // The other ranks may wait in a collective for this one: stop them all.
        if (w.distributed()) w.abort(3);
        return 3;
    }
}

} // namespace

static int run_program(int argc, char** argv) {
    const bool root = perisif::par::world().root();
    CLI::App app{
        "PeriSIF: peridynamic stress intensity factors, verified.\n"
        "Runs LPS peridynamic scenes (2D plane strain or 3D periodic slab) with the dynamic "
        "J-integral and writes result.json, history.h5 and ParaView fields."};
    app.set_version_flag(
        "--version",
        fmt::format("perisif {} (commit {}, results fingerprint {}, {} build, {})",
                    perisif::build_info::version, perisif::build_info::git_commit,
                    perisif::build_info::results_fingerprint, perisif::build_info::build_type,
                    perisif::build_info::compiler));
    app.require_subcommand(1);
    RunCommand run(app);
    CampaignCommand campaign(app);
    PostCommand post(app);
    ReportCommand report(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (!root) return e.get_exit_code() == 0 ? 0 : 2;
        return app.exit(e) == 0 ? 0 : 2;
    }
    try {
        if (*run.cmd) return run.execute(root);
        if (perisif::par::world().distributed())
            throw perisif::SceneError("(command line)", 0, app.get_subcommands().front()->get_name(),
                                      "only `perisif run` runs on several ranks; start this "
                                      "command without an MPI launcher");
        if (*post.cmd) return post.execute();
        if (*campaign.cmd) return campaign.execute(argv[0]);
        if (*report.cmd) return report.execute();
    } catch (...) {
        return exit_status_of_error(root);
    }
    return 0;
}

int main(int argc, char** argv) {
    perisif::par::init(argc, argv);
    const int status = run_program(argc, argv);
    perisif::par::finalize();
    return status;
}
