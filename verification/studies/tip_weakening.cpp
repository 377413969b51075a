// S0*/S0 (the paper's Fig. 19a: "as the ratio of the critical stretch at the tip to the bulk
// material is decreased, both K_Icr and t_i decrease"), at t0 = 10 and 1 ms, dx = 0.05 m.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "verification/studies/studies.hpp"
#include "verification/studies/study_support.hpp"

namespace perisif::verification {
namespace {

const std::vector<double> kRatios = {0.3, 0.5, 0.7, 1.0};
std::string ratio_run_base(double ratio) {
    return ratio == 0.5 ? std::string{} : fmt::format("tw_{:g}", ratio); // 0.5: the scene's own
}

} // namespace

Case tip_weakening_study() {
    Case c;
    c.name = "tip_weakening";
    c.description = "S0*/S0 = 0.3 … 1.0 at t0 = 10 and 1 ms (paper Fig. 19a)";
    c.levels = {Level::Full};
    c.runs = [](Level) {
        std::vector<RunSpec> r;
        for (double t0 : kVariantT0)
            for (double q : kRatios)
                r.push_back(variant_run(ratio_run_base(q), t0,
                                        {{"fracture.tip_weakening", fmt::format("{:g}", q)}}));
        return r;
    };
    c.checks = [](const Runs& runs, Level) {
        std::vector<Check> out;
        std::vector<PressurizedMetrics> pm;
        std::vector<const RunOutcome*> rs;
        for (double q : kRatios) {
            const std::string n = variant_name(ratio_run_base(q), 10e-3);
            const RunOutcome* r = get(runs, n);
            if (!r) return std::vector<Check>{missing({"sweep", "S0*/S0 sweep", CheckKind::Paper}, n)};
            pm.push_back(pressurized_metrics(*r, kVariantDx)), rs.push_back(r);
        }
        std::string values;
        for (std::size_t i = 0; i < pm.size(); ++i)
            values += fmt::format("{}{:g}: K_Icr {:.3f} MPa√m, t_i {:.3f} ms", i ? "; " : "",
                                  kRatios[i], pm[i].K_Icr / 1e6, pm[i].t_init * 1e3);
        // The resolution of a sampled K_Icr and t_i: the K_I rise between the two samples before
        // initiation, and one history sample; a trend must exceed twice each.
        double dK = 0, dt = 0;
        for (const RunOutcome* r : rs) {
            const auto t = col(*r, "time"), K = col(*r, "J/contour0/K_I");
            const auto i0 = initiation_row(*r, kVariantDx);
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
            ch->resolution = fmt::format("2D plane strain, dx = {:g} m, m = 3", kVariantDx);
            out.push_back(*ch);
        }
        return out;
    };
    c.tables = [](const Runs& runs, Level) {
        std::vector<StudyTable> out;
        for (double t0 : kVariantT0) {
            StudyTable t{fmt::format("tip_weakening_t0_{:g}ms", t0 * 1e3),
                         fmt::format("S0*/S0 at t0 = {:g} ms (dx = {:g} m)", t0 * 1e3, kVariantDx),
                         "PD J-integral and tracker",
                         "S0*/S0",
                         kMetricColumns,
                         {},
                         "initiation found"};
            for (double q : kRatios)
                t.rows.push_back(
                    metrics_row(runs, variant_name(ratio_run_base(q), t0), fmt::format("{:g}", q)));
            out.push_back(t);
        }
        return out;
    };
    return c;
}

} // namespace perisif::verification
