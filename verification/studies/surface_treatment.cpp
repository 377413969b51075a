// The surface treatments on the plate under tension and on the edge crack (docs/solver.md,
// "Free surfaces").
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "verification/studies/studies.hpp"
#include "verification/studies/study_support.hpp"

#include "verification/cases/plate_tension.hpp"

namespace perisif::verification {

namespace {
/// The surface treatments compared (docs/solver.md, "Free surfaces"): a tag for the run names,
/// the row label and the material keys.
struct SurfaceConfig {
    std::string tag, label;
    std::vector<Override> material;
};
std::vector<SurfaceConfig> surface_configs() {
    // Every row names its surface correction: the edge-crack scene itself sets "volume".
    const Override none{"material.surface_correction", "none"};
    std::vector<Override> accurate = surface_accurate_material();
    accurate.push_back(none);
    return {{"lps", "LPS, no correction (the default)", {none}},
            {"lps_bond_count", "LPS, bond_count correction",
             {{"material.surface_correction", "bond_count"}}},
            {"lps_volume", "LPS, volume correction (the edge-crack scene's)",
             {{"material.surface_correction", "volume"}}},
            {"pa", "position-aware θ", {{"material.dilatation", "position_aware"}, none}},
            {"pa_iso",
             "position-aware θ, isotropic β",
             {{"material.dilatation", "position_aware"},
              {"material.partial_volume", "isotropic"},
              none}},
            {"pa_dev_iso", "position-aware θ and deviatoric, isotropic β", accurate}};
}
std::string plate_run(const SurfaceConfig& c) {
    return "sf_plate_" + c.tag;
}
std::string surface_edge_run(const SurfaceConfig& c) {
    return pd_name("sf_edge_" + c.tag, 1e-3, 3);
}
} // namespace

Case stability_surface() {
    Case c;
    c.name = "stability_surface";
    c.description = "Where LPS's free surfaces fail: the plate under tension and the edge crack per "
                    "surface treatment";
    c.levels = kStabilityLevels;
    c.runs = [](Level) {
        std::vector<RunSpec> r{edge_crack_fem_run(Level::Stability)};
        for (const SurfaceConfig& sc : surface_configs()) {
            RunSpec plate{plate_run(sc), RunSpec::Method::Computed, "plate_tension.toml", {}, 1e-3,
                          3};
            plate.compute = [material = sc.material] {
                const PlateTension p = solve_plate_tension(plate_tension_scene(material));
                return nlohmann::json{{"scene", "plate_tension"},
                                      {"converged", p.converged},
                                      {"fire_iterations", p.fire_iterations},
                                      {"fire_residual", p.fire_residual},
                                      {"exx_error", p.exx},
                                      {"eyy_error", p.eyy},
                                      {"u_error", p.u_error},
                                      {"solve_s", p.seconds}};
            };
            r.push_back(plate);
            RunSpec edge = edge_elastic("sf_edge_" + sc.tag, 1e-3, 3, {0.02, 0.04, 0.06});
            edge.overrides.insert(edge.overrides.end(), sc.material.begin(), sc.material.end());
            r.push_back(edge);
        }
        return r;
    };
    c.checks = [](const Runs& runs, Level) {
        const SurfaceConfig accurate = surface_configs().back();
        const What what{"plate_gauge_error",
                        "plate under tension 120 × 90, surface-accurate model: max gauge error (ε_xx, "
                        "ε_yy, u)",
                        CheckKind::Computed, plate_run(accurate)};
        const RunOutcome* p = get(runs, plate_run(accurate));
        if (!p) return std::vector<Check>{missing(what, plate_run(accurate))};
        double worst = 0;
        for (const char* k : {"exx_error", "eyy_error", "u_error"}) {
            const double e = std::abs(json_number(p->result, k));
            worst = std::isfinite(e) ? std::max(worst, e) : INFINITY;
        }
        if (!p->result.value("converged", false)) worst = INFINITY;
        Check ch = at_most(what, worst, 0.005, "classical plane strain under uniaxial stress (linear u)",
                           "the solver's stated accuracy for FIRE away from the surfaces; measured "
                           "0.36 % (ε_yy)");
        ch.resolution = "2D, 120 × 90 particles, m = 3";
        return std::vector<Check>{ch};
    };
    c.tables = [](const Runs& runs, Level) {
        StudyTable t{"surface_treatment",
                     "Free surfaces: the plate under tension (120 × 90, FIRE) and the edge crack "
                     "(dx = 1 mm, one elastic step) per surface treatment, m = 3",
                     "PD free surfaces",
                     "surface treatment",
                     {"plate ε_xx error (%)", "plate ε_yy error (%)", "plate u error (%)",
                      "plate solve (s)", "edge K_I/σ max error (%)", "edge run (s)"},
                     {},
                     "plate gauge within 0.5 % of classical and edge-crack K_I/σ within "
                     "2 % of deal.II"};
        const RunOutcome* fem = get(runs, kEdgeCrackFem);
        const double ref = fem ? fem->result["final"]["K_I_over_sigma"].get<double>() : NAN;
        for (const SurfaceConfig& sc : surface_configs()) {
            StudyTable::Row row{sc.label, {}, false, ""};
            const RunOutcome* p = get(runs, plate_run(sc));
            double plate_worst = INFINITY;
            if (p) {
                const auto& j = p->result;
                row.values = {100 * json_number(j, "exx_error"), 100 * json_number(j, "eyy_error"),
                              100 * json_number(j, "u_error"), json_number(j, "solve_s")};
                plate_worst = 0;
                for (const char* k : {"exx_error", "eyy_error", "u_error"}) {
                    const double e = std::abs(json_number(j, k));
                    plate_worst = std::isfinite(e) ? std::max(plate_worst, e) : INFINITY;
                }
                if (!j.value("converged", false)) {
                    plate_worst = INFINITY;
                    row.note += "FIRE did not converge; ";
                }
            } else {
                row.values = {NAN, NAN, NAN, NAN};
                row.note += "plate: " + failure_note(runs, plate_run(sc)) + "; ";
            }
            double edge_err = NAN;
            const RunOutcome* e = get(runs, surface_edge_run(sc));
            if (e && std::isfinite(ref)) {
                edge_err = 0;
                for (std::size_t k = 0; k < contour_sides(*e).size(); ++k)
                    edge_err = std::max(edge_err, std::abs(k_over_sigma(*e, k, load_value(e->scene(), Load::Kind::Traction)) / ref - 1));
                row.values.insert(row.values.end(), {100 * edge_err, e->result.value("wall_time_s", NAN)});
            } else {
                row.values.insert(row.values.end(), {NAN, NAN});
                row.note += "edge: " + failure_note(runs, surface_edge_run(sc));
            }
            row.works = plate_worst < 0.005 && edge_err < 0.02;
            t.rows.push_back(row);
        }
        return std::vector<StudyTable>{t};
    };
    // The surface treatment as a variant on the edge crack's K_I/σ chart (dx = 1 mm, m = 3),
    // on the case's own contour (2r = 40 mm).
    c.cost_points = [](const Runs& runs, Level) {
        std::vector<CostPoint> out;
        for (const SurfaceConfig& sc : surface_configs())
            for (CostPoint& p : edge_k_points(runs, surface_edge_run(sc),
                                              "PD 2D plane strain, " + sc.label + ", m = 3"))
                if (p.options["contour 2r"] == "40 mm") out.push_back(std::move(p));
        return out;
    };
    return c;
}

} // namespace perisif::verification
