// The dynamic J of a stationary crack under a fast ramp, converged in dx against deal.II: the
// pressurised crack (fracture off) under the t0 = 1 ms ramp, 2D at dx = 0.1, 0.05, 0.025 m
// (m = 3), against the elastodynamic deal.II quarter model of the same scene and ramp.
//
// At coarse dx the PD K_I(t) trails deal.II's by a time shift of about dx / c_R (0.047 ms at
// dx = 0.1 m). The study separates the candidate causes with the quantities each one moves:
//   - the load and the body's response, without the J: the external work of the face pressure,
//     PD against deal.II's at t ≤ t0 (the unit-ramp work scaled by (P0/t0)², ×4 for the quarter);
//   - the J itself: its path independence (two contours) — and, run by hand, the time step
//     (the shift does not move with solver.safety) and the surface treatments (nor with them);
//   - the crack's effective length: the same runs with the notch's end moved back by one dx.
//     If the shift comes from PD's crack acting longer than its cut, moving the cut back by
//     about that much removes the shift (it reverses its sign when the cut is moved back by a
//     full dx).
// The metrics: RMS of K_I(PD) − K_I(deal.II) over deal.II's window (0 to 1.5 t_f), over its
// peak there (rms_difference); the best time shift τ minimising the RMS of K_PD(t) −
// K_deal.II(t − τ), searched over |τ| ≤ 0.2 ms in 1 µs steps; the observed order of the RMS
// between the two finest dx.
#include <cmath>
#include <tuple>

#include <fmt/format.h>

#include "verification/studies/studies.hpp"
#include "verification/studies/study_support.hpp"

namespace perisif::verification {
namespace {

constexpr double kT0 = 1e-3;              ///< the ramp: the rate study's fastest but one
constexpr double kWorkTime = 0.8e-3;      ///< t ≤ t0: the unit-ramp work scales by (P0/t0)²
constexpr double kRmsTolerance = 0.03;    ///< the static K_I/p tolerance of the same contour
constexpr double kMinOrder = 0.5;         ///< the RMS falls at least as dx^0.5
constexpr double kWorkTolerance = 0.01;   ///< external work at the finest dx against deal.II
const std::vector<double> kDx = {0.1, 0.05, 0.025};
const std::vector<double> kShiftedDx = {0.1, 0.05}; ///< the notch's end moved back by one dx
const std::string kFemName = "pc_fem_ramps_t0_1ms";

RunSpec fem_run() {
    return {kFemName,
            RunSpec::Method::FemPressurizedRamps,
            "pressurized_crack.toml",
            {{"fem.dynamic.levels", "[0, 1, 2]"},
             {"fem.dynamic.dt_halving", "true"},
             {"fem.dynamic.ramp_times", "[1e-3]"},
             {"fem.dynamic.end_time", "2e-3"}},
            0,
            0};
}

RunSpec pd_run(double dx, bool shifted) {
    const double delta = 3 * dx;
    std::vector<Override> o = {{"fracture.enabled", "false"},
                               {"load[0].t0", fmt::format("{:g}", kT0)},
                               {"solver.end_time", "1.4e-3"},
                               {"jintegral.interval", "4"},
                               {"output.history_interval", "4"},
                               {"output.field_interval", "0"},
                               {"jintegral.contours",
                                contour_list(sides_at_least({0.45, 0.75}, 2 * delta))}};
    if (shifted) o.push_back({"geometry.notch[0].end", fmt::format("[{:.10g}, 15.0]", 16.5 - dx)});
    return pd(shifted ? "pc_kconv_tip_back_dx" : "pc_kconv_t0_1ms", "pressurized_crack.toml", dx,
              3, o);
}

/// The best time shift τ (s) of the reference and the RMS there.
std::pair<double, double> best_shift(const KHistory& pd, const KHistory& ref, const RmsWindow& w) {
    double best_tau = NAN, best = INFINITY;
    for (int i = -200; i <= 200; ++i) {
        KHistory s = ref;
        const double tau = i * 1e-6;
        for (double& t : s.t)
            t += tau;
        const double e = rms_difference(pd, s, w);
        if (std::isfinite(e) && e < best) best = e, best_tau = tau;
    }
    return {best_tau, best};
}

struct Row {
    double rms = NAN, tau = NAN, rms_shifted = NAN, work_ratio = NAN, k_ratio = NAN;
};

/// y(t) linearly interpolated at `when` (NaN past the last sample).
double at(const std::vector<double>& t, const std::vector<double>& y, double when) {
    for (std::size_t i = 1; i < t.size(); ++i)
        if (t[i] >= when) {
            const double f = (when - t[i - 1]) / (t[i] - t[i - 1]);
            return y[i - 1] + f * (y[i] - y[i - 1]);
        }
    return NAN;
}

/// The finest deal.II mesh's unit-ramp external work at t, for the whole body under the t0 ramp.
double fem_work(const RunOutcome& fem, double t) {
    const std::string label = fem.result["final"]["label"];
    const double P0 = fem.result["P0"].get<double>();
    for (const auto& run : fem.result["runs"])
        if (run["label"] == label && run.contains("work"))
            return 4 * (P0 / kT0) * (P0 / kT0) *
                   at(run["t"].get<std::vector<double>>(), run["work"].get<std::vector<double>>(), t);
    return NAN;
}

/// The metrics of one PD run on contour k against the deal.II ring nearest its side.
Row measure(const RunOutcome& r, const RunOutcome& fem, std::size_t k) {
    Row row;
    const double side = contour_sides(r)[k];
    const KHistory ref = fem_ramp_k(fem, kT0, fem_ring_near(fem, side));
    if (ref.t.empty()) return row;
    const KHistory pk = pd_k(r, "K_I", k);
    const RmsWindow w{0, ref.t.back(), ref.t.back(), false};
    row.rms = rms_difference(pk, ref, w);
    std::tie(row.tau, row.rms_shifted) = best_shift(pk, ref, w);
    const auto t = col(r, "time");
    row.work_ratio = at(t, col(r, "energy/external_work"), kWorkTime) / fem_work(fem, kWorkTime);
    row.k_ratio = at(pk.t, pk.K, 1e-3) / at(ref.t, ref.K, 1e-3);
    return row;
}

std::string resolution(double dx) {
    return fmt::format("2D plane strain, dx = {:g} m, m = 3, fracture off", dx);
}

} // namespace

Case pressurized_k_convergence_study() {
    Case c;
    c.name = "pressurized_k_convergence";
    c.description = "Dynamic K_I(t) of the stationary pressurised crack (t0 = 1 ms) against deal.II, "
                    "dx = 0.1 – 0.025 m, with the crack's effective length separated";
    c.levels = {Level::Full};
    c.runs = [](Level) {
        std::vector<RunSpec> r{fem_run()};
        for (double dx : kDx)
            r.push_back(pd_run(dx, false));
        for (double dx : kShiftedDx)
            r.push_back(pd_run(dx, true));
        return r;
    };
    c.checks = [](const Runs& runs, Level) {
        std::vector<Check> out;
        const RunOutcome* fem = get(runs, kFemName);
        const double fine = kDx.back(), coarse = kDx[kDx.size() - 2];
        const RunOutcome* rf = get(runs, pd_run(fine, false).name);
        const RunOutcome* rc = get(runs, pd_run(coarse, false).name);
        if (!fem || !rf || !rc)
            return std::vector<Check>{missing(
                {"rms_finest", "K_I(t) RMS error at the finest dx", CheckKind::Computed},
                !fem ? kFemName : !rf ? pd_run(fine, false).name : pd_run(coarse, false).name)};
        // Contour 2r = 0.75 m at every dx (the last of the list): the quick campaign's contour.
        const std::size_t kf = contour_sides(*rf).size() - 1, kc = contour_sides(*rc).size() - 1;
        const Row f = measure(*rf, *fem, kf), g = measure(*rc, *fem, kc);
        const std::string src = "deal.II elastodynamic quarter model, stationary crack, t0 = 1 ms "
                                "ramp, finest mesh (" + kFemName + ")";
        Check rms = at_most({"rms_finest", "K_I(t) RMS error, dx = 0.025 m, 2r = 0.75 m",
                             CheckKind::Computed, rf->dir.filename().string()},
                            f.rms, kRmsTolerance, src,
                            "3 %: the static K_I/p tolerance of the same contour");
        rms.note = fmt::format("window 0 – 1.5 t_f; best time shift {:+.4f} ms (RMS {:.2f} % there)",
                               f.tau * 1e3, f.rms_shifted * 100);
        rms.resolution = resolution(fine);
        out.push_back(rms);
        Check order = at_least({"rms_order", "observed order of the K_I(t) RMS error in dx",
                                CheckKind::Consistency},
                               std::log(g.rms / f.rms) / std::log(coarse / fine), kMinOrder,
                               "the same runs at dx = 0.05 and 0.025 m",
                               "0.5: the PD error must fall with dx (the static error's bound)");
        order.note = fmt::format("RMS {:.2f} % (dx = {:g} m), {:.2f} % (dx = {:g} m)", g.rms * 100,
                                 coarse, f.rms * 100, fine);
        out.push_back(order);
        Check work = relative({"work_finest", "external work at 0.8 ms, PD / deal.II, dx = 0.025 m",
                               CheckKind::Computed, rf->dir.filename().string()},
                              f.work_ratio, {1.0, src}, kWorkTolerance,
                              "1 %: the face load and the body's response, without the J");
        work.resolution = resolution(fine);
        out.push_back(work);
        return out;
    };
    c.tables = [](const Runs& runs, Level) {
        StudyTable t{"pressurized_k_convergence",
                     "Stationary pressurised crack, t0 = 1 ms ramp: PD K_I(t) against deal.II",
                     "PD dynamic J-integral",
                     "dx, notch end, 2r",
                     {"RMS error (%)", "best time shift (ms)", "RMS at the shift (%)",
                      "shift / dx (ms/m)", "K_I(1 ms) PD / deal.II", "external work (0.8 ms) PD / deal.II"},
                     {},
                     "RMS error ≤ 3 % of deal.II's peak over 0 – 1.5 t_f"};
        const RunOutcome* fem = get(runs, kFemName);
        const auto add = [&](double dx, bool shifted) {
            const RunSpec spec = pd_run(dx, shifted);
            const RunOutcome* r = get(runs, spec.name);
            if (!r || !fem) {
                t.rows.push_back({fmt::format("{:g} m", dx), std::vector<double>(6, NAN), false,
                                  failure_note(runs, !fem ? kFemName : spec.name)});
                return;
            }
            const auto sides = contour_sides(*r);
            for (std::size_t k = 0; k < sides.size(); ++k) {
                const Row m = measure(*r, *fem, k);
                t.rows.push_back({fmt::format("{:g} m, end {}, 2r = {:g} m", dx,
                                              shifted ? "16.5 m − dx" : "16.5 m", sides[k]),
                                  {m.rms * 100, m.tau * 1e3, m.rms_shifted * 100, m.tau * 1e3 / dx,
                                   m.k_ratio, m.work_ratio},
                                  m.rms <= kRmsTolerance,
                                  ""});
            }
        };
        for (double dx : kDx)
            add(dx, false);
        for (double dx : kShiftedDx)
            add(dx, true);
        return std::vector<StudyTable>{t};
    };
    return c;
}

} // namespace perisif::verification
