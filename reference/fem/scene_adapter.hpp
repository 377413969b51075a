#pragma once
// Scene → finite-element problem. The FEM programs read the same TOML scene as the peridynamic
// solver (geometry, material, sets, loads, [jintegral] contours) plus their own [fem] table,
// which is validated here exactly like the rest of the scene: an unknown, missing, mistyped or
// out-of-range key is a perisif::SceneError naming the file, line and key.
//
// [fem] keys of the static edge-crack reference (defaults in brackets):
//   degree [2]            element degree (1..4)
//   coarse_cell [a/4]     edge of the coarse cells, m
//   levels [[0,1,2,3]]    global refinements of the convergence study, increasing
//   tip_refinements [6]   geometric refinement cycles toward the tip
//   tip_radius [a/2]      radius refined by the first cycle, m (halved every cycle)
//   linear_solver ["direct"]  "direct" (UMFPACK) or "cg" (CG + SSOR)
// [fem] keys of the elastodynamic reference:
//   degree [2]
//   cell_sizes [[2e-3,1e-3,5e-4]]  uniform cell sizes of the study, m, decreasing; each must
//                                  divide the crack length, the ligament and both heights
//   end_time [30e-6]       s
//   sample_interval [0.1e-6]   s between K(t) samples (Δt divides it)
//   dt_safety [0.9]        fraction of the element stability bound
//   dt_halving [true]      rerun the finest mesh with Δt/2
//   report_times [[20e-6, 25e-6]]  s
//   field_interval [0]     s between .vtu frames of the finest run (0: first and last)
// Both:
//   contours [jintegral.contours]  ring sides 2r, m
//   ring_width [0.5]       fraction of r over which q falls from 1 to 0
//   write_fields [true]    .vtu output
//
// The pressurised centre crack (docs/scenes.md §3; perisif_fem_pressurized and
// perisif_fem_pressurized_ramps) reads [fem] contours and ring_width as above, and one subtable
// per program; both programs validate both subtables, so a misspelt key fails either.
// Quarter model: the scene's body must be symmetric about the crack's mid-perpendicular and about
// the crack plane, and the pressure's range symmetric about the crack centre. Mesh: a tensor grid
// graded toward the tip (fem_problem.hpp, CoarseGrid).
// [fem.static]:
//   degree [2], levels [[0,1,2]], linear_solver ["direct"]
//   h_tip [a/50]  growth [1.2]  h_max [a/3]   the graded coarse grid
//   tip_refinements [4]  tip_radius [a/10]    geometric cycles toward the tip (hanging nodes)
// [fem.dynamic]:
//   degree [2], levels [[0,1,2]], dt_safety [0.9], dt_halving [true], field_interval [0],
//   write_fields [true]
//   h_tip [a/40]  growth [1.2]  h_max [a/3]   the graded coarse grid (no hanging nodes)
//   end_time [solver.end_time], sample_interval [end_time/2000]
//   ramp_times [[the scene's t0]]  ramp durations t0 of the ramp-hold loads, s; each a multiple
//                                  of sample_interval
//   window_factor [1.5]            K(t) of each ramp is compared up to window_factor × t_f
#include "fem_problem.hpp"
#include "scene/scene.hpp"

namespace perisif::fem {

struct StaticSetup {
    StaticProblem problem;
    StaticOptions options;
    bool write_fields = true;
};

struct DynamicSetup {
    DynamicProblem problem;
    DynamicOptions options;
    bool write_fields = true;
    double K_f = 0, G_c = 0; ///< the scene's material toughness (0: not given)
};

StaticSetup static_setup(const Scene& scene);
DynamicSetup dynamic_setup(const Scene& scene);

/// The pressurised centre crack as a quarter model: x >= x_c (the crack centre), y >= the crack
/// plane, u_x = 0 on x = x_c, u_y = 0 on the ligament, the pressure on the upper face over
/// x_c <= x <= x_c + b.
struct PressurizedCrack {
    double a = 0;        ///< crack half-length, m
    double b = 0;        ///< half-length of the loaded part, centred on the crack, m
    double pressure = 0; ///< the scene's load value P0, Pa
    Profile profile;     ///< the scene's load profile
    double K_f = 0;      ///< the scene's material.K_f, Pa m^½ (0: not given)
    /// K_I of the same crack and load in an infinite plate (Tada, Paris & Irwin, crack faces
    /// loaded over |x| < b): 2 p sqrt(a/π) arcsin(b/a), per unit p.
    double infinite_plate_K_over_p() const;
};

struct PressurizedStaticSetup {
    PressurizedCrack crack;
    StaticSetup setup;
};

struct PressurizedDynamicSetup {
    PressurizedCrack crack;
    /// The scene's problem (its own load profile); unit_rate_ramp() gives the run of the study.
    DynamicSetup setup;
    std::vector<double> ramp_times; ///< t0 of the ramp-hold loads, s
    double window_factor = 1.5;
};

PressurizedStaticSetup pressurized_static_setup(const Scene& scene);
PressurizedDynamicSetup pressurized_dynamic_setup(const Scene& scene);

/// The problem with every load replaced by the same load rising at unit rate, p(t) = t (Pa/s ×
/// s): its K(t) is the response R(t) from which each ramp-hold follows by superposition.
DynamicProblem unit_rate_ramp(const DynamicProblem& problem);

} // namespace perisif::fem
