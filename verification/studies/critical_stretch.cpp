// A 2D critical stretch with a stated target. The paper's s0 is the 3D bond-based expression
// (its model is the 3D slab); the 2D model takes the same s0. The question: is there a 2D rule
// with which 2D matches the slab on both measures the cases use — K at initiation of the
// quasi-static edge crack (dx = 2 mm, the quick campaign's 0.1 MPa steps) and the
// Kalthoff–Winkler initiation time (dx = 0.5 mm) — within 5 %? And the same question against
// LEFM: K at initiation against the scene's K_f, the KW initiation against deal.II's
// stationary crack under the same impact (maximum hoop stress reaching K_f, kw_impact_fem).
//   Rules: the paper's, the 2D bond-based and 2D OSB expressions (docs/solver.md), and the
//   paper's scaled by c = fracture.stretch_scale (a fit over c: K at initiation scales about as
//   c, the KW initiation time rises with c). The table gives each rule's ratios to both targets,
//   the slab's own row against LEFM, and the first broken bond, which separates when bonds
//   start to fail from when the damage forms a tip.
#include <algorithm>
#include <cmath>
#include <tuple>

#include <fmt/format.h>

#include "verification/studies/studies.hpp"
#include "verification/studies/study_support.hpp"

namespace perisif::verification {

namespace {

struct Rule {
    std::string tag, label;
    std::vector<Override> overrides;
};
std::vector<Rule> rules() {
    std::vector<Rule> r = {{"paper", "paper (3D bond-based)", {{"fracture.critical_stretch", "paper"}}},
                           {"bond_based_2d", "2D bond-based", {{"fracture.critical_stretch", "bond_based_2d"}}},
                           {"osb_2d", "2D OSB", {{"fracture.critical_stretch", "osb_2d"}}}};
    for (double c : {1.1, 1.2, 1.3, 1.45, 1.6})
        r.push_back({fmt::format("paper_x{:g}", c), fmt::format("paper × {:g}", c),
                     {{"fracture.critical_stretch", "paper"},
                      {"fracture.stretch_scale", fmt::format("{:g}", c)}}});
    return r;
}
constexpr double kEdgeDx = 2e-3, kKwDx = 0.5e-3;
constexpr double kTarget = 0.05; ///< the stated target: within 5 % of the slab on both

RunSpec edge_run(const Rule& r) {
    RunSpec s = edge_crack_run(PdModel::PlaneStrain, kEdgeDx, Level::Quick);
    s.name = pd_name("cs_rule_" + r.tag + "_edge", kEdgeDx, 3);
    s.overrides.insert(s.overrides.end(), r.overrides.begin(), r.overrides.end());
    return s;
}
RunSpec kw_run(const Rule& r) {
    RunSpec s = kalthoff_impact_run(PdModel::PlaneStrain, kKwDx, 3);
    s.name = pd_name("cs_rule_" + r.tag + "_kw", kKwDx, 3);
    s.overrides.insert(s.overrides.end(), r.overrides.begin(), r.overrides.end());
    s.overrides.push_back({"solver.end_time", "40e-6"});
    return s;
}

/// K at the initiation step of an edge-crack run (MPa√m).
double edge_k_init(const RunOutcome& e) {
    const Scene& sc = e.scene();
    const double sigma = load_value(sc, Load::Kind::Traction);
    const auto i = initiation_row(e, sc.discretization.dx);
    return i ? k_over_sigma(e, 1, sigma) * col(e, "load_factor")[*i] * sigma / 1e6 : NAN;
}
/// The first broken bond and the initiation of a KW run (µs).
std::pair<double, double> kw_times(const RunOutcome& k) {
    const auto t = col(k, "time"), b = col(k, "bonds_broken");
    double first = NAN;
    for (std::size_t i = 0; i < t.size(); ++i)
        if (b[i] > 0) {
            first = t[i] * 1e6;
            break;
        }
    return {first, kalthoff_path(k, k.scene().discretization.dx).t_init * 1e6};
}

} // namespace

Case stability_critical_stretch() {
    Case c;
    c.name = "stability_critical_stretch";
    c.description = "2D critical-stretch rules against the slab and LEFM: edge-crack K at initiation and KW initiation";
    c.levels = kStabilityLevels;
    c.runs = [](Level) {
        std::vector<RunSpec> r{edge_crack_fem_run(Level::Stability),
                               kalthoff_impact_fem_run(Level::Stability),
                               edge_crack_run(PdModel::Slab, kEdgeDx, Level::Quick),
                               kalthoff_impact_run(PdModel::Slab, kKwDx, 3)};
        for (const Rule& rule : rules()) {
            r.push_back(edge_run(rule));
            r.push_back(kw_run(rule));
        }
        return r;
    };
    c.checks = [](const Runs&, Level) { return std::vector<Check>{}; }; // a table of findings
    c.tables = [](const Runs& runs, Level) {
        const std::string edge_slab = edge_crack_run(PdModel::Slab, kEdgeDx, Level::Quick).name,
                          kw_slab = kalthoff_impact_run(PdModel::Slab, kKwDx, 3).name;
        const RunOutcome* es = get(runs, edge_slab);
        const RunOutcome* ks = get(runs, kw_slab);
        const RunOutcome* fem = get(runs, kKalthoffImpactFem);
        const double edge_target = es ? edge_k_init(*es) : NAN;
        const auto [first_target, kw_target] = ks ? kw_times(*ks) : std::pair<double, double>{NAN, NAN};
        const double kw_lefm = fem ? lefm_initiation(*fem).t * 1e6 : NAN;
        StudyTable t{"critical_stretch_rule",
                     fmt::format("2D critical-stretch rules against the 3D slab (edge crack dx = 2 mm: "
                                 "K at initiation {:.4g} MPa√m; KW dx = 0.5 mm: first bond {:.3g} µs, "
                                 "initiation {:.3g} µs) and LEFM (K_f; deal.II's KW initiation "
                                 "{:.4g} µs)",
                                 edge_target, first_target, kw_target, kw_lefm),
                     "PD critical stretch",
                     "rule",
                     {"edge K at initiation (MPa√m)", "edge / slab", "edge / K_f",
                      "KW first broken bond (µs)", "KW initiation (µs)", "KW initiation / slab",
                      "KW initiation / LEFM", "KW first bond to initiation (µs)"},
                     {},
                     "2D within 5 % of the slab on both the edge-crack K at initiation and the KW "
                     "initiation time (the note adds the same test against LEFM)"};
        // One row from an edge-crack run and a KW run (either may be missing).
        auto row_of = [&](const std::string& label, const std::string& edge_name,
                          const std::string& kw_name) {
            StudyTable::Row row{label, std::vector<double>(8, NAN), false, ""};
            if (const RunOutcome* e = get(runs, edge_name)) {
                row.values[0] = edge_k_init(*e);
                row.values[1] = row.values[0] / edge_target;
                row.values[2] = row.values[0] * 1e6 / e->scene().material.K_f;
            } else {
                row.note = failure_note(runs, edge_name);
            }
            if (const RunOutcome* k = get(runs, kw_name)) {
                std::tie(row.values[3], row.values[4]) = kw_times(*k);
                row.values[5] = row.values[4] / kw_target;
                row.values[6] = row.values[4] / kw_lefm;
                row.values[7] = row.values[4] - row.values[3];
            } else {
                row.note += failure_note(runs, kw_name);
            }
            auto within = [](double ratio) { return std::abs(ratio - 1) <= kTarget; };
            auto verdict = [](bool edge_ok, bool kw_ok) {
                return edge_ok && kw_ok ? "meets both"
                       : edge_ok        ? "meets the edge crack only"
                       : kw_ok          ? "meets Kalthoff–Winkler only"
                                        : "meets neither";
            };
            row.works = within(row.values[1]) && within(row.values[5]);
            row.note += fmt::format("slab: {}; LEFM: {}", verdict(within(row.values[1]), within(row.values[5])),
                                    verdict(within(row.values[2]), within(row.values[6])));
            return row;
        };
        for (const Rule& rule : rules())
            t.rows.push_back(row_of(rule.label, edge_run(rule).name, kw_run(rule).name));
        // The slab itself against LEFM (its ratios to the slab are 1 by construction).
        StudyTable::Row slab = row_of("3D slab, paper rule (the target)", edge_slab, kw_slab);
        slab.works = false; // not a 2D rule: the row the others are measured against
        const std::size_t verdicts = slab.note.find("slab: ");
        slab.note = slab.note.substr(0, verdicts) + "the target itself; " +
                    slab.note.substr(slab.note.find("LEFM:"));
        t.rows.push_back(slab);
        return std::vector<StudyTable>{t};
    };
    return c;
}

} // namespace perisif::verification
