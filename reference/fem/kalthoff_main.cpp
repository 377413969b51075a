// perisif_fem_kalthoff: the deal.II elastodynamic reference of the Kalthoff–Winkler scenes
// (docs/scenes.md §2): stationary crack, K_I(t) and K_II(t) by the dynamic interaction integral,
// under the scene's load (the 200 MPa traction of the SIF study, or the 16.5 m/s impact velocity of
// the crack-path scene); with a toughness in the scene's material, the LEFM initiation time and
// kink angle by the maximum-hoop-stress criterion (docs/theory.md §9, lefm.hpp).
//
//   perisif_fem_kalthoff --scene verification/scenes/kalthoff_winkler.toml --out runs/fem_kw
//   perisif_fem_kalthoff --scene verification/scenes/kalthoff_winkler_impact.toml --out DIR
//
// Runs the uniform meshes of [fem] cell_sizes (and the finest again with Δt/2) and writes
// result.json (K at the report times per run: the convergence table, and every run's K(t)),
// history.h5 (K(t), J(t) and the energies of every run) and the finest run's field frames.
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

constexpr double deg = 180 / 3.14159265358979323846;

/// The maximum-hoop-stress initiation of one run: the first time K_eq(t) of the ring-mean K
/// reaches K_f, and the kink angle there. `contact`: K_I clipped at 0 (faces in contact carry
/// the compression; the FE model has no contact, so this is the alternative reading).
struct Initiation {
    std::vector<double> K_eq;
    double t = std::numeric_limits<double>::quiet_NaN();
    double theta = std::numeric_limits<double>::quiet_NaN(), K_I = 0, K_II = 0;
};

Initiation initiation(const DynamicRunResult& r, double K_f, bool contact) {
    Initiation out;
    const std::vector<double> kI = ring_mean(r.K_I), kII = ring_mean(r.K_II);
    for (std::size_t i = 0; i < r.t.size(); ++i)
        out.K_eq.push_back(
            lefm::max_hoop_stress(contact ? std::max(kI[i], 0.0) : kI[i], kII[i]).K_eq);
    out.t = lefm::first_crossing(r.t, out.K_eq, K_f);
    if (std::isfinite(out.t)) {
        out.K_I = lefm::at_time(r.t, kI, out.t);
        out.K_II = lefm::at_time(r.t, kII, out.t);
        out.theta =
            lefm::max_hoop_stress(contact ? std::max(out.K_I, 0.0) : out.K_I, out.K_II).theta;
    }
    return out;
}

json initiation_json(const DynamicSetup& setup, const DynamicResult& result, bool contact) {
    const DynamicOptions& o = setup.options;
    const std::size_t finest = o.cell_sizes.size() - 1;
    std::vector<Initiation> in;
    for (const auto& r : result.runs)
        in.push_back(initiation(r, setup.K_f, contact));
    json runs = json::array();
    for (std::size_t i = 0; i < in.size(); ++i)
        runs.push_back({{"label", result.runs[i].label},
                        {"t_init", in[i].t},
                        {"theta_deg", in[i].theta * deg},
                        {"K_I", in[i].K_I},
                        {"K_II", in[i].K_II}});
    double max_K_eq = 0;
    for (const double k : in[finest].K_eq)
        max_K_eq = std::max(max_K_eq, k);
    json j = {
        {"runs", runs},           {"reached", std::isfinite(in[finest].t)}, {"max_K_eq", max_K_eq},
        {"t_init", in[finest].t}, {"theta_deg", in[finest].theta * deg},    {"K_I", in[finest].K_I},
        {"K_II", in[finest].K_II}};
    if (finest > 0) {
        j["t_init_change_from_previous_mesh"] = (in[finest].t - in[finest - 1].t) / in[finest].t;
        j["theta_change_from_previous_mesh_deg"] = (in[finest].theta - in[finest - 1].theta) * deg;
    }
    if (o.dt_halving) {
        j["t_init_change_with_dt_half"] = (in.back().t - in[finest].t) / in[finest].t;
        j["theta_change_with_dt_half_deg"] = (in.back().theta - in[finest].theta) * deg;
    }
    return j;
}

json kalthoff_json(const DynamicSetup& setup, const DynamicResult& result) {
    const DynamicProblem& p = setup.problem;
    const SlitRectangle& g = p.geometry;
    const ElasticMaterial& m = p.material;
    json j;
    j["case"] = "elastodynamic_crack";
    j["geometry"] = {{"origin", {g.x0, g.y0}},
                     {"size", {g.Lx, g.Ly}},
                     {"crack_y", g.crack_y},
                     {"a", g.crack_length}};
    const double c_d = m.c_d();
    j["material"] = material_json(m);
    // The incident P front reaches the tip after travelling the notch length (docs/scenes.md §2).
    j["p_wave_arrival_at_tip"] = g.crack_length / c_d;
    const DynamicOptions& o = setup.options;
    j["fem"] = {
        {"degree", o.degree},
        {"cell_sizes", o.cell_sizes},
        {"end_time", o.end_time},
        {"sample_interval", o.sample_interval},
        {"dt_safety", o.dt_safety},
        {"dt_halving", o.dt_halving},
        {"ring_sides", p.rings.sides},
        {"ring_width", p.rings.ring_width},
        {"time_integration", "central differences (velocity Verlet), lumped Gauss-Lobatto mass"}};
    j["report_times"] = result.report_times;
    json runs = json::array(), table = json::array();
    for (const auto& r : result.runs) {
        const std::size_t n = r.t.size();
        runs.push_back(dynamic_run_json(r));
        runs.back()["K_I"] = r.K_I;
        runs.back()["K_II"] = r.K_II;
        if (setup.K_f > 0) runs.back()["K_eq"] = initiation(r, setup.K_f, false).K_eq;
        // Ring spread at the report times: (max − min)/|mean|.
        json spread_I = json::array(), spread_II = json::array();
        for (const double tr : result.report_times) {
            const std::size_t i = std::min<std::size_t>(std::lround(tr / o.sample_interval), n - 1);
            spread_I.push_back(ring_spread(r.K_I, i));
            spread_II.push_back(ring_spread(r.K_II, i));
        }
        table.push_back({{"label", r.label},
                         {"h", r.h},
                         {"dt", r.dt},
                         {"n_cells", r.n_cells},
                         {"n_dofs", r.n_dofs},
                         {"n_steps", r.n_steps},
                         {"K_I", r.K_I_at},
                         {"K_II", r.K_II_at},
                         {"K_I_ring_spread", spread_I},
                         {"K_II_ring_spread", spread_II},
                         {"seconds", r.seconds}});
    }
    j["runs"] = runs;
    j["convergence"] = table;
    // The reference: the finest mesh at the chosen Δt; the Δt/2 rerun measures the time error.
    const std::size_t finest = o.cell_sizes.size() - 1;
    const DynamicRunResult& ref = result.runs[finest];
    json fin = {
        {"label", ref.label}, {"K_I", ref.K_I_at}, {"K_II", ref.K_II_at}, {"seconds", ref.seconds}};
    // The comparison window of the RMS changes: up to the LEFM initiation of the finest mesh (the
    // part of K(t) a stationary-crack reference is for), else the whole run.
    double window = o.end_time;
    if (setup.K_f > 0) {
        const double t_init = initiation(ref, setup.K_f, false).t;
        if (std::isfinite(t_init)) window = t_init;
    }
    fin["rms_window_end"] = window;
    // Changes of the finer run (`finer`) against the coarser (`coarser`), relative to the
    // reference run: at the report times, and RMS over the window relative to the peak.
    const auto changes = [&](const DynamicRunResult& finer, const DynamicRunResult& coarser,
                             const std::string& name) {
        json dI = json::array(), dII = json::array();
        for (std::size_t k = 0; k < ref.K_II_at.size(); ++k) {
            dI.push_back((finer.K_I_at[k] - coarser.K_I_at[k]) / std::abs(ref.K_I_at[k]));
            dII.push_back((finer.K_II_at[k] - coarser.K_II_at[k]) / std::abs(ref.K_II_at[k]));
        }
        fin["K_I_change_" + name] = dI;
        fin["K_II_change_" + name] = dII;
        fin["K_I_rms_change_" + name] =
            lefm::rms_change(ref.t, ring_mean(finer.K_I), ring_mean(coarser.K_I), window);
        fin["K_II_rms_change_" + name] =
            lefm::rms_change(ref.t, ring_mean(finer.K_II), ring_mean(coarser.K_II), window);
    };
    if (finest > 0) changes(ref, result.runs[finest - 1], "from_previous_mesh");
    if (o.dt_halving) changes(result.runs.back(), ref, "with_dt_half");
    j["final"] = fin;
    if (setup.K_f > 0) {
        json init = initiation_json(setup, result, false);
        init["criterion"] = "maximum hoop stress (Erdogan & Sih 1963): K_eq(t) = max over theta "
                            "of cos(theta/2) [K_I cos^2(theta/2) - 1.5 K_II sin theta] reaches K_f";
        init["K_f"] = setup.K_f;
        init["G_c"] = setup.G_c;
        init["E_prime"] = m.E_prime();
        init["K"] = "ring mean of the interaction-integral K_I, K_II";
        init["angle"] = "theta from the notch's direction (+x, toward the tip), positive "
                        "counterclockwise (toward +y); the notch runs along +x, so it is also the "
                        "angle from +x";
        init["K_I_negative"] =
            "K_I < 0 (faces pressed together, no contact in the model) enters the criterion as "
            "computed; initiation_with_contact clips it at 0";
        j["initiation"] = init;
        json clipped = initiation_json(setup, result, true);
        clipped["criterion"] = "as initiation, with K_I replaced by max(K_I, 0)";
        j["initiation_with_contact"] = clipped;
        if (init["reached"].get<bool>())
            std::printf("LEFM initiation (maximum hoop stress, K_f = %.4e Pa m^0.5): t = %.4g us, "
                        "kink %.2f deg (K_I clipped at 0: %.4g us, %.2f deg)\n",
                        setup.K_f, init["t_init"].get<double>() * 1e6,
                        init["theta_deg"].get<double>(), clipped["t_init"].get<double>() * 1e6,
                        clipped["theta_deg"].get<double>());
        else
            std::printf("LEFM initiation: K_eq stays below K_f = %.4e Pa m^0.5 up to %.4g us "
                        "(largest K_eq %.4e)\n",
                        setup.K_f, o.end_time * 1e6, init["max_K_eq"].get<double>());
    }
    j["wall_time_solve_s"] = result.seconds;
    for (std::size_t k = 0; k < result.report_times.size(); ++k)
        std::printf("t = %.3g µs: K_I = %.5e, K_II = %.5e Pa m^0.5 (%s)\n",
                    result.report_times[k] * 1e6, ref.K_I_at[k], ref.K_II_at[k], ref.label.c_str());
    return j;
}

} // namespace
} // namespace perisif::fem

int main(int argc, char** argv) {
    using namespace perisif::fem;
    const Program program{
        "perisif_fem_kalthoff",
        "deal.II elastodynamic reference, stationary crack: K_I(t), K_II(t) by the dynamic "
        "interaction integral over mesh levels and a Δt/2 run",
        [](const perisif::Scene& scene) -> PreparedRun {
            const DynamicSetup setup = dynamic_setup(scene);
            return solved_run(
                setup.write_fields,
                [setup](const RunOutput& o) {
                    return solve_elastodynamic_crack(setup.problem, setup.options, o);
                },
                [setup](const DynamicResult& r) { return kalthoff_json(setup, r); });
        }};
    return program_main(argc, argv, program);
}
