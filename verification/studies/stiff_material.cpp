// The stiff material (the paper's Fig. 19b): E = 302 GPa (printed 30.2×10¹⁰; docs/scenes.md §4)
// against the base 30.2 GPa at t0 = 10 and 1 ms, in the paper's model (the 3D slab, dx = 0.1 m: the
// checks) and in 2D (dx = 0.05 m, beside it), both sampled every step.
//   "at low loading rates ... the critical SIF is higher for the softer material";
//   "the characteristic time to fracture decreases as the material stiffness increases": the
//   rise of K_Icr from t0 = 10 to 1 ms is smaller for the stiff material.
#include <cmath>

#include <fmt/format.h>

#include "verification/studies/studies.hpp"
#include "verification/studies/study_support.hpp"

namespace perisif::verification {
namespace {

/// The relative resolution of a sampled K_Icr: the K_I step between the two samples before
/// initiation, over K_Icr.
double kicr_resolution(const RunOutcome& r, const PressurizedMetrics& p, double dx) {
    const auto K = col(r, "J/contour0/K_I");
    const auto i0 = initiation_row(r, dx);
    return i0 && *i0 >= 2 ? std::abs(K[*i0 - 1] - K[*i0 - 2]) / p.K_Icr : NAN;
}

/// J and the history every step (the rate study samples every 5), so that K_Icr is resolved
/// to one step's K_I rise.
PressurizedRun material_run(const VariantModel& vm, bool stiff, double t0) {
    std::vector<Override> o = {{"jintegral.interval", "1"}, {"output.history_interval", "1"}};
    if (stiff) o.push_back({"material.E", "302e9"});
    return variant(vm, stiff ? "stiff1" : "base1", t0, o);
}

} // namespace

Case stiff_material_study() {
    Case c;
    c.name = "stiff_material";
    c.description = "E = 302 GPa against 30.2 GPa at t0 = 10 and 1 ms (paper Fig. 19b)";
    c.levels = {Level::Full};
    c.runs = [](Level) {
        std::vector<RunSpec> r;
        for (const VariantModel& vm : kVariantModels)
            for (double t0 : kVariantT0)
                for (bool stiff : {false, true})
                    r.push_back(pressurized_rate_run(material_run(vm, stiff, t0)));
        return r;
    };
    c.checks = [](const Runs& runs, Level) {
        std::vector<Check> out;
        const VariantModel& vm = kVariantModels.front(); // the paper's model
        PressurizedMetrics m[2][2]; // [stiff][t0 index]
        double res[2][2];
        for (int s = 0; s < 2; ++s)
            for (int k = 0; k < 2; ++k) {
                const std::string n = pressurized_rate_name(material_run(vm, s, kVariantT0[k]));
                const RunOutcome* r = get(runs, n);
                if (!r) return std::vector<Check>{missing({"stiff", "stiff material", CheckKind::Paper}, n)};
                m[s][k] = pressurized_metrics(*r, vm.dx);
                res[s][k] = kicr_resolution(*r, m[s][k], vm.dx);
            }
        // A ratio of two sampled K_Icr is resolved to the sum of their relative resolutions; a
        // finding must exceed twice that.
        const double noise_low = res[0][0] + res[1][0];
        Check low = at_least({"softer_kicr_higher", "K_Icr at t0 = 10 ms, soft / stiff", CheckKind::Paper},
                             m[0][0].K_Icr / m[1][0].K_Icr, 1 + 2 * noise_low,
                             "paper §4, Fig. 19b: at low rates the critical SIF is higher for the "
                             "softer material",
                             "1 plus twice the sampling resolution of the ratio");
        low.note = fmt::format("K_Icr {:.3f} (30.2 GPa) and {:.3f} MPa√m (302 GPa)",
                               m[0][0].K_Icr / 1e6, m[1][0].K_Icr / 1e6);
        out.push_back(low);
        const double rise_soft = m[0][1].K_Icr / m[0][0].K_Icr,
                     rise_stiff = m[1][1].K_Icr / m[1][0].K_Icr;
        const double noise_rise = res[0][0] + res[0][1] + res[1][0] + res[1][1];
        Check ch = at_most({"stiffer_rises_less", "rate rise K_Icr(1 ms)/K_Icr(10 ms), stiff / soft",
                            CheckKind::Paper},
                           rise_stiff / rise_soft, 1 - 2 * noise_rise,
                           "paper §4, Fig. 19b: the characteristic time to fracture decreases as "
                           "the stiffness increases (less rise at the same t0)",
                           "1 minus twice the sampling resolution of the double ratio");
        ch.note = fmt::format("rise {:.3f} (30.2 GPa), {:.3f} (302 GPa)", rise_soft, rise_stiff);
        out.push_back(ch);
        for (Check& x : out)
            x.resolution = fmt::format("{}, dx = {:g} m, m = 3", model_name(vm.model), vm.dx);
        return out;
    };
    c.tables = [](const Runs& runs, Level) {
        std::vector<StudyTable> out;
        for (const VariantModel& vm : kVariantModels) {
            StudyTable t{fmt::format("stiff_material_{}", vm.model == PdModel::Slab ? "3d" : "2d"),
                         fmt::format("Base (30.2 GPa) and stiff (302 GPa) material ({}, dx = {:g} m)",
                                     model_name(vm.model), vm.dx),
                         "PD J-integral and tracker",
                         "E, t0",
                         kMetricColumns,
                         {},
                         "initiation found"};
            for (double t0 : kVariantT0)
                for (bool stiff : {false, true})
                    t.rows.push_back(metrics_row(runs, pressurized_rate_name(material_run(vm, stiff, t0)),
                                                 vm.dx,
                                                 fmt::format("{} GPa, {:g} ms", stiff ? "302" : "30.2",
                                                             t0 * 1e3)));
            out.push_back(t);
        }
        return out;
    };
    return c;
}

} // namespace perisif::verification
