// "Model no more than a scene needs", measured: each quantity the campaigns check, from the 2D
// plane-strain model and from the paper's 3D periodic slab at the same dx, their difference,
// the tolerance it is judged against (the quantity's own check tolerance) and the verdict
// "2D suffices" (difference within it) or "needs 3D", with the cost of each model. The quick
// campaign uses 2D only for the quantities whose rows say it suffices; the rows it rests on are
// consistency checks, the others are reported.
#include <cmath>
#include <functional>

#include <fmt/format.h>

#include "verification/studies/studies.hpp"
#include "verification/studies/study_support.hpp"

namespace perisif::verification {
namespace {

/// The edge crack at dx = 2 mm with the quick campaign's load steps, in either model: its own
/// name, since the full campaign's edge_crack_dx2mm_m3 takes the paper's finer steps.
RunSpec edge_run(PdModel model) {
    RunSpec s = edge_crack_run(model, 2e-3, Level::Quick);
    s.name = pd_name_in(model, "edge_crack_quick_steps", 2e-3, 3);
    return s;
}

/// One quantity at one dx: how to read it from a run (or a pair of runs), and its tolerance.
struct Quantity {
    Quantity(std::string id_, std::string label_, std::string run_2d_, std::string run_3d_)
        : id(std::move(id_)), label(std::move(label_)), run_2d(std::move(run_2d_)),
          run_3d(std::move(run_3d_)) {}
    std::string id, label;
    std::string run_2d, run_3d; ///< run names
    /// The value from one run; NaN when it cannot be measured.
    std::function<double(const Runs&, const RunOutcome&)> value;
    /// The difference 3D − 2D as judged (relative unless `absolute`); default relative.
    bool absolute = false;
    /// Or a difference computed from both runs directly (K(t) histories).
    std::function<double(const RunOutcome& r2, const RunOutcome& r3)> difference;
    double tolerance = 0;
    std::string basis;
    bool quick_uses_2d = false; ///< a consistency check: the quick campaign relies on it
};

double kw_path(const RunOutcome& r, int what) {
    const Scene& sc = r.scene();
    const CrackPath p = kalthoff_path(r, sc.discretization.dx);
    switch (what) {
    case 0:
        return p.t_init * 1e6;
    case 1:
        return p.angle_deg;
    case 2:
        return p.speed / elastic(sc).c_R;
    default:
        return p.branched ? 1.0 : 0.0;
    }
}

double pc_metric(const RunOutcome& r, int what) {
    const PressurizedMetrics p = pressurized_metrics(r, r.scene().discretization.dx);
    return what == 0 ? p.t_init * 1e3 : p.K_Icr / 1e6;
}

std::vector<Quantity> quantities() {
    std::vector<Quantity> q;
    // Kalthoff–Winkler K_II(t), stationary crack: each model against deal.II, and each other.
    {
        Quantity k{"kw_kii", "KW |K_II(t)| RMS 10–25 µs / peak vs deal.II, 2r = 7.5 mm, dx = 1 mm",
                   kalthoff_sif_run(PdModel::PlaneStrain, 1e-3).name,
                   kalthoff_sif_run(PdModel::Slab, 1e-3).name};
        k.value = [](const Runs& runs, const RunOutcome& r) {
            const RunOutcome* fem = get(runs, kKalthoffFem);
            return fem ? kalthoff_kii_error(r, *fem, 0) : NAN;
        };
        k.difference = [](const RunOutcome& r2, const RunOutcome& r3) {
            return rms_difference(pd_k(r3, "K_II", 0), pd_k(r2, "K_II", 0), kKalthoffWindow);
        };
        k.tolerance = 0.074;
        k.basis = "the K_II error tolerated against deal.II at dx = 1 mm";
        k.quick_uses_2d = true;
        q.push_back(k);
    }
    for (double dx : {1e-3, 0.5e-3}) {
        const std::string n2 = kalthoff_impact_run(PdModel::PlaneStrain, dx, 3).name,
                          n3 = kalthoff_impact_run(PdModel::Slab, dx, 3).name;
        const std::string at = fmt::format(", dx = {:g} mm", dx * 1e3);
        const double angle_res = std::atan(3 * dx / 0.020) * 180 / kPi;
        Quantity t{fmt::format("kw_initiation_dx{:g}mm", dx * 1e3), "KW initiation time (µs)" + at,
                   n2, n3};
        t.value = [](const Runs&, const RunOutcome& r) { return kw_path(r, 0); };
        t.tolerance = 0.10;
        t.basis = "the paper check's ± 10 %";
        Quantity a{fmt::format("kw_angle_dx{:g}mm", dx * 1e3), "KW crack angle (°)" + at, n2, n3};
        a.value = [](const Runs&, const RunOutcome& r) { return kw_path(r, 1); };
        a.absolute = true;
        a.tolerance = angle_res;
        a.basis = "the angle a 20 mm path resolves, atan(3 dx / 20 mm)";
        Quantity v{fmt::format("kw_speed_dx{:g}mm", dx * 1e3), "KW crack speed / c_R" + at, n2, n3};
        v.value = [](const Runs&, const RunOutcome& r) { return kw_path(r, 2); };
        v.tolerance = 0.06;
        v.basis = "half the paper check's band (1600–1800 m/s) relative to its centre";
        Quantity b{fmt::format("kw_branched_dx{:g}mm", dx * 1e3), "KW branched (flag)" + at, n2, n3};
        b.value = [](const Runs&, const RunOutcome& r) { return kw_path(r, 3); };
        b.absolute = true;
        b.tolerance = 0;
        b.basis = "the same crack pattern";
        for (Quantity* x : {&t, &a, &v, &b})
            q.push_back(*x);
    }
    // Edge crack (dx = 2 mm, the quick campaign's stepping).
    {
        const std::string n2 = edge_run(PdModel::PlaneStrain).name, n3 = edge_run(PdModel::Slab).name;
        Quantity k{"edge_k_over_sigma", "edge crack K_I/σ, 2r = 40 mm, dx = 2 mm (m^½)", n2, n3};
        k.value = [](const Runs&, const RunOutcome& r) {
            return k_over_sigma(r, 1, load_value(r.scene(), Load::Kind::Traction));
        };
        k.tolerance = 0.01;
        k.basis = "the K/σ check's tolerance";
        k.quick_uses_2d = true;
        Quantity i{"edge_k_icr", "edge crack K at the initiation step, dx = 2 mm (MPa√m)", n2, n3};
        i.value = [](const Runs&, const RunOutcome& r) {
            const Scene& sc = r.scene();
            const double sigma = load_value(sc, Load::Kind::Traction);
            const auto row = initiation_row(r, sc.discretization.dx);
            return row ? k_over_sigma(r, 1, sigma) * col(r, "load_factor")[*row] * sigma / 1e6 : NAN;
        };
        i.tolerance = 0.01;
        i.basis = "the K_Icr check's ± 1 % (without its load-step allowance: both models take "
                  "the same steps)";
        q.push_back(k);
        q.push_back(i);
    }
    // Pressurized crack (dx = 0.1 m): the elastic K(t) before initiation and the fracture.
    for (double t0 : {10e-3, 1e-3}) {
        const std::string n2 = pressurized_rate_name({PdModel::PlaneStrain, 0.1, t0, "", {}}),
                          n3 = pressurized_rate_name({PdModel::Slab, 0.1, t0, "", {}});
        const std::string at = fmt::format(", t0 = {:g} ms, dx = 0.1 m", t0 * 1e3);
        if (t0 == 10e-3) {
            Quantity k{"pc_k_before_initiation", "pressurized K_I(t) before the first broken bond" + at,
                       n2, n3};
            k.value = [](const Runs&, const RunOutcome&) { return NAN; };
            k.difference = [](const RunOutcome& r2, const RunOutcome& r3) {
                const double t1 = std::min(pressurized_metrics(r2, 0.1).t_first_bond,
                                           pressurized_metrics(r3, 0.1).t_first_bond);
                return rms_difference(pd_k(r3, "K_I", 0), pd_k(r2, "K_I", 0),
                                      {-INFINITY, std::nextafter(t1, -INFINITY), t1, false});
            };
            k.tolerance = 0.02;
            k.basis = "the 2 % at which a small box stands for the large one";
            k.quick_uses_2d = true;
            q.push_back(k);
        }
        Quantity ti{fmt::format("pc_initiation_t0_{:g}ms", t0 * 1e3), "pressurized t_i (ms)" + at, n2, n3};
        ti.value = [](const Runs&, const RunOutcome& r) { return pc_metric(r, 0); };
        ti.tolerance = 0.10;
        ti.basis = "the paper checks' ± 10 %";
        Quantity kc{fmt::format("pc_k_icr_t0_{:g}ms", t0 * 1e3), "pressurized K_Icr (MPa√m)" + at, n2, n3};
        kc.value = [](const Runs&, const RunOutcome& r) { return pc_metric(r, 1); };
        kc.tolerance = 0.05;
        kc.basis = "the 5 % of the rate-insensitivity claim";
        q.push_back(ti);
        q.push_back(kc);
    }
    return q;
}

struct Measured {
    double v2 = NAN, v3 = NAN, diff = NAN;
    const RunOutcome *r2 = nullptr, *r3 = nullptr;
};

Measured measure(const Quantity& q, const Runs& runs) {
    Measured m;
    m.r2 = get(runs, q.run_2d), m.r3 = get(runs, q.run_3d);
    if (!m.r2 || !m.r3) return m;
    m.v2 = q.value(runs, *m.r2), m.v3 = q.value(runs, *m.r3);
    if (q.difference)
        m.diff = q.difference(*m.r2, *m.r3);
    else
        m.diff = q.absolute ? std::abs(m.v3 - m.v2) : std::abs(m.v3 - m.v2) / std::abs(m.v3);
    return m;
}

} // namespace

Case model_equivalence_study() {
    Case c;
    c.name = "model_equivalence";
    c.description = "Each checked quantity from the 2D model and the 3D slab at the same dx: where 2D suffices";
    c.levels = {Level::Full};
    c.runs = [](Level) {
        std::vector<RunSpec> r{kalthoff_fem_run(Level::Full)};
        for (double dx : {1e-3, 0.5e-3})
            for (PdModel m : {PdModel::PlaneStrain, PdModel::Slab})
                r.push_back(kalthoff_impact_run(m, dx, 3));
        for (PdModel m : {PdModel::PlaneStrain, PdModel::Slab}) {
            r.push_back(kalthoff_sif_run(m, 1e-3));
            r.push_back(edge_run(m));
            for (double t0 : {10e-3, 1e-3})
                r.push_back(pressurized_rate_run({m, 0.1, t0, "", {}}));
        }
        return r;
    };
    c.checks = [](const Runs& runs, Level) {
        std::vector<Check> out;
        for (const Quantity& q : quantities()) {
            const Measured m = measure(q, runs);
            const What what{q.id, "3D slab vs 2D: " + q.label,
                            q.quick_uses_2d ? CheckKind::Consistency : CheckKind::Info, q.run_3d};
            if (!m.r2 || !m.r3) {
                out.push_back(missing(what, !m.r2 ? q.run_2d : q.run_3d));
                continue;
            }
            const std::string source = "the 3D periodic slab (the paper's model) at the same dx";
            Check ch = q.quick_uses_2d
                           ? at_most(what, m.diff, q.tolerance, source,
                                     q.basis + "; the quick campaign uses 2D for this quantity")
                           : report_only(what, m.diff, source,
                                         "measures where 2D may stand in; the campaigns check this "
                                         "quantity in the slab");
            ch.note = fmt::format("2D {:.5g}, 3D {:.5g}; tolerance {:g} ({})", m.v2, m.v3,
                                  q.tolerance, q.basis);
            out.push_back(ch);
        }
        return out;
    };
    c.tables = [](const Runs& runs, Level) {
        StudyTable t{"model_equivalence",
                     "2D plane strain against the 3D periodic slab, per quantity (same dx)",
                     "2D model",
                     "quantity",
                     {"2D", "3D slab", "difference", "tolerance", "2D wall time (s)",
                      "3D wall time (s)", "2D particles", "3D particles", "2D bonds", "3D bonds"},
                     {},
                     "2D suffices where the difference is within the quantity's tolerance"};
        for (const Quantity& q : quantities()) {
            const Measured m = measure(q, runs);
            StudyTable::Row row{q.label, {}, false, ""};
            const auto cost = [](const RunOutcome* r, const char* what) {
                if (!r) return NAN;
                if (std::string(what) == "wall") return r->result.value("wall_time_s", NAN);
                return r->result["model"].value(what, NAN);
            };
            row.values = {m.v2,
                          m.v3,
                          m.diff,
                          q.tolerance,
                          cost(m.r2, "wall"),
                          cost(m.r3, "wall"),
                          cost(m.r2, "particles"),
                          cost(m.r3, "particles"),
                          cost(m.r2, "bonds"),
                          cost(m.r3, "bonds")};
            row.works = std::isfinite(m.diff) && m.diff <= q.tolerance;
            row.note = !m.r2 || !m.r3 ? "run missing or failed"
                       : row.works    ? "2D suffices"
                                      : "needs 3D";
            t.rows.push_back(row);
        }
        return std::vector<StudyTable>{t};
    };
    return c;
}

} // namespace perisif::verification
