// Quasi-static centre crack under remote tension: K_I of each contour against deal.II's K_I of
// the same square plate. By superposition the remote traction σ gives the crack the K of the
// same plate, its edges free, with the pressure σ on both crack faces (the uniform field
// σ_yy = σ has none), which is what the pressurised-crack reference solves (a quarter model).
// Tada's factor, for an infinitely long strip, stands beside it: the square plate's F is 0.7 %
// higher (measured by deal.II, 1.0133 against 1.0060 at 2a/W = 0.1).
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "analytical/analytical.hpp"
#include "perisif/build_info.hpp"
#include "verification/cases/case_support.hpp"
#include "verification/cases/cases.hpp"

namespace perisif::verification {
namespace {

struct CentreCrack {
    std::string scene = "centre_crack.toml";
    /// The checks read dx = 0.2 mm; 0.4 mm (contours 2r = 2.4 mm = 2δ and up) is the coarser
    /// point of the accuracy-against-cost chart.
    double dx = 0.2e-3, coarser_dx = 0.4e-3;
    /// Twice the largest error measured at dx = 0.2 mm against the full campaign's finest
    /// deal.II level (−0.10 %, 2r = 2.4 mm), plus the reference's own change between its two
    /// finest levels (0.03 %), rounded up. (Against Tada the same runs read +0.65 to +0.68 %: the
    /// strip's F, not the plate's.)
    double tolerance = 0.003;
    /// The deal.II mesh, scaled to the crack's half-length a: tip cells a/40, cells at most W/40,
    /// 6 geometric refinements within a/7.5 of the tip (measured: K_I/p changes 0.04, 0.03,
    /// 0.02 % from level to level).
    double h_tip_over_a = 1.0 / 40, h_max_over_w = 1.0 / 40, tip_radius_over_a = 1 / 7.5;
    int tip_refinements = 6;
};
const CentreCrack kCc;

std::string num(double v) {
    return fmt::format("{:.17g}", v);
}

/// deal.II's K of the same plate (see the top of this file): K_I/p of the finest level × σ.
Reference fem_reference(const RunOutcome& fem, const Scene& sc) {
    return {fem.result["final"]["K_I_over_p"].get<double>() * load_value(sc, Load::Kind::Traction),
            "deal.II, the same square plate with σ on the crack faces (superposition), finest level (" +
                kCentreCrackFem + ")"};
}

/// σ sqrt(πa) F(2a/W) of the run's own scene, F for an infinitely long strip.
double tada_k(const Scene& sc) {
    const double a = 0.5 * notch_length(sc), W = sc.geometry.size[0];
    return load_value(sc, Load::Kind::Traction) * std::sqrt(kPi * a) *
           analytical::tada_centre_factor(2 * a / W);
}

std::vector<Check> centre_checks(const Runs& runs, Level) {
    std::vector<Check> out;
    const std::string run = pd_name("centre_crack", kCc.dx, 3);
    const RunOutcome* r = get(runs, run);
    const RunOutcome* fem = get(runs, kCentreCrackFem);
    if (!r || !fem)
        return std::vector<Check>{missing({"k", "K_I", CheckKind::Computed}, !r ? run : kCentreCrackFem)};
    const Reference ref = fem_reference(*fem, r->scene());
    const double K_tada = tada_k(r->scene());
    for (const auto& k : r->result["jintegral"]["last"]) {
        const double side = k["side"].get<double>();
        const std::string s = fmt::format("{:g}", side * 1e3);
        Check ch = relative({"k.2r" + s + "mm", "K_I, 2r = " + s + " mm", CheckKind::Computed, run},
                            k["K_I"].get<double>(), ref, kCc.tolerance,
                            "twice the largest error measured at dx = 0.2 mm against deal.II "
                            "(−0.10 %), plus the reference's own change between its finest levels");
        ch.alternatives.push_back(
            {"K against Tada's factor for an infinitely long strip, relative (the square plate's F "
             "is 0.7 % higher)",
             k["K_I"].get<double>() / K_tada - 1});
        ch.resolution = fmt::format("2D plane strain, dx = {:g} mm, m = 3", kCc.dx * 1e3);
        ch.figure = "k_vs_load";
        ch.primary = side > 4e-3 && side < 5e-3;
        out.push_back(ch);
    }
    return out;
}

/// Every contour of both runs against deal.II (one family per contour), and deal.II's levels
/// against its finest.
std::vector<CostPoint> centre_cost_points(const Runs& runs, Level) {
    std::vector<CostPoint> out;
    const RunOutcome* fem = get(runs, kCentreCrackFem);
    if (!fem) return out;
    const auto& final = fem->result["final"];
    const double ref_error = std::abs(final.value("K_I_change_from_previous_level", NAN));
    for (double dx : {kCc.coarser_dx, kCc.dx}) {
        const std::string run = pd_name("centre_crack", dx, 3);
        const RunOutcome* r = get(runs, run);
        if (!r) continue;
        const Reference ref = fem_reference(*fem, r->scene());
        const auto& last = r->result["jintegral"]["last"];
        append(out, contour_points(*r, run, "centre crack K_I", "PD 2D plane strain, m = 3", ref, ref_error,
                                   [&](std::size_t k) {
                                       return k < last.size() && last[k].value("valid", true)
                                                  ? std::abs(last[k]["K_I"].get<double>() / ref.value - 1)
                                                  : NAN;
                                   }));
    }
    const double ref_k_over_p = final["K_I_over_p"].get<double>();
    for (const auto& l : fem->result["levels"]) {
        const bool finest = l["level"] == final["level"];
        out.push_back(CostPoint{"centre crack K_I", kCentreCrackFem, "deal.II Q2, tip-graded",
                                std::abs(l["K_I_over_p"].get<double>() / ref_k_over_p - 1),
                                {NAN, "deal.II, finest level (" + kCentreCrackFem + ")"}, ref_error}
                          .at_level(fmt::format("level {}", l["level"].get<int>()),
                                    l["n_dofs"].get<double>(), l["seconds"].get<double>(), finest));
    }
    return out;
}

} // namespace

RunSpec centre_crack_fem_run(Level level) {
    // The pressurised crack's reference program on the centre crack's plate, crack and σ, read
    // from centre_crack.toml: the whole faces loaded, the mesh scaled to the crack.
    const Scene s = load_scene(std::filesystem::path(build_info::source_dir) / "verification" /
                               "scenes" / kCc.scene);
    const Notch& n = s.geometry.notches.front();
    const double a = 0.5 * notch_length(s), W = s.geometry.size[0];
    const auto pair = [](double x, double y) { return fmt::format("[{}, {}]", num(x), num(y)); };
    std::vector<std::string> sides;
    for (double side : s.jintegral.contours)
        sides.push_back(num(side));
    const std::string contours = fmt::format("[{}]", fmt::join(sides, ", "));
    std::vector<Override> o = {
        {"geometry.size", pair(s.geometry.size[0], s.geometry.size[1])},
        {"geometry.notch[0].start", pair(n.start[0], n.start[1])},
        {"geometry.notch[0].end", pair(n.end[0], n.end[1])},
        {"discretization.dx", num(s.discretization.dx)},
        {"set[0].range", pair(0.0, 2 * a)},
        {"load[0].value", num(load_value(s, Load::Kind::Traction))},
        {"jintegral.contours", contours},
        {"jintegral.reference_point", pair(s.jintegral.reference_point[0], s.jintegral.reference_point[1])},
        {"fem.contours", contours},
        {"fem.static.h_tip", num(kCc.h_tip_over_a * a)},
        {"fem.static.h_max", num(kCc.h_max_over_w * W)},
        {"fem.static.tip_radius", num(kCc.tip_radius_over_a * a)},
        {"fem.static.tip_refinements", fmt::format("{}", kCc.tip_refinements)},
        {"fem.static.levels", level == Level::Full ? "[0, 1, 2, 3]" : "[0, 1, 2]"}};
    return {kCentreCrackFem, RunSpec::Method::FemPressurized, "pressurized_crack.toml", o, 0, 0};
}

Case centre_crack() {
    Case c;
    c.name = "centre_crack";
    c.description = "Centre crack 2a/W = 0.1 under remote tension, quasi-static (FIRE), three contours";
    c.runs = [](Level level) {
        return std::vector<RunSpec>{
            pd("centre_crack", kCc.scene, kCc.coarser_dx, 3, edge_row_sets(kCc.scene, kCc.coarser_dx)),
            pd("centre_crack", kCc.scene, kCc.dx, 3, edge_row_sets(kCc.scene, kCc.dx)),
            centre_crack_fem_run(level)};
    };
    c.checks = centre_checks;
    c.cost_points = centre_cost_points;
    return c;
}

} // namespace perisif::verification
