// result.json pieces shared by the FEM programs (see fem_json.hpp).
#include "fem_json.hpp"

#include <algorithm>
#include <cmath>

namespace perisif::fem {

using nlohmann::json;

json ring_json(const RingResult& r) {
    return {{"side", r.side},
            {"K_I", r.K_I},
            {"K_II", r.K_II},
            {"J", r.J},
            {"K_from_J", r.K_from_J},
            {"reaches_loaded_face", r.reaches_loaded_face},
            {"K_I_face_term", r.K_I_face}};
}

double energy_balance_error(const DynamicRunResult& r) {
    const std::size_t n = r.t.size();
    return r.work[n - 1] != 0 ? (r.kinetic[n - 1] + r.strain[n - 1] - r.work[n - 1]) / r.work[n - 1]
                              : 0.0;
}

json dynamic_run_json(const DynamicRunResult& r) {
    return {{"label", r.label},
            {"h", r.h},
            {"dt", r.dt},
            {"dt_stable", r.dt_stable},
            {"n_cells", r.n_cells},
            {"n_dofs", r.n_dofs},
            {"n_steps", r.n_steps},
            {"seconds", r.seconds},
            {"energy_balance_error", energy_balance_error(r)},
            {"t", r.t}};
}

json material_json(const ElasticMaterial& m) {
    return {{"E", m.E},
            {"nu", m.nu},
            {"rho", m.rho},
            {"plane", m.plane_stress ? "stress" : "strain"},
            {"E_prime", m.E_prime()},
            {"c_d", m.c_d()},
            {"c_s", m.wave_speeds().c_s}};
}

std::vector<double> ring_mean(const std::vector<std::vector<double>>& K) {
    std::vector<double> out(K.empty() ? 0 : K.front().size(), 0.0);
    for (const auto& ring : K)
        for (std::size_t i = 0; i < out.size(); ++i)
            out[i] += ring[i] / K.size();
    return out;
}

double ring_spread(const std::vector<std::vector<double>>& K, std::size_t i) {
    double lo = K.front()[i], hi = lo, sum = 0;
    for (const auto& ring : K) {
        lo = std::min(lo, ring[i]);
        hi = std::max(hi, ring[i]);
        sum += ring[i];
    }
    return (hi - lo) / std::abs(sum / K.size());
}

} // namespace perisif::fem
