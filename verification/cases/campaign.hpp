#pragma once
// Verification cases and campaigns. Each case is defined once, in its own file under
// verification/cases/ or verification/studies/: its parameters, the runs it needs at each
// campaign level (scene file + overrides, peridynamic or deal.II) and the checks computed from
// those runs' directories. `perisif campaign quick|full|stability` runs every case, skipping
// runs whose directory already holds a completed result of the same resolved scene written by a
// build of the same results fingerprint (so an interrupted campaign resumes), writes
// summary.json and the report. Each PD and deal.II run is a child process (`perisif run ...`, a
// deal.II program), up to CampaignOptions::jobs at once, optionally through a launcher template
// (srun, ...); docs/verification.md, "Running a campaign".
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/history.hpp"
#include "scene/scene.hpp"
#include "verification/cases/check.hpp"

namespace perisif::verification {

/// quick: coarse versions of every case; full: the paper's studies; stability: where the
/// methods fail (verification/studies/).
enum class Level { Quick, Full, Stability };
const char* level_name(Level level);

/// One run of a case.
struct RunSpec {
    /// Computed: an in-process evaluation (no time stepping) that returns its result.json.
    enum class Method { PD, FemEdgeCrack, FemKalthoff, FemPressurized, FemPressurizedRamps, Computed };
    RunSpec() = default;
    RunSpec(std::string name_, Method method_, std::string scene_, std::vector<Override> o,
            double dx_, double m_)
        : name(std::move(name_)), method(method_), scene(std::move(scene_)),
          overrides(std::move(o)), dx(dx_), m(m_) {}
    std::string name; ///< unique in the campaign: the run directory's name
    Method method = Method::PD;
    std::string scene; ///< file name in verification/scenes/
    std::vector<Override> overrides;
    double dx = 0, m = 0;                    ///< for the accuracy-against-cost chart
    std::function<nlohmann::json()> compute; ///< Method::Computed only
};

/// A finished run as the checks see it. Checks take every scene constant they use (material,
/// geometry, loads) from scene(), the run's own resolved scene, never from a typed-in number.
struct RunOutcome {
    std::filesystem::path dir;
    nlohmann::json result;
    bool ok = false;
    const io::History& history() const; ///< loaded on first use
    const Scene& scene() const;         ///< the run's scene.resolved.toml, parsed on first use
    mutable std::optional<io::History> history_;
    mutable std::optional<Scene> scene_;
};

using Runs = std::map<std::string, RunOutcome>;

/// A study's table: one row per parameter value with the measured numbers and whether the
/// method works there (the report draws the table and the works/fails map).
struct StudyTable {
    std::string name, title, method; ///< method: "PD J-integral", "deal.II interaction integral", …
    std::string parameter;           ///< the swept quantity, e.g. "m = δ/dx"
    std::vector<std::string> columns;
    struct Row {
        std::string parameter;      ///< its value as printed
        std::vector<double> values; ///< one per column (NaN: not measured)
        bool works = false;
        std::string note;
    };
    std::vector<Row> rows;
    std::string criterion; ///< what "works" means, with its threshold
};

/// One point of an accuracy-against-cost chart: a run's (or one deal.II level's) error on one of
/// the headline quantities against that quantity's reference. The campaign adds the cost (wall
/// time, threads, particles or dofs, bonds, steps) and the variant (dx, m, dimension, options)
/// from the run and writes the list to summary.json ("accuracy_cost").
struct CostPoint {
    CostPoint(std::string quantity_, std::string run_, std::string family_, double error_,
              Reference reference_, double reference_error_)
        : quantity(std::move(quantity_)), run(std::move(run_)), family(std::move(family_)),
          error(error_), reference(std::move(reference_)), reference_error(reference_error_) {}
    std::string quantity; ///< e.g. "edge crack K_I/σ"
    std::string run;      ///< the run directory's name
    std::string family;   ///< the points of one family form a line: "PD 2D, m = 3", "deal.II Q2"
    double error = NAN;   ///< relative error against the reference
    Reference reference;
    double reference_error = NAN; ///< the reference's own error: a PD error below it is not resolved
    std::string level;            ///< a deal.II level of the run ("" for the run itself) ...
    double size = NAN, wall_time_s = NAN; ///< ... with its own dofs and wall time
    /// The level that is the reference itself (error null): charted by its cost alone.
    bool is_reference = false;
    /// Variant options beyond the run's overrides, e.g. {"contour 2r", "40 mm"}.
    std::map<std::string, std::string> options;
    /// This point as one level of a reference run (a deal.II mesh): its label, dofs and wall
    /// time; the finest level is the reference itself, so its error is null.
    CostPoint at_level(std::string label, double dofs, double seconds, bool finest) && {
        level = std::move(label);
        size = dofs;
        wall_time_s = seconds;
        is_reference = finest;
        if (finest) error = NAN;
        return std::move(*this);
    }
};

struct Case {
    std::string name, description;
    std::vector<Level> levels = {Level::Quick, Level::Full}; ///< the campaigns that run it
    std::function<std::vector<RunSpec>(Level)> runs;
    std::function<std::vector<Check>(const Runs&, Level)> checks;
    /// Studies only: their tables (empty for the plain cases).
    std::function<std::vector<StudyTable>(const Runs&, Level)> tables;
    /// The points this case adds to the accuracy-against-cost charts (may be empty).
    std::function<std::vector<CostPoint>(const Runs&, Level)> cost_points;
};

/// Every case and study of the campaigns, in the order the report lists them (registry.cpp):
/// the paper's scenes (edge crack, Kalthoff–Winkler, pressurized crack) and the centre crack
/// (verification/cases/), then the studies of verification/studies/ (time step, horizon, contour
/// size, rate past branching, the deal.II discretisation, critical stretch, surface treatment,
/// tip weakening, stiff material, the pressurized crack's K convergence, absorbing box, 2D
/// against the 3D slab, model equivalence).
const std::vector<Case>& cases();

struct CampaignOptions {
    Level level = Level::Quick;
    std::filesystem::path out; ///< default runs/campaign-<level>
    /// Threads of each run, PD and deal.II (0: OpenMP's default of the campaign process, i.e.
    /// OMP_NUM_THREADS or all cores); with jobs > 1, jobs × threads run at once.
    int threads = 0;
    int jobs = 1; ///< runs at once
    /// Each PD and deal.II run's command is handed to this template (empty: run directly); see
    /// expand_launcher().
    std::string launcher;
    /// The perisif program that runs the PD runs as `perisif run ...` (an absolute path: the
    /// running program itself, so that its results fingerprint is the one resume compares).
    std::filesystem::path program;
    bool quiet = false;
    bool report = true;
    /// Run nothing: take every run directory as it stands, whatever build wrote it, and write
    /// summary.json and the report from them (a run without a result counts as failed).
    bool no_run = false;
    std::vector<std::string> only; ///< case names (empty: all)
    /// MPI ranks of each dynamic PD run ({ranks} of the launcher, which must be given when
    /// this is above 1); quasi-static PD runs (one rank only) and deal.II runs keep 1.
    int ranks = 1;
    /// Scene overrides appended to every PD run's own (--set): the same campaign on another
    /// model variant (e.g. material.kinematics=linear), its checks side by side with the
    /// default's. deal.II runs and in-process computations do not take them.
    std::vector<Override> pd_overrides;
};

/// What a launcher template receives for one run.
struct LaunchedRun {
    std::vector<std::string> command; ///< the run's argv
    int ranks = 1; ///< CampaignOptions::ranks for a dynamic PD run, else 1
    int threads = 1;
    std::string name; ///< the run's name
    std::filesystem::path dir;
};

/// Why a launcher template is unusable ("" when it is fine): it must contain {command}, and
/// every {word} in it must be one of {command}, {ranks}, {threads}, {name}, {dir} (a shell's
/// ${VAR} is left alone).
std::string launcher_problem(const std::string& launcher);

/// The shell command line of a run under a launcher template: {command} becomes the run's argv,
/// each word shell-quoted; {name} and {dir} are shell-quoted; {ranks} and {threads} are numbers.
/// /bin/sh runs the result. Throws std::invalid_argument when launcher_problem() is not empty.
std::string expand_launcher(const std::string& launcher, const LaunchedRun& run);

/// Runs the campaign; returns 0 when every check passes, 1 otherwise.
int run_campaign(const CampaignOptions& options);

/// Builds the HTML report of campaign or run directories with reports/perisif_report.py.
int make_report(const std::filesystem::path& out, const std::vector<std::filesystem::path>& inputs);

} // namespace perisif::verification
