// Every run of every campaign level can be set up: each case's run list, checks and tables build
// (with no run finished), and each peridynamic run's scene file with its overrides passes the
// scene reader's validation (a run that would stop with a scene error fails here, not hours into
// a campaign), and a run name shared by two cases names the same run.
#include <filesystem>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "perisif/build_info.hpp"
#include "verification/cases/campaign.hpp"

namespace perisif::verification {
namespace {

void expect_level_plans(Level level) {
    const std::filesystem::path scenes =
        std::filesystem::path(build_info::source_dir) / "verification" / "scenes";
    int pd_runs = 0;
    // A run name is one run directory: every case that names it must define the same run.
    std::map<std::string, std::string> specs;
    const auto spec_key = [](const RunSpec& r) {
        std::string k = std::to_string(int(r.method)) + "|" + r.scene;
        for (const Override& o : r.overrides)
            k += "|" + o.key + "=" + o.value;
        return k;
    };
    for (const Case& c : cases()) {
        bool in_level = false;
        for (Level l : c.levels)
            in_level = in_level || l == level;
        if (!in_level) continue;
        std::vector<RunSpec> runs;
        try {
            runs = c.runs(level);
        } catch (const std::exception& e) {
            ADD_FAILURE() << level_name(level) << " / " << c.name << ": the run list: " << e.what();
            continue;
        }
        // With no run finished, the checks, tables and cost points still build (each missing
        // run a failing check), so a spec they rebuild is validated too.
        try {
            const Runs none;
            (void)c.checks(none, level);
            if (c.tables) (void)c.tables(none, level);
            if (c.cost_points) (void)c.cost_points(none, level);
        } catch (const std::exception& e) {
            ADD_FAILURE() << level_name(level) << " / " << c.name << ": the checks: " << e.what();
        }
        for (const RunSpec& r : runs) {
            if (r.method == RunSpec::Method::Computed) continue;
            const auto [it, first] = specs.emplace(r.name, spec_key(r));
            if (!first && it->second != spec_key(r))
                ADD_FAILURE() << level_name(level) << " / " << c.name << " / " << r.name
                              << ": defined differently by an earlier case (" << spec_key(r)
                              << " against " << it->second << ")";
            if (r.method != RunSpec::Method::PD) continue;
            ++pd_runs;
            try {
                (void)load_scene(scenes / r.scene, r.overrides);
            } catch (const std::exception& e) {
                ADD_FAILURE() << level_name(level) << " / " << c.name << " / " << r.name << ": "
                              << e.what();
            }
        }
    }
    EXPECT_GT(pd_runs, 0) << level_name(level);
}

TEST(CampaignPlan, EveryQuickRunLoads) { expect_level_plans(Level::Quick); }
TEST(CampaignPlan, EveryFullRunLoads) { expect_level_plans(Level::Full); }
TEST(CampaignPlan, EveryStabilityRunLoads) { expect_level_plans(Level::Stability); }

} // namespace
} // namespace perisif::verification
