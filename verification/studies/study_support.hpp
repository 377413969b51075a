#pragma once
// What the studies (one file each in verification/studies/) share: table notes, contour lists,
// the one-step elastic edge crack, and the pressurized-crack variants of the paper's Fig. 19.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "verification/cases/case_support.hpp"
#include "verification/cases/cases.hpp"

namespace perisif::verification {

inline const std::vector<Level> kStabilityLevels = {Level::Stability};

/// The outcome's failure text (or status) for a table note.
std::string failure_note(const Runs& runs, const std::string& name);
/// "[a, b, …]" with full precision, for a jintegral.contours override.
std::string contour_list(const std::vector<double>& sides);
/// The sides of `sides` at least `min_side` wide.
std::vector<double> sides_at_least(std::vector<double> sides, double min_side);
/// A number of a result.json object, NaN if absent or not a number.
double json_number(const nlohmann::json& j, const char* key);

/// One elastic load step of the edge crack (σ = 1 MPa, fracture off): K/σ per contour.
RunSpec edge_elastic(const std::string& base, double dx, double m, std::vector<double> sides,
                     double min_side_over_delta = 2);

// The pressurized-crack variants of the paper's Fig. 19 (full campaign): in the paper's model,
// the 3D slab at dx = 0.1 m, and in 2D at dx = 0.05 m beside it.
struct VariantModel {
    PdModel model;
    double dx;
};
inline const std::vector<VariantModel> kVariantModels = {{PdModel::Slab, 0.1},
                                                         {PdModel::PlaneStrain, 0.05}};
inline const std::vector<double> kVariantT0 = {10e-3, 1e-3};
/// A rate run of the base scene (variant "") or of a variant with `extra` overrides.
PressurizedRun variant(const VariantModel& vm, const std::string& name, double t0,
                       std::vector<Override> extra = {});
/// A Table-2 row (first bond, t_i, Δt_f, K_Icr, mean K_Id, speed) for one run.
StudyTable::Row metrics_row(const Runs& runs, const std::string& name, double dx,
                            std::string parameter);
extern const std::vector<std::string> kMetricColumns;

} // namespace perisif::verification
