// A smaller box with absorbing layers against the 30 m box (t0 = 10 ms, 0 – 4 ms, fracture on).
//   K(t) difference: RMS over the window of K_I(small) − K_I(30 m), the latter interpolated at
//   the small box's times, over the peak |K_I(30 m)| in the window; also over the window
//   before the 30 m box's initiation (the deterministic, elastic part).
//   Cost fraction: wall time (and particles) of the small box over the 30 m box's.
//   First reflection: the earliest time a dilatational wave from the loaded faces can come back
//   to the tip from the box's edge. The shortest path runs along the crack line: from the
//   loaded part's end (b from the centre) out to the ±x face (L/2) and back to the tip (a):
//   t_refl = (L − a − b) / c_d. A box whose t_refl lies after the window cannot differ from a
//   larger one within it, layers or not.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "verification/studies/studies.hpp"
#include "verification/studies/study_support.hpp"

namespace perisif::verification {


namespace {
constexpr double kDx = 0.05; // the full campaign's 2D spacing of the pressurized crack
struct Box {
    double size, layer;     ///< m; layer 0: no absorbing layers
    bool impedance = false; ///< the layer's profile: graded (false) or impedance (true)
    std::string base() const {
        if (layer <= 0) return fmt::format("pc_box{:g}m_free", size);
        return fmt::format("pc_box{:g}m_{}{:g}m", size, impedance ? "impedance" : "layer", layer);
    }
    std::string label() const {
        return layer > 0 ? fmt::format("{:g}, {:g} {}", size, layer, impedance ? "impedance" : "graded")
                         : fmt::format("{:g}, none", size);
    }
    /// The in-plane scene (pd_in makes the slab of it).
    std::vector<Override> overrides() const {
        const double c = 0.5 * size; // the crack stays centred
        std::vector<Override> o = {{"geometry.size", fmt::format("[{:g}, {:g}]", size, size)},
                                   {"geometry.notch[0].start", fmt::format("[{:g}, {:g}]", c - 1.5, c)},
                                   {"geometry.notch[0].end", fmt::format("[{:g}, {:g}]", c + 1.5, c)},
                                   {"jintegral.reference_point", fmt::format("[{:g}, {:g}]", c, c)}};
        if (layer > 0) {
            o.push_back({"absorbing.enabled", "true"});
            o.push_back({"absorbing.thickness", fmt::format("{:g}", layer)});
            if (impedance) o.push_back({"absorbing.profile", "\"impedance\""});
        }
        return o;
    }
};
/// Every box the study runs under the t0 = 10 ms ramp to 4 ms: graded layers, impedance bands
/// of 0.4 – 1 m (8 – 20 dx), and boxes without layers.
const std::vector<Box> kBoxes = {{12, 0},          {12, 2.5},       {12, 0.4, true}, {12, 0.5, true},
                                 {12, 0.75, true}, {12, 1, true},   {15, 0},         {15, 0.5, true},
                                 {18, 0},          {18, 0.5, true}, {20, 0},         {20, 3}};
const Box kGraded12{12, 2.5}, kImpedance15{15, 0.5, true}, kFree15{15, 0}, kFree18{18, 0};
/// The boxes run again at every rate of the rate study (to 0.3 t0 + 3 ms).
const std::vector<Box> kRateBoxes = {kImpedance15, kFree15, kFree18};
/// The paper's model, the 3D slab, at its quick spacing 0.1 m (the band's 2δ is then 0.6 m).
constexpr double kSlabDx = 0.1;
const std::vector<Box> kSlabBoxes = {{15, 0}, {15, 0.6, true}, {18, 0}};
constexpr double kTarget = 0.01; ///< K(t) within 1 % of the 30 m box's
constexpr double kWindowEnd = 4e-3; ///< s, the runs' end time (pressurized_dynamic_run)

/// (L − a − b)/c_d of the run's scene (the header comment).
double first_reflection(const RunOutcome& r) {
    const Scene& sc = r.scene();
    const auto& range = sc.find_set("faces")->range;
    const double a = 0.5 * notch_length(sc), b = 0.5 * ((*range)[1] - (*range)[0]);
    return (sc.geometry.size[0] - a - b) / elastic(sc).c_d;
}

RunSpec box_run(const Box& b, PdModel model = PdModel::PlaneStrain, double dx = kDx) {
    return pressurized_dynamic_run(model, dx, b.overrides(), b.base());
}
PressurizedRun rate_box_run(const Box& b, double t0) {
    return {PdModel::PlaneStrain, kDx, t0, b.base(), b.overrides()};
}
PressurizedRun rate_reference_run(double t0) {
    return {PdModel::PlaneStrain, kDx, t0, "", {}};
}

struct KDifference {
    double window = NAN, before_initiation = NAN;
};
KDifference k_difference(const RunOutcome& small, const RunOutcome& big) {
    const KHistory ks = pd_k(small, "K_I", 0), kb = pd_k(big, "K_I", 0);
    const double t_init = pressurized_metrics(big, big.scene().discretization.dx).t_init;
    KDifference d;
    d.window = rms_difference(ks, kb, {});
    // Before the 30 m box's initiation (t < t_i; every sample when it does not initiate), over
    // the peak in that window; an invalid sample in it voids it (one after it, as a branched
    // crack gives, voids the window only).
    const double before = std::isfinite(t_init) ? std::nextafter(t_init, -INFINITY) : INFINITY;
    d.before_initiation = rms_difference(ks, kb, {-INFINITY, before, before});
    return d;
}
/// The boxes of one model against its 30 m box under the t0 = 10 ms ramp, 0–4 ms.
StudyTable box_table(const Runs& runs, PdModel model, double dx, const std::vector<Box>& boxes) {
    const bool slab = model == PdModel::Slab;
    StudyTable t{slab ? "absorbing_box_3d" : "absorbing_box",
                 fmt::format("Smaller boxes against the 30 m box (t0 = 10 ms, 0–4 ms, {}, dx = {:g} m)",
                             model_name(model), dx),
                 "PD absorbing layers",
                 "box, layer (m)",
                 {"particles / 30 m box", "wall time / 30 m box",
                  "K(t) difference 0–4 ms / peak (%)", "before initiation (%)",
                  "first reflection at the tip (ms)", "t_i − t_i(30 m) (ms)"},
                 {},
                 "K(t) within 2 % of the 30 m box over the window"};
    const RunOutcome* big = get(runs, pd_name_in(model, "pc_t0_10ms", dx, 3));
    for (const Box& b : boxes) {
        const std::string n = pd_name_in(model, b.base(), dx, 3);
        StudyTable::Row row{b.label(), {}, false, ""};
        const RunOutcome* r = get(runs, n);
        if (r && big) {
            const KDifference d = k_difference(*r, *big);
            row.values = {r->result["model"].value("particles", NAN) /
                              big->result["model"].value("particles", NAN),
                          r->result.value("wall_time_s", NAN) / big->result.value("wall_time_s", NAN),
                          100 * d.window, 100 * d.before_initiation, 1e3 * first_reflection(*r),
                          1e3 * (pressurized_metrics(*r, dx).t_init - pressurized_metrics(*big, dx).t_init)};
            row.works = d.window < 0.02;
        } else {
            row.values.assign(6, NAN);
            row.note = "run missing or failed";
        }
        t.rows.push_back(row);
    }
    return t;
}
} // namespace

Case absorbing_box_study() {
    Case c;
    c.name = "absorbing_box";
    c.description = "Pressurized crack: 12 – 20 m boxes with graded or impedance layers or none, "
                    "against the 30 m box (K(t) over 0–4 ms and at every rate, and cost)";
    c.levels = {Level::Full};
    c.runs = [](Level) {
        std::vector<RunSpec> r{pressurized_dynamic_run(PdModel::PlaneStrain, kDx)};
        for (const Box& b : kBoxes)
            r.push_back(box_run(b));
        r.push_back(pressurized_dynamic_run(PdModel::Slab, kSlabDx));
        for (const Box& b : kSlabBoxes)
            r.push_back(box_run(b, PdModel::Slab, kSlabDx));
        for (double t0 : kPressurizedRateT0) {
            r.push_back(pressurized_rate_run(rate_reference_run(t0)));
            for (const Box& b : kRateBoxes)
                r.push_back(pressurized_rate_run(rate_box_run(b, t0)));
        }
        return r;
    };
    c.checks = [](const Runs& runs, Level) {
        const std::string big_name = pd_name("pc_t0_10ms", kDx, 3);
        const RunOutcome* big = get(runs, big_name);
        // The claim: the smallest box with layers that the study offers (12 m, 16 % of the
        // particles) reproduces K(t) within 2 %; the 20 m box is reported in the table.
        const Box& b = kGraded12;
        const std::string n = pd_name(b.base(), kDx, 3);
        const RunOutcome* r = get(runs, n);
        const What what{"k_difference_12m_layers", "K(t) difference 0–4 ms / peak, 12 m box with 2.5 m layers",
                        CheckKind::Consistency, n};
        if (!big || !r) return std::vector<Check>{missing(what, !big ? big_name : n)};
        const KDifference d = k_difference(*r, *big);
        Check ch = at_most(what, d.window, 0.02, "the 30 m box, same scene and resolution",
                           "a small box stands for the large one when K(t) agrees to the 2 % "
                           "at which the rate study's K_Icr trends are read");
        ch.note = fmt::format("cost {:.0f} % of the 30 m box's wall time",
                              100 * r->result.value("wall_time_s", NAN) /
                                  big->result.value("wall_time_s", NAN));
        ch.resolution = fmt::format("2D plane strain, dx = {:g} m, m = 3", kDx);
        // Causality: the 18 m box without layers (36 % of the particles), whose first
        // reflection reaches the tip after the window, must give the 30 m box's K(t).
        const Box& f = kFree18;
        const std::string fn = pd_name(f.base(), kDx, 3);
        const What fwhat{"k_difference_18m_free",
                         "K(t) difference 0–4 ms / peak, 18 m box without layers (no reflection "
                         "reaches the tip in the window)",
                         CheckKind::Consistency, fn};
        const RunOutcome* fr = get(runs, fn);
        if (!fr) return std::vector<Check>{ch, missing(fwhat, fn)};
        Check cf = at_most(fwhat, k_difference(*fr, *big).window, 0.01,
                           "the 30 m box, same scene and resolution",
                           "no wave from the box's edge reaches the tip before the window ends, so "
                           "the two boxes solve the same problem there: 1 %, the target a small box "
                           "must meet");
        cf.note = fmt::format("first reflection at the tip {:.2f} ms (window {:g} ms); cost {:.0f} % "
                              "of the 30 m box's wall time, {:.0f} % of its particles",
                              1e3 * first_reflection(*fr), 1e3 * kWindowEnd,
                              100 * fr->result.value("wall_time_s", NAN) /
                                  big->result.value("wall_time_s", NAN),
                              100 * fr->result["model"].value("particles", NAN) /
                                  big->result["model"].value("particles", NAN));
        cf.resolution = ch.resolution;
        std::vector<Check> out{ch, cf};
        // The impedance band: the 15 m box (25 % of the particles), whose first reflection
        // reaches the tip at 3.35 ms, inside the window.
        const std::string in = pd_name(kImpedance15.base(), kDx, 3);
        const What iwhat{"k_difference_15m_impedance",
                         "K(t) difference 0–4 ms / peak, 15 m box with a 0.5 m impedance band",
                         CheckKind::Consistency, in};
        if (const RunOutcome* ir = get(runs, in)) {
            Check ci = at_most(iwhat, k_difference(*ir, *big).window, kTarget,
                               "the 30 m box, same scene and resolution",
                               "1 %: the target a small box must meet to stand for the 30 m one");
            ci.note = fmt::format("first reflection at the tip {:.2f} ms; cost {:.0f} % of the 30 m "
                                  "box's wall time; the band (10 dx) as measured best on the 12 m "
                                  "box among 0.4 – 1 m, with 0.4 m",
                                  1e3 * first_reflection(*ir),
                                  100 * ir->result.value("wall_time_s", NAN) /
                                      big->result.value("wall_time_s", NAN));
            ci.resolution = ch.resolution;
            out.push_back(ci);
        } else {
            out.push_back(missing(iwhat, in));
        }
        return out;
    };
    c.tables = [](const Runs& runs, Level) {
        StudyTable t = box_table(runs, PdModel::PlaneStrain, kDx, kBoxes);
        StudyTable ts = box_table(runs, PdModel::Slab, kSlabDx, kSlabBoxes);
        // Every rate, against the 30 m box's rate run: K(t) up to the 30 m box's initiation
        // (what t_i and K_Icr are read from; after it the cracks may branch and the contours
        // lose their validity) and t_i itself.
        std::vector<std::string> cols;
        for (const Box& b : kRateBoxes) {
            cols.push_back(fmt::format("{}: K(t) difference before t_i / peak (%)", b.label()));
            cols.push_back(fmt::format("{}: t_i / t_i(30 m) − 1 (%)", b.label()));
        }
        cols.push_back("t_i(30 m) (ms)");
        StudyTable rt{"absorbing_box_rates",
                      "Smaller boxes against the 30 m box at every rate of the rate study (2D, dx = 0.05 m)",
                      "PD absorbing layers",
                      "P0/t0 (MPa/ms)",
                      cols,
                      {},
                      "K(t) before initiation and t_i within 1 % of the 30 m box's, every box of the row"};
        for (double t0 : kPressurizedRateT0) {
            StudyTable::Row row{fmt::format("{:g}", 10e6 / t0 / 1e9), {}, true, ""};
            const RunOutcome* ref = get(runs, pressurized_rate_name(rate_reference_run(t0)));
            for (const Box& b : kRateBoxes) {
                const RunOutcome* r = get(runs, pressurized_rate_name(rate_box_run(b, t0)));
                if (r && ref) {
                    const KDifference d = k_difference(*r, *ref);
                    const double ti = pressurized_metrics(*r, kDx).t_init /
                                          pressurized_metrics(*ref, kDx).t_init - 1;
                    row.values.push_back(100 * d.before_initiation);
                    row.values.push_back(100 * ti);
                    row.works = row.works && d.before_initiation < kTarget && std::abs(ti) < kTarget;
                } else {
                    row.values.insert(row.values.end(), {NAN, NAN});
                    row.works = false;
                    row.note = "run missing or failed";
                }
            }
            row.values.push_back(ref ? 1e3 * pressurized_metrics(*ref, kDx).t_init : NAN);
            rt.rows.push_back(row);
        }
        return std::vector<StudyTable>{t, ts, rt};
    };
    return c;
}

} // namespace perisif::verification
