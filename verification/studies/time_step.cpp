// Time step: where velocity Verlet blows up, Δt = f × the computed stable limit on the elastic
// block. A run "blows up" when it stops on NaN/Inf or on the energy bound.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "verification/studies/studies.hpp"
#include "verification/studies/study_support.hpp"

namespace perisif::verification {
namespace {
/// Sampled densely around the limit: 0.95, 0.98, 1.0 below, 1.02, 1.05 above.
const std::vector<double> kStepFactors = {0.5,  0.8,  0.9, 0.95, 0.98, 1.0,
                                          1.02, 1.05, 1.1, 1.2,  1.3};
std::string step_run(double f) {
    return fmt::format("stability_dt_{:g}", f);
}
} // namespace

Case stability_time_step() {
    Case c;
    c.name = "stability_time_step";
    c.description = "Where velocity Verlet blows up: Δt = f × the computed stable limit";
    c.levels = {Level::Quick, Level::Full, Level::Stability};
    c.runs = [](Level) {
        std::vector<RunSpec> r;
        for (double f : kStepFactors)
            r.push_back({step_run(f),
                         RunSpec::Method::PD,
                         "elastic_block.toml",
                         {{"solver.safety", fmt::format("{:g}", f)}, {"solver.end_time", "6e-5"}},
                         1e-3,
                         3});
        return r;
    };
    c.checks = [](const Runs& runs, Level) {
        std::vector<Check> out;
        double largest_stable = 0, smallest_unstable = INFINITY;
        for (double f : kStepFactors) {
            auto it = runs.find(step_run(f));
            if (it == runs.end() || !it->second.result.is_object()) continue;
            const std::string st = it->second.result.value("status", "");
            if (st == "completed")
                largest_stable = std::max(largest_stable, f);
            else if (st == "failed")
                smallest_unstable = std::min(smallest_unstable, f);
        }
        const std::string source = "the computed limit 2/sqrt(λ_max) (Lanczos; docs/solver.md)";
        Check a = band({"largest_stable", "largest stable Δt / computed limit", CheckKind::Computed},
                       largest_stable, 0.95, 1.0, source,
                       "one sampled factor below the limit: the Lanczos estimate of λ_max is from "
                       "below, so the limit itself must run");
        a.note = "runs of 6e-5 s";
        Check b = band({"smallest_unstable", "smallest unstable Δt / computed limit", CheckKind::Computed},
                       smallest_unstable, 1.0, 1.05, source,
                       "one sampled factor above the limit: the top mode grows by |z| > 1 per step");
        for (Check* ch : {&a, &b}) {
            ch->resolution = "elastic block, dx = 1 mm, m = 3";
            out.push_back(*ch);
        }
        return out;
    };
    c.tables = [](const Runs& runs, Level) {
        StudyTable t{"time_step",
                     "Velocity Verlet: Δt against the computed limit (elastic block, 6e-5 s)",
                     "PD velocity Verlet",
                     "Δt / limit",
                     {"steps run", "dt (s)", "dt limit (s)"},
                     {},
                     "runs to the end time without NaN/Inf or the energy bound"};
        for (double f : kStepFactors) {
            StudyTable::Row row{fmt::format("{:g}", f), {NAN, NAN, NAN}, false, ""};
            auto it = runs.find(step_run(f));
            if (it != runs.end() && it->second.result.is_object()) {
                const auto& r = it->second.result;
                row.values = {r.value("steps", NAN), r["time_step"].value("dt", NAN),
                              r["time_step"].value("dt_limit", NAN)};
                row.works = r.value("status", "") == "completed";
                if (!row.works) row.note = failure_note(runs, step_run(f));
            }
            t.rows.push_back(row);
        }
        return std::vector<StudyTable>{t};
    };
    return c;
}

} // namespace perisif::verification
