// perisif_fem_pressurized_ramps: the elastodynamic deal.II reference of the pressurised centre
// crack under the ramp-hold loads of the loading-rate study (docs/scenes.md §3): K_I(t) of the
// stationary crack for each ramp time t0, and the LEFM time t_f at which K_I first reaches K_f.
//
//   perisif_fem_pressurized_ramps --scene verification/scenes/pressurized_crack.toml --out DIR
//
// The problem is linear and starts from rest, so one run per mesh under the unit-rate ramp
// p(t) = t gives every ramp-hold p(t) = P0 min(t/t0, 1) by superposition (lefm.hpp):
// K(t) = (P0/t0)[R(t) − R(t − t0)]. Quarter model on a tensor grid graded toward the tip
// (no hanging nodes), explicit central differences (elastodynamics.cpp), the levels of
// [fem.dynamic] and the finest again with Δt/2.
#include "fem_json.hpp"
#include "lefm.hpp"
#include "run_support.hpp"
#include "scene_adapter.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace perisif::fem {
namespace {

using nlohmann::json;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

/// One run's K(t) for one ramp time: per ring and ring mean.
struct RampCurve {
    std::vector<std::vector<double>> K; ///< [ring][sample]
    std::vector<double> mean;
    double t_f = nan;
};

RampCurve ramp_curve(const DynamicRunResult& r, double interval, double t0, double P0, double K_f) {
    RampCurve c;
    for (const auto& ring : r.K_I)
        c.K.push_back(lefm::ramp_hold_response(ring, interval, t0, P0));
    c.mean = ring_mean(c.K);
    if (K_f > 0) c.t_f = lefm::first_crossing(r.t, c.mean, K_f);
    return c;
}

/// The scene's part of the result: geometry, material, loads and the FE discretisation.
json setup_json(const PressurizedDynamicSetup& ps) {
    const DynamicProblem& p = ps.setup.problem;
    const DynamicOptions& o = ps.setup.options;
    const SlitRectangle& g = p.geometry;
    const PressurizedCrack& c = ps.crack;
    json j;
    j["case"] = "elastodynamic_crack";
    j["model"] = "pressurized_centre_crack_ramps";
    j["geometry"] = {{"crack_centre", {g.x0, g.y0}},
                     {"a", c.a},
                     {"b", c.b},
                     {"tip", {g.tip()[0], g.tip()[1]}},
                     {"quarter_size", {g.Lx, g.Ly}},
                     {"symmetry", "quarter model: u_x = 0 on x = x_c, u_y = 0 on the ligament; "
                                  "K_I from twice the upper half of each ring, K_II = 0"}};
    j["material"] = material_json(p.material);
    j["K_f"] = c.K_f;
    j["P0"] = c.pressure;
    j["ramp_times"] = ps.ramp_times;
    j["superposition"] = "K(t) = (P0/t0) [R(t) - R(t - t0)], R = K_I under the unit-rate ramp "
                         "p(t) = t (runs[].R_I, Pa m^0.5 per Pa/s)";
    j["fem"] = {
        {"degree", o.degree},
        {"h_tip", o.graded.h_tip},
        {"growth", o.graded.growth},
        {"h_max", o.graded.h_max},
        {"levels", o.levels},
        {"end_time", o.end_time},
        {"sample_interval", o.sample_interval},
        {"dt_safety", o.dt_safety},
        {"dt_halving", o.dt_halving},
        {"window_factor", ps.window_factor},
        {"ring_sides", p.rings.sides},
        {"ring_width", p.rings.ring_width},
        {"mesh", "tensor grid graded toward the tip, refined globally per level"},
        {"time_integration", "central differences (velocity Verlet), lumped Gauss-Lobatto mass"}};
    return j;
}

/// Every run's K_I(t) under every ramp: curves[run][ramp].
using RampCurves = std::vector<std::vector<RampCurve>>;

/// The convergence figures of the whole result: the largest changes over the ramps.
struct Worst {
    double rms = 0, at_times = 0, dt = 0;
};

/// One ramp: its window (up to window_factor × t_f of the finest mesh), t_f per run, K_I at the
/// report times, the ring spread and the finest mesh's change from the one before and from Δt/2.
json ramp_json(const PressurizedDynamicSetup& ps, const DynamicResult& result,
               const RampCurves& curves, std::size_t k, Worst& worst) {
    const DynamicOptions& o = ps.setup.options;
    const double dt_s = o.sample_interval, t0 = ps.ramp_times[k];
    const std::size_t n_mesh = o.levels.size(), finest = n_mesh - 1;
    const DynamicRunResult& ref = result.runs[finest];
    const RampCurve& fine = curves[finest][k];
    const double t_f = fine.t_f;
    const double t_w = std::isfinite(t_f) ? std::min(o.end_time, ps.window_factor * t_f) : o.end_time;
    json jr = {{"t0", t0},
               {"rate", ps.crack.pressure / t0},
               {"t_f", t_f},
               {"window_end", t_w},
               {"reaches_K_f", std::isfinite(t_f)}};
    json tf_runs = json::array();
    for (std::size_t i = 0; i < result.runs.size(); ++i)
        tf_runs.push_back({{"label", result.runs[i].label}, {"t_f", curves[i][k].t_f}});
    jr["t_f_by_run"] = tf_runs;
    // Report times: half t_f, t_f and the window's end (of the finest mesh).
    std::vector<double> times;
    if (std::isfinite(t_f)) times = {0.5 * t_f, t_f};
    times.push_back(t_w);
    jr["report_times"] = times;
    json at = json::object();
    for (std::size_t i = 0; i < result.runs.size(); ++i) {
        json v = json::array();
        for (const double t : times)
            v.push_back(lefm::at_time(result.runs[i].t, curves[i][k].mean, t));
        at[result.runs[i].label] = v;
    }
    jr["K_I_at"] = at;
    // Ring spread at the report times (finest).
    json spread = json::array();
    for (const double t : times)
        spread.push_back(ring_spread(fine.K, std::lround(t / dt_s)));
    jr["ring_spread"] = spread;
    const auto compare = [&](const RampCurve& other, const char* name) {
        double peak = 0;
        for (std::size_t s = 0; s < ref.t.size() && ref.t[s] <= t_w * (1 + 1e-12); ++s)
            peak = std::max(peak, std::abs(fine.mean[s]));
        const double rms = lefm::rms_change(ref.t, fine.mean, other.mean, t_w);
        json d = json::array();
        double largest = 0;
        for (const double t : times) {
            const double x =
                (lefm::at_time(ref.t, fine.mean, t) - lefm::at_time(ref.t, other.mean, t)) / peak;
            d.push_back(x);
            largest = std::max(largest, std::abs(x));
        }
        jr[std::string("rms_change_") + name] = rms;
        jr[std::string("change_at_report_times_") + name] = d;
        jr[std::string("t_f_change_") + name] = (t_f - other.t_f) / t_f;
        return std::pair{rms, largest};
    };
    if (n_mesh > 1) {
        const auto [rms, at_t] = compare(curves[finest - 1][k], "from_previous_mesh");
        worst.rms = std::max(worst.rms, rms);
        worst.at_times = std::max(worst.at_times, at_t);
    }
    if (o.dt_halving) {
        const auto [rms, at_t] = compare(curves.back()[k], "with_dt_half");
        worst.dt = std::max({worst.dt, rms, at_t});
    }
    return jr;
}

/// One run (mesh level, or the Δt/2 rerun): its mesh, time step, energies, the unit-rate
/// response and each ramp's K_I(t) up to that ramp's window end.
json run_json(const PressurizedDynamicSetup& ps, const DynamicRunResult& r,
              const std::vector<RampCurve>& curves, const std::vector<double>& window_end) {
    const double dt_s = ps.setup.options.sample_interval;
    const std::size_t n = r.t.size();
    json per_ramp = json::array();
    for (std::size_t k = 0; k < ps.ramp_times.size(); ++k) {
        // Up to the window's end only: the part the comparisons use.
        const std::size_t m = std::min<std::size_t>(n, std::lround(window_end[k] / dt_s) + 1);
        std::vector<double> t(r.t.begin(), r.t.begin() + m);
        json K = json::array();
        for (const auto& ring : curves[k].K)
            K.push_back(std::vector<double>(ring.begin(), ring.begin() + m));
        per_ramp.push_back({{"t0", ps.ramp_times[k]}, {"t_f", curves[k].t_f}, {"t", t}, {"K_I", K}});
    }
    json j = dynamic_run_json(r);
    j["level"] = r.level;
    j["h_min"] = r.h_min;
    j["h_max"] = r.h_max;
    j["R_I"] = r.K_I;
    // Energies under the unit-rate ramp (quarter model, J/m per (Pa/s)^2): for t <= t0 a
    // ramp-hold run's are (P0/t0)^2 times these.
    j["work"] = r.work;
    j["kinetic"] = r.kinetic;
    j["strain"] = r.strain;
    j["ramps"] = per_ramp;
    return j;
}

json ramps_json(const PressurizedDynamicSetup& ps, const DynamicResult& result) {
    const DynamicOptions& o = ps.setup.options;
    const double P0 = ps.crack.pressure, K_f = ps.crack.K_f, dt_s = o.sample_interval;
    json j = setup_json(ps);
    RampCurves curves;
    for (const auto& r : result.runs) {
        std::vector<RampCurve> per;
        for (const double t0 : ps.ramp_times)
            per.push_back(ramp_curve(r, dt_s, t0, P0, K_f));
        curves.push_back(std::move(per));
    }
    const std::size_t n_mesh = o.levels.size(), finest = n_mesh - 1;
    const DynamicRunResult& ref = result.runs[finest];

    json ramps = json::array();
    std::vector<double> window_end;
    Worst worst;
    for (std::size_t k = 0; k < ps.ramp_times.size(); ++k) {
        ramps.push_back(ramp_json(ps, result, curves, k, worst));
        window_end.push_back(ramps.back()["window_end"].get<double>());
    }
    j["ramps"] = ramps;
    json runs = json::array();
    for (std::size_t i = 0; i < result.runs.size(); ++i)
        runs.push_back(run_json(ps, result.runs[i], curves[i], window_end));
    j["runs"] = runs;

    json fin = {{"label", ref.label}, {"n_dofs", ref.n_dofs}, {"seconds", ref.seconds}};
    json tf = json::array();
    for (std::size_t k = 0; k < ps.ramp_times.size(); ++k)
        tf.push_back(curves[finest][k].t_f);
    fin["t_f"] = tf;
    if (n_mesh > 1) {
        fin["max_rms_change_from_previous_mesh"] = worst.rms;
        fin["max_change_at_report_times_from_previous_mesh"] = worst.at_times;
    }
    if (o.dt_halving) fin["max_change_with_dt_half"] = worst.dt;
    j["final"] = fin;
    j["wall_time_solve_s"] = result.seconds;

    std::printf("%10s %12s %12s\n", "t0 [ms]", "t_f [ms]", "rms change");
    for (std::size_t k = 0; k < ps.ramp_times.size(); ++k)
        std::printf("%10.4g %12.6g %12.3e\n", ps.ramp_times[k] * 1e3, curves[finest][k].t_f * 1e3,
                    ramps[k].value("rms_change_from_previous_mesh", nan));
    return j;
}

} // namespace
} // namespace perisif::fem

int main(int argc, char** argv) {
    using namespace perisif::fem;
    const Program program{
        "perisif_fem_pressurized_ramps",
        "deal.II elastodynamic reference of the pressurised centre crack: K_I(t) under each "
        "ramp-hold load and the LEFM time t_f at which it reaches K_f",
        [](const perisif::Scene& scene) -> PreparedRun {
            const PressurizedDynamicSetup ps = pressurized_dynamic_setup(scene);
            return solved_run(
                ps.setup.write_fields,
                [ps](const RunOutput& o) {
                    return solve_elastodynamic_crack(unit_rate_ramp(ps.setup.problem),
                                                     ps.setup.options, o);
                },
                [ps](const DynamicResult& r) { return ramps_json(ps, r); });
        }};
    return program_main(argc, argv, program);
}
