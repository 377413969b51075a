#pragma once
// result.json pieces shared by the FEM programs' mains (no deal.II).
#include "fem_problem.hpp"

#include <nlohmann/json.hpp>

#include <vector>

namespace perisif::fem {

/// One ring: side, K_I, K_II, J, sqrt(E' J), and whether its q reaches a loaded crack face (with
/// that face term's share of K_I).
nlohmann::json ring_json(const RingResult& r);

/// E, ν, ρ, the plane, E' and the wave speeds of the 2D problem.
nlohmann::json material_json(const ElasticMaterial& m);

/// The run's energy balance at its last sample: (kinetic + strain − work)/work, 0 without work.
double energy_balance_error(const DynamicRunResult& r);

/// What every elastodynamic run writes of itself: its label, mesh and time step, cost, energy
/// balance and sample times (each program adds its K histories).
nlohmann::json dynamic_run_json(const DynamicRunResult& r);

/// Ring mean of K[ring][sample] at every sample.
std::vector<double> ring_mean(const std::vector<std::vector<double>>& K);

/// (max − min)/|mean| over the rings at sample i.
double ring_spread(const std::vector<std::vector<double>>& K, std::size_t i);

} // namespace perisif::fem
