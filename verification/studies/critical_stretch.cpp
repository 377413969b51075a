// The critical-stretch rule (physics.md §2): the paper's 3D bond-based s0 against the 2D
// bond-based and 2D OSB expressions, judged by the two measures the cases use: K at initiation
// of the quasi-static edge crack against the input K_f (the J-integral as the arbiter; dx = 2 mm,
// 0.1 MPa steps as the quick campaign) and the Kalthoff–Winkler initiation time (dx = 0.5 mm,
// the experiment's band 20–30 µs). Works: K_Icr within 5 % of K_f and t_i in the band.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "verification/studies/studies.hpp"
#include "verification/studies/study_support.hpp"

namespace perisif::verification {

namespace {
const std::vector<std::string> kRules = {"paper", "bond_based_2d", "osb_2d"};
} // namespace

Case stability_critical_stretch() {
    Case c;
    c.name = "stability_critical_stretch";
    c.description = "The critical-stretch rules against K_f (edge crack) and the KW initiation";
    c.levels = kStabilityLevels;
    c.runs = [](Level) {
        std::vector<RunSpec> r{edge_crack_fem_run(Level::Stability)};
        for (const auto& rule : kRules) {
            r.push_back(pd("cs_rule_" + rule + "_edge", "edge_crack.toml", 2e-3, 3,
                           {{"solver.load_increment", "0.1"},
                            {"solver.fire_tolerance", "1e-4"},
                            {"solver.fire_max_iterations", "3000"},
                            {"fracture.critical_stretch", rule}}));
            r.push_back(pd("cs_rule_" + rule + "_kw", "kalthoff_winkler_impact.toml", 0.5e-3, 3,
                           {{"fracture.critical_stretch", rule},
                            {"solver.end_time", "40e-6"},
                            {"jintegral.interval", "5"},
                            {"output.history_interval", "5"}}));
        }
        return r;
    };
    c.checks = [](const Runs&, Level) { return std::vector<Check>{}; }; // a table of findings
    c.tables = [](const Runs& runs, Level) {
        StudyTable t{"critical_stretch_rule",
                     "Critical-stretch rules: edge-crack K at initiation and KW initiation time",
                     "PD critical stretch",
                     "rule",
                     {"edge crack K_Icr / K_f", "KW first broken bond (µs)", "KW initiation (µs)"},
                     {},
                     "K_Icr within 5 % of K_f = 1.26 MPa√m and the KW initiation in 20–30 µs"};
        for (const auto& rule : kRules) {
            StudyTable::Row row{rule, {NAN, NAN, NAN}, false, ""};
            const std::string ne = pd_name("cs_rule_" + rule + "_edge", 2e-3, 3),
                              nk = pd_name("cs_rule_" + rule + "_kw", 0.5e-3, 3);
            if (const RunOutcome* e = get(runs, ne)) {
                const auto lf = col(*e, "load_factor");
                const auto i = initiation_row(*e, 2e-3);
                if (i) {
                    const Scene& sc = e->scene();
                    const double sigma = load_value(sc, Load::Kind::Traction);
                    row.values[0] = k_over_sigma(*e, 1, sigma) * lf[*i] * sigma / sc.material.K_f;
                }
            } else {
                row.note = failure_note(runs, ne);
            }
            if (const RunOutcome* k = get(runs, nk)) {
                const auto t = col(*k, "time"), b = col(*k, "bonds_broken");
                for (std::size_t i = 0; i < t.size(); ++i)
                    if (b[i] > 0) {
                        row.values[1] = t[i] * 1e6;
                        break;
                    }
                row.values[2] = kalthoff_path(*k, 0.5e-3).t_init * 1e6;
            } else {
                row.note += failure_note(runs, nk);
            }
            row.works =
                std::abs(row.values[0] - 1) <= 0.05 && row.values[2] >= 20 && row.values[2] <= 30;
            t.rows.push_back(row);
        }
        return std::vector<StudyTable>{t};
    };
    return c;
}
} // namespace perisif::verification
