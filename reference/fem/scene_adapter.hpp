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
};

StaticSetup static_setup(const Scene& scene);
DynamicSetup dynamic_setup(const Scene& scene);

} // namespace perisif::fem
