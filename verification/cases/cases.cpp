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
#include "verification/cases/campaign.hpp"

namespace perisif::verification {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// A failing check for a run that is missing or failed, so that nothing passes silently.
Check missing(const std::string& name, const std::string& case_name, const std::string& run) {
    Check c{name, case_name, NAN, NAN, "run " + run, 0, "relative", "the run did not complete"};
    c.pass = false;
    c.run = run;
    c.note = "run missing or failed";
    return c;
}

const RunOutcome* get(const Runs& runs, const std::string& name) {
    auto it = runs.find(name);
    return it != runs.end() && it->second.ok ? &it->second : nullptr;
}

/// Initiation, defined once: the first history row at which the tracked tip has advanced at
/// least one lattice spacing beyond the notch tip.
std::optional<std::size_t> initiation_row(const RunOutcome& r, double dx) {
    const auto& len = r.history().column("tip/length");
    for (std::size_t i = 0; i < len.size(); ++i)
        if (len[i] >= dx * (1 - 1e-9)) return i;
    return std::nullopt;
}

std::vector<double> col(const RunOutcome& r, const std::string& name) {
    return r.history().column(name);
}

/// Least-squares slope of y against x (through the origin when `origin`).
double slope(const std::vector<double>& x, const std::vector<double>& y, bool origin) {
    const std::size_t n = x.size();
    if (n == 0) return NAN;
    double mx = 0, my = 0;
    if (!origin) {
        mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
        my = std::accumulate(y.begin(), y.end(), 0.0) / n;
    }
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < n; ++i)
        sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
    return sxx > 0 ? sxy / sxx : NAN;
}

std::string pd_name(const std::string& base, double dx, double m) {
    return fmt::format("{}_dx{:g}mm_m{:g}", base, dx * 1e3, m);
}

RunSpec pd(const std::string& base, const std::string& scene, double dx, double m,
           std::vector<Override> extra = {}) {
    RunSpec r{pd_name(base, dx, m), RunSpec::Method::PD, scene, {}, dx, m};
    r.overrides = {{"discretization.dx", fmt::format("{:.17g}", dx)},
                   {"discretization.m", fmt::format("{:g}", m)}};
    for (auto& o : extra)
        r.overrides.push_back(o);
    return r;
}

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
        const auto broken = col(*r, "bonds_broken");
        const std::size_t n_contours = r->result["jintegral"]["last"].size();
        const double ref = fem ? fem->result["final"]["K_I_over_sigma"].get<double>() : NAN;
        std::vector<double> ratios;
        for (std::size_t k = 0; k < n_contours; ++k) {
            const auto K = col(*r, fmt::format("J/contour{}/K_I", k));
            const auto valid = col(*r, fmt::format("J/contour{}/valid", k));
            std::vector<double> s, kk;
            for (std::size_t i = 0; i < lf.size(); ++i)
                if (lf[i] > 0 && broken[i] == 0 && valid[i] == 1)
                    s.push_back(lf[i] * sigma_unit), kk.push_back(K[i]);
            const double ratio = slope(s, kk, true);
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

Case kalthoff() {
    Case c;
    c.name = "kalthoff_winkler";
    c.description = "Kalthoff–Winkler half model: crack path (16.5 m/s) and SIFs (200 MPa step)";
    c.runs = [](Level level) {
        std::vector<RunSpec> r;
        const std::vector<double> dxs = level == Level::Quick
                                            ? std::vector<double>{0.5e-3}
                                            : std::vector<double>{2e-3, 1e-3, 0.5e-3, 0.25e-3};
        // J (and so the tip) every 5 steps: ~1.5 mm of growth between samples at 0.6 c_R.
        for (double dx : dxs)
            r.push_back(pd("kw_impact", "kalthoff_winkler_impact.toml", dx, 3,
                           {{"jintegral.interval", "5"}, {"output.history_interval", "5"}}));
        // m-convergence (paper Figs. 9, 13; cases.md §2): δ = 3 mm with dx = 1, 0.75, 0.5 mm and
        // δ = 0.75 mm with dx = 0.25, 0.1875, 0.125 mm (the m = 3 members are the runs above).
        if (level == Level::Full)
            for (auto [dx, m] :
                 {std::pair{0.75e-3, 4.0}, {0.5e-3, 6.0}, {0.1875e-3, 4.0}, {0.125e-3, 6.0}})
                r.push_back(pd("kw_impact", "kalthoff_winkler_impact.toml", dx, m,
                               {{"jintegral.interval", "5"}, {"output.history_interval", "5"}}));
        for (double dx : dxs) {
            // The paper's contours 2r = 3.75, 7.5, 15 mm, those at least 2δ = 6 dx wide.
            std::string contours;
            for (double side : {3.75e-3, 7.5e-3, 15e-3})
                if (side >= 6 * dx)
                    contours += (contours.empty() ? "" : ", ") + fmt::format("{:g}", side);
            r.push_back(pd("kw_sif", "kalthoff_winkler.toml", dx, 3,
                           {{"solver.end_time", "30e-6"},
                            {"fracture.enabled", "false"},
                            {"jintegral.contours", "[" + contours + "]"},
                            {"jintegral.interval", "5"},
                            {"output.history_interval", "5"}}));
        }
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
            const auto t = col(*r, "time"), len = col(*r, "tip/length"), x = col(*r, "tip/x"),
                       y = col(*r, "tip/y");
            const std::size_t i0 = initiation_row(*r, dx).value_or(t.size());
            const double t_init = i0 < t.size() ? t[i0] : NAN;
            Check ci = band_check("initiation time (µs)", name, t_init * 1e6, 20, 30,
                                  "paper ≈ 23 µs (cases.md §2)",
                                  "issue 5 band: experiments and the paper");
            ci.run = imp;
            out.push_back(ci);
            std::vector<double> px, py, tt, ll;
            for (std::size_t i = i0; i < t.size(); ++i) {
                if (len[i] <= 0.020) px.push_back(x[i]), py.push_back(y[i]);
                const bool near_edge = x[i] > 0.1 - 6 * dx || y[i] > 0.1 - 6 * dx;
                if (!near_edge) tt.push_back(t[i]), ll.push_back(len[i]);
            }
            // Angle of the path: direction of the principal axis of the tip positions.
            double angle = NAN;
            if (px.size() >= 2) {
                const double mx = std::accumulate(px.begin(), px.end(), 0.0) / px.size();
                const double my = std::accumulate(py.begin(), py.end(), 0.0) / py.size();
                double sxx = 0, syy = 0, sxy = 0;
                for (std::size_t i = 0; i < px.size(); ++i)
                    sxx += (px[i] - mx) * (px[i] - mx), syy += (py[i] - my) * (py[i] - my),
                        sxy += (px[i] - mx) * (py[i] - my);
                angle = 0.5 * std::atan2(2 * sxy, sxx - syy) * 180 / kPi;
                if (angle < 0) angle += 180;
                if (angle > 90) angle = 180 - angle; // from the notch line, whichever sense
            }
            Check ca = band_check("crack angle from the notch (deg)", name, angle, 63, 72,
                                  "experiment ≈ 70°, paper 68–70° (cases.md §2)", "issue 5 band");
            ca.run = imp;
            ca.figure = "damage";
            out.push_back(ca);
            const double v = tt.size() >= 3 ? slope(tt, ll, false) : NAN;
            Check cv =
                band_check("crack speed / c_R", name, v / ws.c_R, 0.55, 0.68,
                           fmt::format("paper ≈ 1725 m/s = 0.62 c_R (c_R = {:.1f} m/s)", ws.c_R),
                           "issue 5 band (XFEM 1800, DEM 1600 m/s)");
            cv.run = imp;
            out.push_back(cv);
            Check cb =
                upper_check("branched (secondary front flagged)", name,
                            r->result["jintegral"]["tip"].value("branched", false) ? 1.0 : 0.0, 0.0,
                            "experiment: one crack",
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
        // The finest deal.II run's K_II on its first ring.
        const auto& fr = fem->result;
        const std::string label = fr["final"]["label"];
        std::vector<double> ft, fK;
        for (const auto& run : fr["runs"])
            if (run["label"] == label) {
                ft = run["t"].get<std::vector<double>>();
                fK = run["K_II"][0].get<std::vector<double>>();
            }
        const auto t = col(*ps, "time");
        double peak = 0;
        for (std::size_t i = 0; i < ft.size(); ++i)
            if (ft[i] <= 25e-6) peak = std::max(peak, std::abs(fK[i]));
        const std::size_t n_contours = ps->result["jintegral"]["last"].size();
        for (std::size_t k = 0; k < n_contours; ++k) {
            const auto K = col(*ps, fmt::format("J/contour{}/K_II", k));
            double se = 0;
            int n = 0;
            for (std::size_t i = 0; i < t.size(); ++i) {
                if (t[i] < 10e-6 || t[i] > 25e-6 || ft.size() < 2) continue;
                // Linear interpolation of the FEM history at the PD time.
                const auto it = std::lower_bound(ft.begin(), ft.end(), t[i]);
                if (it == ft.begin() || it == ft.end()) continue;
                const std::size_t j = std::size_t(it - ft.begin());
                const double w = (t[i] - ft[j - 1]) / (ft[j] - ft[j - 1]);
                const double kf = fK[j - 1] + w * (fK[j] - fK[j - 1]);
                // The sign of K_II depends on the crack axes (the paper calls it arbitrary):
                // compare magnitudes of the mode-II history.
                const double d = std::abs(K[i]) - std::abs(kf);
                se += d * d;
                ++n;
            }
            const double rms = n ? std::sqrt(se / n) / peak : NAN;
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
        return out;
    };
    return c;
}

// ---------------------------------------------------------------------------------------------
// Pressurized crack (cases.md §3).
//   dip:    the minimum of K_I before the Rayleigh wave from the load edge reaches the tip
//           (t_R = 0.75 m / c_R) is negative, and K_I is positive and rising after it;
//   static: K_I/P(t) in the quasi-static limit against 2 sqrt(a/π) arcsin(b/a) = 0.7236 m^½.

const std::vector<double> kRateT0 = {100e-3, 50e-3, 20e-3, 10e-3, 5e-3, 4e-3, 2e-3, 1e-3};
std::string rate_run(double t0) {
    return fmt::format("pc_rate_t0_{:g}ms", t0 * 1e3);
}

Case pressurized() {
    Case c;
    c.name = "pressurized_crack";
    c.description =
        "Centre crack 3 m in a 30 m box, faces pressurised, ramp to 10 MPa (cases.md §3)";
    c.runs = [](Level level) {
        std::vector<RunSpec> r;
        const double dx = level == Level::Quick ? 0.1 : 0.05;
        // J every 2 steps: the dip before the Rayleigh arrival (0.37 ms) needs samples.
        r.push_back(pd("pc_t0_10ms", "pressurized_crack.toml", dx, 3,
                       {{"solver.end_time", "4e-3"},
                        {"jintegral.interval", "2"},
                        {"output.history_interval", "2"}}));
        // Loading-rate study (paper Fig. 18, Table 2): t0 = 100 … 1 ms, run past initiation
        // (K_I ≈ 0.72 P(t) reaches K_Icr ≈ 1.5 MPa√m near P = 2 MPa, i.e. t ≈ 0.2 t0).
        if (level == Level::Full)
            for (double t0 : kRateT0)
                r.push_back(pd(rate_run(t0), "pressurized_crack.toml", dx, 3,
                               {{"load[0].t0", fmt::format("{:g}", t0)},
                                {"solver.end_time", fmt::format("{:g}", 0.3 * t0 + 3e-3)},
                                {"jintegral.interval", "5"},
                                {"output.history_interval", "5"},
                                {"output.field_interval", "2000"}}));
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
        // Rate study: K_Icr = K_I at initiation (the tip has advanced ≥ dx).
        std::map<double, double> kcr;
        for (double t0 : kRateT0) {
            const RunOutcome* r = get(runs, pd_name(rate_run(t0), dx, 3));
            if (!r) continue;
            if (const auto i = initiation_row(*r, dx)) kcr[t0] = col(*r, "J/contour0/K_I")[*i];
        }
        double lo = INFINITY, hi = -INFINITY;
        for (const auto& [t0, k] : kcr)
            if (t0 >= 10e-3) lo = std::min(lo, k), hi = std::max(hi, k);
        out.push_back(upper_check("K_Icr spread over t0 >= 10 ms", name, (hi - lo) / lo, 0.05,
                                  "paper §4: K_Icr insensitive to rate while t_i > ~1 ms",
                                  "issue 5: within 5 % across t0 >= 10 ms"));
        const double fast = kcr.count(1e-3) ? kcr[1e-3] : NAN,
                     slow = kcr.count(10e-3) ? kcr[10e-3] : NAN;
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
        return out;
    };
    return c;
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

// ---------------------------------------------------------------------------------------------
// Stability of the time step (issue 7): the elastic block at Δt = f × the computed limit for
// f from 0.5 to 1.3; a run "blows up" when it stops on NaN/Inf or on the energy bound.

const std::vector<double> kStepFactors = {0.5,  0.8,  0.9, 0.95, 0.98, 1.0,
                                          1.02, 1.05, 1.1, 1.2,  1.3};

std::string step_run(double f) {
    return fmt::format("stability_dt_{:g}", f);
}

Case stability_time_step() {
    Case c;
    c.name = "stability_time_step";
    c.description = "Where velocity Verlet blows up: Δt = f × the computed stable limit (issue 7)";
    c.runs = [](Level) {
        std::vector<RunSpec> r;
        for (double f : kStepFactors)
            r.push_back({step_run(f),
                         RunSpec::Method::PD,
                         "elastic_block.toml",
                         {{"solver.safety", fmt::format("{:g}", f)}, {"solver.end_time", "6e-5"}},
                         1e-3,
                         3});
        return r;
    };
    c.checks = [name = c.name](const Runs& runs, Level) {
        std::vector<Check> out;
        double largest_stable = 0, smallest_unstable = INFINITY;
        for (double f : kStepFactors) {
            auto it = runs.find(step_run(f));
            if (it == runs.end() || !it->second.result.is_object()) continue;
            const std::string st = it->second.result.value("status", "");
            if (st == "completed")
                largest_stable = std::max(largest_stable, f);
            else if (st == "failed")
                smallest_unstable = std::min(smallest_unstable, f);
        }
        Check a = band_check("largest stable Δt / computed limit", name, largest_stable, 0.95, 1.0,
                             "the limit 2/sqrt(λ_max) (physics.md §4)",
                             "stable up to the limit: the Lanczos estimate is from below");
        a.note += "; runs of 6e-5 s";
        out.push_back(a);
        Check b =
            band_check("smallest unstable Δt / computed limit", name, smallest_unstable, 1.0, 1.05,
                       "the limit 2/sqrt(λ_max) (physics.md §4)",
                       "blows up just above the limit (the top mode grows by |z| > 1 per step)");
        out.push_back(b);
        return out;
    };
    return c;
}

} // namespace

const std::vector<Case>& cases() {
    static const std::vector<Case> all = {edge_crack(), kalthoff(), pressurized(), centre_crack(),
                                          stability_time_step()};
    return all;
}

} // namespace perisif::verification
