// Contour size 2r/δ = 1 … 12 (m = 3; the edge crack also at m = 2, 4, 6 for the (2r/δ, m) map).
//   Williams field: the exact mode I, mode II and mixed (K_II/K_I = 0.5) fields imposed on a
//   120 × 120 lattice (dx = 1 mm, steel), error max(|ΔK_I|, |ΔK_II|)/|K|;
//   edge crack: K/σ (dx = 1 mm) against deal.II. Works: within 2 %.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "verification/studies/studies.hpp"
#include "verification/studies/study_support.hpp"

#include "analytical/analytical.hpp"
#include "jintegral/jintegral.hpp"
#include "lps/kernel.hpp"

namespace perisif::verification {

namespace {
const std::vector<double> kContourRatios = {1, 2, 3, 4, 5, 6, 8, 10, 12};
/// The edge crack's contour sweep at dx = 1 mm: m = 3 is the table's; the others chart the
/// (2r/δ, m) map.
constexpr double kContourEdgeDx = 1e-3;
const std::vector<double> kContourEdgeM = {2, 3, 4, 6};
std::vector<double> contour_sides_for(double m) {
    std::vector<double> sides;
    for (double q : kContourRatios)
        sides.push_back(q * m * kContourEdgeDx);
    return sides;
}

/// The Williams-field evaluations, one row per 2r/δ and three mode mixes per row.
nlohmann::json williams_contour_sweep() {
    namespace pa = analytical;
    const std::string toml = R"([scene]
name = "williams_contour_sweep"
[discretization]
dimension = 2
dx = 1e-3
m = 3
[geometry]
size = [0.12, 0.12]
[[geometry.notch]]
name = "crack"
start = [0.0, 0.06]
end = [0.06, 0.06]
mode = "cut_only"
[material]
E = 190e9
nu = 0.3
rho = 8000
[solver]
steps = 1
)";
    const Scene scene = parse_scene(toml, "williams_contour_sweep");
    const double dx = scene.discretization.dx;
    // docs/scenes.md §2's steel, as the scene gives it; the tip is the notch's end.
    const pa::Material steel{{scene.material.E, scene.material.nu, true}, scene.material.rho};
    const Vec2 tip = scene.geometry.notches.front().end;
    const std::vector<pa::Williams> mixes = {{1e6, 0}, {0, 1e6}, {1e6, 0.5e6}};
    nlohmann::json rows = nlohmann::json::array();
    std::vector<std::vector<double>> errors(kContourRatios.size());
    for (const pa::Williams& K : mixes) {
        Model m = build_model(scene);
        const pa::StaticCrack crack{steel.elastic, K, {{tip[0], tip[1]}, 0.0}};
        for (std::size_t p = 0; p < m.size(); ++p) {
            const auto x = m.lat.position(p);
            const auto f = pa::williams_field(crack, {x[0], x[1]});
            m.u[0][p] = f.u.x, m.u[1][p] = f.u.y;
        }
        // Static equilibrium as the J-integral reads it: b = −f, so the acceleration is zero.
        lps::evaluate(m);
        for (std::size_t p = 0; p < m.size(); ++p)
            for (int c = 0; c < 2; ++c)
                m.b[c][p] = -m.f[c][p];
        const double delta = jint::horizon_reach(m);
        const jint::ParticleFields f =
            jint::compute_fields(m, {true}, jint::window_around(m.lat, tip, 32 * dx, 0));
        const double Kn = std::hypot(K.K_I, K.K_II);
        for (std::size_t i = 0; i < kContourRatios.size(); ++i) {
            const jint::ContourResult r =
                jint::evaluate_contour(m, f, {tip, 0.0, 0.0}, kContourRatios[i] * delta, {});
            errors[i].push_back(
                r.valid ? std::max(std::abs(r.K_I - K.K_I), std::abs(r.K_II - K.K_II)) / Kn : NAN);
        }
    }
    for (std::size_t i = 0; i < kContourRatios.size(); ++i)
        rows.push_back({{"side_over_delta", kContourRatios[i]},
                        {"error_mode_I", errors[i][0]},
                        {"error_mode_II", errors[i][1]},
                        {"error_mixed", errors[i][2]}});
    return {{"scene", "williams_contour_sweep"},
            {"description", "Williams fields imposed on a 120 × 120 lattice, dx = 1 mm, m = 3"},
            {"rows", rows}};
}
} // namespace

Case stability_contour_size() {
    Case c;
    c.name = "stability_contour_size";
    c.description = "The smallest contour 2r/δ that still gives K within 2 % (m = 3)";
    c.levels = kStabilityLevels;
    c.runs = [](Level) {
        RunSpec w{"williams_contour_sweep", RunSpec::Method::Computed, "", {}, 1e-3, 3};
        w.compute = williams_contour_sweep;
        std::vector<RunSpec> r{edge_crack_fem_run(Level::Stability), w};
        for (double m : kContourEdgeM)
            r.push_back(edge_elastic("cs_edge", kContourEdgeDx, m, contour_sides_for(m), 1.0));
        return r;
    };
    c.checks = [](const Runs& runs, Level) {
        // Theory: J is path independent once the contour's particles see no bond across the tip
        // region, i.e. from 2r = 2δ on; the suite's default minimum. Checked on the Williams
        // field, where the reference is exact.
        const What what{"williams_error_2delta", "max K error of a Williams field, 2r ≥ 2δ",
                        CheckKind::Computed, "williams_contour_sweep"};
        const RunOutcome* w = get(runs, "williams_contour_sweep");
        if (!w) return std::vector<Check>{missing(what, "williams_contour_sweep")};
        double worst = 0;
        for (const auto& row : w->result["rows"])
            if (row["side_over_delta"].get<double>() >= 2)
                for (const char* k : {"error_mode_I", "error_mode_II", "error_mixed"}) {
                    const double e = json_number(row, k);
                    worst = std::isfinite(e) ? std::max(worst, e) : INFINITY;
                }
        Check ch = at_most(what, worst, 0.02, "exact Williams field (reference/analytical)",
                           "the smallest default contour (2δ) must give K within 2 %; measured "
                           "1.41 % (mixed mode) at 2δ, 8–14 % at δ");
        ch.resolution = "dx = 1 mm, m = 3";
        return std::vector<Check>{ch};
    };
    c.tables = [](const Runs& runs, Level) {
        StudyTable t{"contour_size",
                     "K against the contour size 2r/δ (m = 3, dx = 1 mm)",
                     "PD J-integral",
                     "2r/δ",
                     {"Williams mode I error (%)", "Williams mode II error (%)",
                      "Williams mixed error (%)", "edge crack K/σ error (%)"},
                     {},
                     "every K within 2 % of its reference (exact Williams field; deal.II)"};
        const RunOutcome* w = get(runs, "williams_contour_sweep");
        const RunOutcome* fem = get(runs, kEdgeCrackFem);
        const std::string edge = pd_name("cs_edge", kContourEdgeDx, 3);
        const RunOutcome* e = get(runs, edge);
        const double ref = fem ? fem->result["final"]["K_I_over_sigma"].get<double>() : NAN;
        for (std::size_t i = 0; i < kContourRatios.size(); ++i) {
            StudyTable::Row row{fmt::format("{:g}", kContourRatios[i]), {}, true, ""};
            for (const char* k : {"error_mode_I", "error_mode_II", "error_mixed"})
                row.values.push_back(w ? 100 * json_number(w->result["rows"][i], k) : NAN);
            double ee = NAN;
            if (e) {
                const auto valid = col(*e, fmt::format("J/contour{}/valid", i));
                ee = !valid.empty() && valid.back() == 1
                         ? k_over_sigma(*e, i, load_value(e->scene(), Load::Kind::Traction)) / ref - 1
                         : NAN;
                if (!std::isfinite(ee)) row.note = "edge-crack contour invalid";
            }
            row.values.push_back(100 * ee);
            for (double v : row.values)
                row.works = row.works && std::isfinite(v) && std::abs(v) < 2.0;
            t.rows.push_back(row);
        }
        return std::vector<StudyTable>{t};
    };
    // Every contour of every m on the accuracy-against-cost chart: one family per 2r/δ, m
    // growing along it (a contour that leaves the plate has no K and is not drawn).
    c.cost_points = [](const Runs& runs, Level) {
        std::vector<CostPoint> out;
        for (double m : kContourEdgeM) {
            std::vector<CostPoint> points = edge_k_points(runs, pd_name("cs_edge", kContourEdgeDx, m), "");
            for (std::size_t k = 0; k < points.size() && k < kContourRatios.size(); ++k) {
                points[k].family = fmt::format("PD 2D plane strain, Δx = {:g} mm, 2r/δ = {:g}",
                                               kContourEdgeDx * 1e3, kContourRatios[k]);
                out.push_back(std::move(points[k]));
            }
        }
        return out;
    };
    return c;
}

} // namespace perisif::verification
