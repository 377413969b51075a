// Quasi-static centre crack under remote tension: K_I of each contour against σ sqrt(πa) F(2a/W)
// with Tada's centre-crack factor (reference/analytical), every constant from the run's scene.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "analytical/analytical.hpp"
#include "verification/cases/case_support.hpp"
#include "verification/cases/cases.hpp"

namespace perisif::verification {
namespace {

struct CentreCrack {
    std::string scene = "centre_crack.toml";
    /// The checks read dx = 0.2 mm; 0.4 mm (contours 2r = 2.4 mm = 2δ and up) is the coarser
    /// point of the accuracy-against-cost chart.
    double dx = 0.2e-3, coarser_dx = 0.4e-3;
    /// Twice the error measured at dx = 0.2 mm (+0.7 %); Tada's factor is exact to 0.1 % at
    /// 2a/W = 0.1 (Tada, Paris & Irwin), so the tolerance is the PD discretisation's.
    double tolerance = 0.015;
    double tada_accuracy = 0.001;
};
const CentreCrack kCc;

/// σ sqrt(πa) F(2a/W) of the run's own scene.
Reference tada_reference(const Scene& sc) {
    const double a = 0.5 * notch_length(sc), W = sc.geometry.size[0];
    const double sigma = load_value(sc, Load::Kind::Traction);
    return {sigma * std::sqrt(kPi * a) * analytical::tada_centre_factor(2 * a / W),
            fmt::format("σ sqrt(πa) F(2a/W), Tada's centre-crack factor, 2a/W = {:g} "
                        "(reference/analytical)",
                        2 * a / W)};
}

std::vector<Check> centre_checks(const Runs& runs, Level) {
    std::vector<Check> out;
    const std::string run = pd_name("centre_crack", kCc.dx, 3);
    const RunOutcome* r = get(runs, run);
    if (!r) return std::vector<Check>{missing({"k", "K_I", CheckKind::Computed}, run)};
    const Reference ref = tada_reference(r->scene());
    for (const auto& k : r->result["jintegral"]["last"]) {
        const double side = k["side"].get<double>();
        const std::string s = fmt::format("{:g}", side * 1e3);
        Check ch = relative({"k.2r" + s + "mm", "K_I, 2r = " + s + " mm", CheckKind::Computed, run},
                            k["K_I"].get<double>(), ref, kCc.tolerance,
                            "twice the error measured at dx = 0.2 mm (+0.7 %); Tada's factor "
                            "is exact to 0.1 % here");
        ch.resolution = fmt::format("2D plane strain, dx = {:g} mm, m = 3", kCc.dx * 1e3);
        ch.figure = "k_vs_load";
        ch.primary = side > 4e-3 && side < 5e-3;
        out.push_back(ch);
    }
    return out;
}

/// Every contour of both runs against Tada (one family per contour).
std::vector<CostPoint> centre_cost_points(const Runs& runs, Level) {
    std::vector<CostPoint> out;
    for (double dx : {kCc.coarser_dx, kCc.dx}) {
        const std::string run = pd_name("centre_crack", dx, 3);
        const RunOutcome* r = get(runs, run);
        if (!r) continue;
        const Reference ref = tada_reference(r->scene());
        const auto& last = r->result["jintegral"]["last"];
        append(out, contour_points(*r, run, "centre crack K_I", "PD 2D plane strain, m = 3", ref,
                                   kCc.tada_accuracy, [&](std::size_t k) {
                                       return k < last.size() && last[k].value("valid", true)
                                                  ? std::abs(last[k]["K_I"].get<double>() / ref.value - 1)
                                                  : NAN;
                                   }));
    }
    return out;
}

} // namespace

Case centre_crack() {
    Case c;
    c.name = "centre_crack";
    c.description = "Centre crack 2a/W = 0.1 under remote tension, quasi-static (FIRE), three contours";
    c.runs = [](Level) {
        return std::vector<RunSpec>{
            pd("centre_crack", kCc.scene, kCc.coarser_dx, 3, edge_row_sets(kCc.scene, kCc.coarser_dx)),
            pd("centre_crack", kCc.scene, kCc.dx, 3, edge_row_sets(kCc.scene, kCc.dx))};
    };
    c.checks = centre_checks;
    c.cost_points = centre_cost_points;
    return c;
}

} // namespace perisif::verification
