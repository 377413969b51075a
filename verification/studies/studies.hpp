#pragma once
// The studies, one file each in verification/studies/. Where the methods fail, run by `perisif
// campaign stability` (the time-step study also by the quick and full campaigns), and the
// paper's further studies, run by the full campaign. Each is a Case: its runs, its checks and
// its tables, which the report turns into a table and a works/fails map per method.
#include "verification/cases/campaign.hpp"

namespace perisif::verification {

/// Velocity Verlet at Δt = f × the computed limit, f = 0.5 … 1.3 (elastic block).
Case stability_time_step();
/// m = δ/dx = 1 … 6: edge-crack K/σ and its contour spread (quasi-static), Kalthoff–Winkler
/// K_II(t) against deal.II and the crack path (angle, lattice directions, branching).
Case stability_horizon();
/// 2r/δ = 1 … 12: K of an imposed Williams field and of the edge crack against their references.
Case stability_contour_size();
/// The pressurized crack loaded faster than the paper's branching rate (2.5 MPa/ms): what the
/// tracker and K do once the crack branches.
Case stability_rate();
/// The deal.II references themselves: element degree and tip refinement (edge crack), cell size
/// (Kalthoff–Winkler), against their converged runs.
Case stability_fem();
/// The critical-stretch rules (paper, 2D bond-based, 2D OSB) against K_f on the edge crack and
/// the experiment's initiation band on Kalthoff–Winkler.
Case stability_critical_stretch();
/// The surface treatments (LPS, its two corrections, the position-aware dilatation and
/// deviatoric part, isotropic partial volumes) on the plate under tension and the edge crack.
Case stability_surface();

} // namespace perisif::verification

namespace perisif::verification {

// The paper's further studies of the pressurized crack (docs/scenes.md §3; full campaign).
/// S0*/S0 = 0.3, 0.5, 0.7, 1.0 at t0 = 10 and 1 ms (paper Fig. 19a).
Case tip_weakening_study();
/// The stiff material E = 302 GPa at t0 = 10 and 1 ms against the base material (Fig. 19b).
Case stiff_material_study();
/// The stationary crack under the t0 = 1 ms ramp, fracture off: PD K_I(t) against deal.II at
/// dx = 0.1, 0.05, 0.025 m, and with the notch's end moved back by one dx.
Case pressurized_k_convergence_study();
/// A smaller box with absorbing layers against the 30 m box over the same window.
Case absorbing_box_study();
/// The 3D periodic slab (the paper's setting) against the 2D plane-strain model: K_II(t) of
/// Kalthoff–Winkler, and what the 2D saves.
Case dimension_study();
/// Every checked quantity from the 2D model and the 3D slab at the same dx: where 2D suffices.
Case model_equivalence_study();

} // namespace perisif::verification
