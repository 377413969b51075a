#pragma once
// Named particle sets and the loads on them: prescribed velocity, traction (as a body force on
// the boundary layer with the exact total force), crack-face pressure, symmetry and fixed
// constraints, each scaled by its time profile (or by the quasi-static load factor).
#include <vector>

#include "lps/model.hpp"

namespace perisif {

/// The particles of a set (existing particles only), in index order.
std::vector<std::size_t> select_set(const Model& m, const Scene& scene, const ParticleSet& set);

/// One load bound to its particles, with the body-force density per unit value precomputed.
struct BoundLoad {
    Load load;
    std::vector<std::size_t> particles;
    /// Traction/pressure: body force density per unit of load value, per particle and component.
    std::vector<std::array<double, 3>> unit_force;
    double total_force_per_value = 0; ///< |Σ b V| per unit value (checked by a test)
};

struct LoadSet {
    std::vector<BoundLoad> loads;
    /// Constrained components: mask[c][i] = 1 when velocity component c of i is prescribed.
    std::array<std::vector<uint8_t>, 3> constrained;
    bool has_velocity = false;

    /// b = Σ value·f(t)·unit_force (or value·λ in quasi-static when factor is given).
    void body_force(Model& m, double scale_time, std::optional<double> factor = std::nullopt) const;
    /// Sets the prescribed velocity components at time t (0 for fixed/symmetry).
    void prescribe_velocity(Model& m, double t) const;
    /// Zeroes the constrained components of a vector field (FIRE velocities, residuals).
    void zero_constrained(VecField& v) const;
};

/// Binds every load of the scene; throws SceneError for a set that selects no particle.
LoadSet bind_loads(const Model& m, const Scene& scene);

} // namespace perisif
