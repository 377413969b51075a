#pragma once
// The plate under uniform tension (the test of FIRE; verification/scenes/plate_tension.toml),
// defined once for its unit test (verification/tests/test_plate_tension.cpp) and the stability
// campaign's surface study: solve the quasi-static step as `perisif run` does (linear CG
// predictor, then FIRE at the scene's tolerance and Δt = safety × the computed limit) and
// measure the gauge against classical plane strain under uniaxial stress.
#include <filesystem>
#include <vector>

#include "lps/model.hpp"
#include "scene/scene.hpp"

namespace perisif::verification {

struct PlateTension {
    Model model; ///< the converged state
    bool converged = false;
    long fire_iterations = 0;
    double fire_residual = 0; ///< max|f + b| / max|b|
    int predictor_iterations = 0;
    /// Gauge = the middle half of the plate in x and in y. exx, eyy: the gauge strains (from the
    /// displacement differences between its ends) over the classical ones, minus 1. u_error:
    /// max |u − u_classical| over the gauge / max |u_classical| there, the centre particle's
    /// displacement (the rigid translation) removed; the rotation is zero by symmetry.
    double exx = 0, eyy = 0, u_error = 0;
    double seconds = 0; ///< wall time of the solve (set-up included)
};

/// `predictor = false`: FIRE alone from rest (to test the minimiser, not the predictor).
PlateTension solve_plate_tension(const Scene& scene, bool predictor = true);

/// verification/scenes/plate_tension.toml with overrides (as `perisif run --set`).
Scene plate_tension_scene(const std::vector<Override>& overrides = {});

/// The configuration that meets FIRE's 0.5 % on the plate (docs/solver.md, "Free surfaces").
std::vector<Override> surface_accurate_material();

} // namespace perisif::verification
