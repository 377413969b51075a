// Pressurized crack (docs/scenes.md §3; the paper's §4, Figs. 16–18, Table 2): the static K of the
// scene, the early K(t) under the t0 = 10 ms ramp, and the loading-rate study with the paper's
// claims as checks. The metrics are pressurized_metrics (case_support.hpp).
#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "analytical/analytical.hpp"
#include "verification/cases/case_support.hpp"
#include "verification/cases/cases.hpp"

namespace perisif::verification {
namespace {

struct Pressurized {
    std::string scene = "pressurized_crack.toml";
    /// The static K and the early K(t) in 2D (elastic: 2D stands for the slab there); the
    /// fracture findings in the paper's model, the 3D slab. The same 2D spacing in quick and
    /// full: the K_I(t) error against deal.II falls at first order in dx (study
    /// pressurized_k_convergence), and 0.1 m leaves it above the check's 3 % (4.8 % under the
    /// t0 = 10 ms ramp), 0.05 m below (2.6 %).
    double dx_2d = 0.05;
    /// The quick campaign's second 2D resolution (static and dynamic), for its accuracy against
    /// cost; the checks read dx_2d.
    double quick_coarser_dx = 0.1;
    double quick_slab_dx = 0.1;
    /// The rate study in both models at three resolutions each; its claims are checked in the
    /// slab's finest.
    std::vector<double> rate_dx_2d = {0.2, 0.1, 0.05}, rate_dx_slab = {0.2, 0.15, 0.1};
    /// The paper's t0 = 10 ms run (§4, Fig. 16): first broken bond 2.0 ms, initiation 2.3 ms,
    /// K_Icr = 1.53 MPa√m, then a running K_Id ≈ 1.35 MPa√m at 880 m/s; ± 10 %, the relative
    /// scatter of the methods the paper compares with on Kalthoff–Winkler (1600–1800 m/s).
    double paper_first_bond = 2.0e-3, paper_t_init = 2.3e-3, paper_K_Icr = 1.53e6,
           paper_K_Id = 1.35e6, paper_speed = 880, paper_scatter = 0.10;
    /// The rate study (paper Fig. 18, Table 2): t0 = 100 … 1 ms, P0/t0 = 0.1 … 10 MPa/ms.
    const std::vector<double>& rate_t0 = kPressurizedRateT0;
    /// "Insensitive to rate" over t0 ≥ 10 ms (t_i ≈ 2.3 ms and more in the paper): a spread of at
    /// most 5 %, a quarter of the +21 % the paper reports at 1 MPa/ms over the quasi-static K_f
    /// (1.53 against 1.26 MPa√m).
    double insensitive = 0.05;
    /// "Rises markedly": four times the spread allowed for insensitivity.
    double marked_rise = 1.2;
    /// The mean running K_Id "is not sensitive to loading rate": twice the K_Icr spread, as the
    /// running K is oscillatory (the paper: high-frequency waves from each broken bond).
    double kid_insensitive = 0.10;
    double branching_rate = 2.5; ///< MPa/ms: "branching for all loading rates above 2.5 MPa/ms"
    /// The full campaign's static runs beside dx = 0.05 m: the PD error against deal.II in dx.
    std::vector<double> static_dx_coarser = {0.2, 0.1};
    double min_static_order = 0.5; ///< the error falls at least as dx^0.5
    /// PD K_I(t) against deal.II's before the first broken bond: the static check's 3 %.
    double dynamic_k_tolerance = 0.03;

    static double rate(double t0) { return 10e6 / t0 / 1e9; } ///< P0/t0 in MPa/ms (P0 = 10 MPa)
};
const Pressurized kPc;

PressurizedRun rate_run(PdModel model, double dx, double t0) {
    return {model, dx, t0, "", {}};
}

/// The quasi-static run of the same scene (FIRE), fracture off, at P0.
RunSpec static_run(double dx) {
    return pd("pc_static", kPc.scene, dx, 3,
              {{"solver.mode", "quasi_static"},
               {"solver.load_increment", "1"},
               {"solver.load_steps", "1"},
               {"fracture.enabled", "false"},
               {"solver.fire_tolerance", "1e-5"},
               {"solver.fire_max_iterations", "200000"},
               {"jintegral.contours", pressurized_contours(dx)}});
}

std::string resolution(const Scene& sc) {
    return fmt::format("{}, dx = {:g} m, m = {:g}",
                       sc.discretization.dimension == 3 ? "3D periodic slab" : "2D plane strain",
                       sc.discretization.dx, sc.discretization.m);
}

/// The samples bracketing the K_Icr peak: the K_I rise between the two samples before
/// initiation, the resolution of a sampled K_Icr (its "noise").
double kicr_sampling(const RunOutcome& r, double dx) {
    const auto i0 = initiation_row(r, dx);
    const auto K = col(r, "J/contour0/K_I");
    if (!i0 || *i0 < 2) return NAN;
    return std::abs(K[*i0 - 1] - K[*i0 - 2]);
}

std::vector<Check> rate_checks(const Runs& runs, PdModel model, double dx) {
    std::vector<Check> out;
    std::map<double, PressurizedMetrics> pm; // by t0, ascending: fastest loading first
    std::map<double, const RunOutcome*> run_of;
    for (double t0 : kPc.rate_t0)
        if (const RunOutcome* r = get(runs, pressurized_rate_name(rate_run(model, dx, t0))))
            pm[t0] = pressurized_metrics(*r, dx), run_of[t0] = r;
    // Every rate run must be there: a missing run makes the rate checks NaN (failing), never a
    // verdict over the runs that happened to finish.
    const bool all = pm.size() == kPc.rate_t0.size();
    const std::string res = all ? resolution(run_of.begin()->second->scene()) : "";
    const auto finish = [&](Check c) {
        c.resolution = res;
        c.note += fmt::format("{}{} of {} rate runs", c.note.empty() ? "" : "; ", pm.size(),
                              kPc.rate_t0.size());
        out.push_back(std::move(c));
    };
    // (a) insensitive for t0 ≥ 10 ms.
    double lo = INFINITY, hi = -INFINITY, noise = 0;
    for (const auto& [t0, p] : pm)
        if (t0 >= 10e-3) {
            lo = std::min(lo, p.K_Icr), hi = std::max(hi, p.K_Icr);
            noise = std::max(noise, kicr_sampling(*run_of[t0], dx));
        }
    double lo0 = INFINITY, hi0 = -INFINITY; // the same with K_Icr as first defined
    for (const auto& [t0, p] : pm)
        if (t0 >= 10e-3) lo0 = std::min(lo0, p.K_at_init), hi0 = std::max(hi0, p.K_at_init);
    Check a = at_most({"kicr_insensitive", "K_Icr spread over t0 ≥ 10 ms / lowest", CheckKind::Paper},
                      all ? (hi - lo) / lo : NAN, kPc.insensitive,
                      "paper §4: K_Icr insensitive to rate while t_i is on the order of 1 ms and above",
                      "a quarter of the +21 % the paper reports at 1 MPa/ms over K_f");
    a.note = fmt::format("K_Icr sampling step up to {:.3g} MPa√m", noise / 1e6);
    a.alternatives.push_back({"K_Icr = K_I at the initiation output", all ? (hi0 - lo0) / lo0 : NAN});
    finish(a);
    // (b) a marked rise at high rates.
    const double fast = pm.count(1e-3) ? pm[1e-3].K_Icr : NAN,
                 slow = pm.count(10e-3) ? pm[10e-3].K_Icr : NAN;
    Check b = at_least({"kicr_rise", "K_Icr(t0 = 1 ms) / K_Icr(t0 = 10 ms)", CheckKind::Paper},
                       all ? fast / slow : NAN, kPc.marked_rise,
                       "paper §4: with higher loading rates K_Icr increases markedly",
                       "four times the 5 % spread allowed for 'insensitive'");
    if (all)
        b.alternatives.push_back({"K_Icr = K_I at the initiation output",
                                  pm[1e-3].K_at_init / pm[10e-3].K_at_init});
    finish(b);
    // (c) Δt_f falls with rate (paper: 8, 0.6, 0.2 ms at 0.1, 1, 10 MPa/ms): each step down by
    // more than two history samples, the resolution of a time read off the history.
    for (auto [slower, faster] : {std::pair{100e-3, 10e-3}, std::pair{10e-3, 1e-3}}) {
        double d = NAN, sample = NAN;
        if (all) {
            d = pm[slower].dt_f - pm[faster].dt_f;
            const auto t = col(*run_of[faster], "time");
            sample = t.size() > 1 ? t[1] - t[0] : NAN;
        }
        Check c = at_least({fmt::format("dtf_falls.{:g}_to_{:g}MPa_per_ms", kPc.rate(slower),
                                        kPc.rate(faster)),
                            fmt::format("Δt_f at {:g} MPa/ms − Δt_f at {:g} MPa/ms (ms)",
                                        kPc.rate(slower), kPc.rate(faster)),
                            CheckKind::Paper},
                           d * 1e3, 2 * sample * 1e3,
                           "paper §4: Δt_f = 8, 0.6, 0.2 ms at 0.1, 1, 10 MPa/ms (falls with rate)",
                           "two history samples: a fall the history can resolve");
        if (all)
            c.note = fmt::format("Δt_f {:.3g} and {:.3g} ms", pm[slower].dt_f * 1e3,
                                 pm[faster].dt_f * 1e3);
        finish(c);
    }
    // (d) the crack speed rises with rate: the fastest unbranched-window speed over the
    // slowest's, above 1 by twice the fits' combined standard error.
    double v_fast = NAN, v_slow = NAN, e_fast = NAN, e_slow = NAN, t_fast = NAN, t_slow = NAN;
    for (const auto& [t0, p] : pm)
        if (std::isfinite(p.speed)) {
            if (!std::isfinite(v_fast)) v_fast = p.speed, e_fast = p.speed_error, t_fast = t0;
            v_slow = p.speed, e_slow = p.speed_error, t_slow = t0;
        }
    const double ratio = v_fast / v_slow;
    const double ratio_err = ratio * std::hypot(e_fast / v_fast, e_slow / v_slow);
    Check d = at_least({"speed_rises", "crack speed, fastest / slowest loading", CheckKind::Paper},
                       all ? ratio : NAN, 1 + 2 * ratio_err,
                       "paper §4, Table 2: 360 m/s at 0.1 MPa/ms to ≈ 0.55 c_R at 2.5 MPa/ms",
                       "1 plus twice the standard error of the ratio (from the two speed fits)");
    d.note = fmt::format("t0 = {:g} ms against {:g} ms (the fastest and slowest rates with a "
                         "running window)",
                         t_fast * 1e3, t_slow * 1e3);
    finish(d);
    // (e) branching above 2.5 MPa/ms and not below.
    int below = 0, above = 0, n_above = 0;
    for (const auto& [t0, p] : pm) {
        if (kPc.rate(t0) <= kPc.branching_rate) below += p.branched;
        else above += p.branched, ++n_above;
    }
    finish(at_most({"no_branching_at_or_below_2.5", "runs at ≤ 2.5 MPa/ms that branch", CheckKind::Paper},
                   all ? double(below) : NAN, 0,
                   "paper §4: branching for all loading rates above 2.5 MPa/ms",
                   "none below the paper's threshold"));
    finish(at_least({"branching_above_2.5", "runs above 2.5 MPa/ms that branch", CheckKind::Paper},
                    all ? double(above) : NAN, n_above,
                    "paper §4: branching for all loading rates above 2.5 MPa/ms",
                    "every run above the paper's threshold"));
    // (f) the mean running K_Id insensitive to rate.
    double klo = INFINITY, khi = -INFINITY, ksum = 0;
    int kn = 0;
    for (const auto& [t0, p] : pm)
        if (std::isfinite(p.K_Id)) klo = std::min(klo, p.K_Id), khi = std::max(khi, p.K_Id), ksum += p.K_Id, ++kn;
    Check f = at_most({"kid_insensitive", "mean K_Id spread over the rates / mean", CheckKind::Paper},
                      all && kn >= 2 ? (khi - klo) / (ksum / kn) : NAN, kPc.kid_insensitive,
                      "paper §4: the mean running K_Id is not sensitive to loading rate",
                      "twice the K_Icr spread allowed, the running K being oscillatory");
    f.note = fmt::format("{} rates have a running window", kn);
    finish(f);
    return out;
}

/// The paper's Table 2 for the rate runs of one model and spacing (full campaign only).
StudyTable rate_table(const Runs& runs, PdModel model, double dx) {
    StudyTable t{fmt::format("rate_study_{}_dx{:g}mm", model == PdModel::Slab ? "3d" : "2d", dx * 1e3),
                 fmt::format("Pressurized crack: loading rate (paper Fig. 18, Table 2), {}, dx = {:g} m",
                             model_name(model), dx),
                 "PD J-integral and tracker",
                 "P0/t0 (MPa/ms)",
                 {"first bond (ms)", "t_i (ms)", "Δt_f (ms)", "K_Icr (MPa√m)", "mean K_Id (MPa√m)",
                  "speed (m/s)", "branch flag (ms)"},
                 {},
                 "initiation found and a single front over the run"};
    for (double t0 : kPc.rate_t0) {
        StudyTable::Row row{fmt::format("{:g}", kPc.rate(t0)), {}, false, ""};
        if (const RunOutcome* r = get(runs, pressurized_rate_name(rate_run(model, dx, t0)))) {
            const PressurizedMetrics p = pressurized_metrics(*r, dx);
            row.values = {p.t_first_bond * 1e3, p.t_init * 1e3, p.dt_f * 1e3,    p.K_Icr / 1e6,
                          p.K_Id / 1e6,         p.speed,        p.t_branch * 1e3};
            row.works = std::isfinite(p.t_init) && !p.branched;
            row.note = p.branched ? "branched" : "";
        } else {
            row.values.assign(7, NAN);
            row.note = "run missing or failed";
        }
        t.rows.push_back(row);
    }
    return t;
}

/// The paper's findings for the t0 = 10 ms run (§4, Fig. 16), in the run's model.
std::vector<Check> paper_t0_10ms_checks(const RunOutcome& r, const std::string& run) {
    const Scene& sc = r.scene();
    const double dx = sc.discretization.dx;
    const PressurizedMetrics p = pressurized_metrics(r, dx);
    const double q = kPc.paper_scatter;
    const std::string basis = "± 10 %: the relative scatter of the methods the paper compares with "
                              "on Kalthoff–Winkler (its own values come at an unstated resolution)";
    const auto paper = [&](const char* id, const char* name, double value, double ref, const char* words) {
        Check c = band({id, name, CheckKind::Paper, run}, value, (1 - q) * ref, (1 + q) * ref,
                       words, basis);
        c.resolution = resolution(sc);
        return c;
    };
    return {paper("t0_10ms.first_bond", "first broken bond, t0 = 10 ms (ms)", p.t_first_bond * 1e3,
                  kPc.paper_first_bond * 1e3, "paper §4: the first bond breaks at 2.0 ms"),
            paper("t0_10ms.initiation", "initiation, t0 = 10 ms (ms)", p.t_init * 1e3,
                  kPc.paper_t_init * 1e3, "paper §4: initiation at 2.3 ms"),
            paper("t0_10ms.k_icr", "K_Icr, t0 = 10 ms (MPa√m)", p.K_Icr / 1e6, kPc.paper_K_Icr / 1e6,
                  "paper §4: K_Icr = 1.53 MPa√m"),
            paper("t0_10ms.k_id", "mean running K_Id, t0 = 10 ms (MPa√m)", p.K_Id / 1e6,
                  kPc.paper_K_Id / 1e6, "paper §4: K_Id stabilises at 1.35 MPa√m"),
            paper("t0_10ms.speed", "crack speed, t0 = 10 ms (m/s)", p.speed, kPc.paper_speed,
                  "paper §4: v_c = 880 m/s")};
}

/// The ramp's t0 in the run's scene (NaN without a pressure load).
double ramp_t0(const Scene& sc) {
    double t0 = NAN;
    for (const Load& l : sc.loads)
        if (l.kind == Load::Kind::Pressure) t0 = l.profile.t0;
    return t0;
}

/// deal.II's summary of the ramp with this t0 (its window, t_f, mesh change), or null.
const nlohmann::json* fem_ramp_summary(const RunOutcome& fem, double t0) {
    const nlohmann::json* found = nullptr;
    for (const auto& ramp : fem.result["ramps"])
        if (std::abs(ramp["t0"].get<double>() - t0) <= 1e-9 * t0) found = &ramp;
    return found;
}

/// The RMS K_I(t) error of lefm_ramp_checks and its window's end.
struct RampError {
    double error = NAN, t_end = NAN;
};
RampError ramp_k_error(const RunOutcome& r, const RunOutcome& fem) {
    const Scene& sc = r.scene();
    const double t0 = ramp_t0(sc);
    const PressurizedMetrics p = pressurized_metrics(r, sc.discretization.dx);
    const nlohmann::json* ramp = fem_ramp_summary(fem, t0);
    const double window_end = ramp ? (*ramp)["window_end"].get<double>() : NAN;
    const KHistory ref = fem_ramp_k(fem, t0, fem_ring_near(fem, contour_sides(r).front()));
    RampError out;
    out.t_end = window_end;
    if (std::isfinite(p.t_first_bond)) out.t_end = std::min(out.t_end, p.t_first_bond);
    if (!ref.t.empty())
        out.error = rms_difference(pd_k(r, "K_I", 0), ref, RmsWindow{0, out.t_end, out.t_end, false});
    return out;
}

/// The static run's K_I/p (contour 0, at the last load step).
double static_k_over_p(const RunOutcome& r) {
    const auto lf = col(r, "load_factor"), K = col(r, "J/contour0/K_I");
    return K.back() / (load_value(r.scene(), Load::Kind::Pressure) * lf.back());
}

/// A PD run of the scene against deal.II's K_I(t) of its ramp (pc_fem_ramps): the RMS of
/// K_I(PD, contour 0) − K_I(deal.II, the ring nearest the contour) over [0, the earlier of the
/// first broken bond and the end of deal.II's window], over deal.II's peak there, i.e. the
/// dynamic J under the transient load before any bond breaks; then, as reported numbers, PD's
/// initiation delay after the LEFM time t_f and K_Icr / K_f.
std::vector<Check> lefm_ramp_checks(const RunOutcome& r, const std::string& run,
                                    const RunOutcome& fem, const std::string& id_suffix) {
    const Scene& sc = r.scene();
    const double dx = sc.discretization.dx;
    const double t0 = ramp_t0(sc);
    const PressurizedMetrics p = pressurized_metrics(r, dx);
    std::vector<Check> out;
    const std::string src = fmt::format("deal.II elastodynamic quarter model, stationary crack, "
                                        "t0 = {:g} ms ramp, finest mesh ({})",
                                        t0 * 1e3, kPressurizedFemRamps);
    const nlohmann::json* ramp = fem_ramp_summary(fem, t0);
    const double t_f = ramp && (*ramp)["t_f"].is_number() ? (*ramp)["t_f"].get<double>() : NAN;
    const double side = contour_sides(r).front();
    const RampError re = ramp_k_error(r, fem);
    const double t_end = re.t_end;
    Check ck = at_most({"lefm.k_before_first_bond" + id_suffix,
                        fmt::format("RMS K_I error 0 – first broken bond / peak, 2r = {:g} m", side),
                        CheckKind::Computed, run},
                       re.error,
                       kPc.dynamic_k_tolerance, src,
                       "3 %: the static K_I/p tolerance of the same contour (the dynamic J adds "
                       "only its inertia term)");
    ck.note = fmt::format("window 0 – {:.3g} ms", t_end * 1e3);
    ck.resolution = resolution(sc);
    ck.figure = "k_vs_time";
    out.push_back(ck);
    const double K_f = fem.result["K_f"].get<double>();
    Check cd = report_only({"lefm.initiation_delay" + id_suffix,
                            "PD initiation − LEFM t_f (ms)", CheckKind::Info, run},
                           (p.t_init - t_f) * 1e3, src,
                           "PD's delay after K_I(LEFM) reaches K_f (the paper's Δt_f): reported");
    cd.note = fmt::format("LEFM t_f = {:.3g} ms, PD initiation {:.3g} ms", t_f * 1e3, p.t_init * 1e3);
    cd.resolution = resolution(sc);
    out.push_back(cd);
    Check ckf = report_only({"lefm.kicr_over_kf" + id_suffix, "PD K_Icr / K_f", CheckKind::Info, run},
                            p.K_Icr / K_f,
                            fmt::format("LEFM: a stationary crack initiates at K_I = K_f = {:.3g} "
                                        "MPa√m (sqrt(E' G_c))",
                                        K_f / 1e6),
                            "LEFM's value is 1: reported");
    ckf.resolution = resolution(sc);
    out.push_back(ckf);
    return out;
}

} // namespace

RunSpec pressurized_fem_static_run(Level level) {
    std::vector<Override> o;
    if (level != Level::Full) o = {{"fem.static.levels", "[0, 1, 2]"}};
    return {kPressurizedFemStatic, RunSpec::Method::FemPressurized, kPc.scene, o, 0, 0};
}

RunSpec pressurized_fem_ramps_run(Level level) {
    std::vector<Override> o;
    if (level != Level::Full)
        o = {{"fem.dynamic.levels", "[0, 1, 2]"},
             {"fem.dynamic.dt_halving", "false"},
             {"fem.dynamic.ramp_times", "[10e-3]"},
             {"fem.dynamic.end_time", "4e-3"}};
    return {kPressurizedFemRamps, RunSpec::Method::FemPressurizedRamps, kPc.scene, o, 0, 0};
}

namespace {

/// The runs of each level: 2D and slab runs to 4 ms (quick), the rate study in both models
/// (full), the static runs and the deal.II references.
std::vector<RunSpec> pressurized_runs(Level level) {
    const double dx = kPc.dx_2d;
    std::vector<RunSpec> r{pressurized_dynamic_run(PdModel::PlaneStrain, dx)};
    if (level == Level::Quick) {
        r.push_back(pressurized_dynamic_run(PdModel::Slab, kPc.quick_slab_dx));
        r.push_back(pressurized_dynamic_run(PdModel::PlaneStrain, kPc.quick_coarser_dx));
        r.push_back(static_run(kPc.quick_coarser_dx));
    }
    if (level == Level::Full) {
        for (double h : kPc.rate_dx_slab)
            for (double t0 : kPc.rate_t0)
                r.push_back(pressurized_rate_run(rate_run(PdModel::Slab, h, t0)));
        for (double h : kPc.rate_dx_2d)
            for (double t0 : kPc.rate_t0)
                r.push_back(pressurized_rate_run(rate_run(PdModel::PlaneStrain, h, t0)));
    }
    r.push_back(static_run(dx));
    if (level == Level::Full)
        for (double h : kPc.static_dx_coarser)
            r.push_back(static_run(h));
    r.push_back(pressurized_fem_static_run(level));
    r.push_back(pressurized_fem_ramps_run(level));
    return r;
}

/// The full campaign's rate-study tables, one per model and spacing.
std::vector<StudyTable> pressurized_tables(const Runs& runs, Level level) {
    std::vector<StudyTable> t;
    if (level != Level::Full) return t;
    for (double h : kPc.rate_dx_slab)
        t.push_back(rate_table(runs, PdModel::Slab, h));
    for (double h : kPc.rate_dx_2d)
        t.push_back(rate_table(runs, PdModel::PlaneStrain, h));
    return t;
}

/// The sign of K_I(t) under the ramp: its dip before the Rayleigh arrival and its value at the
/// end (reported).
void k_sign_checks(const Runs& runs, const std::string& dyn, std::vector<Check>& out) {
    if (const RunOutcome* r = get(runs, dyn)) {
        const Scene& sc = r->scene();
        const Elastic el = elastic(sc);
        // The loaded part of the faces ends 0.75 m before the tip (the set's range): the
        // Rayleigh wave from there arrives at t_R.
        const double tR = 0.75 / el.c_R;
        const auto t = col(*r, "time"), J = col(*r, "J/contour0/J1"),
                   K = col(*r, "J/contour0/K_I");
        double kmin = INFINITY, kmin_old = INFINITY;
        for (std::size_t i = 0; i < t.size(); ++i)
            if (t[i] > 0 && t[i] < tR) {
                kmin = std::min(kmin, std::copysign(std::sqrt(el.E_prime * std::abs(J[i])), J[i]));
                kmin_old = std::min(kmin_old, K[i]);
            }
        // The sign alone says little: a verdict on the dip needs the deal.II K(t) of the
        // same ramp.
        Check dip = report_only(
            {"k_dip", "min sgn(J) sqrt(E'|J|) before the Rayleigh arrival (MPa√m)",
             CheckKind::Info, dyn},
            kmin / 1e6, "paper §4: K first dips negative (the bulge of the loaded faces)",
            "a sign, not a magnitude: reported until a computed K(t) of the ramp stands beside it");
        dip.note = fmt::format("t_R = {:.3g} ms", tR * 1e3);
        dip.alternatives.push_back({"min K_I of contour 0 before t_R (MPa√m), the first "
                                    "definition",
                                    kmin_old / 1e6});
        dip.resolution = resolution(sc);
        dip.figure = "k_vs_time";
        out.push_back(dip);
        Check end = report_only({"k_end", "K_I at the end of the run (MPa√m)", CheckKind::Info, dyn},
                                K.back() / 1e6, "paper §4: K rises after the Rayleigh arrival",
                                "a sign, not a magnitude");
        end.resolution = resolution(sc);
        out.push_back(end);
    } else {
        out.push_back(missing({"k_dip", "K_I(t) dip", CheckKind::Info}, dyn));
    }
}

/// The static K_I/p against deal.II's of the same box, and (full) the observed order of its
/// error in dx.
void static_checks(const Runs& runs, Level level, std::vector<Check>& out) {
    const double dx = kPc.dx_2d;
    const std::string st = pd_name("pc_static", dx, 3);
    if (const RunOutcome* r = get(runs, st)) {
        const Scene& sc = r->scene();
        const auto& range = sc.find_set("faces")->range;
        const double a = 0.5 * notch_length(sc), b = 0.5 * ((*range)[1] - (*range)[0]);
        const double K_inf = analytical::partially_pressurised_K({a, b, 1.0});
        // The reference is deal.II's K_I/p of the same finite box; the infinite plate's
        // (the box's 2a/W = 0.1 is not in it) is shown beside it.
        const RunOutcome* fs = get(runs, kPressurizedFemStatic);
        const double K_fem = fs ? fs->result["final"]["K_I_over_p"].get<double>() : NAN;
        Check cs = relative({"static_k_over_p", "static K_I / p (m^½)", CheckKind::Computed, st},
                            static_k_over_p(*r),
                            {K_fem, "deal.II quarter model of the same box, finest level (" +
                                        kPressurizedFemStatic + ")"},
                            0.03, "the J-integral's 3 % for a centre crack");
        cs.resolution = resolution(sc);
        cs.primary = true;
        cs.alternatives.push_back({"K_I / p of the infinite plate, 2p sqrt(a/π) arcsin(b/a) "
                                   "(the reference first used)",
                                   K_inf});
        out.push_back(cs);
    } else {
        out.push_back(missing({"static_k_over_p", "static K_I/p", CheckKind::Computed}, st));
    }
    // The static error against deal.II in dx (full): its observed order.
    if (level == Level::Full) {
        const RunOutcome* fs = get(runs, kPressurizedFemStatic);
        std::vector<double> ldx, lerr;
        std::string values;
        std::vector<double> hs = kPc.static_dx_coarser;
        hs.push_back(kPc.dx_2d);
        for (double h : hs)
            if (const RunOutcome* r = get(runs, pd_name("pc_static", h, 3)); r && fs) {
                const double rel =
                    static_k_over_p(*r) / fs->result["final"]["K_I_over_p"].get<double>() - 1,
                             e = std::abs(rel);
                values += fmt::format("{}dx {:g} m: {:+.2f} %", values.empty() ? "" : "; ", h,
                                      100 * rel);
                if (std::isfinite(e) && e > 0) ldx.push_back(std::log(h)), lerr.push_back(std::log(e));
            }
        Check co = at_least({"static_k_error_order", "observed order of the static K_I/p error in dx",
                             CheckKind::Consistency},
                            ldx.size() == hs.size() ? slope(ldx, lerr, false) : NAN,
                            kPc.min_static_order,
                            "deal.II, same box (" + kPressurizedFemStatic + "); pc_static at dx = 0.2, 0.1, 0.05 m",
                            "the error falls at least as dx^0.5, as the Kalthoff–Winkler K_II error's order "
                            "is required to: an error that grows as dx falls fails");
        co.note = values;
        out.push_back(co);
    }
}

/// PD against LEFM: the dynamic runs of both models against deal.II's K_I(t).
void lefm_checks(const Runs& runs, Level level, const std::string& dyn, std::vector<Check>& out) {
    if (const RunOutcome* fem = get(runs, kPressurizedFemRamps)) {
        std::vector<std::pair<std::string, std::string>> lefm_runs = {{dyn, ""}};
        if (level == Level::Quick)
            lefm_runs.push_back({pd_name_in(PdModel::Slab, "pc_t0_10ms", kPc.quick_slab_dx, 3), "_3d"});
        else
            for (double t0 : kPc.rate_t0)
                lefm_runs.push_back(
                    {pressurized_rate_name(rate_run(PdModel::Slab, kPc.rate_dx_slab.back(), t0)),
                     fmt::format(".t0_{:g}ms_3d", t0 * 1e3)});
        for (const auto& [name, suffix] : lefm_runs)
            if (const RunOutcome* r = get(runs, name))
                for (Check& ch : lefm_ramp_checks(*r, name, *fem, suffix))
                    out.push_back(ch);
            else
                out.push_back(missing({"lefm.k_before_first_bond" + suffix, "K_I(t) against deal.II",
                                       CheckKind::Computed},
                                      name));
    } else {
        out.push_back(missing({"lefm", "K_I(t) against deal.II", CheckKind::Computed},
                              kPressurizedFemRamps));
    }
}

std::vector<Check> pressurized_checks(const Runs& runs, Level level) {
    std::vector<Check> out;
    const double dx = kPc.dx_2d;
    // The paper's t0 = 10 ms findings, in the slab (quick: its own run to 4 ms; full: the
    // rate study's t0 = 10 ms run at the slab's finest spacing).
    const std::string paper_run =
        level == Level::Quick
            ? pd_name_in(PdModel::Slab, "pc_t0_10ms", kPc.quick_slab_dx, 3)
            : pressurized_rate_name(rate_run(PdModel::Slab, kPc.rate_dx_slab.back(), 10e-3));
    if (const RunOutcome* r = get(runs, paper_run))
        for (Check& ch : paper_t0_10ms_checks(*r, paper_run))
            out.push_back(ch);
    else
        out.push_back(missing({"t0_10ms", "the paper's t0 = 10 ms findings", CheckKind::Paper}, paper_run));
    const std::string dyn = pd_name("pc_t0_10ms", dx, 3);
    k_sign_checks(runs, dyn, out);
    static_checks(runs, level, out);
    lefm_checks(runs, level, dyn, out);
    if (level == Level::Full)
        for (Check& ch : rate_checks(runs, PdModel::Slab, kPc.rate_dx_slab.back()))
            out.push_back(ch);
    return out;
}



/// The static K_I/p of the PD runs and of every deal.II level.
void static_cost_points(const Runs& runs, Level level, std::vector<CostPoint>& out) {
    const std::vector<double> static_dxs =
        level == Level::Quick ? std::vector<double>{kPc.quick_coarser_dx, kPc.dx_2d}
                              : std::vector<double>{kPc.static_dx_coarser[0], kPc.static_dx_coarser[1], kPc.dx_2d};
    if (const RunOutcome* fs = get(runs, kPressurizedFemStatic)) {
        const auto& final = fs->result["final"];
        const std::string q = "pressurized crack static K_I/p";
        const Reference ref{final["K_I_over_p"].get<double>(),
                            "deal.II quarter model of the same box, finest level (" +
                                kPressurizedFemStatic + ")"};
        const double ref_error = std::abs(final.value("K_I_change_from_previous_level", NAN));
        for (double h : static_dxs)
            if (const RunOutcome* r = get(runs, pd_name("pc_static", h, 3)))
                out.push_back({q, pd_name("pc_static", h, 3), "PD 2D plane strain, m = 3",
                               std::abs(static_k_over_p(*r) / ref.value - 1), ref, ref_error});
        for (const auto& l : fs->result["levels"]) {
            const bool finest = l["level"] == final["level"];
            out.push_back(CostPoint{q, kPressurizedFemStatic, "deal.II Q2, tip-graded",
                                    std::abs(l["K_I_over_p"].get<double>() / ref.value - 1), ref,
                                    ref_error}
                              .at_level(fmt::format("level {}", l["level"].get<int>()),
                                        l["n_dofs"].get<double>(), l["seconds"].get<double>(), finest));
        }
    }
}

/// K_I(t) under the t0 = 10 ms ramp before the first broken bond (lefm_ramp_checks), PD
/// runs and deal.II meshes.
void ramp_cost_points(const Runs& runs, Level level, const RunOutcome* fem, std::vector<CostPoint>& out) {
    const double t0 = 10e-3;
    const std::string q = "pressurized crack K_I(t), t0 = 10 ms, RMS before the first bond / peak";
    const nlohmann::json* summary = fem_ramp_summary(*fem, t0);
    const double ref_error =
        summary ? std::abs(summary->value("rms_change_from_previous_mesh", NAN)) : NAN;
    const double window_end = summary ? (*summary)["window_end"].get<double>() : NAN;
    const Reference ref{NAN, fmt::format("deal.II elastodynamic quarter model, t0 = 10 ms ramp, "
                                         "finest mesh ({})",
                                         kPressurizedFemRamps)};
    std::vector<std::pair<PdModel, double>> dyn;
    if (level == Level::Quick)
        dyn = {{PdModel::PlaneStrain, kPc.quick_coarser_dx},
               {PdModel::PlaneStrain, kPc.dx_2d},
               {PdModel::Slab, kPc.quick_slab_dx}};
    else
        dyn = {{PdModel::PlaneStrain, kPc.dx_2d}};
    std::vector<std::pair<std::string, std::string>> named; // run, family
    for (auto [model, h] : dyn)
        named.push_back({pressurized_dynamic_run(model, h).name,
                         fmt::format("PD {}, m = 3, to 4 ms", model_name(model))});
    if (level == Level::Full) {
        for (double h : kPc.rate_dx_slab)
            named.push_back({pressurized_rate_name(rate_run(PdModel::Slab, h, t0)),
                             fmt::format("PD {}, m = 3, rate study", model_name(PdModel::Slab))});
        for (double h : kPc.rate_dx_2d)
            named.push_back({pressurized_rate_name(rate_run(PdModel::PlaneStrain, h, t0)),
                             fmt::format("PD {}, m = 3, rate study", model_name(PdModel::PlaneStrain))});
    }
    for (const auto& [name, family] : named)
        if (const RunOutcome* r = get(runs, name))
            out.push_back({q, name, family, ramp_k_error(*r, *fem).error, ref, ref_error});
    // Each mesh's K_I(t) against the finest's over the same window, ring nearest 0.75 m.
    const std::size_t ring = fem_ring_near(*fem, 0.75);
    const KHistory finest = fem_ramp_k(*fem, t0, ring);
    const std::string label = fem->result["final"]["label"];
    for (const auto& run : fem->result["runs"])
        for (const auto& ramp : run["ramps"])
            if (std::abs(ramp["t0"].get<double>() - t0) <= 1e-9 * t0 && ring < ramp["K_I"].size()) {
                const bool is_finest = run["label"] == label;
                const KHistory h{ramp["t"].get<std::vector<double>>(),
                                 ramp["K_I"][ring].get<std::vector<double>>(), {}};
                out.push_back(
                    CostPoint{q, kPressurizedFemRamps, "deal.II Q2, tip-graded",
                              rms_difference(h, finest, RmsWindow{0, window_end, window_end, false}),
                              ref, ref_error}
                        .at_level(run["label"].get<std::string>(), run.value("n_dofs", NAN),
                                  run.value("seconds", NAN), is_finest));
            }
}

/// K_Icr at the slowest rate (0.1 MPa/ms, quasi-static: LEFM initiates at K_f), full campaign.
void kicr_cost_points(const Runs& runs, const RunOutcome* fem, std::vector<CostPoint>& out) {
    const double t0 = kPc.rate_t0.front(), K_f = fem->result["K_f"].get<double>();
    const std::string q = "pressurized crack K_Icr / K_f at 0.1 MPa/ms";
    const Reference ref{K_f, "LEFM: initiation at K_I = K_f = sqrt(E' G_c)"};
    for (auto [model, hs] : {std::pair{PdModel::Slab, kPc.rate_dx_slab},
                             std::pair{PdModel::PlaneStrain, kPc.rate_dx_2d}})
        for (double h : hs) {
            const std::string name = pressurized_rate_name(rate_run(model, h, t0));
            if (const RunOutcome* r = get(runs, name))
                out.push_back({q, name, fmt::format("PD {}, m = 3", model_name(model)),
                               pressurized_metrics(*r, h).K_Icr / K_f - 1, ref, NAN});
        }
}

/// Accuracy against cost: the static K_I/p, K_I(t) under the t0 = 10 ms ramp, and (full) K_Icr
/// at the slowest rate, for every PD run and deal.II level that has them.
std::vector<CostPoint> pressurized_cost_points(const Runs& runs, Level level) {
    std::vector<CostPoint> out;
    static_cost_points(runs, level, out);
    const RunOutcome* fem = get(runs, kPressurizedFemRamps);
    if (!fem) return out;
    ramp_cost_points(runs, level, fem, out);
    if (level == Level::Full) kicr_cost_points(runs, fem, out);
    return out;
}

} // namespace

Case pressurized_crack() {
    Case c;
    c.name = "pressurized_crack";
    c.description =
        "Centre crack 3 m in a 30 m box, faces pressurised, ramp to 10 MPa (docs/scenes.md §3)";
    c.runs = pressurized_runs;
    c.tables = pressurized_tables;
    c.checks = pressurized_checks;
    c.cost_points = pressurized_cost_points;
    return c;
}

} // namespace perisif::verification
