// The paper's further studies of the internally pressurized crack (cases.md §3, paper §4,
// Fig. 19), run by the full campaign at its resolution dx = 0.05 m: the tip-weakening ratio
// S0*/S0, the stiff material, and a smaller box with absorbing layers ("model no more than a
// scene needs"). Metrics: pressurized_metrics (case_support.hpp).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "verification/cases/case_support.hpp"
#include "verification/studies/studies.hpp"

namespace perisif::verification {
namespace {

constexpr double kDx = 0.05; // the full campaign's pressurized-crack spacing
const std::vector<double> kStudyT0 = {10e-3, 1e-3};

std::string ratio_base(double ratio) {
    return fmt::format("tw_{:g}", ratio);
}

/// The rate run of the base scene (S0*/S0 = 0.5, E = 30.2 GPa) is the pressurized case's own.
RunSpec variant_run(const std::string& base, double t0, std::vector<Override> extra) {
    return base.empty() ? pressurized_rate_run(t0, kDx)
                        : pressurized_rate_run(t0, kDx, extra, base);
}
std::string variant_name(const std::string& base, double t0) {
    return base.empty() ? pressurized_rate_name(t0, kDx) : pressurized_rate_name(t0, kDx, base);
}

/// A Table-2 row for one run.
StudyTable::Row metrics_row(const Runs& runs, const std::string& name, std::string parameter) {
    StudyTable::Row row{std::move(parameter), {}, false, ""};
    if (const RunOutcome* r = get(runs, name)) {
        const PressurizedMetrics p = pressurized_metrics(*r, kDx);
        row.values = {p.t_first_bond * 1e3, p.t_init * 1e3, p.dt_f * 1e3,
                      p.K_Icr / 1e6,        p.K_Id / 1e6,   p.speed};
        row.works = std::isfinite(p.t_init);
        row.note = p.branched ? fmt::format("branched at {:.3g} ms", p.t_branch * 1e3) : "";
    } else {
        row.values.assign(6, NAN);
        row.note = "run missing or failed";
    }
    return row;
}

const std::vector<std::string> kMetricColumns = {"first bond (ms)",   "t_i (ms)",
                                                 "Δt_f (ms)",         "K_Icr (MPa√m)",
                                                 "mean K_Id (MPa√m)", "speed (m/s)"};

} // namespace

// ---------------------------------------------------------------------------------------------
// S0*/S0 (paper Fig. 19a: "as the ratio of the critical stretch at the tip to the bulk material
// is decreased, both K_Icr and t_i decrease").

namespace {
const std::vector<double> kRatios = {0.3, 0.5, 0.7, 1.0};
std::string ratio_run_base(double ratio) {
    return ratio == 0.5 ? std::string{} : ratio_base(ratio); // 0.5: the scene's own value
}
} // namespace

Case tip_weakening_study() {
    Case c;
    c.name = "tip_weakening";
    c.description = "S0*/S0 = 0.3 … 1.0 at t0 = 10 and 1 ms (paper Fig. 19a)";
    c.levels = {Level::Full};
    c.runs = [](Level) {
        std::vector<RunSpec> r;
        for (double t0 : kStudyT0)
            for (double q : kRatios)
                r.push_back(variant_run(ratio_run_base(q), t0,
                                        {{"fracture.tip_weakening", fmt::format("{:g}", q)}}));
        return r;
    };
    c.checks = [name = c.name](const Runs& runs, Level) {
        std::vector<Check> out;
        std::vector<PressurizedMetrics> pm;
        for (double q : kRatios) {
            const RunOutcome* r = get(runs, variant_name(ratio_run_base(q), 10e-3));
            if (!r)
                return std::vector<Check>{
                    missing("S0 sweep", name, variant_name(ratio_run_base(q), 10e-3))};
            pm.push_back(pressurized_metrics(*r, kDx));
        }
        // Monotonic in the ratio: the number of neighbouring pairs that rise, of three.
        int k_up = 0, t_up = 0;
        for (std::size_t i = 1; i < pm.size(); ++i)
            k_up += pm[i].K_Icr > pm[i - 1].K_Icr, t_up += pm[i].t_init > pm[i - 1].t_init;
        std::string values;
        for (std::size_t i = 0; i < pm.size(); ++i)
            values += fmt::format("{}{:g}: K_Icr {:.3f} MPa√m, t_i {:.3f} ms", i ? "; " : "",
                                  kRatios[i], pm[i].K_Icr / 1e6, pm[i].t_init * 1e3);
        for (auto [what, n] : {std::pair{"K_Icr", k_up}, std::pair{"t_i", t_up}}) {
            Check ch{fmt::format("{} rises with S0*/S0 (rising pairs of 3), t0 = 10 ms", what),
                     name,
                     double(n),
                     3,
                     "paper §4, Fig. 19a: lower S0*/S0 lowers K_Icr and t_i",
                     3,
                     "lower",
                     "issue 5: the trend of the paper"};
            ch.pass = n == 3;
            ch.note = values;
            out.push_back(ch);
        }
        return out;
    };
    c.tables = [](const Runs& runs, Level) {
        std::vector<StudyTable> out;
        for (double t0 : kStudyT0) {
            StudyTable t{fmt::format("tip_weakening_t0_{:g}ms", t0 * 1e3),
                         fmt::format("S0*/S0 at t0 = {:g} ms (dx = 0.05 m)", t0 * 1e3),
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

// ---------------------------------------------------------------------------------------------
// The stiff material (paper Fig. 19b): E = 302 GPa (printed 30.2×10¹⁰; cases.md).
//   "at low loading rates ... the critical SIF is higher for the softer material";
//   "the characteristic time to fracture decreases as the material stiffness increases": the
//   rise of K_Icr from t0 = 10 to 1 ms is smaller for the stiff material.

Case stiff_material_study() {
    Case c;
    c.name = "stiff_material";
    c.description = "E = 302 GPa against 30.2 GPa at t0 = 10 and 1 ms (paper Fig. 19b)";
    c.levels = {Level::Full};
    c.runs = [](Level) {
        std::vector<RunSpec> r;
        for (double t0 : kStudyT0) {
            r.push_back(variant_run("", t0, {}));
            r.push_back(variant_run("stiff", t0, {{"material.E", "302e9"}}));
        }
        return r;
    };
    c.checks = [name = c.name](const Runs& runs, Level) {
        std::vector<Check> out;
        PressurizedMetrics m[2][2]; // [stiff][t0 index]
        for (int s = 0; s < 2; ++s)
            for (int k = 0; k < 2; ++k) {
                const std::string n = variant_name(s ? "stiff" : "", kStudyT0[k]);
                const RunOutcome* r = get(runs, n);
                if (!r) return std::vector<Check>{missing("stiff material", name, n)};
                m[s][k] = pressurized_metrics(*r, kDx);
            }
        Check low{"K_Icr at t0 = 10 ms, soft / stiff",
                  name,
                  m[0][0].K_Icr / m[1][0].K_Icr,
                  1.0,
                  "paper §4, Fig. 19b: the softer material's K_Icr is higher at low rates",
                  1.0,
                  "lower",
                  "the paper's finding (direction only)"};
        low.pass = std::isfinite(low.value) && low.value > 1;
        low.note = fmt::format("K_Icr {:.3f} (30.2 GPa) and {:.3f} MPa√m (302 GPa)",
                               m[0][0].K_Icr / 1e6, m[1][0].K_Icr / 1e6);
        out.push_back(low);
        const double rise_soft = m[0][1].K_Icr / m[0][0].K_Icr,
                     rise_stiff = m[1][1].K_Icr / m[1][0].K_Icr;
        Check ch{"rate rise K_Icr(1 ms)/K_Icr(10 ms), stiff / soft",
                 name,
                 rise_stiff / rise_soft,
                 1.0,
                 "paper §4, Fig. 19b: the characteristic time is shorter for the stiffer material",
                 1.0,
                 "upper",
                 "the paper's finding (direction only): a shorter characteristic time means less "
                 "rise at the same t0"};
        ch.pass = std::isfinite(ch.value) && ch.value < 1;
        ch.note = fmt::format("rise {:.3f} (30.2 GPa), {:.3f} (302 GPa)", rise_soft, rise_stiff);
        out.push_back(ch);
        return out;
    };
    c.tables = [](const Runs& runs, Level) {
        StudyTable t{"stiff_material",
                     "Base (30.2 GPa) and stiff (302 GPa) material (dx = 0.05 m)",
                     "PD J-integral and tracker",
                     "E, t0",
                     kMetricColumns,
                     {},
                     "initiation found"};
        for (double t0 : kStudyT0) {
            t.rows.push_back(metrics_row(runs, variant_name("", t0),
                                         fmt::format("30.2 GPa, {:g} ms", t0 * 1e3)));
            t.rows.push_back(metrics_row(runs, variant_name("stiff", t0),
                                         fmt::format("302 GPa, {:g} ms", t0 * 1e3)));
        }
        return std::vector<StudyTable>{t};
    };
    return c;
}

// ---------------------------------------------------------------------------------------------
// A smaller box with absorbing layers against the 30 m box (t0 = 10 ms, 0 – 4 ms, fracture on).
//   K(t) difference: RMS over the window of K_I(small) − K_I(30 m), the latter interpolated at
//   the small box's times, over the peak |K_I(30 m)| in the window; also over the window
//   before the 30 m box's initiation (the deterministic, elastic part).
//   Cost fraction: wall time (and particles) of the small box over the 30 m box's.

namespace {
struct Box {
    double size, layer; ///< m; layer 0: no absorbing layers
    std::string base() const {
        return layer > 0 ? fmt::format("pc_box{:g}m_layer{:g}m", size, layer)
                         : fmt::format("pc_box{:g}m_free", size);
    }
};
const std::vector<Box> kBoxes = {{12, 0}, {12, 2.5}, {20, 0}, {20, 3}};

RunSpec box_run(const Box& b) {
    const double c = 0.5 * b.size; // the crack stays centred
    std::vector<Override> o = {{"geometry.size", fmt::format("[{:g}, {:g}]", b.size, b.size)},
                               {"geometry.notch[0].start", fmt::format("[{:g}, {:g}]", c - 1.5, c)},
                               {"geometry.notch[0].end", fmt::format("[{:g}, {:g}]", c + 1.5, c)},
                               {"jintegral.reference_point", fmt::format("[{:g}, {:g}]", c, c)}};
    if (b.layer > 0) {
        o.push_back({"absorbing.enabled", "true"});
        o.push_back({"absorbing.thickness", fmt::format("{:g}", b.layer)});
    }
    return pressurized_dynamic_run(kDx, o, b.base());
}

struct KDifference {
    double window = NAN, before_initiation = NAN;
};
KDifference k_difference(const RunOutcome& small, const RunOutcome& big) {
    const KHistory ks = pd_k(small, "K_I", 0), kb = pd_k(big, "K_I", 0);
    const double t_init = pressurized_metrics(big, kDx).t_init;
    KDifference d;
    d.window = rms_difference(ks, kb, {});
    // Before the 30 m box's initiation (t < t_i; every sample when it does not initiate); an
    // invalid sample anywhere voids both, as the window's does.
    const double before = std::isfinite(t_init) ? std::nextafter(t_init, -INFINITY) : INFINITY;
    if (std::isfinite(d.window)) d.before_initiation = rms_difference(ks, kb, {-INFINITY, before});
    return d;
}
} // namespace

Case absorbing_box_study() {
    Case c;
    c.name = "absorbing_box";
    c.description = "Pressurized crack: 12 and 20 m boxes, with and without absorbing layers, "
                    "against the 30 m box (K(t) over 0–4 ms and cost)";
    c.levels = {Level::Full};
    c.runs = [](Level) {
        std::vector<RunSpec> r{pressurized_dynamic_run(kDx)};
        for (const Box& b : kBoxes)
            r.push_back(box_run(b));
        return r;
    };
    c.checks = [name = c.name](const Runs& runs, Level) {
        std::vector<Check> out;
        const std::string big_name = pd_name("pc_t0_10ms", kDx, 3);
        const RunOutcome* big = get(runs, big_name);
        // The claim: the smallest box with layers that the study offers (12 m, 16 % of the
        // particles) reproduces K(t) within 2 %; the 20 m box is reported in the table.
        const Box& b = kBoxes[1];
        const std::string n = pd_name(b.base(), kDx, 3);
        const RunOutcome* r = get(runs, n);
        if (!big || !r)
            return std::vector<Check>{missing("absorbing box", name, !big ? big_name : n)};
        const KDifference d = k_difference(*r, *big);
        Check ch = upper_check("K(t) difference 0–4 ms / peak, 12 m box with 2.5 m layers", name,
                               d.window, 0.02, "the 30 m box, same scene and resolution",
                               "issue 5: within 2 % over the same window");
        ch.run = n;
        ch.note = fmt::format("cost {:.0f} % of the 30 m box's wall time",
                              100 * r->result.value("wall_time_s", NAN) /
                                  big->result.value("wall_time_s", NAN));
        out.push_back(ch);
        return out;
    };
    c.tables = [](const Runs& runs, Level) {
        StudyTable t{"absorbing_box",
                     "Smaller boxes against the 30 m box (t0 = 10 ms, 0–4 ms, dx = 0.05 m)",
                     "PD absorbing layers",
                     "box, layer (m)",
                     {"particles / 30 m box", "wall time / 30 m box",
                      "K(t) difference 0–4 ms / peak (%)", "before initiation (%)"},
                     {},
                     "K(t) within 2 % of the 30 m box over the window"};
        const RunOutcome* big = get(runs, pd_name("pc_t0_10ms", kDx, 3));
        for (const Box& b : kBoxes) {
            const std::string n = pd_name(b.base(), kDx, 3);
            StudyTable::Row row{fmt::format("{:g}, {:g}", b.size, b.layer), {}, false, ""};
            const RunOutcome* r = get(runs, n);
            if (r && big) {
                const KDifference d = k_difference(*r, *big);
                row.values = {r->result["model"].value("particles", NAN) /
                                  big->result["model"].value("particles", NAN),
                              r->result.value("wall_time_s", NAN) /
                                  big->result.value("wall_time_s", NAN),
                              100 * d.window, 100 * d.before_initiation};
                row.works = d.window < 0.02;
            } else {
                row.values.assign(4, NAN);
                row.note = "run missing or failed";
            }
            t.rows.push_back(row);
        }
        return std::vector<StudyTable>{t};
    };
    return c;
}

} // namespace perisif::verification
