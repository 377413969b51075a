// The stiff material (the paper's Fig. 19b): E = 302 GPa (printed 30.2×10¹⁰; cases.md) against
// the base 30.2 GPa at t0 = 10 and 1 ms, dx = 0.05 m.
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
double kicr_resolution(const RunOutcome& r, const PressurizedMetrics& p) {
    const auto K = col(r, "J/contour0/K_I");
    const auto i0 = initiation_row(r, kVariantDx);
    return i0 && *i0 >= 2 ? std::abs(K[*i0 - 1] - K[*i0 - 2]) / p.K_Icr : NAN;
}

} // namespace

Case stiff_material_study() {
    Case c;
    c.name = "stiff_material";
    c.description = "E = 302 GPa against 30.2 GPa at t0 = 10 and 1 ms (paper Fig. 19b)";
    c.levels = {Level::Full};
    c.runs = [](Level) {
        std::vector<RunSpec> r;
        for (double t0 : kVariantT0) {
            r.push_back(variant_run("", t0, {}));
            r.push_back(variant_run("stiff", t0, {{"material.E", "302e9"}}));
        }
        return r;
    };
    c.checks = [](const Runs& runs, Level) {
        std::vector<Check> out;
        PressurizedMetrics m[2][2]; // [stiff][t0 index]
        double res[2][2];
        for (int s = 0; s < 2; ++s)
            for (int k = 0; k < 2; ++k) {
                const std::string n = variant_name(s ? "stiff" : "", kVariantT0[k]);
                const RunOutcome* r = get(runs, n);
                if (!r) return std::vector<Check>{missing({"stiff", "stiff material", CheckKind::Paper}, n)};
                m[s][k] = pressurized_metrics(*r, kVariantDx);
                res[s][k] = kicr_resolution(*r, m[s][k]);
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
        for (Check& x : out) x.resolution = fmt::format("2D plane strain, dx = {:g} m, m = 3", kVariantDx);
        return out;
    };
    c.tables = [](const Runs& runs, Level) {
        StudyTable t{"stiff_material",
                     fmt::format("Base (30.2 GPa) and stiff (302 GPa) material (dx = {:g} m)", kVariantDx),
                     "PD J-integral and tracker",
                     "E, t0",
                     kMetricColumns,
                     {},
                     "initiation found"};
        for (double t0 : kVariantT0) {
            t.rows.push_back(metrics_row(runs, variant_name("", t0),
                                         fmt::format("30.2 GPa, {:g} ms", t0 * 1e3)));
            t.rows.push_back(metrics_row(runs, variant_name("stiff", t0),
                                         fmt::format("302 GPa, {:g} ms", t0 * 1e3)));
        }
        return std::vector<StudyTable>{t};
    };
    return c;
}

} // namespace perisif::verification
