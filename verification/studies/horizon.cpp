// Horizon ratio m = δ/dx at fixed dx.
//   Edge crack (dx = 2 mm): K/σ of each contour of side ≥ 2δ among 20/40/60 mm against deal.II;
//   works: every contour within 2 % and the spread below 2 %, FIRE converged.
//   Kalthoff–Winkler (dx = 0.5 mm): K_II(t) error (kalthoff_kii_error, smallest valid contour)
//   works below 10 % of the peak; the crack path works when its angle lies in the
//   experiment's 63–72° band and there is no second front. A path within 3° of a lattice
//   direction (0°, 45°, 90°) is marked as a lattice artefact.

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "verification/studies/studies.hpp"
#include "verification/studies/study_support.hpp"

namespace perisif::verification {

namespace {
const std::vector<double> kHorizonRatios = {1, 1.5, 2, 3, 4, 6};
constexpr double kHorizonEdgeDx = 2e-3, kHorizonKwDx = 0.5e-3;

std::vector<RunSpec> horizon_runs(Level) {
    std::vector<RunSpec> r{edge_crack_fem_run(Level::Stability), kalthoff_fem_run(Level::Stability),
                           kalthoff_impact_fem_run(Level::Stability)};
    for (double m : kHorizonRatios) {
        const double de = m * kHorizonEdgeDx, dk = m * kHorizonKwDx;
        r.push_back(edge_elastic("hz_edge", kHorizonEdgeDx, m,
                                 sides_at_least({0.02, 0.04, 0.06}, 2 * de)));
        r.push_back(pd("hz_kw_sif", "kalthoff_winkler.toml", kHorizonKwDx, m,
                       {{"solver.end_time", "30e-6"},
                        {"fracture.enabled", "false"},
                        {"jintegral.contours",
                         contour_list(sides_at_least({3.75e-3, 7.5e-3, 15e-3}, 2 * dk))},
                        {"jintegral.interval", "5"},
                        {"output.history_interval", "5"}}));
        r.push_back(pd("hz_kw_impact", "kalthoff_winkler_impact.toml", kHorizonKwDx, m,
                       {{"jintegral.interval", "5"}, {"output.history_interval", "5"}}));
    }
    return r;
}

std::vector<Check> horizon_checks(const Runs& runs, Level) {
    // The m = 3 members are the paper's setting and must work (the other rows are findings).
    const RunOutcome* fem = get(runs, kEdgeCrackFem);
    const std::string run = pd_name("hz_edge", kHorizonEdgeDx, 3);
    const RunOutcome* r = get(runs, run);
    const What what{"k_over_sigma_m3", "K_I/σ at m = 3, 2r = 40 mm", CheckKind::Computed, run};
    if (!fem || !r) return std::vector<Check>{missing(what, !fem ? kEdgeCrackFem : run)};
    Check ch = relative(what, k_over_sigma(*r, 1, load_value(r->scene(), Load::Kind::Traction)),
                        {fem->result["final"]["K_I_over_sigma"].get<double>(),
                         "deal.II, same plate (" + kEdgeCrackFem + ")"},
                        0.01,
                        "the edge-crack case's tolerance at dx = 2 mm: twice its largest "
                        "measured error");
    ch.resolution = "2D plane strain, dx = 2 mm, m = 3, one elastic step";
    return std::vector<Check>{ch};
}

/// Edge crack K_I/σ per m: every contour against deal.II, their spread, FIRE's convergence.
StudyTable horizon_edge_table(const Runs& runs) {
    StudyTable edge{"horizon_edge_crack",
                    "Edge crack K_I/σ against m (dx = 2 mm, one elastic FIRE step)",
                    "PD J-integral",
                    "m = δ/dx",
                    {"δ (mm)", "valid contours", "max |K/σ error| (%)", "contour spread (%)",
                     "FIRE residual"},
                    {},
                    "every contour within 2 % of deal.II, spread < 2 %, FIRE converged"};
    const RunOutcome* fem = get(runs, kEdgeCrackFem);
    const double ref = fem ? fem->result["final"]["K_I_over_sigma"].get<double>() : NAN;
    for (double m : kHorizonRatios) {
        const std::string name = pd_name("hz_edge", kHorizonEdgeDx, m);
        StudyTable::Row row{fmt::format("{:g}", m), {m * kHorizonEdgeDx * 1e3}, false, ""};
        if (const RunOutcome* r = get(runs, name)) {
            // Contours that leave the body (side/2 + δ beyond the tip's distance to an
            // edge) are invalid and left out; a row needs two valid ones for a spread.
            const auto sides = contour_sides(*r);
            double err = 0, lo = INFINITY, hi = -INFINITY;
            int n_valid = 0;
            for (std::size_t k = 0; k < sides.size(); ++k) {
                const double ks = k_over_sigma(*r, k, load_value(r->scene(), Load::Kind::Traction));
                if (!std::isfinite(ks)) {
                    row.note += fmt::format("2r = {:g} mm invalid; ", sides[k] * 1e3);
                    continue;
                }
                ++n_valid;
                err = std::isfinite(ref) ? std::max(err, std::abs(ks / ref - 1)) : NAN;
                lo = std::min(lo, ks), hi = std::max(hi, ks);
            }
            const auto& steps = r->result["load_steps"];
            const bool converged = !steps.empty() && steps.back().value("converged", false);
            const double spread = n_valid >= 2 ? (hi - lo) / ref : NAN;
            row.values.insert(row.values.end(),
                              {double(n_valid), n_valid ? 100 * err : NAN, 100 * spread,
                               steps.empty() ? NAN : steps.back().value("residual", NAN)});
            row.works = converged && n_valid >= 2 && err < 0.02 && spread < 0.02;
            if (!converged) row.note += "FIRE did not converge";
        } else {
            row.values.insert(row.values.end(), {NAN, NAN, NAN, NAN});
            row.note = failure_note(runs, name);
        }
        edge.rows.push_back(row);
    }
    return edge;
}

/// Kalthoff–Winkler K_II(t) per m against deal.II, smallest and largest contour.
StudyTable horizon_sif_table(const Runs& runs) {
    StudyTable sif{"horizon_kalthoff_sif",
                   "Kalthoff–Winkler K_II(t) against deal.II, 10–25 µs (dx = 0.5 mm)",
                   "PD J-integral",
                   "m = δ/dx",
                   {"δ (mm)", "smallest contour (mm)", "RMS |K_II| error / peak (%)",
                    "largest contour error (%)"},
                   {},
                   "RMS error below 10 % of the peak K_II on every contour"};
    const RunOutcome* kfem = get(runs, kKalthoffFem);
    for (double m : kHorizonRatios) {
        const std::string name = pd_name("hz_kw_sif", kHorizonKwDx, m);
        StudyTable::Row row{fmt::format("{:g}", m), {m * kHorizonKwDx * 1e3}, false, ""};
        const RunOutcome* r = get(runs, name);
        if (r && kfem) {
            const auto sides = contour_sides(*r);
            const double e0 = kalthoff_kii_error(*r, *kfem, 0);
            const double e1 = kalthoff_kii_error(*r, *kfem, sides.size() - 1);
            row.values.insert(row.values.end(), {sides.front() * 1e3, 100 * e0, 100 * e1});
            row.works = e0 < 0.10 && e1 < 0.10;
        } else {
            row.values.insert(row.values.end(), {NAN, NAN, NAN});
            row.note = failure_note(runs, r ? kKalthoffFem : name);
        }
        sif.rows.push_back(row);
    }
    return sif;
}

/// The Kalthoff–Winkler crack path per m: initiation, angle, speed, branching.
StudyTable horizon_path_table(const Runs& runs) {
    StudyTable path{"horizon_kalthoff_path",
                    "Kalthoff–Winkler crack path (16.5 m/s, dx = 0.5 mm)",
                    "PD crack path",
                    "m = δ/dx",
                    {"δ (mm)", "initiation (µs)", "angle (°)", "speed / c_R", "branched"},
                    {},
                    "angle 63–72° and speed 0.55–0.68 c_R, one front"};
    for (double m : kHorizonRatios) {
        const std::string name = pd_name("hz_kw_impact", kHorizonKwDx, m);
        StudyTable::Row row{fmt::format("{:g}", m), {m * kHorizonKwDx * 1e3}, false, ""};
        if (const RunOutcome* r = get(runs, name)) {
            const CrackPath p = kalthoff_path(*r, kHorizonKwDx);
            row.values.insert(row.values.end(), {p.t_init * 1e6, p.angle_deg, p.speed / elastic(r->scene()).c_R,
                                                 p.branched ? 1.0 : 0.0});
            row.works = p.angle_deg >= 63 && p.angle_deg <= 72 && p.speed / elastic(r->scene()).c_R >= 0.55 &&
                        p.speed / elastic(r->scene()).c_R <= 0.68 && !p.branched;
            if (p.speed / elastic(r->scene()).c_R < 0.1) row.note = "the crack arrests";
            for (double lattice : {0.0, 45.0, 90.0})
                if (std::abs(p.angle_deg - lattice) < 3)
                    row.note = fmt::format("along the lattice direction {:g}°", lattice);
            if (!std::isfinite(p.angle_deg)) row.note = "no crack growth";
            if (p.branched)
                row.note += (row.note.empty() ? "" : "; ") + std::string("branched");
        } else {
            row.values.insert(row.values.end(), {NAN, NAN, NAN, NAN});
            row.note = failure_note(runs, name);
        }
        path.rows.push_back(row);
    }
    return path;
}

/// The horizon ratio as a variant on the accuracy-against-cost charts: one family per Δx (and
/// contour), m growing along it.
std::vector<CostPoint> horizon_cost_points(const Runs& runs, Level) {
    std::vector<CostPoint> out;
    const std::string edge = fmt::format("PD 2D plane strain, Δx = {:g} mm", kHorizonEdgeDx * 1e3);
    const std::string kw = fmt::format("PD 2D plane strain, Δx = {:g} mm", kHorizonKwDx * 1e3);
    for (double m : kHorizonRatios) {
        append(out, edge_k_points(runs, pd_name("hz_edge", kHorizonEdgeDx, m), edge));
        append(out, kw_kii_points(runs, pd_name("hz_kw_sif", kHorizonKwDx, m), kw));
        append(out, kw_initiation_points(runs, pd_name("hz_kw_impact", kHorizonKwDx, m),
                                    kHorizonKwDx, kw));
    }
    return out;
}

} // namespace

Case stability_horizon() {
    Case c;
    c.name = "stability_horizon";
    c.description = "Where the PD J-integral and crack path fail as m = δ/dx goes from 1 to 6";
    c.levels = kStabilityLevels;
    c.runs = horizon_runs;
    c.checks = horizon_checks;
    c.tables = [](const Runs& runs, Level) {
        return std::vector<StudyTable>{horizon_edge_table(runs), horizon_sif_table(runs),
                                       horizon_path_table(runs)};
    };
    c.cost_points = horizon_cost_points;
    return c;
}

} // namespace perisif::verification
