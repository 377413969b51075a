// perisif_fem_kalthoff: the deal.II elastodynamic reference of the Kalthoff–Winkler SIF study
// (cases.md §2): stationary crack, K_I(t) and K_II(t) by the dynamic interaction integral.
//
//   perisif_fem_kalthoff --scene verification/scenes/kalthoff_winkler.toml --out runs/fem_kw
//
// Runs the uniform meshes of [fem] cell_sizes (and the finest again with Δt/2) and writes
// result.json (K at the report times per run: the convergence table, and every run's K(t)),
// history.h5 (K(t), J(t) and the energies of every run) and the finest run's field frames.
#include "run_support.hpp"
#include "scene_adapter.hpp"

#include <cmath>
#include <cstdio>

namespace perisif::fem {
namespace {

using nlohmann::json;

/// Ring-mean of [ring][sample] at sample i.
double ring_mean(const std::vector<std::vector<double>>& k, std::size_t i) {
    double s = 0;
    for (const auto& ring : k)
        s += ring[i];
    return s / k.size();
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
    j["material"] = {{"E", m.E},
                     {"nu", m.nu},
                     {"rho", m.rho},
                     {"plane", m.plane_stress ? "stress" : "strain"},
                     {"E_prime", m.E_prime()},
                     {"c_d", c_d},
                     {"c_s", std::sqrt(m.mu() / m.rho)}};
    // The incident P front reaches the tip after travelling the notch length (cases.md §2).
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
        const double energy_error =
            r.work[n - 1] != 0
                ? (r.kinetic[n - 1] + r.strain[n - 1] - r.work[n - 1]) / r.work[n - 1]
                : 0;
        json K_I_rings = r.K_I, K_II_rings = r.K_II;
        runs.push_back({{"label", r.label},
                        {"h", r.h},
                        {"dt", r.dt},
                        {"dt_stable", r.dt_stable},
                        {"n_cells", r.n_cells},
                        {"n_dofs", r.n_dofs},
                        {"n_steps", r.n_steps},
                        {"seconds", r.seconds},
                        {"energy_balance_error", energy_error},
                        {"t", r.t},
                        {"K_I", K_I_rings},
                        {"K_II", K_II_rings}});
        // Ring spread at the report times: (max − min)/|mean| of K_II.
        json spread = json::array();
        for (const double tr : result.report_times) {
            const std::size_t i = std::min<std::size_t>(std::lround(tr / o.sample_interval), n - 1);
            double lo = r.K_II[0][i], hi = lo;
            for (const auto& ring : r.K_II)
                lo = std::min(lo, ring[i]), hi = std::max(hi, ring[i]);
            spread.push_back((hi - lo) / std::abs(ring_mean(r.K_II, i)));
        }
        table.push_back({{"label", r.label},
                         {"h", r.h},
                         {"dt", r.dt},
                         {"n_dofs", r.n_dofs},
                         {"K_I", r.K_I_at},
                         {"K_II", r.K_II_at},
                         {"K_II_ring_spread", spread},
                         {"seconds", r.seconds}});
    }
    j["runs"] = runs;
    j["convergence"] = table;
    // The reference: the finest mesh at the chosen Δt; the Δt/2 rerun measures the time error.
    const std::size_t finest = o.cell_sizes.size() - 1;
    const DynamicRunResult& ref = result.runs[finest];
    json fin = {
        {"label", ref.label}, {"K_I", ref.K_I_at}, {"K_II", ref.K_II_at}, {"seconds", ref.seconds}};
    if (finest > 0) {
        json d = json::array();
        for (std::size_t k = 0; k < ref.K_II_at.size(); ++k)
            d.push_back((ref.K_II_at[k] - result.runs[finest - 1].K_II_at[k]) /
                        std::abs(ref.K_II_at[k]));
        fin["K_II_change_from_previous_mesh"] = d;
    }
    if (o.dt_halving) {
        json d = json::array();
        const DynamicRunResult& half = result.runs.back();
        for (std::size_t k = 0; k < ref.K_II_at.size(); ++k)
            d.push_back((half.K_II_at[k] - ref.K_II_at[k]) / std::abs(ref.K_II_at[k]));
        fin["K_II_change_with_dt_half"] = d;
    }
    j["final"] = fin;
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
            return [setup](const RunOutput& out) {
                RunOutput o = out;
                o.write_fields = o.write_fields && setup.write_fields;
                const DynamicResult r = solve_elastodynamic_crack(setup.problem, setup.options, o);
                if (!o.dir.empty()) write_history(o.dir / "history.h5", r);
                return kalthoff_json(setup, r);
            };
        }};
    return program_main(argc, argv, program);
}
