// Kalthoff–Winkler (docs/scenes.md §2): the crack path under the 16.5 m/s impact against the
// paper's findings, and K_II(t) under the 200 MPa step against the deal.II elastodynamic
// reference of the same half model. The metrics (initiation, angle, speed, branching, the K_II
// error) are defined once in case_support.hpp.
#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include <fmt/format.h>

#include "verification/cases/case_support.hpp"
#include "verification/cases/cases.hpp"

namespace perisif::verification {
namespace {

struct Kalthoff {
    std::string impact_scene = "kalthoff_winkler_impact.toml", sif_scene = "kalthoff_winkler.toml";
    /// The paper's contours 2r = 3.75, 7.5, 15 mm (Fig. 11); a run keeps those at least 2δ wide.
    std::vector<double> contours = {3.75e-3, 7.5e-3, 15e-3};
    /// δ-convergence at m = 3 (Figs. 8, 12).
    std::vector<double> dxs = {2e-3, 1e-3, 0.5e-3, 0.25e-3};
    /// The full campaign's crack-path runs: δ-convergence at m = 3, then m-convergence (Figs. 9,
    /// 13): δ = 3 mm with dx = 1, 0.75, 0.5 mm and δ = 0.75 mm with dx = 0.25, 0.1875, 0.125 mm.
    std::vector<std::pair<double, double>> path_runs = {{2e-3, 3},      {1e-3, 3},    {0.5e-3, 3},
                                                        {0.25e-3, 3},   {0.75e-3, 4}, {0.5e-3, 6},
                                                        {0.1875e-3, 4}, {0.125e-3, 6}};
    /// The paper's own model, the 3D slab: its crack-path findings are checked there (2D
    /// initiates 7 µs early and branches; the model-equivalence table), at dx = 1, 0.5, 0.25 mm.
    std::vector<double> slab_dxs = {1e-3, 0.5e-3, 0.25e-3};
    /// The quick campaign's K_II(t) runs (the checks read the finest) and its 2D crack-path
    /// runs, which chart the initiation time against LEFM beside the slab's.
    std::vector<double> quick_dxs = {1e-3, 0.5e-3};
    /// The quick campaign's slab impact: 0.5 mm (280 000 particles, about 5 minutes on 2 cores).
    /// At 1 mm the slab initiates at 26.0 µs, branches and runs at 53° (measured): too coarse
    /// for the findings it checks.
    double quick_slab_dx = 0.5e-3;
    double sif_end_time = 30e-6;
    /// The paper's findings (docs/scenes.md §2): initiation 23 µs; crack at 68–70° (its principal
    /// stress direction 68°, the experiment ≈ 70°); 1725 m/s, against 1600 (DEM) and 1800 m/s
    /// (XFEM) of the methods it compares with; one crack.
    double t_init_paper = 23e-6, angle_lo = 68, angle_hi = 70, v_lo = 1600, v_hi = 1800;
    /// RMS K_II error tolerance at dx: the error measured one refinement coarser in the full
    /// campaign's δ-convergence (15 mm contour: 7.4, 4.5, 2.4, 1.4 % at dx = 2, 1, 0.5,
    /// 0.25 mm), so that losing one level of resolution fails.
    std::map<double, double> kii_tolerance = {{1e-3, 0.074}, {0.5e-3, 0.045}, {0.25e-3, 0.024}};
    double min_order = 0.5; ///< observed order of the K_II error in dx (measured 0.81)

    std::vector<double> dx_of(Level l) const {
        return l == Level::Quick ? quick_dxs : dxs;
    }
    /// The impact runs of a level as (model, dx, m): quick, the slab at quick_slab_dx and 2D at
    /// quick_dxs; else the slab's δ-convergence and 2D's path runs.
    std::vector<std::tuple<PdModel, double, double>> impacts(Level l) const {
        std::vector<std::tuple<PdModel, double, double>> out;
        if (l == Level::Quick) {
            out.push_back({PdModel::Slab, quick_slab_dx, 3});
            for (double dx : quick_dxs)
                out.push_back({PdModel::PlaneStrain, dx, 3});
        } else {
            for (double dx : slab_dxs)
                out.push_back({PdModel::Slab, dx, 3});
            for (auto [dx, m] : path_runs)
                out.push_back({PdModel::PlaneStrain, dx, m});
        }
        return out;
    }
    std::string contour_list(double dx, double m) const {
        std::string c;
        for (double side : contours)
            if (side >= 2 * m * dx * (1 - 1e-12))
                c += (c.empty() ? "" : ", ") + fmt::format("{:g}", side);
        return "[" + c + "]";
    }
    /// J (and so the tip) every 5 steps: ~1.5 mm of growth between samples at 0.6 c_R.
    RunSpec impact(PdModel model, double dx, double m) const {
        return pd_in(model, "kw_impact", impact_scene, dx, m,
                     {{"jintegral.contours", contour_list(dx, m)},
                      {"jintegral.interval", "5"},
                      {"output.history_interval", "5"}});
    }
    RunSpec sif(PdModel model, double dx) const {
        return pd_in(model, "kw_sif", sif_scene, dx, 3,
                     {{"solver.end_time", fmt::format("{:g}", sif_end_time)},
                      {"fracture.enabled", "false"},
                      {"jintegral.contours", contour_list(dx, 3)},
                      {"jintegral.interval", "5"},
                      {"output.history_interval", "5"}});
    }
};
const Kalthoff kKw;

/// The crack-path checks of one impact run (the paper's findings, in the run's model).
std::vector<Check> path_checks(const RunOutcome& r, const std::string& run) {
    const Scene& sc = r.scene();
    const double dx = sc.discretization.dx, c_R = elastic(sc).c_R;
    const std::string res =
        fmt::format("{}, dx = {:g} mm, m = {:g}",
                    sc.discretization.dimension == 3 ? "3D periodic slab" : "2D plane strain",
                    dx * 1e3, sc.discretization.m);
    const CrackPath p = kalthoff_path(r, dx);
    std::vector<Check> out;
    Check ci = band({"initiation_time", "initiation time (µs)", CheckKind::Paper, run},
                    p.t_init * 1e6, 0.9 * kKw.t_init_paper * 1e6, 1.1 * kKw.t_init_paper * 1e6,
                    "paper §3.2: initiation at 23 µs (its own PD, resolution unstated)",
                    "± 10 %: the relative scatter of the crack speeds of the methods the paper "
                    "compares with (1600–1800 m/s around its 1725)");
    // The angle of a path fitted over 20 mm of growth on a lattice of spacing dx resolves to
    // about atan(3 dx / 20 mm) (the tip is a damaged particle averaged with its neighbours).
    const double resolution = std::atan(3 * dx / 0.020) * 180 / kPi;
    Check ca = band({"crack_angle", "crack angle from the notch (deg)", CheckKind::Paper, run},
                    p.angle_deg, kKw.angle_lo - resolution, kKw.angle_hi + resolution,
                    "paper §3.2: 68° (its maximum principal stress); the experiment ≈ 70°",
                    fmt::format("68–70° ± {:.1f}°: the angle a 20 mm path resolves on the lattice, "
                                "atan(3 dx / 20 mm)",
                                resolution));
    ca.figure = "damage";
    Check cv = band({"crack_speed", "crack speed / c_R", CheckKind::Paper, run}, p.speed / c_R,
                    kKw.v_lo / c_R, kKw.v_hi / c_R,
                    fmt::format("paper §3.2: 1725 m/s ≈ 0.6 c_R (c_R = {:.0f} m/s, the scene's)", c_R),
                    "the methods the paper compares with: DEM 1600, XFEM 1800 m/s");
    Check cb = at_most({"branched", "branched (secondary front flagged)", CheckKind::Paper, run},
                       p.branched ? 1.0 : 0.0, 0.0, "paper §3.2 and the experiment: one crack",
                       "no second front at any time");
    for (Check* c : {&ci, &ca, &cv, &cb}) {
        c->resolution = res;
        out.push_back(*c);
    }
    return out;
}

/// The impact run against LEFM: deal.II's stationary crack under the same 16.5 m/s impact
/// (kw_impact_fem). Before initiation the PD K_II(t) of each contour against deal.II's (RMS over
/// 10 µs to the earlier of the two initiation times, magnitudes, over deal.II's peak there); the
/// PD initiation's delay after the LEFM time; the PD path angle against the maximum-hoop-stress
/// kink angle.
std::vector<Check> lefm_impact_checks(const RunOutcome& r, const std::string& run,
                                      const RunOutcome& fem) {
    const Scene& sc = r.scene();
    const double dx = sc.discretization.dx;
    const std::string res =
        fmt::format("{}, dx = {:g} mm, m = {:g}",
                    sc.discretization.dimension == 3 ? "3D periodic slab" : "2D plane strain",
                    dx * 1e3, sc.discretization.m);
    const CrackPath p = kalthoff_path(r, dx);
    const LefmInitiation lefm = lefm_initiation(fem);
    const double t_lefm = lefm.t, theta = lefm.angle_deg;
    const std::string src = "deal.II elastodynamic, stationary crack, 16.5 m/s impact, finest mesh (" +
                            kKalthoffImpactFem + ")";
    std::vector<Check> out;
    const double t_end = std::min(p.t_init, t_lefm);
    const auto sides = contour_sides(r);
    const double tol = kKw.kii_tolerance.count(dx) ? kKw.kii_tolerance.at(dx) : NAN;
    for (std::size_t k = 0; k < sides.size(); ++k) {
        const std::string side = fmt::format("{:g}", sides[k] * 1e3);
        const RmsWindow w{10e-6, t_end, t_end, true};
        Check ck = at_most(
            {"lefm.kii_before_initiation.2r" + side + "mm",
             "impact: RMS |K_II| error 10 µs – initiation / peak, 2r = " + side + " mm",
             CheckKind::Computed, run},
            rms_difference(pd_k(r, "K_II", k), fem_k(fem, "K_II", fem_ring_near(fem, sides[k])), w),
            tol, src,
            fmt::format("{:.1f} %: the K_II(t) tolerance of the 200 MPa scene at this dx (the same "
                        "J on the same lattice)",
                        100 * tol));
        ck.resolution = res;
        ck.figure = "k_vs_time";
        ck.note = fmt::format("window 10 – {:.2f} µs", t_end * 1e6);
        out.push_back(ck);
    }
    Check cd = report_only({"lefm.initiation_delay", "PD initiation − LEFM initiation (µs)",
                            CheckKind::Info, run},
                           (p.t_init - t_lefm) * 1e6, src,
                           "the PD delay after the LEFM time (the paper's Δt_f): reported");
    cd.note = fmt::format("LEFM initiation {:.2f} µs (maximum hoop stress, K_f = sqrt(E' G_c)); "
                          "PD {:.2f} µs",
                          t_lefm * 1e6, p.t_init * 1e6);
    cd.resolution = res;
    out.push_back(cd);
    const double resolution = std::atan(3 * dx / 0.020) * 180 / kPi;
    Check ca = band({"lefm.kink_angle", "crack angle against the LEFM kink angle (deg)",
                     CheckKind::Computed, run},
                    p.angle_deg, theta - resolution, theta + resolution,
                    src + ": the maximum-hoop-stress angle at the LEFM initiation",
                    fmt::format("± {:.1f}°: the angle a 20 mm path resolves on the lattice, "
                                "atan(3 dx / 20 mm)",
                                resolution));
    ca.resolution = res;
    // The same criterion at PD's own initiation time: the direction LEFM would give when the PD
    // crack starts (the K ratio has changed since the LEFM initiation).
    const double theta_pd = lefm_kink_angle_at(fem, p.t_init);
    ca.note = fmt::format("deal.II's maximum-hoop-stress angle: {:.1f}° at the LEFM initiation "
                          "({:.2f} µs), {:.1f}° at the PD initiation ({:.2f} µs)",
                          theta, t_lefm * 1e6, theta_pd, p.t_init * 1e6);
    ca.alternatives.push_back(
        {"the PD angle minus deal.II's maximum-hoop-stress angle at the PD initiation time (deg)",
         p.angle_deg - theta_pd});
    out.push_back(ca);
    return out;
}

} // namespace

RunSpec kalthoff_impact_fem_run(Level level) {
    std::vector<Override> o;
    if (level != Level::Full) o = {{"fem.cell_sizes", "[2.5e-3, 1e-3, 5e-4]"}, {"fem.dt_halving", "false"}};
    return {kKalthoffImpactFem, RunSpec::Method::FemKalthoff, kKw.impact_scene, o, 0, 0};
}

RunSpec kalthoff_impact_run(PdModel model, double dx, double m) {
    return kKw.impact(model, dx, m);
}
RunSpec kalthoff_sif_run(PdModel model, double dx) {
    return kKw.sif(model, dx);
}

RunSpec kalthoff_fem_run(Level level) {
    std::vector<Override> o;
    if (level != Level::Full) o = {{"fem.cell_sizes", "[2.5e-3, 1e-3, 5e-4]"}, {"fem.dt_halving", "false"}};
    return {kKalthoffFem, RunSpec::Method::FemKalthoff, kKw.sif_scene, o, 0, 0};
}

namespace {

/// The runs of each level: the impact in the slab and in 2D, the SIF scene in 2D, deal.II.
std::vector<RunSpec> kw_runs(Level level) {
    std::vector<RunSpec> r;
    for (auto [model, dx, m] : kKw.impacts(level))
        r.push_back(kKw.impact(model, dx, m));
    // K_II(t) of the stationary crack: 2D suffices (the model-equivalence table).
    for (double dx : kKw.dx_of(level))
        r.push_back(kKw.sif(PdModel::PlaneStrain, dx));
    r.push_back(kalthoff_fem_run(level));
    r.push_back(kalthoff_impact_fem_run(level));
    return r;
}

std::vector<Check> kw_checks(const Runs& runs, Level level) {
    std::vector<Check> out;
    const double dx = kKw.dx_of(level).back(); // the finest of the level
    const double slab_dx = level == Level::Quick ? kKw.quick_slab_dx : kKw.slab_dxs.back();
    const std::string imp = pd_name_in(PdModel::Slab, "kw_impact", slab_dx, 3),
                      sif = pd_name("kw_sif", dx, 3);
    const RunOutcome* ifem = get(runs, kKalthoffImpactFem);
    if (const RunOutcome* r = get(runs, imp)) {
        for (Check& ch : path_checks(*r, imp))
            out.push_back(ch);
        if (ifem)
            for (Check& ch : lefm_impact_checks(*r, imp, *ifem))
                out.push_back(ch);
        else
            out.push_back(missing({"lefm", "impact against LEFM", CheckKind::Computed},
                                  kKalthoffImpactFem));
    } else {
        out.push_back(missing({"crack_path", "crack path", CheckKind::Paper}, imp));
    }
    const RunOutcome* fem = get(runs, kKalthoffFem);
    const RunOutcome* ps = get(runs, sif);
    if (!fem || !ps) {
        out.push_back(missing({"kii_error", "K_II(t) against deal.II", CheckKind::Computed},
                              !fem ? kKalthoffFem : sif));
        return out;
    }
    const auto sides = contour_sides(*ps);
    const double tol = kKw.kii_tolerance.at(dx);
    for (std::size_t k = 0; k < sides.size(); ++k) {
        const std::string side = fmt::format("{:g}", sides[k] * 1e3);
        Check ck = at_most(
            {"kii_error.2r" + side + "mm", "RMS |K_II| error 10–25 µs / peak, 2r = " + side + " mm",
             CheckKind::Computed, sif},
            kalthoff_kii_error(*ps, *fem, k), tol,
            "deal.II elastodynamic, same half model, finest mesh (" + kKalthoffFem + ")",
            fmt::format("{:.1f} %: the error measured at dx = {:g} mm, one refinement coarser "
                        "(full campaign, 15 mm contour)",
                        100 * tol, 2 * dx * 1e3));
        ck.resolution = fmt::format("2D plane strain, dx = {:g} mm, m = 3", dx * 1e3);
        ck.figure = "k_vs_time";
        ck.primary = k == 0;
        out.push_back(ck);
    }
    if (level != Level::Full) return out;
    // δ-convergence of K_II(t) (m = 3): the error on the 15 mm contour (valid at every dx);
    // the observed order is the least-squares slope of log error against log dx.
    std::vector<double> ldx, lerr;
    std::string values;
    for (double h : kKw.dxs)
        if (const RunOutcome* r = get(runs, pd_name("kw_sif", h, 3))) {
            const double e = kalthoff_kii_error(*r, *fem, contour_sides(*r).size() - 1);
            values += fmt::format("{}dx {:g} mm: {:.2f} %", values.empty() ? "" : "; ", h * 1e3,
                                  100 * e);
            if (std::isfinite(e) && e > 0) ldx.push_back(std::log(h)), lerr.push_back(std::log(e));
        }
    Check cr = at_least({"kii_error_order", "observed order of the K_II(t) error in dx (2r = 15 mm)",
                         CheckKind::Consistency},
                        ldx.size() == kKw.dxs.size() ? slope(ldx, lerr, false) : NAN,
                        kKw.min_order, "deal.II finest mesh; kw_sif at dx = 2, 1, 0.5, 0.25 mm",
                        "the error falls at least as dx^0.5 (measured 0.81): a stalled "
                        "convergence fails");
    cr.note = values;
    out.push_back(cr);
    return out;
}

std::vector<StudyTable> kw_tables(const Runs& runs, Level level) {
    if (level != Level::Full) return std::vector<StudyTable>{};
    StudyTable t{"kalthoff_convergence",
                 "Kalthoff–Winkler δ- and m-convergence: crack path and K_II(t)",
                 "PD crack path",
                 "model, dx (mm), m",
                 {"δ (mm)", "initiation (µs)", "angle (°)", "speed / c_R", "branched",
                  "K_II error, 2r = 15 mm (%)"},
                 {},
                 "every path check of the case passes (the paper's findings)"};
    const RunOutcome* fem = get(runs, kKalthoffFem);
    for (auto [model, dx, m] : kKw.impacts(Level::Full)) {
        StudyTable::Row row{fmt::format("{}, {:g}, {:g}", model == PdModel::Slab ? "3D" : "2D",
                                        dx * 1e3, m),
                            {m * dx * 1e3},
                            false,
                            ""};
        const std::string name = pd_name_in(model, "kw_impact", dx, m);
        if (const RunOutcome* r = get(runs, name)) {
            const CrackPath p = kalthoff_path(*r, dx);
            row.values.insert(row.values.end(),
                              {p.t_init * 1e6, p.angle_deg, p.speed / elastic(r->scene()).c_R,
                               p.branched ? 1.0 : 0.0});
            row.works = true;
            for (const Check& ch : path_checks(*r, name))
                row.works = row.works && ch.pass;
            row.note = p.branched ? "second front" : "";
        } else {
            row.values.insert(row.values.end(), {NAN, NAN, NAN, NAN});
            row.note = "run missing or failed";
        }
        const RunOutcome* s =
            m == 3 && model == PdModel::PlaneStrain ? get(runs, pd_name("kw_sif", dx, 3)) : nullptr;
        row.values.push_back(
            s && fem ? 100 * kalthoff_kii_error(*s, *fem, contour_sides(*s).size() - 1) : NAN);
        t.rows.push_back(row);
    }
    return std::vector<StudyTable>{t};
}

/// A reference value with its own error (its finest mesh against the one before).
struct ChartReference {
    Reference ref;
    double error = NAN;
};

/// LEFM's initiation time under the impact: deal.II's stationary crack, maximum hoop stress
/// reaching K_f, finest mesh.
ChartReference kw_initiation_reference(const RunOutcome& ifem) {
    return {{lefm_initiation(ifem).t,
             "deal.II elastodynamic, stationary crack, maximum hoop stress = K_f, finest mesh (" +
                 kKalthoffImpactFem + ")"},
            std::abs(ifem.result["initiation"].value("t_init_change_from_previous_mesh", NAN))};
}

/// deal.II's K_II(t) of the 200 MPa step, finest mesh; its error is the RMS difference from
/// the mesh before it.
ChartReference kw_kii_reference(const RunOutcome& fem) {
    ChartReference c{{NAN, "deal.II elastodynamic, finest mesh (" + kKalthoffFem + ")"}, NAN};
    const KHistory finest = fem_kii(fem);
    const auto& fr = fem.result["runs"];
    const std::string label = fem.result["final"]["label"];
    for (std::size_t i = 1; i < fr.size(); ++i)
        if (fr[i]["label"] == label) {
            KHistory prev{fr[i - 1]["t"].get<std::vector<double>>(),
                          fr[i - 1]["K_II"][0].get<std::vector<double>>(), {}};
            c.error = rms_difference(prev, finest, kKalthoffWindow);
        }
    return c;
}

std::vector<CostPoint> kw_cost_points(const Runs& runs, Level level) {
    std::vector<CostPoint> out;
    // The crack-path runs' initiation time against LEFM's: deal.II's stationary crack under
    // the same impact, maximum hoop stress reaching K_f. PD initiates later (the paper's
    // Δt_f); the relative delay is charted as the error.
    for (auto [model, dx, m] : kKw.impacts(level))
        append(out, kw_initiation_points(runs, kKw.impact(model, dx, m).name, dx,
                                    fmt::format("PD {}, m = {:g}", model_name(model), m)));
    append(out, kw_initiation_fem_points(runs));
    // Every contour of every run: the contour size is a variant (one family per 2r).
    for (PdModel model : {PdModel::PlaneStrain, PdModel::Slab})
        for (double dx : kKw.dx_of(level))
            append(out, kw_kii_points(runs, kKw.sif(model, dx).name,
                                 fmt::format("PD {}, m = 3", model_name(model))));
    append(out, kw_kii_fem_points(runs));
    return out;
}

} // namespace

std::vector<CostPoint> kw_initiation_points(const Runs& runs, const std::string& run, double dx,
                                            const std::string& family) {
    const RunOutcome* ifem = get(runs, kKalthoffImpactFem);
    const RunOutcome* r = get(runs, run);
    if (!ifem || !r) return {};
    const auto [ref, ref_error] = kw_initiation_reference(*ifem);
    return {CostPoint{kKwInitiationQuantity, run, family,
                      kalthoff_path(*r, dx).t_init / ref.value - 1, ref, ref_error}};
}

std::vector<CostPoint> kw_kii_points(const Runs& runs, const std::string& run,
                                     const std::string& family) {
    const RunOutcome* fem = get(runs, kKalthoffFem);
    const RunOutcome* r = get(runs, run);
    if (!fem || !r) return {};
    const auto [ref, ref_error] = kw_kii_reference(*fem);
    return contour_points(*r, run, kKwKiiQuantity, family, ref, ref_error,
                          [&](std::size_t k) { return kalthoff_kii_error(*r, *fem, k); });
}

std::vector<CostPoint> kw_initiation_fem_points(const Runs& runs) {
    std::vector<CostPoint> out;
    const RunOutcome* ifem = get(runs, kKalthoffImpactFem);
    if (!ifem) return out;
    const auto [ref, ref_error] = kw_initiation_reference(*ifem);
    // deal.II's meshes (and its Δt/2 rerun) against its finest mesh.
    const auto& fr = ifem->result["runs"];
    const std::string final_label = ifem->result["final"]["label"];
    for (const auto& l : ifem->result["initiation"]["runs"]) {
        const std::string label = l["label"];
        const auto mesh =
            std::find_if(fr.begin(), fr.end(), [&](const auto& x) { return x["label"] == label; });
        if (mesh == fr.end()) continue;
        const bool finest = label == final_label;
        out.push_back(CostPoint{kKwInitiationQuantity, kKalthoffImpactFem, "deal.II Q2, uniform",
                                l["t_init"].get<double>() / ref.value - 1, ref, ref_error}
                          .at_level(label, (*mesh).value("n_dofs", NAN),
                                    (*mesh).value("seconds", NAN), finest));
    }
    return out;
}

std::vector<CostPoint> kw_kii_fem_points(const Runs& runs) {
    std::vector<CostPoint> out;
    const RunOutcome* fem = get(runs, kKalthoffFem);
    if (!fem) return out;
    const auto [ref, ref_error] = kw_kii_reference(*fem);
    const KHistory finest = fem_kii(*fem);
    const std::string label = fem->result["final"]["label"];
    for (const auto& run : fem->result["runs"]) {
        KHistory h{run["t"].get<std::vector<double>>(), run["K_II"][0].get<std::vector<double>>(), {}};
        const bool is_finest = run["label"] == label;
        out.push_back(CostPoint{kKwKiiQuantity, kKalthoffFem, "deal.II Q2, uniform",
                                rms_difference(h, finest, kKalthoffWindow), ref, ref_error}
                          .at_level(run["label"].get<std::string>(), run.value("n_dofs", NAN),
                                    run.value("seconds", NAN), is_finest));
    }
    return out;
}

Case kalthoff_winkler() {
    Case c;
    c.name = "kalthoff_winkler";
    c.description = "Kalthoff–Winkler half model: crack path (16.5 m/s) and SIFs (200 MPa step)";
    c.runs = kw_runs;
    c.checks = kw_checks;
    c.tables = kw_tables;
    c.cost_points = kw_cost_points;
    return c;
}

} // namespace perisif::verification
