// Loading rate past branching (pressurized crack, dx = 0.1 m): P0/t0 = 1 … 20 MPa/ms.
//   branching: the tracker flags a second front (first time reported);
//   tracker jump: the largest tip displacement between two evaluations over what a tip at c_R
//                 can cover in that time plus 2 dx (> 1: the tracker jumped between branches);
//   works: K is usable, i.e. the crack did not branch, or the tracker stayed on one front
//          (jump ≤ 1) with every contour valid.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "verification/studies/studies.hpp"
#include "verification/studies/study_support.hpp"

namespace perisif::verification {

namespace {
const std::vector<double> kBranchT0 = {10e-3, 4e-3, 2e-3, 1e-3, 0.5e-3};
constexpr double kBranchDx = 0.1;
std::string branch_run(double t0) {
    return pd_name(fmt::format("br_t0_{:g}ms", t0 * 1e3), kBranchDx, 3);
}
} // namespace

Case stability_rate() {
    Case c;
    c.name = "stability_rate";
    c.description = "Pressurized crack loaded past the branching rate: tracker and K";
    c.levels = kStabilityLevels;
    c.runs = [](Level) {
        std::vector<RunSpec> r;
        for (double t0 : kBranchT0) {
            RunSpec s =
                pd(fmt::format("br_t0_{:g}ms", t0 * 1e3), "pressurized_crack.toml", kBranchDx, 3,
                   {{"load[0].t0", fmt::format("{:g}", t0)},
                    {"solver.end_time", fmt::format("{:g}", 0.3 * t0 + 3e-3)},
                    {"jintegral.interval", "5"},
                    {"output.history_interval", "5"}});
            r.push_back(s);
        }
        return r;
    };
    c.checks = [](const Runs& runs, Level) {
        // The paper reports branching above 2.5 MPa/ms: at 20 MPa/ms the crack must branch, and
        // the report must then say so (the flag), whatever K does.
        const std::string run = branch_run(0.5e-3);
        const What what{"branching_at_20MPa_per_ms", "branching flagged at 20 MPa/ms", CheckKind::Paper, run};
        const RunOutcome* r = get(runs, run);
        if (!r) return std::vector<Check>{missing(what, run)};
        const auto b = col(*r, "tip/branched");
        Check ch = at_least(what, std::any_of(b.begin(), b.end(), [](double v) { return v == 1; }) ? 1.0 : 0.0,
                            1.0, "paper §4: branching for all loading rates above 2.5 MPa/ms",
                            "the tracker must report a second front at eight times the threshold");
        ch.resolution = "2D plane strain, dx = 0.1 m, m = 3";
        return std::vector<Check>{ch};
    };
    c.tables = [](const Runs& runs, Level) {
        StudyTable t{"rate_branching",
                     "Pressurized crack past the branching rate (dx = 0.1 m)",
                     "PD J-integral and tracker",
                     "P0/t0 (MPa/ms)",
                     {"initiation (ms)", "K_Icr (MPa√m)", "first branch flag (ms)",
                      "max tracker jump", "invalid J after branching (%)"},
                     {},
                     "unbranched, or the tracker stays on one front with every contour valid"};
        for (double t0 : kBranchT0) {
            const std::string name = branch_run(t0);
            StudyTable::Row row{fmt::format("{:g}", 10e6 / t0 / 1e9), {}, false, ""};
            const RunOutcome* r = get(runs, name);
            if (!r) {
                row.values = {NAN, NAN, NAN, NAN, NAN};
                row.note = failure_note(runs, name);
                t.rows.push_back(row);
                continue;
            }
            const auto time = col(*r, "time"), x = col(*r, "tip/x"), y = col(*r, "tip/y"),
                       br = col(*r, "tip/branched"), valid = col(*r, "J/contour0/valid");
            const PressurizedMetrics pm = pressurized_metrics(*r, kBranchDx);
            std::size_t ib = time.size();
            for (std::size_t i = 0; i < time.size(); ++i)
                if (br[i] == 1) {
                    ib = i;
                    break;
                }
            double jump = 0;
            for (std::size_t i = 1; i < time.size(); ++i)
                jump = std::max(jump, std::hypot(x[i] - x[i - 1], y[i] - y[i - 1]) /
                                          (elastic(r->scene()).c_R * (time[i] - time[i - 1]) + 2 * kBranchDx));
            std::size_t invalid = 0;
            for (std::size_t i = ib; i < time.size(); ++i)
                invalid += valid[i] != 1;
            const double frac_invalid =
                ib < time.size() ? double(invalid) / double(time.size() - ib) : 0.0;
            row.values = {pm.t_init * 1e3, pm.K_Icr / 1e6, ib < time.size() ? time[ib] * 1e3 : NAN,
                          jump, 100 * frac_invalid};
            const bool branched = ib < time.size();
            row.works = !branched || (jump <= 1 && frac_invalid == 0);
            row.note = branched ? (jump > 1 ? "branched; the tracker jumps between fronts"
                                            : "branched; the tracker stays on one front")
                                : "single crack";
            t.rows.push_back(row);
        }
        return std::vector<StudyTable>{t};
    };
    return c;
}

} // namespace perisif::verification
