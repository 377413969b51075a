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

    perisif::RunOptions ro;
    std::vector<std::string> sets;
    std::string scene, out;
    auto* run = app.add_subcommand("run", "Run one scene file and write its run directory");
    std::string restart;
    run->add_option("scene", scene, "Scene file (TOML; see docs/scene-format.md)");
    run->add_option("--restart", restart,
                    "Continue the interrupted run in DIR from its checkpoint.h5")
        ->excludes(run->get_option("scene"));
    run->add_option("--set", sets,
                    "Override a scene key, e.g. --set material.E=2.1e11 (repeatable)");
    run->add_option("--out", out,
                    "Run directory (default runs/<scene name>); written as DIR.partial-PID "
                    "and renamed when complete");
    run->add_option("--threads", ro.threads,
                    "OpenMP threads (default: OMP_NUM_THREADS or all cores)")
        ->check(CLI::Range(1, 1024));
    run->add_flag("--quiet", ro.quiet, "No progress output");
    // Test hook (hidden): behave as if interrupted after this step, writing the checkpoint.
    run->add_option("--stop-after-step", ro.stop_after_step)->group("");
    run->add_flag(
        "--force", ro.force,
        "Replace an existing completed run directory (only once the new run is complete)");

    perisif::verification::CampaignOptions co;
    std::string level, campaign_out;
    auto* campaign =
        app.add_subcommand("campaign", "Run a verification campaign: every case's runs (resumable: "
                                       "completed runs are skipped), checks, summary.json, report");
    campaign
        ->add_option("level", level,
                     "quick (coarse, ≤ 10 min on 2 cores), full (the paper's studies) or "
                     "stability (where the methods fail)")
        ->required()
        ->check(CLI::IsMember({"quick", "full", "stability"}));
    campaign->add_option("--out", campaign_out,
                         "Campaign directory (default runs/campaign-<level>)");
    campaign
        ->add_option("--threads", co.threads,
                     "Threads of each run, PD and deal.II (default: OMP_NUM_THREADS or all "
                     "cores); --jobs N runs N such runs at once")
        ->check(CLI::Range(1, 1024));
    campaign
        ->add_option("--jobs", co.jobs,
                     "Runs at once (default 1), each with --threads threads: give --threads = "
                     "cores / N")
        ->check(CLI::Range(1, 1024));
    campaign
        ->add_option("--launcher", co.launcher,
                     "Hand every PD and deal.II run's command to this template, run by /bin/sh, "
                     "e.g. 'srun -n {ranks} -c {threads} --job-name {name} {command}' "
                     "(placeholders: {command} the run's command, shell-quoted; {ranks}; "
                     "{threads}; {name} the run's name; {dir} its directory)")
        ->check([](const std::string& t) { return perisif::verification::launcher_problem(t); });
    campaign
        ->add_option("--ranks", co.ranks,
                     "MPI ranks of each dynamic PD run (default 1), through --launcher, whose "
                     "{ranks} it fills: e.g. --launcher 'mpirun -np {ranks} {command}' or "
                     "'srun -n {ranks} -c {threads} {command}'")
        ->check(CLI::Range(1, 65536));
    campaign->add_option("--case", co.only, "Only these cases (repeatable)");
    std::vector<std::string> campaign_sets;
    campaign->add_option("--set", campaign_sets,
                         "Override a scene key of every PD run, e.g. --set "
                         "material.kinematics=linear (repeatable; deal.II runs keep their scenes)");
    bool no_report = false;
    campaign->add_flag("--no-report", no_report, "Skip the HTML report");
    campaign->add_flag("--quiet", co.quiet, "Only the summary");
    campaign->add_flag("--no-run", co.no_run,
                       "Run nothing: write summary.json and the report from the run directories "
                       "as they stand, whatever build wrote them");

    perisif::PostOptions po;
    std::vector<std::string> post_sets, post_dumps, post_fields;
    std::string post_scene, post_out, post_log;
    auto* post = app.add_subcommand(
        "post", "Post-process another code's particle states (LAMMPS text dumps, or .vtu/.pvd "
                "frames in the exchange format of docs/exchange-format.md) on a scene's lattice "
                "and bonds: the J-integral, K_I, K_II and the fields, in a run directory like "
                "`perisif run` writes");
    auto* post_lammps = post->add_option("--lammps", post_dumps,
                                         "LAMMPS text dumps (dump custom; any number of files "
                                         "and frames, taken by increasing timestep)");
    post->add_option("--fields", post_fields,
                     "Frames in the exchange format: .vtu files or a .pvd collection")
        ->excludes(post_lammps);
    post->add_option("--scene", post_scene, "The scene the frames were computed from")->required();
    post->add_option("--set", post_sets, "Override a scene key, as for run (repeatable)");
    post->add_option("--out", post_out, "Run directory (default runs/<scene name>-post)");
    post->add_option("--lammps-log", post_log,
                     "The LAMMPS log of the run (its version and loop time go into result.json)");
    post->add_option("--code", po.code, "Name of the code that wrote the frames (result.json)");
    post->add_option("--threads", po.threads, "OpenMP threads")->check(CLI::Range(1, 1024));
    post->add_flag("--quiet", po.quiet, "No progress output");
    post->add_flag("--force", po.force, "Replace an existing completed run directory");

    std::vector<std::string> report_inputs;
    std::string report_out = "report";
    auto* report = app.add_subcommand(
        "report", "Rebuild the HTML report from existing run or campaign directories");
    report->add_option("dirs", report_inputs, "Run or campaign directories")->required();
    report->add_option("--out", report_out, "Report directory (index.html + figures + summary.md)");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (!root) return e.get_exit_code() == 0 ? 0 : 2;
        return app.exit(e) == 0 ? 0 : 2;
    }

    try {
        if (*run) {
            if (scene.empty() && restart.empty())
                throw perisif::SceneError("(command line)", 0, "scene",
                                          "give a scene file or --restart DIR");
            ro.scene_file = scene;
            ro.out_dir = out;
            ro.restart = restart;
            ro.overrides = parse_overrides(sets);
            const perisif::RunSummary s = perisif::run_scene(ro);
            if (!s.ok) {
                if (root)
                    fmt::print(stderr, "perisif: run failed: {} (result.json in {})\n", s.failure,
                           s.dir.string());
                return 1;
            }
            return 0;
        }
        if (perisif::par::world().distributed())
            throw perisif::SceneError("(command line)", 0, app.get_subcommands().front()->get_name(),
                                      "only `perisif run` runs on several ranks; start this "
                                      "command without an MPI launcher");
        if (*post) {
            if (post_dumps.empty() && post_fields.empty())
                throw perisif::SceneError("(command line)", 0, "post",
                                          "give --lammps DUMP... or --fields FILE...");
            po.scene_file = post_scene;
            po.overrides = parse_overrides(post_sets);
            po.lammps_dumps.assign(post_dumps.begin(), post_dumps.end());
            po.field_files.assign(post_fields.begin(), post_fields.end());
            po.lammps_log = post_log;
            po.out_dir = post_out;
            perisif::post_process(po);
            return 0;
        }
        if (*campaign) {
            using perisif::verification::Level;
            co.level = level == "quick"  ? Level::Quick
                       : level == "full" ? Level::Full
                                         : Level::Stability;
            co.out = campaign_out;
            if (co.ranks > 1 && co.launcher.empty())
                throw perisif::SceneError("(command line)", 0, "--ranks",
                                          "several ranks per run need --launcher with {ranks}, e.g. "
                                          "--launcher 'mpirun -np {ranks} {command}'");
            // The PD runs are children running this very program, so that their results carry
            // the fingerprint the campaign compares on resume (and the campaign library never
            // links the program: it only knows its path). An absolute path: a launcher may start
            // the run on another node of a shared filesystem.
            std::error_code ec;
            co.program = std::filesystem::canonical("/proc/self/exe", ec);
            if (ec) co.program = std::filesystem::absolute(argv[0]);
            co.report = !no_report;
            co.pd_overrides = parse_overrides(campaign_sets);
            return perisif::verification::run_campaign(co);
        }
        if (*report) {
            std::vector<std::filesystem::path> in(report_inputs.begin(), report_inputs.end());
            return perisif::verification::make_report(report_out, in);
        }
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
    return 0;
}


int main(int argc, char** argv) {
    perisif::par::init(argc, argv);
    const int status = run_program(argc, argv);
    perisif::par::finalize();
    return status;
}
