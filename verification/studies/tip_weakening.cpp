// S0*/S0 (the paper's Fig. 19a: "as the ratio of the critical stretch at the tip to the bulk
// material is decreased, both K_Icr and t_i decrease"), at t0 = 10 and 1 ms, in the paper's model
// (the 3D slab, dx = 0.1 m: the checks) and in 2D (dx = 0.05 m, beside it). J and the history
// every step, so that t_i is resolved to one step instead of the rate study's 5.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "verification/studies/studies.hpp"
#include "verification/studies/study_support.hpp"

namespace perisif::verification {
namespace {

const std::vector<double> kRatios = {0.3, 0.5, 0.7, 1.0};
/// The run of ratio q: the scene's own 0.5 keeps the rate study's name and sampling (the same
/// run, in the tables only); the others sample J and the history every step.
PressurizedRun ratio_run(const VariantModel& vm, double q, double t0) {
    if (q == 0.5) return variant(vm, "", t0);
    return variant(vm, fmt::format("tw1_{:g}", q), t0,
                   {{"fracture.tip_weakening", fmt::format("{:g}", q)},
                    {"jintegral.interval", "1"},
                    {"output.history_interval", "1"}});
}

} // namespace

Case tip_weakening_study() {
    Case c;
    c.name = "tip_weakening";
    c.description = "S0*/S0 = 0.3 … 1.0 at t0 = 10 and 1 ms (paper Fig. 19a)";
    c.levels = {Level::Full};
    c.runs = [](Level) {
        std::vector<RunSpec> r;
        for (const VariantModel& vm : kVariantModels)
            for (double t0 : kVariantT0)
                for (double q : kRatios)
                    r.push_back(pressurized_rate_run(ratio_run(vm, q, t0)));
        return r;
    };
    c.checks = [](const Runs& runs, Level) {
        std::vector<Check> out;
        std::vector<PressurizedMetrics> pm;
        std::vector<const RunOutcome*> rs;
        const VariantModel& vm = kVariantModels.front(); // the paper's model
        for (double q : kRatios) {
            const std::string n = pressurized_rate_name(ratio_run(vm, q, 10e-3));
            const RunOutcome* r = get(runs, n);
            if (!r) return std::vector<Check>{missing({"sweep", "S0*/S0 sweep", CheckKind::Paper}, n)};
            pm.push_back(pressurized_metrics(*r, vm.dx)), rs.push_back(r);
        }
        std::string values;
        for (std::size_t i = 0; i < pm.size(); ++i)
            values += fmt::format("{}{:g}: K_Icr {:.3f} MPa√m, t_i {:.3f} ms", i ? "; " : "",
                                  kRatios[i], pm[i].K_Icr / 1e6, pm[i].t_init * 1e3);
        // The resolution of a sampled K_Icr and t_i: the K_I rise between the two samples before
        // initiation, and one history sample, of the two runs the trend compares (S0*/S0 = 0.3
        // and 1); a trend must exceed twice each.
        double dK = 0, dt = 0;
        for (const RunOutcome* r : {rs.front(), rs.back()}) {
            const auto t = col(*r, "time"), K = col(*r, "J/contour0/K_I");
            const auto i0 = initiation_row(*r, vm.dx);
            if (i0 && *i0 >= 2) dK = std::max(dK, std::abs(K[*i0 - 1] - K[*i0 - 2]));
            if (t.size() > 1) dt = std::max(dt, t[1] - t[0]);
        }
        const std::string source = "paper §4, Fig. 19a: lowering S0*/S0 lowers K_Icr and t_i";
        Check k = at_least({"kicr_rises_with_ratio", "K_Icr(S0*/S0 = 1) − K_Icr(0.3), t0 = 10 ms (MPa√m)",
                            CheckKind::Paper},
                           (pm.back().K_Icr - pm.front().K_Icr) / 1e6, 2 * dK / 1e6, source,
                           "twice the K_I step between the samples before initiation");
        Check t = at_least({"ti_rises_with_ratio", "t_i(S0*/S0 = 1) − t_i(0.3), t0 = 10 ms (ms)", CheckKind::Paper},
                           (pm.back().t_init - pm.front().t_init) * 1e3, 2 * dt * 1e3, source,
                           "two history samples");
        for (Check* ch : {&k, &t}) {
            ch->note = values;
            ch->resolution = fmt::format("{}, dx = {:g} m, m = 3", model_name(vm.model), vm.dx);
            out.push_back(*ch);
        }
        return out;
    };
    c.tables = [](const Runs& runs, Level) {
        std::vector<StudyTable> out;
        for (const VariantModel& vm : kVariantModels)
            for (double t0 : kVariantT0) {
                StudyTable t{fmt::format("tip_weakening_{}_t0_{:g}ms",
                                         vm.model == PdModel::Slab ? "3d" : "2d", t0 * 1e3),
                             fmt::format("S0*/S0 at t0 = {:g} ms ({}, dx = {:g} m)", t0 * 1e3,
                                         model_name(vm.model), vm.dx),
                             "PD J-integral and tracker",
                             "S0*/S0",
                             kMetricColumns,
                             {},
                             "initiation found"};
                for (double q : kRatios)
                    t.rows.push_back(metrics_row(runs, pressurized_rate_name(ratio_run(vm, q, t0)),
                                                 vm.dx, fmt::format("{:g}", q)));
                out.push_back(t);
            }
        return out;
    };
    return c;
}

} // namespace perisif::verification
