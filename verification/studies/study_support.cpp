#include "verification/studies/study_support.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace perisif::verification {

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

std::vector<double> sides_at_least(std::vector<double> sides, double min_side) {
    std::erase_if(sides, [&](double s) { return s < min_side * (1 - 1e-12); });
    return sides;
}

double json_number(const nlohmann::json& j, const char* key) {
    return j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN;
}

RunSpec edge_elastic(const std::string& base, double dx, double m, std::vector<double> sides,
                     double min_side_over_delta) {
    return pd(base, "edge_crack.toml", dx, m,
              {{"solver.load_increment", "1"},
               {"solver.load_steps", "1"},
               {"fracture.enabled", "false"},
               {"jintegral.contours", contour_list(sides)},
               {"jintegral.min_side_over_delta", fmt::format("{:g}", min_side_over_delta)}});
}

PressurizedRun variant(const VariantModel& vm, const std::string& name, double t0,
                       std::vector<Override> extra) {
    return {vm.model, vm.dx, t0, name, std::move(extra)};
}

const std::vector<std::string> kMetricColumns = {"first bond (ms)",   "t_i (ms)",
                                                 "Δt_f (ms)",         "K_Icr (MPa√m)",
                                                 "mean K_Id (MPa√m)", "speed (m/s)"};

StudyTable::Row metrics_row(const Runs& runs, const std::string& name, double dx,
                            std::string parameter) {
    StudyTable::Row row{std::move(parameter), {}, false, ""};
    if (const RunOutcome* r = get(runs, name)) {
        const PressurizedMetrics p = pressurized_metrics(*r, dx);
        row.values = {p.t_first_bond * 1e3, p.t_init * 1e3, p.dt_f * 1e3,
                      p.K_Icr / 1e6,        p.K_Id / 1e6,   p.speed};
        row.works = std::isfinite(p.t_init);
        row.note = p.branched ? fmt::format("branched at {:.3g} ms", p.t_branch * 1e3) : "";
    } else {
        row.values.assign(6, NAN);
        row.note = "run missing or failed";
    }
    return row;
}

} // namespace perisif::verification
