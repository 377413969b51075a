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

enum class Level { Quick, Full };

/// One run of a case.
struct RunSpec {
    std::string name; ///< unique in the campaign: the run directory's name
    enum class Method { PD, FemEdgeCrack, FemKalthoff } method = Method::PD;
    std::string scene; ///< file name in verification/scenes/
    std::vector<Override> overrides;
    double dx = 0, m = 0; ///< for the accuracy-against-cost chart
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

struct Case {
    std::string name, description;
    std::function<std::vector<RunSpec>(Level)> runs;
    std::function<std::vector<Check>(const Runs&, Level)> checks;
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
