// Edge crack (docs/scenes.md §1; the paper's Fig. 5): K_I/σ of the PD J-integral against the
// converged deal.II factor of the same plate on three contours, their spread, and K at
// initiation against the input toughness K_f.
//   K/σ:        least-squares slope (through the origin) of K_I against σ over the load steps
//               before the first broken bond (k_over_sigma);
//   initiation: the first load step after which the tracked tip has advanced ≥ dx;
//   K_Icr:      (K/σ) × σ at the initiation step, contour 2r = 40 mm, in the 3D periodic slab at
//               dx = 2 mm (the model-equivalence study: 2D differs there). The crack initiates between
//               the last two load steps, so K_Icr overestimates the critical K by at most one
//               step's ΔK = (K/σ) Δσ.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include <fmt/format.h>

#include "verification/cases/case_support.hpp"
#include "verification/cases/cases.hpp"

namespace perisif::verification {
namespace {

/// The case's parameters, from which its runs and checks are derived.
struct EdgeCrack {
    std::string scene = "edge_crack.toml";
    /// Quick: dx = 2.5 and 2 mm and 0.1 MPa load steps; full: the paper's 0.05 MPa steps at 2 and
    /// 1 mm. The checks read the finest of the level; the coarser run gives the quick accuracy
    /// against cost its second resolution.
    std::vector<double> dx(Level l) const {
        return l == Level::Quick ? std::vector<double>{2.5e-3, 2e-3} : std::vector<double>{2e-3, 1e-3};
    }
    std::vector<Override> load_stepping(Level l) const {
        // The initiation step of a load-controlled plate runs the crack through it: FIRE cannot
        // converge there, so its budget is capped (the step is marked unconverged).
        if (l == Level::Quick)
            return {{"solver.load_increment", "0.1"},
                    {"solver.fire_tolerance", "1e-4"},
                    {"solver.fire_max_iterations", "3000"}};
        return {};
    }
    /// |K/σ − deal.II| over deal.II: twice the largest error measured at dx = 2 mm (−0.53 % on
    /// the 20 mm contour; −0.29 % at 1 mm), so that a doubling of the discretisation error fails.
    double k_tolerance = 0.01;
    /// Contour spread of K/σ (path independence): measured 0.24 % at 2 mm, 0.07 % at 1 mm; the
    /// exact Williams field spreads ≤ 0.2 % in mode I over 2r = 2δ … 12δ.
    double spread_tolerance = 0.01;
    std::size_t k_contour = 1; ///< the contour whose K/σ gives K_Icr (2r = 40 mm)
    /// K_Icr is checked in the 3D periodic slab (the paper's model) at dx = 2 mm: the model
    /// equivalence study (verification/studies/model_equivalence.cpp) finds 2D's K at the
    /// initiation step differs from the slab's by more than this check's tolerance, while K/σ
    /// before initiation agrees within it (2D suffices there).
    double initiation_dx = 2e-3;
};
const EdgeCrack kEdge;

std::string pd_run(double dx) {
    return pd_name("edge_crack", dx, 3);
}

/// K at the initiation step, (K/σ) × σ there, and the step's ΔK = (K/σ) Δσ that bounds its
/// overestimate of the critical K (NaN without an initiation).
struct InitiationK {
    double K = NAN, dK = NAN;
    std::optional<std::size_t> row;
};
InitiationK initiation_k(const RunOutcome& r, double k_over_sigma_value, double sigma_unit) {
    InitiationK out;
    const auto lf = col(r, "load_factor");
    out.row = initiation_row(r, r.scene().discretization.dx);
    if (!out.row) return out;
    out.K = k_over_sigma_value * lf[*out.row] * sigma_unit;
    if (*out.row > 0) out.dK = k_over_sigma_value * (lf[*out.row] - lf[*out.row - 1]) * sigma_unit;
    return out;
}

/// K_Icr against LEFM: K at the initiation step of run r (its own K/σ on the K_Icr contour).
Check k_icr_check(const RunOutcome& r, const std::string& run) {
    const Scene& sc = r.scene();
    const double sigma_unit = load_value(sc, Load::Kind::Traction); // σ at load factor 1
    const double dx = sc.discretization.dx, K_f = sc.material.K_f;
    const auto lf = col(r, "load_factor");
    const InitiationK ik = initiation_k(r, k_over_sigma(r, kEdge.k_contour, sigma_unit), sigma_unit);
    Check ki = band({"k_icr_over_k_f", "K_Icr at the initiation step (MPa√m)", CheckKind::Computed, run},
                    ik.K / 1e6, K_f * (1 - kEdge.k_tolerance) / 1e6,
                    (K_f * (1 + kEdge.k_tolerance) + ik.dK) / 1e6,
                    fmt::format("LEFM: initiation at K_I = K_f = {:.4g} MPa√m, the scene's "
                                "input toughness (paper: 1.2892 at initiation, +2.3 %)",
                                K_f / 1e6),
                    "the crack initiates between the last two load steps, so K at the "
                    "initiation step exceeds the critical K by at most one step's ΔK; ± the "
                    "K/σ tolerance (1 %)");
    ki.resolution = fmt::format("{}, dx = {:g} mm, m = 3, load steps of {:g} MPa",
                                sc.discretization.dimension == 3 ? "3D periodic slab" : "2D plane strain",
                                dx * 1e3, sc.solver.load_increment * sigma_unit / 1e6);
    ki.note = ik.row ? fmt::format("initiation at σ = {:.4g} MPa; the step before: {:.4g} MPa",
                                   lf[*ik.row] * sigma_unit / 1e6,
                                   (*ik.row > 0 ? lf[*ik.row - 1] : 0.0) * sigma_unit / 1e6)
                     : "no initiation";
    ki.alternatives.push_back(
        {"the same K_Icr relative to K_f (judged within ± 5 % of K_f)",
         ik.K / K_f - 1});
    return ki;
}

} // namespace

RunSpec edge_crack_run(PdModel model, double dx, Level level) {
    std::vector<Override> o = kEdge.load_stepping(level);
    for (const Override& r : edge_row_sets(kEdge.scene, dx))
        o.push_back(r);
    return pd_in(model, "edge_crack", kEdge.scene, dx, 3, o);
}

/// The same run with linear kinematics (material.kinematics = "linear"): the cheaper model's
/// K_I/σ and K_Icr beside the default's on the accuracy-against-cost charts (no check reads it).
RunSpec edge_crack_linear_run(double dx, Level level) {
    RunSpec r = edge_crack_run(PdModel::PlaneStrain, dx, level);
    r.name = pd_name("edge_crack_linear", dx, 3);
    r.overrides.push_back({"material.kinematics", "linear"});
    return r;
}

RunSpec edge_crack_fem_run(Level level) {
    std::vector<Override> o;
    if (level == Level::Quick) o = {{"fem.levels", "[0, 1, 2]"}};
    return {kEdgeCrackFem, RunSpec::Method::FemEdgeCrack, kEdge.scene, o, 0, 0};
}

namespace {

std::vector<RunSpec> edge_runs(Level level) {
    std::vector<RunSpec> r;
    for (double dx : kEdge.dx(level))
        r.push_back(edge_crack_run(PdModel::PlaneStrain, dx, level));
    for (double dx : kEdge.dx(level))
        r.push_back(edge_crack_linear_run(dx, level));
    r.push_back(edge_crack_run(PdModel::Slab, kEdge.initiation_dx, level));
    r.push_back(edge_crack_fem_run(level));
    return r;
}

/// deal.II's K_I/σ of the same plate, finest level: the reference of every PD K_I/σ (NaN
/// without the run).
Reference edge_k_reference(const RunOutcome* fem) {
    return {fem ? fem->result["final"]["K_I_over_sigma"].get<double>() : NAN,
            "deal.II, same plate, finest level (" + kEdgeCrackFem + ")"};
}

std::vector<Check> edge_checks(const Runs& runs, Level level) {
    std::vector<Check> out;
    const RunOutcome* fem = get(runs, kEdgeCrackFem);
    const double dx = kEdge.dx(level).back(); // the finest of the level
    const std::string run = pd_run(dx);
    const RunOutcome* r = get(runs, run);
    if (!fem) out.push_back(missing({"fem", "deal.II reference", CheckKind::Computed}, kEdgeCrackFem));
    // K_Icr, from the slab run (independent of the 2D run's checks below).
    const std::string slab_run = edge_crack_run(PdModel::Slab, kEdge.initiation_dx, level).name;
    const RunOutcome* sr = get(runs, slab_run);
    const Check ki = sr ? k_icr_check(*sr, slab_run)
                        : missing({"k_icr_over_k_f", "K_Icr at the initiation step (MPa√m)",
                                   CheckKind::Computed},
                                  slab_run);
    if (!r) {
        out.push_back(missing({"k_over_sigma", "K_I/σ", CheckKind::Computed}, run));
        out.push_back(ki);
        return out;
    }
    const Scene& sc = r->scene();
    const double sigma_unit = load_value(sc, Load::Kind::Traction); // σ at load factor 1
    const std::string res = fmt::format("2D plane strain, dx = {:g} mm, m = 3", dx * 1e3);
    const Reference ref = edge_k_reference(fem);
    std::vector<double> ratios;
    const auto sides = contour_sides(*r);
    for (std::size_t k = 0; k < sides.size(); ++k) {
        const double ratio = k_over_sigma(*r, k, sigma_unit);
        ratios.push_back(ratio);
        const std::string side = fmt::format("{:g}", sides[k] * 1e3);
        Check ch = relative({"k_over_sigma.2r" + side + "mm", "K_I/σ, 2r = " + side + " mm",
                             CheckKind::Computed, run},
                            ratio, ref, kEdge.k_tolerance,
                            "twice the largest error measured at dx = 2 mm (−0.53 %, 2r = 20 "
                            "mm; −0.29 % at 1 mm): a doubled discretisation error fails");
        ch.resolution = res;
        ch.figure = "k_vs_load";
        ch.primary = k == kEdge.k_contour;
        out.push_back(ch);
    }
    const auto [lo, hi] = std::minmax_element(ratios.begin(), ratios.end());
    const double mean = std::accumulate(ratios.begin(), ratios.end(), 0.0) / ratios.size();
    Check spread = at_most({"contour_spread", "contour spread of K_I/σ", CheckKind::Consistency, run},
                           (*hi - *lo) / std::abs(mean), kEdge.spread_tolerance,
                           "path independence: J does not depend on the contour",
                           "measured 0.24 % at dx = 2 mm and 0.07 % at 1 mm; the exact "
                           "Williams field spreads ≤ 0.2 % (mode I) over 2r = 2δ … 12δ");
    spread.resolution = res;
    spread.figure = "path_independence";
    out.push_back(spread);

    out.push_back(ki);
    if (fem) {
        // The reference itself: its change between the two finest levels bounds its own
        // error, and must stay below a tenth of the PD tolerance it supports.
        Check conv = at_most(
            {"fem_convergence", "deal.II F change between the two finest levels",
             CheckKind::Consistency, kEdgeCrackFem},
            std::abs(fem->result["final"].value("F_change_from_previous_level", NAN)),
            0.1 * kEdge.k_tolerance, "mesh convergence of the reference",
            "a tenth of the K/σ tolerance it supports (1 %)");
        out.push_back(conv);
    }
    return out;
}

std::vector<CostPoint> edge_cost_points(const Runs& runs, Level level) {
    std::vector<CostPoint> out;
    std::vector<double> dxs = kEdge.dx(level);
    if (level == Level::Full) dxs.push_back(2e-3); // the slab's (model equivalence)
    // (run name, family): the default model in 2D and in the slab, and 2D with linear
    // kinematics.
    std::vector<std::pair<std::string, std::string>> pd_runs;
    auto add = [&](const std::string& name, const std::string& family) {
        for (const auto& p : pd_runs)
            if (p.first == name) return;
        pd_runs.push_back({name, family});
    };
    for (PdModel model : {PdModel::PlaneStrain, PdModel::Slab})
        for (double dx : dxs)
            add(edge_crack_run(model, dx, level).name, fmt::format("PD {}", model_name(model)));
    for (double dx : kEdge.dx(level))
        add(edge_crack_linear_run(dx, level).name,
            fmt::format("PD {}, linear kinematics", model_name(PdModel::PlaneStrain)));
    // K_Icr against LEFM's K_f (the scene's input toughness), contour 2r = 40 mm: its error
    // includes the one load step by which K at the initiation step overestimates it.
    const std::string qk = "edge crack K_Icr / K_f";
    for (const auto& [name, family] : pd_runs) {
        const RunOutcome* r = get(runs, name);
        if (!r) continue;
        const double sigma_unit = load_value(r->scene(), Load::Kind::Traction);
        const auto sides = contour_sides(*r);
        if (sides.size() <= kEdge.k_contour) continue;
        const double K_f = r->scene().material.K_f;
        const InitiationK ik = initiation_k(*r, k_over_sigma(*r, kEdge.k_contour, sigma_unit), sigma_unit);
        CostPoint p{qk, name, family + ", m = 3", ik.K / K_f - 1,
                    {K_f, "LEFM: initiation at K_I = K_f, the scene's input toughness"}, NAN};
        p.options["contour 2r"] = fmt::format("{:g} mm", sides[kEdge.k_contour] * 1e3);
        out.push_back(p);
    }
    for (const auto& [name, family] : pd_runs)
        append(out, edge_k_points(runs, name, family + ", m = 3"));
    append(out, edge_fem_points(runs));
    return out;
}

} // namespace

std::vector<CostPoint> edge_k_points(const Runs& runs, const std::string& run,
                                     const std::string& family, const std::string& quantity) {
    const RunOutcome* fem = get(runs, kEdgeCrackFem);
    const RunOutcome* r = get(runs, run);
    if (!fem || !r) return {};
    const Reference ref = edge_k_reference(fem);
    const double ref_error =
        std::abs(fem->result["final"].value("F_change_from_previous_level", NAN));
    const double sigma_unit = load_value(r->scene(), Load::Kind::Traction);
    return contour_points(*r, run, quantity, family, ref, ref_error, [&](std::size_t k) {
        return std::abs(k_over_sigma(*r, k, sigma_unit) / ref.value - 1);
    });
}

std::vector<CostPoint> edge_fem_points(const Runs& runs) {
    std::vector<CostPoint> out;
    const RunOutcome* fem = get(runs, kEdgeCrackFem);
    if (!fem) return out;
    const auto& final = fem->result["final"];
    const Reference ref = edge_k_reference(fem);
    const double ref_error = std::abs(final.value("F_change_from_previous_level", NAN));
    // K/σ is F σ√(πa): the levels' K/σ errors are their F errors.
    const double F_ref = final["F"].get<double>();
    for (const auto& l : fem->result["levels"]) {
        const bool finest = l["level"] == final["level"];
        out.push_back(CostPoint{kEdgeKQuantity, kEdgeCrackFem, "deal.II Q2, tip-graded",
                                std::abs(l["F"].get<double>() / F_ref - 1), ref, ref_error}
                          .at_level(fmt::format("level {}", l["level"].get<int>()),
                                    l["n_dofs"].get<double>(), l["seconds"].get<double>(), finest));
    }
    return out;
}

Case edge_crack() {
    Case c;
    c.name = "edge_crack";
    c.description =
        "Quasi-static edge crack, 200 × 200 mm, a = 40 mm (docs/scenes.md §1, paper Fig. 5)";
    c.runs = edge_runs;
    c.checks = edge_checks;
    c.cost_points = edge_cost_points;
    return c;
}

} // namespace perisif::verification
