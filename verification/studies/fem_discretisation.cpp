// The deal.II references' own failure map.
//   Edge crack: degree 1 and 2, tip refinements 0, 2, 4, 6 on the coarse mesh (level 0); error
//   of F against the converged scene run (levels 0–3, degree 2, 10 tip refinements).
//   Kalthoff–Winkler: single meshes of 5, 2.5, 1.25 and 1 mm cells (degree 2), RMS K_II error
//   against the 0.5 mm run. Works: 2 % (static), 10 % of the peak (dynamic, as the PD criterion).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "verification/studies/studies.hpp"
#include "verification/studies/study_support.hpp"

namespace perisif::verification {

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

std::vector<RunSpec> fem_runs(Level) {
    std::vector<RunSpec> r{edge_crack_fem_run(Level::Stability), kalthoff_fem_run(Level::Stability),
                           kalthoff_impact_fem_run(Level::Stability)};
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
}

std::vector<Check> fem_checks(const Runs& runs, Level) {
    // Quadratic elements on the scene's tip-refined mesh must be converged already on the
    // coarse level: within a tenth of the PD tolerance this reference supports (1 %).
    const std::string run = fem_static_run({2, 6});
    const What what{"q2_tip6_level0", "deal.II F, degree 2, 6 tip refinements, level 0",
                    CheckKind::Consistency, run};
    const RunOutcome* ref = get(runs, kEdgeCrackFem);
    const RunOutcome* r = get(runs, run);
    if (!ref || !r) return std::vector<Check>{missing(what, !ref ? kEdgeCrackFem : run)};
    return std::vector<Check>{relative(what, r->result["final"]["F"].get<double>(),
                                       {ref->result["final"]["F"].get<double>(),
                                        "deal.II converged run (" + kEdgeCrackFem + ")"},
                                       0.001,
                                       "a tenth of the PD K/σ tolerance it supports (1 %); "
                                       "measured −0.03 %")};
}

std::vector<StudyTable> fem_tables(const Runs& runs, Level) {
    std::vector<StudyTable> out;
    StudyTable st{"fem_edge_crack",
                  "deal.II edge crack: element degree and tip refinement (level 0)",
                  "deal.II interaction integral",
                  "degree, tip refinements",
                  {"dofs", "F", "F error (%)", "ring spread (%)"},
                  {},
                  "F within 2 % of the converged run"};
    const RunOutcome* ref = get(runs, kEdgeCrackFem);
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
    const RunOutcome* kref = get(runs, kKalthoffFem);
    for (double h : kFemKwCells) {
        StudyTable::Row row{fmt::format("{:g}", h * 1e3), {NAN}, false, ""};
        const RunOutcome* r = get(runs, fem_kw_run(h));
        if (r && kref) {
            row.values = {100 * rms_difference(fem_kii(*r), fem_kii(*kref), kKalthoffWindow)};
            row.works = row.values[0] < 10;
        } else {
            row.note = failure_note(runs, r ? kKalthoffFem : fem_kw_run(h));
        }
        dy.rows.push_back(row);
    }
    out.push_back(dy);
    return out;
}

/// The campaign's deal.II points: the converged references' levels (the PD studies' points are
/// charted against them) and the single-mesh variants above, each against its reference.
std::vector<CostPoint> fem_cost_points(const Runs& runs, Level) {
    std::vector<CostPoint> out;
    append(out, edge_fem_points(runs));
    append(out, kw_kii_fem_points(runs));
    append(out, kw_initiation_fem_points(runs));
    const RunOutcome* ref = get(runs, kEdgeCrackFem);
    const RunOutcome* kref = get(runs, kKalthoffFem);
    for (const FemVariant& v : kFemStatic) {
        const RunOutcome* r = get(runs, fem_static_run(v));
        if (!ref || !r) continue;
        const auto& f = r->result["final"];
        // K/σ = F σ√(πa): the error of K/σ is the error of F.
        const double F_ref = ref->result["final"]["F"].get<double>();
        CostPoint p{kEdgeKQuantity, fem_static_run(v),
                    fmt::format("deal.II Q{}, level 0, tip refinements", v.degree),
                    std::abs(f["F"].get<double>() / F_ref - 1),
                    {ref->result["final"]["K_I_over_sigma"].get<double>(),
                     "deal.II converged run (" + kEdgeCrackFem + ")"},
                    NAN};
        const auto& l = r->result["levels"].front();
        out.push_back(std::move(p).at_level(fmt::format("tip {}", v.tip_refinements),
                                            l["n_dofs"].get<double>(), l["seconds"].get<double>(),
                                            false));
    }
    for (double h : kFemKwCells) {
        const RunOutcome* r = get(runs, fem_kw_run(h));
        if (!kref || !r) continue;
        const auto& run = r->result["runs"].front();
        CostPoint p{kKwKiiQuantity, fem_kw_run(h), "deal.II Q2, uniform, single mesh",
                    rms_difference(fem_kii(*r), fem_kii(*kref), kKalthoffWindow),
                    {NAN, "deal.II elastodynamic, finest mesh (" + kKalthoffFem + ")"}, NAN};
        out.push_back(std::move(p).at_level(fmt::format("h{:g}mm", h * 1e3), run.value("n_dofs", NAN),
                                            run.value("seconds", NAN), false));
    }
    return out;
}

} // namespace

Case stability_fem() {
    Case c;
    c.name = "stability_fem";
    c.description = "Where the deal.II references fail: degree, tip refinement, cell size";
    c.levels = kStabilityLevels;
    c.runs = fem_runs;
    c.checks = fem_checks;
    c.tables = fem_tables;
    c.cost_points = fem_cost_points;
    return c;
}

} // namespace perisif::verification
