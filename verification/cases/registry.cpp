// Every case and study of the campaigns, in the order the report lists them.
#include "verification/cases/cases.hpp"
#include "verification/studies/studies.hpp"

namespace perisif::verification {

const std::vector<Case>& cases() {
    static const std::vector<Case> all = {edge_crack(),
                                          kalthoff_winkler(),
                                          pressurized_crack(),
                                          centre_crack(),
                                          stability_time_step(),
                                          stability_horizon(),
                                          stability_contour_size(),
                                          stability_rate(),
                                          stability_fem(),
                                          stability_critical_stretch(),
                                          stability_surface(),
                                          tip_weakening_study(),
                                          stiff_material_study(),
                                          pressurized_k_convergence_study(),
                                          absorbing_box_study(),
                                          dimension_study(),
                                          model_equivalence_study()};
    return all;
}

} // namespace perisif::verification
