// Where the methods fail (issue 7): time step, horizon ratio m, contour size, loading rate past
// branching, and the deal.II references' own discretisation. Every table row holds measured
// numbers and whether the method works there by a criterion stated in the table; the checks
// assert the few boundaries that theory predicts (docs/verification.md, "Stability study").
#include "verification/studies/studies.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "analytical/analytical.hpp"
#include "jintegral/jintegral.hpp"
#include "lps/kernel.hpp"
#include "verification/cases/case_support.hpp"
#include "verification/cases/plate_tension.hpp"

namespace perisif::verification {
namespace {

const std::vector<Level> kStabilityLevels = {Level::Stability};

/// The outcome's failure text (or status) for a table note.
std::string failure_note(const Runs& runs, const std::string& name) {
    auto it = runs.find(name);
    if (it == runs.end() || !it->second.result.is_object()) return "run missing";
    const auto& r = it->second.result;
    if (r.contains("failure") && r["failure"].is_string()) return r["failure"].get<std::string>();
    return "status " + r.value("status", std::string("?"));
}

std::string contour_list(const std::vector<double>& sides) {
    std::string s = "[";
    for (std::size_t i = 0; i < sides.size(); ++i)
        s += (i ? ", " : "") + fmt::format("{:.17g}", sides[i]);
    return s + "]";
}

// The converged deal.II references the PD rows are measured against: the edge crack at the
// scene's levels (0–3) and Kalthoff–Winkler at 1 and 0.5 mm cells (the quick campaign's, whose
// K_II at 20/25 µs is within 0.3 % of the 0.25 mm mesh: reference/fem/README.md).
RunSpec edge_fem_reference() {
    return {"edge_crack_fem", RunSpec::Method::FemEdgeCrack, "edge_crack.toml", {}, 0, 0};
}
RunSpec kalthoff_fem_reference() {
    return {"kw_fem",
            RunSpec::Method::FemKalthoff,
            "kalthoff_winkler.toml",
            {{"fem.cell_sizes", "[1e-3, 5e-4]"}, {"fem.dt_halving", "false"}},
            0,
            0};
}

/// One elastic load step of the edge crack (σ = 1 MPa, fracture off): K/σ per contour.
RunSpec edge_elastic(const std::string& base, double dx, double m, std::vector<double> sides,
                     double min_side_over_delta = 2) {
    return pd(base, "edge_crack.toml", dx, m,
              {{"solver.load_increment", "1"},
               {"solver.load_steps", "1"},
               {"fracture.enabled", "false"},
               {"jintegral.contours", contour_list(sides)},
               {"jintegral.min_side_over_delta", fmt::format("{:g}", min_side_over_delta)}});
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Time step. A run "blows up" when it stops on NaN/Inf or on the energy bound.

namespace {
const std::vector<double> kStepFactors = {0.5,  0.8,  0.9, 0.95, 0.98, 1.0,
                                          1.02, 1.05, 1.1, 1.2,  1.3};
std::string step_run(double f) {
    return fmt::format("stability_dt_{:g}", f);
}
} // namespace

Case stability_time_step() {
    Case c;
    c.name = "stability_time_step";
    c.description = "Where velocity Verlet blows up: Δt = f × the computed stable limit (issue 7)";
    c.levels = {Level::Quick, Level::Full, Level::Stability};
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
    c.tables = [](const Runs& runs, Level) {
        StudyTable t{"time_step",
                     "Velocity Verlet: Δt against the computed limit (elastic block, 6e-5 s)",
                     "PD velocity Verlet",
                     "Δt / limit",
                     {"steps run", "dt (s)", "dt limit (s)"},
                     {},
                     "runs to the end time without NaN/Inf or the energy bound"};
        for (double f : kStepFactors) {
            StudyTable::Row row{fmt::format("{:g}", f), {NAN, NAN, NAN}, false, ""};
            auto it = runs.find(step_run(f));
            if (it != runs.end() && it->second.result.is_object()) {
                const auto& r = it->second.result;
                row.values = {r.value("steps", NAN), r["time_step"].value("dt", NAN),
                              r["time_step"].value("dt_limit", NAN)};
                row.works = r.value("status", "") == "completed";
                if (!row.works) row.note = failure_note(runs, step_run(f));
            }
            t.rows.push_back(row);
        }
        return std::vector<StudyTable>{t};
    };
    return c;
}

// ---------------------------------------------------------------------------------------------
// Horizon ratio m = δ/dx at fixed dx.
//   Edge crack (dx = 2 mm): K/σ of each contour of side ≥ 2δ among 20/40/60 mm against deal.II;
//   works: every contour within 2 % and the spread below 2 %, FIRE converged.
//   Kalthoff–Winkler (dx = 0.5 mm): K_II(t) error (kalthoff_kii_error, smallest valid contour)
//   works below 10 % of the peak; the crack path works when its angle lies in the
//   experiment's 63–72° band and there is no second front. A path within 3° of a lattice
//   direction (0°, 45°, 90°) is marked as a lattice artefact.

namespace {
const std::vector<double> kHorizonRatios = {1, 1.5, 2, 3, 4, 6};
constexpr double kHorizonEdgeDx = 2e-3, kHorizonKwDx = 0.5e-3;

std::vector<double> sides_at_least(std::vector<double> sides, double min_side) {
    std::erase_if(sides, [&](double s) { return s < min_side * (1 - 1e-12); });
    return sides;
}
} // namespace

Case stability_horizon() {
    Case c;
    c.name = "stability_horizon";
    c.description = "Where the PD J-integral and crack path fail as m = δ/dx goes from 1 to 6";
    c.levels = kStabilityLevels;
    c.runs = [](Level) {
        std::vector<RunSpec> r{edge_fem_reference(), kalthoff_fem_reference()};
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
    };
    c.checks = [name = c.name](const Runs& runs, Level) {
        // The m = 3 members are the paper's setting and must work (the other rows are findings).
        std::vector<Check> out;
        const RunOutcome* fem = get(runs, "edge_crack_fem");
        const std::string run = pd_name("hz_edge", kHorizonEdgeDx, 3);
        const RunOutcome* r = get(runs, run);
        if (!fem || !r) return std::vector<Check>{missing("K/σ at m = 3", name, run)};
        const double ref = fem->result["final"]["K_I_over_sigma"].get<double>();
        Check ch = relative_check("K_I/σ at m = 3, 2r = 40 mm", name, k_over_sigma(*r, 1, 1e6), ref,
                                  "deal.II, same plate (edge_crack_fem)", 0.03,
                                  "issue 5: PD J-integral at m = 3 against the converged FEM");
        ch.run = run;
        out.push_back(ch);
        return out;
    };
    c.tables = [](const Runs& runs, Level) {
        std::vector<StudyTable> out;
        StudyTable edge{"horizon_edge_crack",
                        "Edge crack K_I/σ against m (dx = 2 mm, one elastic FIRE step)",
                        "PD J-integral",
                        "m = δ/dx",
                        {"δ (mm)", "valid contours", "max |K/σ error| (%)", "contour spread (%)",
                         "FIRE residual"},
                        {},
                        "every contour within 2 % of deal.II, spread < 2 %, FIRE converged"};
        const RunOutcome* fem = get(runs, "edge_crack_fem");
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
                    const double ks = k_over_sigma(*r, k, 1e6);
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
        out.push_back(edge);

        StudyTable sif{"horizon_kalthoff_sif",
                       "Kalthoff–Winkler K_II(t) against deal.II, 10–25 µs (dx = 0.5 mm)",
                       "PD J-integral",
                       "m = δ/dx",
                       {"δ (mm)", "smallest contour (mm)", "RMS |K_II| error / peak (%)",
                        "largest contour error (%)"},
                       {},
                       "RMS error below 10 % of the peak K_II on every contour (issue 5)"};
        const RunOutcome* kfem = get(runs, "kw_fem");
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
                row.note = failure_note(runs, r ? "kw_fem" : name);
            }
            sif.rows.push_back(row);
        }
        out.push_back(sif);

        StudyTable path{"horizon_kalthoff_path",
                        "Kalthoff–Winkler crack path (16.5 m/s, dx = 0.5 mm)",
                        "PD crack path",
                        "m = δ/dx",
                        {"δ (mm)", "initiation (µs)", "angle (°)", "speed / c_R", "branched"},
                        {},
                        "angle 63–72° and speed 0.55–0.68 c_R (issue 5's bands), one front"};
        const double c_R = analytical::wave_speeds({{190e9, 0.3, true}, 8000}).c_R;
        for (double m : kHorizonRatios) {
            const std::string name = pd_name("hz_kw_impact", kHorizonKwDx, m);
            StudyTable::Row row{fmt::format("{:g}", m), {m * kHorizonKwDx * 1e3}, false, ""};
            if (const RunOutcome* r = get(runs, name)) {
                const CrackPath p = kalthoff_path(*r, kHorizonKwDx);
                row.values.insert(row.values.end(), {p.t_init * 1e6, p.angle_deg, p.speed / c_R,
                                                     p.branched ? 1.0 : 0.0});
                row.works = p.angle_deg >= 63 && p.angle_deg <= 72 && p.speed / c_R >= 0.55 &&
                            p.speed / c_R <= 0.68 && !p.branched;
                if (p.speed / c_R < 0.1) row.note = "the crack arrests";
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
        out.push_back(path);
        return out;
    };
    return c;
}

// ---------------------------------------------------------------------------------------------
// Contour size 2r/δ = 1 … 12 (m = 3).
//   Williams field: the exact mode I, mode II and mixed (K_II/K_I = 0.5) fields imposed on a
//   120 × 120 lattice (dx = 1 mm, steel), error max(|ΔK_I|, |ΔK_II|)/|K|;
//   edge crack: K/σ (dx = 1 mm) against deal.II. Works: within 2 % (the issue's criterion).

namespace {
const std::vector<double> kContourRatios = {1, 2, 3, 4, 5, 6, 8, 10, 12};

/// The Williams-field evaluations, one row per 2r/δ and three mode mixes per row.
nlohmann::json williams_contour_sweep() {
    namespace pa = analytical;
    const double dx = 1e-3;
    const pa::Material steel{{190e9, 0.3, true}, 8000.0}; // cases.md §2's steel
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
    const Vec2 tip{0.06, 0.06};
    const std::vector<pa::Williams> mixes = {{1e6, 0}, {0, 1e6}, {1e6, 0.5e6}};
    nlohmann::json rows = nlohmann::json::array();
    std::vector<std::vector<double>> errors(kContourRatios.size());
    for (const pa::Williams& K : mixes) {
        Model m = build_model(parse_scene(toml, "williams_contour_sweep"));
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

double json_number(const nlohmann::json& j, const char* key) {
    return j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN;
}
} // namespace

Case stability_contour_size() {
    Case c;
    c.name = "stability_contour_size";
    c.description = "The smallest contour 2r/δ that still gives K within 2 % (m = 3)";
    c.levels = kStabilityLevels;
    c.runs = [](Level) {
        std::vector<double> sides;
        for (double q : kContourRatios)
            sides.push_back(q * 3e-3);
        RunSpec w{"williams_contour_sweep", RunSpec::Method::Computed, "", {}, 1e-3, 3};
        w.compute = williams_contour_sweep;
        return std::vector<RunSpec>{edge_fem_reference(), w,
                                    edge_elastic("cs_edge", 1e-3, 3, sides, 1.0)};
    };
    c.checks = [name = c.name](const Runs& runs, Level) {
        // Theory: J is path independent once the contour's particles see no bond across the tip
        // region, i.e. from 2r = 2δ on; the suite's default minimum. Checked on the Williams
        // field, where the reference is exact.
        std::vector<Check> out;
        const RunOutcome* w = get(runs, "williams_contour_sweep");
        if (!w)
            return std::vector<Check>{missing("Williams sweep", name, "williams_contour_sweep")};
        double worst = 0;
        for (const auto& row : w->result["rows"])
            if (row["side_over_delta"].get<double>() >= 2)
                for (const char* k : {"error_mode_I", "error_mode_II", "error_mixed"}) {
                    const double e = json_number(row, k);
                    worst = std::isfinite(e) ? std::max(worst, e) : INFINITY;
                }
        Check ch = upper_check("max K error of a Williams field, 2r ≥ 2δ", name, worst, 0.02,
                               "exact Williams field (reference/analytical)",
                               "issue 7: the smallest contour accepted by default (2δ) is within "
                               "2 %");
        ch.run = "williams_contour_sweep";
        out.push_back(ch);
        return out;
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
        const RunOutcome* fem = get(runs, "edge_crack_fem");
        const std::string edge = pd_name("cs_edge", 1e-3, 3);
        const RunOutcome* e = get(runs, edge);
        const double ref = fem ? fem->result["final"]["K_I_over_sigma"].get<double>() : NAN;
        for (std::size_t i = 0; i < kContourRatios.size(); ++i) {
            StudyTable::Row row{fmt::format("{:g}", kContourRatios[i]), {}, true, ""};
            for (const char* k : {"error_mode_I", "error_mode_II", "error_mixed"})
                row.values.push_back(w ? 100 * json_number(w->result["rows"][i], k) : NAN);
            double ee = NAN;
            if (e) {
                const auto valid = col(*e, fmt::format("J/contour{}/valid", i));
                ee = !valid.empty() && valid.back() == 1 ? k_over_sigma(*e, i, 1e6) / ref - 1 : NAN;
                if (!std::isfinite(ee)) row.note = "edge-crack contour invalid";
            }
            row.values.push_back(100 * ee);
            for (double v : row.values)
                row.works = row.works && std::isfinite(v) && std::abs(v) < 2.0;
            t.rows.push_back(row);
        }
        return std::vector<StudyTable>{t};
    };
    return c;
}

// ---------------------------------------------------------------------------------------------
// Loading rate past branching (pressurized crack, dx = 0.1 m): P0/t0 = 1 … 20 MPa/ms.
//   branching: the tracker flags a second front (first time reported);
//   tracker jump: the largest tip displacement between two evaluations over what a tip at c_R
//                 can cover in that time plus 2 dx (> 1: the tracker jumped between branches);
//   works: K is usable, i.e. the crack did not branch, or the tracker stayed on one front
//          (jump ≤ 1) with every contour valid.

namespace {
const std::vector<double> kBranchT0 = {10e-3, 4e-3, 2e-3, 1e-3, 0.5e-3};
constexpr double kBranchDx = 0.1;
std::string branch_run(double t0) {
    return pd_name(fmt::format("br_t0_{:g}ms", t0 * 1e3), kBranchDx, 3);
}
} // namespace

Case stability_rate() {
    Case c;
    c.name = "stability_rate";
    c.description = "Pressurized crack loaded past the branching rate: tracker and K (issue 7)";
    c.levels = kStabilityLevels;
    c.runs = [](Level) {
        std::vector<RunSpec> r;
        for (double t0 : kBranchT0) {
            RunSpec s =
                pd(fmt::format("br_t0_{:g}ms", t0 * 1e3), "pressurized_crack.toml", kBranchDx, 3,
                   {{"load[0].t0", fmt::format("{:g}", t0)},
                    {"solver.end_time", fmt::format("{:g}", 0.3 * t0 + 3e-3)},
                    {"jintegral.interval", "5"},
                    {"output.history_interval", "5"}});
            r.push_back(s);
        }
        return r;
    };
    c.checks = [name = c.name](const Runs& runs, Level) {
        // The paper reports branching above 2.5 MPa/ms: at 20 MPa/ms the crack must branch, and
        // the report must then say so (the flag), whatever K does.
        std::vector<Check> out;
        const std::string run = branch_run(0.5e-3);
        const RunOutcome* r = get(runs, run);
        if (!r) return std::vector<Check>{missing("branching at 20 MPa/ms", name, run)};
        const auto b = col(*r, "tip/branched");
        Check ch{"branching flagged at 20 MPa/ms",
                 name,
                 std::any_of(b.begin(), b.end(), [](double v) { return v == 1; }) ? 1.0 : 0.0,
                 1.0,
                 "paper §4: branching above 2.5 MPa/ms",
                 1.0,
                 "lower",
                 "the tracker must report a second front"};
        ch.pass = ch.value == 1.0;
        ch.run = run;
        out.push_back(ch);
        return out;
    };
    c.tables = [](const Runs& runs, Level) {
        StudyTable t{"rate_branching",
                     "Pressurized crack past the branching rate (dx = 0.1 m)",
                     "PD J-integral and tracker",
                     "P0/t0 (MPa/ms)",
                     {"initiation (ms)", "K_Icr (MPa√m)", "first branch flag (ms)",
                      "max tracker jump", "invalid J after branching (%)"},
                     {},
                     "unbranched, or the tracker stays on one front with every contour valid"};
        const double c_R = analytical::wave_speeds({{30.2e9, 0.25, true}, 2500}).c_R;
        for (double t0 : kBranchT0) {
            const std::string name = branch_run(t0);
            StudyTable::Row row{fmt::format("{:g}", 10e6 / t0 / 1e9), {}, false, ""};
            const RunOutcome* r = get(runs, name);
            if (!r) {
                row.values = {NAN, NAN, NAN, NAN, NAN};
                row.note = failure_note(runs, name);
                t.rows.push_back(row);
                continue;
            }
            const auto time = col(*r, "time"), x = col(*r, "tip/x"), y = col(*r, "tip/y"),
                       br = col(*r, "tip/branched"), valid = col(*r, "J/contour0/valid");
            const PressurizedMetrics pm = pressurized_metrics(*r, kBranchDx);
            std::size_t ib = time.size();
            for (std::size_t i = 0; i < time.size(); ++i)
                if (br[i] == 1) {
                    ib = i;
                    break;
                }
            double jump = 0;
            for (std::size_t i = 1; i < time.size(); ++i)
                jump = std::max(jump, std::hypot(x[i] - x[i - 1], y[i] - y[i - 1]) /
                                          (c_R * (time[i] - time[i - 1]) + 2 * kBranchDx));
            std::size_t invalid = 0;
            for (std::size_t i = ib; i < time.size(); ++i)
                invalid += valid[i] != 1;
            const double frac_invalid =
                ib < time.size() ? double(invalid) / double(time.size() - ib) : 0.0;
            row.values = {pm.t_init * 1e3, pm.K_Icr / 1e6, ib < time.size() ? time[ib] * 1e3 : NAN,
                          jump, 100 * frac_invalid};
            const bool branched = ib < time.size();
            row.works = !branched || (jump <= 1 && frac_invalid == 0);
            row.note = branched ? (jump > 1 ? "branched; the tracker jumps between fronts"
                                            : "branched; the tracker stays on one front")
                                : "single crack";
            t.rows.push_back(row);
        }
        return std::vector<StudyTable>{t};
    };
    return c;
}

// ---------------------------------------------------------------------------------------------
// The deal.II references' own failure map.
//   Edge crack: degree 1 and 2, tip refinements 0, 2, 4, 6 on the coarse mesh (level 0); error
//   of F against the converged scene run (levels 0–3, degree 2, 10 tip refinements).
//   Kalthoff–Winkler: single meshes of 5, 2.5, 1.25 and 1 mm cells (degree 2), RMS K_II error
//   against the 0.5 mm run. Works: 2 % (static), 10 % of the peak (dynamic, as the PD criterion).

namespace {
struct FemVariant {
    unsigned degree, tip_refinements;
};
const std::vector<FemVariant> kFemStatic = {{1, 0}, {1, 2}, {1, 4}, {1, 6},
                                            {2, 0}, {2, 2}, {2, 4}, {2, 6}};
// The cells must divide the half model's lengths (25 mm the smallest).
const std::vector<double> kFemKwCells = {5e-3, 2.5e-3, 1.25e-3, 1e-3};
std::string fem_static_run(const FemVariant& v) {
    return fmt::format("fem_edge_p{}_tip{}", v.degree, v.tip_refinements);
}
std::string fem_kw_run(double h) {
    return fmt::format("fem_kw_h{:g}mm", h * 1e3);
}
} // namespace

Case stability_fem() {
    Case c;
    c.name = "stability_fem";
    c.description = "Where the deal.II references fail: degree, tip refinement, cell size";
    c.levels = kStabilityLevels;
    c.runs = [](Level) {
        std::vector<RunSpec> r{edge_fem_reference(), kalthoff_fem_reference()};
        for (const FemVariant& v : kFemStatic)
            r.push_back({fem_static_run(v),
                         RunSpec::Method::FemEdgeCrack,
                         "edge_crack.toml",
                         {{"fem.levels", "[0]"},
                          {"fem.degree", fmt::format("{}", v.degree)},
                          {"fem.tip_refinements", fmt::format("{}", v.tip_refinements)}},
                         0,
                         0});
        for (double h : kFemKwCells)
            r.push_back(
                {fem_kw_run(h),
                 RunSpec::Method::FemKalthoff,
                 "kalthoff_winkler.toml",
                 {{"fem.cell_sizes", fmt::format("[{:g}]", h)}, {"fem.dt_halving", "false"}},
                 0,
                 0});
        return r;
    };
    c.checks = [name = c.name](const Runs& runs, Level) {
        // Quadratic elements on the scene's tip-refined mesh must be within 0.5 % already on the
        // coarse level (issue 9's converged reference differs from it by < 0.1 %).
        std::vector<Check> out;
        const RunOutcome* ref = get(runs, "edge_crack_fem");
        const std::string run = fem_static_run({2, 6});
        const RunOutcome* r = get(runs, run);
        if (!ref || !r) return std::vector<Check>{missing("deal.II degree 2", name, run)};
        Check ch = relative_check("deal.II F, degree 2, 6 tip refinements, level 0", name,
                                  r->result["final"]["F"].get<double>(),
                                  ref->result["final"]["F"].get<double>(),
                                  "deal.II converged run (edge_crack_fem)", 0.005,
                                  "a Q2 mesh graded to the tip resolves the r^½ field");
        ch.run = run;
        out.push_back(ch);
        return out;
    };
    c.tables = [](const Runs& runs, Level) {
        std::vector<StudyTable> out;
        StudyTable st{"fem_edge_crack",
                      "deal.II edge crack: element degree and tip refinement (level 0)",
                      "deal.II interaction integral",
                      "degree, tip refinements",
                      {"dofs", "F", "F error (%)", "ring spread (%)"},
                      {},
                      "F within 2 % of the converged run"};
        const RunOutcome* ref = get(runs, "edge_crack_fem");
        const double Fref = ref ? ref->result["final"]["F"].get<double>() : NAN;
        for (const FemVariant& v : kFemStatic) {
            StudyTable::Row row{fmt::format("Q{}, {}", v.degree, v.tip_refinements), {}, false, ""};
            if (const RunOutcome* r = get(runs, fem_static_run(v))) {
                const auto& f = r->result["final"];
                const double F = f["F"].get<double>();
                row.values = {f.value("n_dofs", NAN), F, 100 * (F / Fref - 1),
                              100 * f.value("ring_spread", NAN)};
                row.works = std::abs(F / Fref - 1) < 0.02;
            } else {
                row.values = {NAN, NAN, NAN, NAN};
                row.note = failure_note(runs, fem_static_run(v));
            }
            st.rows.push_back(row);
        }
        out.push_back(st);
        StudyTable dy{"fem_kalthoff",
                      "deal.II Kalthoff–Winkler: cell size (degree 2)",
                      "deal.II interaction integral",
                      "cell size (mm)",
                      {"RMS |K_II| error / peak (%)"},
                      {},
                      "RMS error over 10–25 µs below 10 % of the peak against the 0.5 mm mesh"};
        const RunOutcome* kref = get(runs, "kw_fem");
        for (double h : kFemKwCells) {
            StudyTable::Row row{fmt::format("{:g}", h * 1e3), {NAN}, false, ""};
            const RunOutcome* r = get(runs, fem_kw_run(h));
            if (r && kref) {
                row.values = {100 * rms_difference(fem_kii(*r), fem_kii(*kref), kKalthoffWindow)};
                row.works = row.values[0] < 10;
            } else {
                row.note = failure_note(runs, r ? "kw_fem" : fem_kw_run(h));
            }
            dy.rows.push_back(row);
        }
        out.push_back(dy);
        return out;
    };
    return c;
}

// ---------------------------------------------------------------------------------------------
// The critical-stretch rule (physics.md §2): the paper's 3D bond-based s0 against the 2D
// bond-based and 2D OSB expressions, judged by the two measures the cases use: K at initiation
// of the quasi-static edge crack against the input K_f (the J-integral as the arbiter; dx = 2 mm,
// 0.1 MPa steps as the quick campaign) and the Kalthoff–Winkler initiation time (dx = 0.5 mm,
// the experiment's band 20–30 µs). Works: K_Icr within 5 % of K_f and t_i in the band.

namespace {
const std::vector<std::string> kRules = {"paper", "bond_based_2d", "osb_2d"};
} // namespace

Case stability_critical_stretch() {
    Case c;
    c.name = "stability_critical_stretch";
    c.description = "The critical-stretch rules against K_f (edge crack) and the KW initiation";
    c.levels = kStabilityLevels;
    c.runs = [](Level) {
        std::vector<RunSpec> r{edge_fem_reference()};
        for (const auto& rule : kRules) {
            r.push_back(pd("cs_rule_" + rule + "_edge", "edge_crack.toml", 2e-3, 3,
                           {{"solver.load_increment", "0.1"},
                            {"solver.fire_tolerance", "1e-4"},
                            {"solver.fire_max_iterations", "3000"},
                            {"fracture.critical_stretch", rule}}));
            r.push_back(pd("cs_rule_" + rule + "_kw", "kalthoff_winkler_impact.toml", 0.5e-3, 3,
                           {{"fracture.critical_stretch", rule},
                            {"solver.end_time", "40e-6"},
                            {"jintegral.interval", "5"},
                            {"output.history_interval", "5"}}));
        }
        return r;
    };
    c.checks = [](const Runs&, Level) { return std::vector<Check>{}; };
    c.tables = [](const Runs& runs, Level) {
        StudyTable t{"critical_stretch_rule",
                     "Critical-stretch rules: edge-crack K at initiation and KW initiation time",
                     "PD critical stretch",
                     "rule",
                     {"edge crack K_Icr / K_f", "KW first broken bond (µs)", "KW initiation (µs)"},
                     {},
                     "K_Icr within 5 % of K_f = 1.26 MPa√m and the KW initiation in 20–30 µs"};
        for (const auto& rule : kRules) {
            StudyTable::Row row{rule, {NAN, NAN, NAN}, false, ""};
            const std::string ne = pd_name("cs_rule_" + rule + "_edge", 2e-3, 3),
                              nk = pd_name("cs_rule_" + rule + "_kw", 0.5e-3, 3);
            if (const RunOutcome* e = get(runs, ne)) {
                const auto lf = col(*e, "load_factor");
                const auto i = initiation_row(*e, 2e-3);
                if (i) row.values[0] = k_over_sigma(*e, 1, 1e6) * lf[*i] * 1e6 / 1.26e6;
            } else {
                row.note = failure_note(runs, ne);
            }
            if (const RunOutcome* k = get(runs, nk)) {
                const auto t = col(*k, "time"), b = col(*k, "bonds_broken");
                for (std::size_t i = 0; i < t.size(); ++i)
                    if (b[i] > 0) {
                        row.values[1] = t[i] * 1e6;
                        break;
                    }
                row.values[2] = kalthoff_path(*k, 0.5e-3).t_init * 1e6;
            } else {
                row.note += failure_note(runs, nk);
            }
            row.works =
                std::abs(row.values[0] - 1) <= 0.05 && row.values[2] >= 20 && row.values[2] <= 30;
            t.rows.push_back(row);
        }
        return std::vector<StudyTable>{t};
    };
    return c;
}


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
                    "surface treatment (issue 3)";
    c.levels = kStabilityLevels;
    c.runs = [](Level) {
        std::vector<RunSpec> r{edge_fem_reference()};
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
    c.checks = [name = c.name](const Runs& runs, Level) {
        const SurfaceConfig accurate = surface_configs().back();
        const RunOutcome* p = get(runs, plate_run(accurate));
        if (!p) return std::vector<Check>{missing("plate under tension", name, plate_run(accurate))};
        double worst = 0;
        for (const char* k : {"exx_error", "eyy_error", "u_error"}) {
            const double e = std::abs(json_number(p->result, k));
            worst = std::isfinite(e) ? std::max(worst, e) : INFINITY;
        }
        if (!p->result.value("converged", false)) worst = INFINITY;
        Check ch = upper_check(
            "plate under tension 120 × 90, surface-accurate model: max gauge error (ε_xx, ε_yy, u)",
            name, worst, 0.005, "classical plane strain under uniaxial stress (linear u)",
            "issue 3: FIRE converges to the classical displacement within 0.5 % away from the "
            "surfaces");
        ch.run = plate_run(accurate);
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
                     "plate gauge within 0.5 % of classical (issue 3) and edge-crack K_I/σ within "
                     "2 % of deal.II"};
        const RunOutcome* fem = get(runs, "edge_crack_fem");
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
                    edge_err = std::max(edge_err, std::abs(k_over_sigma(*e, k, 1e6) / ref - 1));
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
    return c;
}

} // namespace perisif::verification
