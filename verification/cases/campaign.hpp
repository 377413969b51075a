#pragma once
// Verification cases and campaigns. Each case is defined once (cases.cpp): the runs it needs at
// each campaign level (scene file + overrides, peridynamic or deal.II) and the checks computed
// from those runs' directories. `perisif campaign quick|full` runs every case, skipping runs
// whose directory already holds a completed result of the same resolved scene (so an
// interrupted campaign resumes), writes summary.json and the report.
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/history.hpp"
#include "scene/scene.hpp"

namespace perisif::verification {

/// quick: coarse versions of every case; full: the paper's studies; stability: where the
/// methods fail (verification/studies/).
enum class Level { Quick, Full, Stability };
const char* level_name(Level level);

/// One run of a case.
struct RunSpec {
    /// Computed: an in-process evaluation (no time stepping) that returns its result.json.
    enum class Method { PD, FemEdgeCrack, FemKalthoff, Computed };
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

/// A finished run as the checks see it.
struct RunOutcome {
    std::filesystem::path dir;
    nlohmann::json result;
    bool ok = false;
    const io::History& history() const; ///< loaded on first use
    mutable std::optional<io::History> history_;
};

/// One pass/fail check: every number with its reference, source, tolerance and the reason.
struct Check {
    Check() = default;
    Check(std::string name_, std::string case_, double value_, double reference_,
          std::string source, double tolerance_, std::string kind, std::string reason)
        : name(std::move(name_)), case_name(std::move(case_)), value(value_), reference(reference_),
          reference_source(std::move(source)), tolerance(tolerance_),
          tolerance_kind(std::move(kind)), tolerance_reason(std::move(reason)) {}
    std::string name, case_name;
    double value = 0, reference = 0;
    std::string reference_source;
    double tolerance = 0;
    std::string tolerance_kind = "relative"; ///< relative | absolute | band | upper | lower
    std::string tolerance_reason;
    bool pass = false;
    std::string run, figure, note;
    bool primary = false; ///< this check's relative error is the run's error in the cost chart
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

struct Case {
    std::string name, description;
    std::vector<Level> levels = {Level::Quick, Level::Full}; ///< the campaigns that run it
    std::function<std::vector<RunSpec>(Level)> runs;
    std::function<std::vector<Check>(const Runs&, Level)> checks;
    /// Studies only: their tables (empty for the plain cases).
    std::function<std::vector<StudyTable>(const Runs&, Level)> tables;
};

/// Every verification case (edge crack, Kalthoff–Winkler, pressurized crack, elastic block).
const std::vector<Case>& cases();

struct CampaignOptions {
    Level level = Level::Quick;
    std::filesystem::path out; ///< default runs/campaign-<level>
    int threads = 0;
    bool quiet = false;
    bool report = true;
    std::vector<std::string> only; ///< case names (empty: all)
};

/// Runs the campaign; returns 0 when every check passes, 1 otherwise.
int run_campaign(const CampaignOptions& options);

/// Builds the HTML report of campaign or run directories with reports/perisif_report.py.
int make_report(const std::filesystem::path& out, const std::vector<std::filesystem::path>& inputs);

// Check helpers shared by the case definitions.
Check relative_check(std::string name, std::string case_name, double value, double reference,
                     std::string source, double tol, std::string reason);
Check band_check(std::string name, std::string case_name, double value, double lo, double hi,
                 std::string source, std::string reason);
Check upper_check(std::string name, std::string case_name, double value, double bound,
                  std::string source, std::string reason);

} // namespace perisif::verification
