// perisif_fem_pressurized: the static deal.II reference of the pressurised centre crack
// (docs/scenes.md §3): K_I/p of the scene's own finite box with its partly loaded faces.
//
//   perisif_fem_pressurized --scene verification/scenes/pressurized_crack.toml --out runs/fem_pc
//
// Quarter model (x >= the crack centre, above the crack plane; scene_adapter.hpp), Q2 on a tensor
// grid graded toward the tip plus geometric tip cycles, one solve per level of [fem.static]
// levels at the scene's pressure. Writes result.json (K_I/p per level and ring, the convergence
// table, the infinite-plate formula beside it), history.h5 and the finest level's fields.
#include "fem_json.hpp"
#include "run_support.hpp"
#include "scene_adapter.hpp"

#include <cmath>
#include <cstdio>

namespace perisif::fem {
namespace {

using nlohmann::json;

json pressurized_static_json(const PressurizedStaticSetup& ps, const StaticResult& result) {
    const StaticSetup& setup = ps.setup;
    const StaticProblem& p = setup.problem;
    const SlitRectangle& g = p.geometry;
    const PressurizedCrack& c = ps.crack;
    const double P = c.pressure;
    json j;
    j["case"] = "static_crack";
    j["model"] = "pressurized_centre_crack";
    j["geometry"] = {
        {"crack_centre", {g.x0, g.y0}},
        {"a", c.a},
        {"b", c.b},
        {"tip", {g.tip()[0], g.tip()[1]}},
        {"quarter_origin", {g.x0, g.y0}},
        {"quarter_size", {g.Lx, g.Ly}},
        {"symmetry",
         "quarter model x >= x_c, y >= y_c: u_x = 0 on x = x_c, u_y = 0 on the ligament; K_I "
         "from twice the upper half of each ring, K_II = 0 by symmetry"}};
    j["material"] = material_json(p.material);
    j["pressure"] = P;
    j["load"] = "pressure on both crack faces over |x - x_c| <= b (the quarter: the upper face, "
                "x_c <= x <= x_c + b), at the scene's load value";
    const StaticOptions& o = setup.options;
    j["fem"] = {
        {"degree", o.degree},
        {"h_tip", o.coarse.h_tip},
        {"growth", o.coarse.growth},
        {"h_max", o.coarse.h_max},
        {"levels", o.levels},
        {"tip_refinements", o.tip_refinements},
        {"tip_radius", o.tip_radius},
        {"ring_sides", p.rings.sides},
        {"ring_width", p.rings.ring_width},
        {"linear_solver", o.linear_solver == StaticOptions::LinearSolver::CG ? "cg" : "direct"}};
    json levels = json::array();
    for (const auto& l : result.levels) {
        json rings = json::array();
        for (const auto& r : l.rings) {
            json rj = ring_json(r);
            rj["K_I_over_p"] = r.K_I / P;
            rings.push_back(rj);
        }
        levels.push_back({{"level", l.level},
                          {"n_cells", l.n_cells},
                          {"n_dofs", l.n_dofs},
                          {"h_min", l.h_min},
                          {"h_max", l.h_max},
                          {"K_I", l.K_I},
                          {"K_I_over_p", l.K_I / P},
                          {"ring_spread", l.ring_spread},
                          {"support_force_over_load", l.reaction},
                          {"seconds", l.seconds},
                          {"rings", rings}});
    }
    j["levels"] = levels;
    const StaticLevelResult& fin = result.levels.back();
    const double inf_plate = c.infinite_plate_K_over_p();
    json final_ = {{"level", fin.level},
                   {"n_dofs", fin.n_dofs},
                   {"K_I", fin.K_I},
                   {"K_I_over_p", fin.K_I / P},
                   {"ring_spread", fin.ring_spread},
                   {"finite_box_over_infinite_plate", fin.K_I / P / inf_plate},
                   {"seconds", fin.seconds}};
    if (result.levels.size() > 1) {
        const double prev = result.levels[result.levels.size() - 2].K_I;
        final_["K_I_change_from_previous_level"] = (fin.K_I - prev) / prev;
    }
    double kj = 0;
    for (const auto& r : fin.rings)
        kj += r.K_from_J / fin.rings.size();
    final_["K_from_J_over_K_I"] = kj / fin.K_I;
    if (c.K_f > 0) {
        final_["K_f"] = c.K_f;
        final_["static_critical_pressure"] = c.K_f / (fin.K_I / P);
    }
    j["final"] = final_;
    j["analytical"] = {{"infinite_plate_K_over_p", inf_plate},
                       {"formula",
                        "K_I = 2 p sqrt(a/pi) arcsin(b/a): the same crack and load in an infinite "
                        "plate (Tada, Paris & Irwin); for information, the scene's box is finite"}};
    j["wall_time_solve_s"] = result.seconds;
    std::printf("K_I/p = %.7f m^0.5 (level %u, %u dofs, ring spread %.2e); infinite plate %.7f "
                "(box/infinite = %.5f)\n",
                fin.K_I / P, fin.level, fin.n_dofs, fin.ring_spread, inf_plate,
                fin.K_I / P / inf_plate);
    return j;
}

} // namespace
} // namespace perisif::fem

int main(int argc, char** argv) {
    using namespace perisif::fem;
    const Program program{
        "perisif_fem_pressurized",
        "deal.II static reference of the pressurised centre crack: K_I/p of the scene's box over "
        "mesh levels (quarter model)",
        [](const perisif::Scene& scene) -> PreparedRun {
            const PressurizedStaticSetup ps = pressurized_static_setup(scene);
            return solved_run(
                ps.setup.write_fields,
                [ps](const RunOutput& o) {
                    return solve_static_crack(ps.setup.problem, ps.setup.options, o);
                },
                [ps](const StaticResult& r) { return pressurized_static_json(ps, r); });
        }};
    return program_main(argc, argv, program);
}
