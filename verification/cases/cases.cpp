// The verification cases, each defined once: its runs per campaign level and its checks. Every
// metric has one written definition (docs/verification.md repeats them); every reference names
// its source and every tolerance its reason.
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>

#include <fmt/format.h>

#include "analytical/analytical.hpp"
#include "verification/cases/case_support.hpp"
#include "verification/studies/studies.hpp"

namespace perisif::verification {
namespace {

// ---------------------------------------------------------------------------------------------
// Edge crack (cases.md §1): K_I/σ of the PD J-integral against the converged deal.II factor of
// the same plate, for three contours; K at initiation against the input toughness K_f.
//   K/σ:        least-squares slope (through the origin) of K_I against σ over the load steps
//               before the first broken bond;
//   initiation: the first load step after which the tracked tip has advanced ≥ dx;
//   K_Icr:      (K/σ) × σ at the initiation step.

const double kEdgeA = 0.04;

Case edge_crack() {
    Case c;
    c.name = "edge_crack";
    c.description = "Quasi-static edge crack, 200 × 200 mm, a = 40 mm (cases.md §1, paper Fig. 5)";
    c.runs = [](Level level) {
        std::vector<RunSpec> r;
        // Quick: dx = 2 mm and 0.1 MPa load steps (the paper's 0.05 MPa in the full campaign).
        if (level == Level::Quick) {
            // The initiation step of a load-controlled plate runs the crack through it: FIRE cannot
            // converge there, so its budget is capped (the step is marked unconverged).
            r.push_back(pd("edge_crack", "edge_crack.toml", 2e-3, 3,
                           {{"solver.load_increment", "0.1"},
                            {"solver.fire_tolerance", "1e-4"},
                            {"solver.fire_max_iterations", "3000"}}));
            r.push_back({"edge_crack_fem",
                         RunSpec::Method::FemEdgeCrack,
                         "edge_crack.toml",
                         {{"fem.levels", "[0, 1]"}},
                         0,
                         0});
        } else {
            for (double dx : {2e-3, 1e-3})
                r.push_back(pd("edge_crack", "edge_crack.toml", dx, 3));
            r.push_back(
                {"edge_crack_fem", RunSpec::Method::FemEdgeCrack, "edge_crack.toml", {}, 0, 0});
        }
        return r;
    };
    c.checks = [name = c.name](const Runs& runs, Level level) {
        std::vector<Check> out;
        const RunOutcome* fem = get(runs, "edge_crack_fem");
        const double dx =
            2e-3; // the run the quick checks read (the finest in the full campaign: 1 mm)
        const std::string pd_run = pd_name("edge_crack", level == Level::Quick ? dx : 1e-3, 3);
        const RunOutcome* r = get(runs, pd_run);
        if (!fem) out.push_back(missing("deal.II reference", name, "edge_crack_fem"));
        if (!r) {
            out.push_back(missing("K_I/sigma", name, pd_run));
            return out;
        }
        const double sigma_unit = 1.0e6; // the scene's load value (Pa) at load factor 1
        const auto lf = col(*r, "load_factor");
        const std::size_t n_contours = r->result["jintegral"]["last"].size();
        const double ref = fem ? fem->result["final"]["K_I_over_sigma"].get<double>() : NAN;
        std::vector<double> ratios;
        for (std::size_t k = 0; k < n_contours; ++k) {
            const double ratio = k_over_sigma(*r, k, sigma_unit);
            ratios.push_back(ratio);
            const double side = r->result["jintegral"]["last"][k]["side"].get<double>();
            Check ch =
                relative_check(fmt::format("K_I/sigma, 2r = {:g} mm", side * 1e3), name, ratio, ref,
                               "deal.II, same plate, finest level (edge_crack_fem)", 0.03,
                               "issue 5: PD J-integral at m = 3 against the converged FEM factor");
            ch.run = pd_run;
            ch.figure = "k_vs_load";
            ch.primary = k == 1; // the middle contour measures the run's accuracy in the cost chart
            out.push_back(ch);
        }
        const auto [lo, hi] = std::minmax_element(ratios.begin(), ratios.end());
        const double mean = std::accumulate(ratios.begin(), ratios.end(), 0.0) / ratios.size();
        Check spread =
            upper_check("contour spread of K_I/sigma", name, (*hi - *lo) / std::abs(mean), 0.02,
                        "path independence (J is contour independent)",
                        "issue 5: < 2 % between 2r = 20, 40, 60 mm");
        spread.run = pd_run;
        spread.figure = "path_independence";
        out.push_back(spread);
        const auto init_row = initiation_row(*r, r->result["model"]["dx"].get<double>());
        const double s_init = init_row ? lf[*init_row] * sigma_unit : NAN;
        const double K_f = 1.26e6; // the scene's material.K_f (cases.md §1, the paper's input)
        Check init = relative_check(
            "K_Icr at initiation / K_f", name, ratios.size() > 1 ? ratios[1] * s_init : NAN, K_f,
            "input toughness K_f = 1.26 MPa√m (paper: 1.2892 at initiation, +2.3 %)", 0.05,
            "issue 5: the J-integral is the arbiter of the critical-stretch rule");
        init.run = pd_run;
        init.note = fmt::format("initiation at σ = {:.4g} MPa", s_init / 1e6);
        out.push_back(init);
        if (fem) {
            // The FEM reference itself: converged (change between the two finest levels).
            const double change =
                std::abs(fem->result["final"].value("F_change_from_previous_level", NAN));
            Check conv = upper_check(
                "deal.II F change between the two finest levels", name, change,
                level == Level::Quick ? 0.01 : 0.001, "mesh convergence of the reference",
                "issue 9: < 0.1 % on the converged levels (1 % on the quick campaign's two "
                "coarse levels)");
            conv.run = "edge_crack_fem";
            out.push_back(conv);
        }
        return out;
    };
    return c;
}

// ---------------------------------------------------------------------------------------------
// Kalthoff–Winkler (cases.md §2).
//   initiation: the first time the tracked tip has advanced ≥ dx beyond the notch tip;
//   angle:      the angle from the notch direction (+x) of the principal axis of the tip
//               positions over the first 20 mm of growth;
//   speed:      least-squares slope of tip path length against time from initiation, leaving out
//               the samples with the tip within 6 dx of the boundary;
//   K(t) error: RMS over 10–25 µs of K_II(PD) − K_II(deal.II finest), over the peak
//   |K_II(deal.II)|.

const std::vector<double> kKwDxs = {2e-3, 1e-3, 0.5e-3, 0.25e-3};
/// The full campaign's crack-path runs: δ-convergence at m = 3, then m-convergence (paper Figs.
/// 9, 13; cases.md §2): δ = 3 mm with dx = 1, 0.75, 0.5 mm and δ = 0.75 mm with dx = 0.25,
/// 0.1875, 0.125 mm (the m = 3 members are the δ-convergence runs).
const std::vector<std::pair<double, double>> kKwRuns = {{2e-3, 3},      {1e-3, 3},    {0.5e-3, 3},
                                                        {0.25e-3, 3},   {0.75e-3, 4}, {0.5e-3, 6},
                                                        {0.1875e-3, 4}, {0.125e-3, 6}};

Case kalthoff() {
    Case c;
    c.name = "kalthoff_winkler";
    c.description = "Kalthoff–Winkler half model: crack path (16.5 m/s) and SIFs (200 MPa step)";
    c.runs = [](Level level) {
        std::vector<RunSpec> r;
        const std::vector<double> dxs =
            level == Level::Quick ? std::vector<double>{0.5e-3} : kKwDxs;
        // The paper's contours 2r = 3.75, 7.5, 15 mm, those at least 2δ wide.
        const auto contours = [](double dx, double m) {
            std::string c;
            for (double side : {3.75e-3, 7.5e-3, 15e-3})
                if (side >= 2 * m * dx * (1 - 1e-12))
                    c += (c.empty() ? "" : ", ") + fmt::format("{:g}", side);
            return "[" + c + "]";
        };
        // J (and so the tip) every 5 steps: ~1.5 mm of growth between samples at 0.6 c_R.
        const auto impact = [&](double dx, double m) {
            return pd("kw_impact", "kalthoff_winkler_impact.toml", dx, m,
                      {{"jintegral.contours", contours(dx, m)},
                       {"jintegral.interval", "5"},
                       {"output.history_interval", "5"}});
        };
        if (level == Level::Quick)
            r.push_back(impact(0.5e-3, 3));
        else
            for (auto [dx, m] : kKwRuns)
                r.push_back(impact(dx, m));
        for (double dx : dxs)
            r.push_back(pd("kw_sif", "kalthoff_winkler.toml", dx, 3,
                           {{"solver.end_time", "30e-6"},
                            {"fracture.enabled", "false"},
                            {"jintegral.contours", contours(dx, 3)},
                            {"jintegral.interval", "5"},
                            {"output.history_interval", "5"}}));
        if (level == Level::Quick)
            r.push_back({"kw_fem",
                         RunSpec::Method::FemKalthoff,
                         "kalthoff_winkler.toml",
                         {{"fem.cell_sizes", "[1e-3, 5e-4]"}, {"fem.dt_halving", "false"}},
                         0,
                         0});
        else
            r.push_back(
                {"kw_fem", RunSpec::Method::FemKalthoff, "kalthoff_winkler.toml", {}, 0, 0});
        return r;
    };
    c.checks = [name = c.name](const Runs& runs, Level level) {
        std::vector<Check> out;
        const double dx = level == Level::Quick ? 0.5e-3 : 0.25e-3; // the finest of the level
        const std::string imp = pd_name("kw_impact", dx, 3), sif = pd_name("kw_sif", dx, 3);
        const analytical::WaveSpeeds ws =
            analytical::wave_speeds({{190e9, 0.3, true}, 8000}); // the scene's steel, plane strain
        if (const RunOutcome* r = get(runs, imp)) {
            const CrackPath path = kalthoff_path(*r, dx);
            Check ci = band_check("initiation time (µs)", name, path.t_init * 1e6, 20, 30,
                                  "paper ≈ 23 µs (cases.md §2)",
                                  "issue 5 band: experiments and the paper");
            ci.run = imp;
            out.push_back(ci);
            const double angle = path.angle_deg, v = path.speed;
            Check ca = band_check("crack angle from the notch (deg)", name, angle, 63, 72,
                                  "experiment ≈ 70°, paper 68–70° (cases.md §2)", "issue 5 band");
            ca.run = imp;
            ca.figure = "damage";
            out.push_back(ca);
            Check cv =
                band_check("crack speed / c_R", name, v / ws.c_R, 0.55, 0.68,
                           fmt::format("paper ≈ 1725 m/s = 0.62 c_R (c_R = {:.1f} m/s)", ws.c_R),
                           "issue 5 band (XFEM 1800, DEM 1600 m/s)");
            cv.run = imp;
            out.push_back(cv);
            Check cb = upper_check("branched (secondary front flagged)", name,
                                   path.branched ? 1.0 : 0.0, 0.0, "experiment: one crack",
                                   "issue 5: secondary crack absent at the finest dx, or reported");
            cb.run = imp;
            out.push_back(cb);
        } else {
            out.push_back(missing("crack path", name, imp));
        }
        const RunOutcome* fem = get(runs, "kw_fem");
        const RunOutcome* ps = get(runs, sif);
        if (!fem || !ps) {
            out.push_back(missing("K_II(t) against deal.II", name, !fem ? "kw_fem" : sif));
            return out;
        }
        const std::size_t n_contours = ps->result["jintegral"]["last"].size();
        for (std::size_t k = 0; k < n_contours; ++k) {
            const double rms = kalthoff_kii_error(*ps, *fem, k);
            const double side = ps->result["jintegral"]["last"][k]["side"].get<double>();
            Check ck = upper_check(
                fmt::format("RMS |K_II| error 10–25 µs / peak, 2r = {:g} mm", side * 1e3), name,
                rms, 0.10, "deal.II elastodynamic, same half model, finest mesh (kw_fem)",
                "issue 5: below 10 % of the peak K_II at dx ≤ 0.5 mm");
            ck.run = sif;
            ck.figure = "k_vs_time";
            ck.primary = k == 0;
            out.push_back(ck);
        }
        if (level != Level::Full) return out;
        // δ-convergence of K_II(t) (m = 3): the error on the 15 mm contour (valid at every dx)
        // falls as dx falls; the observed rate is the least-squares slope of log error against
        // log dx.
        std::vector<double> ldx, lerr;
        std::string values;
        for (double h : kKwDxs)
            if (const RunOutcome* r = get(runs, pd_name("kw_sif", h, 3))) {
                const double e = kalthoff_kii_error(*r, *fem, contour_sides(*r).size() - 1);
                values += fmt::format("{}dx {:g} mm: {:.2f} %", values.empty() ? "" : "; ", h * 1e3,
                                      100 * e);
                if (std::isfinite(e) && e > 0)
                    ldx.push_back(std::log(h)), lerr.push_back(std::log(e));
            }
        const double rate = ldx.size() >= 2 ? slope(ldx, lerr, false) : NAN;
        Check cr{"observed convergence rate of the K_II(t) error in dx (2r = 15 mm)",
                 name,
                 rate,
                 0.0,
                 "deal.II finest mesh (kw_fem); runs kw_sif at dx = 2, 1, 0.5, 0.25 mm",
                 0.0,
                 "lower",
                 "issue 5: the error falls as dx falls (a positive rate)"};
        cr.pass = std::isfinite(rate) && rate > 0;
        cr.note = values;
        out.push_back(cr);
        return out;
    };
    c.tables = [](const Runs& runs, Level level) {
        if (level != Level::Full) return std::vector<StudyTable>{};
        const double c_R = analytical::wave_speeds({{190e9, 0.3, true}, 8000}).c_R;
        StudyTable t{"kalthoff_convergence",
                     "Kalthoff–Winkler δ- and m-convergence: crack path and K_II(t)",
                     "PD crack path",
                     "dx (mm), m",
                     {"δ (mm)", "initiation (µs)", "angle (°)", "speed / c_R", "branched",
                      "K_II error, 2r = 15 mm (%)"},
                     {},
                     "angle 63–72°, speed 0.55–0.68 c_R, one front (issue 5's bands)"};
        const RunOutcome* fem = get(runs, "kw_fem");
        for (auto [dx, m] : kKwRuns) {
            StudyTable::Row row{fmt::format("{:g}, {:g}", dx * 1e3, m), {m * dx * 1e3}, false, ""};
            if (const RunOutcome* r = get(runs, pd_name("kw_impact", dx, m))) {
                const CrackPath p = kalthoff_path(*r, dx);
                row.values.insert(row.values.end(), {p.t_init * 1e6, p.angle_deg, p.speed / c_R,
                                                     p.branched ? 1.0 : 0.0});
                row.works = p.angle_deg >= 63 && p.angle_deg <= 72 && p.speed / c_R >= 0.55 &&
                            p.speed / c_R <= 0.68 && !p.branched;
                row.note = p.branched ? "second front" : "";
            } else {
                row.values.insert(row.values.end(), {NAN, NAN, NAN, NAN});
                row.note = "run missing or failed";
            }
            const RunOutcome* s = m == 3 ? get(runs, pd_name("kw_sif", dx, 3)) : nullptr;
            row.values.push_back(
                s && fem ? 100 * kalthoff_kii_error(*s, *fem, contour_sides(*s).size() - 1) : NAN);
            t.rows.push_back(row);
        }
        return std::vector<StudyTable>{t};
    };
    return c;
}

// ---------------------------------------------------------------------------------------------
// Pressurized crack (cases.md §3).
//   dip:    the minimum of K_I before the Rayleigh wave from the load edge reaches the tip
//           (t_R = 0.75 m / c_R) is negative, and K_I is positive and rising after it;
//   static: K_I/P(t) in the quasi-static limit against 2 sqrt(a/π) arcsin(b/a) = 0.7236 m^½.

const std::vector<double> kRateT0 = {100e-3, 50e-3, 20e-3, 10e-3, 5e-3, 4e-3, 2e-3, 1e-3};

std::vector<StudyTable> pressurized_rate_table(const Runs& runs, Level level);

Case pressurized() {
    Case c;
    c.name = "pressurized_crack";
    c.description =
        "Centre crack 3 m in a 30 m box, faces pressurised, ramp to 10 MPa (cases.md §3)";
    c.runs = [](Level level) {
        std::vector<RunSpec> r;
        const double dx = level == Level::Quick ? 0.1 : 0.05;
        r.push_back(pressurized_dynamic_run(dx));
        // Loading-rate study (paper Fig. 18, Table 2): t0 = 100 … 1 ms.
        if (level == Level::Full)
            for (double t0 : kRateT0)
                r.push_back(pressurized_rate_run(t0, dx));
        // Quasi-static reference of the same scene (FIRE), fracture off, at P0.
        r.push_back(pd("pc_static", "pressurized_crack.toml", dx, 3,
                       {{"solver.mode", "quasi_static"},
                        {"solver.load_increment", "1"},
                        {"solver.load_steps", "1"},
                        {"fracture.enabled", "false"},
                        {"solver.fire_tolerance", "1e-5"},
                        {"solver.fire_max_iterations", "200000"}}));
        return r;
    };
    c.tables = [](const Runs& runs, Level level) { return pressurized_rate_table(runs, level); };
    c.checks = [name = c.name](const Runs& runs, Level level) {
        std::vector<Check> out;
        const double dx = level == Level::Quick ? 0.1 : 0.05;
        const analytical::WaveSpeeds ws = analytical::wave_speeds({{30.2e9, 0.25, true}, 2500});
        const double K_static = analytical::partially_pressurised_K({1.5, 0.75, 1.0}); // per unit p
        const std::string dyn = pd_name("pc_t0_10ms", dx, 3);
        if (const RunOutcome* r = get(runs, dyn)) {
            // The paper's K = sgn(J) sqrt(E' |J|): negative while J_1 < 0, i.e. while the bulge
            // of the loaded faces reaches the tip ahead of the Rayleigh wave.
            const auto t = col(*r, "time"), J = col(*r, "J/contour0/J1");
            const double Ep = 30.2e9 / (1 - 0.25 * 0.25); // the scene's E' (plane strain)
            const double tR = 0.75 / ws.c_R;
            double kmin = INFINITY;
            for (std::size_t i = 0; i < t.size(); ++i)
                if (t[i] > 0 && t[i] < tR)
                    kmin = std::min(kmin, std::copysign(std::sqrt(Ep * std::abs(J[i])), J[i]));
            Check dip{"min sgn(J) sqrt(E'|J|) before the Rayleigh arrival (MPa√m)",
                      name,
                      kmin / 1e6,
                      0.0,
                      "paper §4: K first dips negative (surface bulge before the Rayleigh wave)",
                      0.0,
                      "upper",
                      "sign only: strictly negative"};
            dip.pass = std::isfinite(kmin) && kmin < 0;
            dip.note = fmt::format("t_R = {:.3g} ms", tR * 1e3);
            dip.run = dyn;
            dip.figure = "k_vs_time";
            out.push_back(dip);
            // ... then rises: positive at the end of the run.
            const auto K = col(*r, "J/contour0/K_I");
            Check rise{"K_I at the end of the run (MPa√m)",
                       name,
                       K.back() / 1e6,
                       0.0,
                       "paper §4: K rises after the Rayleigh arrival",
                       0.0,
                       "lower",
                       "sign only: positive"};
            rise.pass = K.back() > 0;
            rise.run = dyn;
            out.push_back(rise);
        } else {
            out.push_back(missing("K_I(t) dip", name, dyn));
        }
        const std::string st = pd_name("pc_static", dx, 3);
        if (const RunOutcome* r = get(runs, st)) {
            const auto lf = col(*r, "load_factor"), K = col(*r, "J/contour0/K_I");
            const double p = 10e6 * lf.back();
            Check cs = relative_check(
                "static K_I / p (m^½)", name, K.back() / p, K_static,
                "2p sqrt(a/π) arcsin(b/a), a = 1.5 m, b = 0.75 m (cases.md §3)", 0.03,
                "PD J-integral at m = 3 (issue 4's 3 % for a centre crack); the 30 m box "
                "adds < 1 % finite-width effect (2a/W = 0.1)");
            cs.run = st;
            cs.primary = true;
            out.push_back(cs);
        } else {
            out.push_back(missing("static K_I/p", name, st));
        }
        if (level != Level::Full) return out;
        // Rate study (paper Fig. 18, Table 2), metrics of pressurized_metrics.
        std::map<double, PressurizedMetrics> pm;
        for (double t0 : kRateT0)
            if (const RunOutcome* r = get(runs, pressurized_rate_name(t0, dx)))
                pm[t0] = pressurized_metrics(*r, dx);
        // Every rate run must be there: a missing run or an undefined K_Icr makes the check
        // NaN (failing), never a spread over the runs that happened to finish.
        const bool all_runs = pm.size() == kRateT0.size();
        double lo = INFINITY, hi = -INFINITY;
        for (const auto& [t0, p] : pm)
            if (t0 >= 10e-3)
                lo = std::isfinite(p.K_Icr) ? std::min(lo, p.K_Icr) : NAN,
                hi = std::isfinite(p.K_Icr) ? std::max(hi, p.K_Icr) : NAN;
        Check spread =
            upper_check("K_Icr spread over t0 >= 10 ms", name, all_runs ? (hi - lo) / lo : NAN,
                        0.05, "paper §4: K_Icr insensitive to rate while t_i > ~1 ms",
                        "issue 5: within 5 % across t0 >= 10 ms");
        spread.note = fmt::format("{} of {} rate runs", pm.size(), kRateT0.size());
        out.push_back(spread);
        const double fast = pm.count(1e-3) ? pm[1e-3].K_Icr : NAN,
                     slow = pm.count(10e-3) ? pm[10e-3].K_Icr : NAN;
        Check up{"K_Icr(t0 = 1 ms) / K_Icr(t0 = 10 ms)",
                 name,
                 fast / slow,
                 1.2,
                 "paper §4: K_Icr rises sharply at high rates",
                 1.2,
                 "lower",
                 "issue 5: at least 20 % higher"};
        up.pass = std::isfinite(fast / slow) && fast / slow >= 1.2;
        out.push_back(up);
        double klo = INFINITY, khi = -INFINITY, ksum = 0;
        int kn = 0;
        for (const auto& [t0, p] : pm)
            if (std::isfinite(p.K_Id))
                klo = std::min(klo, p.K_Id), khi = std::max(khi, p.K_Id), ksum += p.K_Id, ++kn;
        Check kid = upper_check("mean K_Id spread over the rates / mean", name,
                                all_runs && kn >= 2 ? (khi - klo) / (ksum / kn) : NAN, 0.10,
                                "paper §4: the running K_Id is insensitive to rate",
                                "issue 5: within 10 % across rates");
        kid.note = fmt::format("{} of {} rates have a running window", kn, kRateT0.size());
        out.push_back(kid);
        // Speed rises with rate: the slowest rate's speed below the fastest unbranched one's.
        double v_slow = NAN, v_fast = NAN, t_fast = NAN, t_slow = NAN;
        for (const auto& [t0, p] : pm) // ascending t0: fastest loading first
            if (std::isfinite(p.speed)) {
                if (!std::isfinite(v_fast)) v_fast = p.speed, t_fast = t0;
                v_slow = p.speed, t_slow = t0;
            }
        if (!all_runs) v_fast = NAN;
        Check sp{"crack speed, fastest / slowest loading",
                 name,
                 v_fast / v_slow,
                 1.0,
                 "paper §4, Table 2: 360 m/s at 0.1 MPa/ms to ≈ 0.55 c_R at 2.5 MPa/ms",
                 1.0,
                 "lower",
                 "issue 5: speed rises with rate"};
        sp.pass = std::isfinite(v_fast / v_slow) && v_fast > v_slow;
        sp.note = fmt::format("t0 = {:g} ms against {:g} ms (the fastest and slowest rates with a "
                              "running window)",
                              t_fast * 1e3, t_slow * 1e3);
        out.push_back(sp);
        double slowest_branched = NAN; // the lowest rate P0/t0 at which the crack branches
        for (const auto& [t0, p] : pm)
            if (p.branched) slowest_branched = 10e6 / t0 / 1e9;
        Check bc{"lowest loading rate with branching (MPa/ms)",
                 name,
                 slowest_branched,
                 2.5,
                 "paper §4: branching above 2.5 MPa/ms",
                 0,
                 "report",
                 "issue 5: branching reported above a rate (reported, no tolerance)"};
        bc.pass = std::isfinite(slowest_branched);
        bc.note = "pass = branching was detected and reported at some rate";
        out.push_back(bc);
        return out;
    };
    return c;
}

/// The paper's Table 2 for the rate runs (full campaign only).
std::vector<StudyTable> pressurized_rate_table(const Runs& runs, Level level) {
    if (level != Level::Full) return {};
    const double dx = 0.05;
    StudyTable t{"rate_study",
                 "Pressurized crack: loading rate (paper Fig. 18, Table 2; dx = 0.05 m)",
                 "PD J-integral and tracker",
                 "P0/t0 (MPa/ms)",
                 {"first bond (ms)", "t_i (ms)", "Δt_f (ms)", "K_Icr (MPa√m)", "mean K_Id (MPa√m)",
                  "speed (m/s)", "branch flag (ms)"},
                 {},
                 "initiation found and a single front over the run"};
    for (double t0 : kRateT0) {
        StudyTable::Row row{fmt::format("{:g}", 10e6 / t0 / 1e9), {}, false, ""};
        if (const RunOutcome* r = get(runs, pressurized_rate_name(t0, dx))) {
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
    return {t};
}

// ---------------------------------------------------------------------------------------------
// Quasi-static centre crack under remote tension (issue 4): K_I of each contour against
// σ sqrt(πa) F(2a/W) with Tada's centre-crack factor.

Case centre_crack() {
    Case c;
    c.name = "centre_crack";
    c.description =
        "Centre crack 2a/W = 0.1 under remote tension, quasi-static (FIRE), three contours";
    c.runs = [](Level) {
        return std::vector<RunSpec>{pd("centre_crack", "centre_crack.toml", 0.2e-3, 3)};
    };
    c.checks = [name = c.name](const Runs& runs, Level) {
        std::vector<Check> out;
        const std::string run = pd_name("centre_crack", 0.2e-3, 3);
        const RunOutcome* r = get(runs, run);
        if (!r) return std::vector<Check>{missing("K_I", name, run)};
        const double a = 0.004, W = 0.08, sigma = 1.0e6; // the scene's geometry and load
        const double ref = sigma * std::sqrt(kPi * a) * analytical::tada_centre_factor(2 * a / W);
        for (const auto& k : r->result["jintegral"]["last"]) {
            Check ch = relative_check(
                fmt::format("K_I, 2r = {:g} mm", k["side"].get<double>() * 1e3), name,
                k["K_I"].get<double>(), ref,
                "σ sqrt(πa) F(2a/W), Tada's centre-crack factor (reference/analytical)", 0.03,
                "issue 4: within 3 % for three contour sizes");
            ch.run = run;
            ch.figure = "k_vs_load";
            ch.primary = k["side"].get<double>() > 4e-3 && k["side"].get<double>() < 5e-3;
            out.push_back(ch);
        }
        return out;
    };
    return c;
}

} // namespace

const std::vector<Case>& cases() {
    static const std::vector<Case> all = {edge_crack(),
                                          kalthoff(),
                                          pressurized(),
                                          centre_crack(),
                                          stability_time_step(),
                                          stability_horizon(),
                                          stability_contour_size(),
                                          stability_rate(),
                                          stability_fem(),
                                          stability_critical_stretch(),
                                          stability_surface(),
                                          tip_weakening_study(),
                                          stiff_material_study(),
                                          absorbing_box_study(),
                                          dimension_study()};
    return all;
}

} // namespace perisif::verification
