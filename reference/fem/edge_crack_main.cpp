// perisif_fem_edge_crack: the deal.II reference of the quasi-static edge crack (docs/scenes.md §1).
//
//   perisif_fem_edge_crack --scene verification/scenes/edge_crack.toml --out runs/fem_edge_crack
//
// Solves the scene's plate at every mesh level of [fem] levels and writes result.json (K_I, F
// and the ring values per level: the convergence table), history.h5 (the same table) and the
// finest level's fields (fields/level_<n>.vtu). See README.md for the discussion of results.
#include "fem_json.hpp"
#include "run_support.hpp"
#include "scene_adapter.hpp"

#include "mechanics/geometry_factors.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

namespace perisif::fem {
namespace {

using nlohmann::json;

json edge_crack_json(const StaticSetup& setup, const StaticResult& result) {
    const StaticProblem& p = setup.problem;
    const SlitRectangle& g = p.geometry;
    const double alpha = g.crack_length / g.Lx;
    json j;
    j["case"] = "static_crack";
    j["geometry"] = {{"origin", {g.x0, g.y0}}, {"size", {g.Lx, g.Ly}}, {"crack_y", g.crack_y},
                     {"a", g.crack_length},    {"a_over_W", alpha},    {"H_over_W", g.Ly / g.Lx}};
    j["material"] = {{"E", p.material.E},
                     {"nu", p.material.nu},
                     {"rho", p.material.rho},
                     {"plane", p.material.plane_stress ? "stress" : "strain"},
                     {"E_prime", p.material.E_prime()}};
    j["sigma"] = p.sigma_nominal;
    const StaticOptions& o = setup.options;
    j["fem"] = {
        {"degree", o.degree},
        {"coarse_cell", o.coarse.h},
        {"levels", o.levels},
        {"tip_refinements", o.tip_refinements},
        {"tip_radius", o.tip_radius},
        {"ring_sides", p.rings.sides},
        {"ring_width", p.rings.ring_width},
        {"linear_solver", o.linear_solver == StaticOptions::LinearSolver::CG ? "cg" : "direct"},
        {"supports", p.dirichlet.empty() ? "minimal gauge: u at (x0+Lx, crack_y), u_y at the tip"
                                         : "scene Dirichlet loads"}};
    json levels = json::array();
    for (const auto& l : result.levels) {
        json rings = json::array();
        for (const auto& r : l.rings)
            rings.push_back(ring_json(r));
        levels.push_back({{"level", l.level},
                          {"n_cells", l.n_cells},
                          {"n_dofs", l.n_dofs},
                          {"h_min", l.h_min},
                          {"h_max", l.h_max},
                          {"K_I", l.K_I},
                          {"K_II", l.K_II},
                          {"F", l.F},
                          {"ring_spread", l.ring_spread},
                          {"reaction", l.reaction},
                          {"seconds", l.seconds},
                          {"rings", rings}});
    }
    j["levels"] = levels;
    const StaticLevelResult& fin = result.levels.back();
    json final_ = {{"level", fin.level},
                   {"n_dofs", fin.n_dofs},
                   {"F", fin.F},
                   {"K_I", fin.K_I},
                   {"K_I_over_sigma", fin.K_I / p.sigma_nominal},
                   {"K_II", fin.K_II},
                   {"ring_spread", fin.ring_spread},
                   {"seconds", fin.seconds}};
    if (result.levels.size() > 1) {
        const double prev = result.levels[result.levels.size() - 2].F;
        final_["F_change_from_previous_level"] = (fin.F - prev) / prev;
    }
    double kj = 0;
    for (const auto& r : fin.rings)
        kj += r.K_from_J / fin.rings.size();
    final_["K_from_J_over_K_I"] = kj / fin.K_I;
    j["final"] = final_;
    // Approximations for other geometries, reported beside the FE result as the paper plotted
    // them (docs/scenes.md §1): the reference for this scene is the FE solution itself.
    j["analytical"] = {
        {"tada_long_strip_F", mechanics::tada_edge_factor(alpha)},
        {"brown_srawley_F", mechanics::brown_srawley_edge_factor(alpha)},
        {"half_plane_F", 1.12},
        {"paper_eq16_F", mechanics::tangent_factor(alpha)},
        {"note", "F = K_I/(sigma sqrt(pi a)); long-strip and half-plane formulas, not this plate"}};
    j["wall_time_solve_s"] = result.seconds;
    std::printf("F = %.6f, K_I = %.6e Pa m^0.5 at sigma = %.6e Pa (level %u, %u dofs, ring spread "
                "%.2e); Tada long strip F(%.3g) = %.4f\n",
                fin.F, fin.K_I, p.sigma_nominal, fin.level, fin.n_dofs, fin.ring_spread, alpha,
                mechanics::tada_edge_factor(alpha));
    return j;
}

} // namespace
} // namespace perisif::fem

int main(int argc, char** argv) {
    using namespace perisif::fem;
    const Program program{
        "perisif_fem_edge_crack",
        "deal.II reference of the static edge crack: K_I, F = K_I/(σ√(πa)) and J over mesh levels",
        [](const perisif::Scene& scene) -> PreparedRun {
            const StaticSetup setup = static_setup(scene);
            return solved_run(
                setup.write_fields,
                [setup](const RunOutput& o) {
                    return solve_static_crack(setup.problem, setup.options, o);
                },
                [setup](const StaticResult& r) { return edge_crack_json(setup, r); });
        }};
    return program_main(argc, argv, program);
}
