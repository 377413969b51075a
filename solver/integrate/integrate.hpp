#pragma once
// Time integration: the stable step from the operator itself, velocity Verlet for dynamics and
// FIRE 2.0 for quasi-static load steps. The update order of a step is written once, here.
#include <array>
#include <string>

#include "loads/loads.hpp"
#include "lps/model.hpp"

namespace perisif {

/// Largest eigenvalue of the linearised acceleration operator A = −(1/ρ) ∂f/∂u (free degrees of
/// freedom only) by Lanczos iteration (A is symmetric: it derives from the strain energy); the
/// largest Ritz value approaches λ_max from below. Δt_limit = 2 / sqrt(λ_max) (docs/theory.md §4).
/// The model's state is restored.
struct StableStep {
    double dt_limit = 0;
    double lambda_max = 0;
    int iterations = 0;
    double rel_change = 0; ///< last relative change of the Rayleigh quotient
};
StableStep stable_time_step(Model& m, const LoadSet& loads, int max_iterations = 200,
                            double tolerance = 1e-7);

/// Energies since the start of the run (J, or J per unit thickness in 2D).
struct Energies {
    double kinetic = 0, strain = 0, external_work = 0;
    double absorbed = 0; ///< taken out by the absorbing layers
    /// external_work − kinetic − strain − absorbed: the energy taken by broken bonds (with
    /// fracture) plus the integration error (without it, this is the energy error).
    double dissipated() const { return external_work - kinetic - strain - absorbed; }
};

/// Absorbing layers (scene [absorbing]): the damped particles and their damping rates c (1/s)
/// per component x, y, z.
/// - graded: c = c_max (depth/thickness)² on every component, with c_max = 3 c_d ln(1/R) /
///   thickness (R: the amplitude ratio of a normal-incidence wave after its round trip through
///   the band); depth is measured from the inner edge of the band towards the face.
/// - impedance: c = c_d/thickness on the component normal to the face, c_s/thickness on the
///   others, uniform over the band: for waves much longer than the band, the band's damping
///   force per unit area, ∫ ρ c v dx = ρ c_d v_n (ρ c_s v_t), is Lysmer & Kuhlemeyer's viscous
///   boundary, which takes a normal-incidence wave of any frequency, slow ones included.
/// The largest over the faces counts at corners, per component.
struct Damping {
    std::vector<std::size_t> particles;
    std::vector<std::array<double, 3>> rate;
    double max_rate() const; ///< over particles and components (0 when none)
};
Damping absorbing_layers(const Model& m, const Absorbing& a);

/// Velocity Verlet (docs/theory.md §4) with prescribed velocities, body forces and the external
/// work they do. One call of step() advances one Δt.
class Verlet {
public:
    Verlet(Model& m, const LoadSet& loads, double dt, Damping damping = {});
    /// Forces and loads at the current time (call once before the first step).
    void initialize();
    /// Advances one step; returns false if a NaN or Inf appeared (the state is then invalid).
    bool step();
    double dt() const { return dt_; }
    double external_work() const { return work_; }
    void set_external_work(double w) { work_ = w; } ///< restart from a checkpoint
    double absorbed() const { return absorbed_; }
    void set_absorbed(double e) { absorbed_ = e; } ///< restart from a checkpoint
    Energies energies() const;
    long bonds_broken_last_step() const { return broken_; }

private:
    Model& m_;
    const LoadSet& loads_;
    double dt_;
    double work_ = 0, absorbed_ = 0;
    long broken_ = 0;
    Damping damping_;
    std::vector<std::array<double, 3>> decay_; ///< exp(−c Δt/2) per damped particle and component
    /// v ← v exp(−c Δt/2) on the damped particles (exact for dv/dt = −c v over a half step,
    /// so the layers never limit the stable step), on each side of the drift; adds the kinetic
    /// energy removed to absorbed_.
    void damp();
    struct Old {
        double u[3], v[3], f[3], b[3];
    };
    std::vector<std::size_t> tracked_; ///< particles with a body force or a prescribed component
    std::vector<Old> old_;             ///< their state at the start of the step
};

/// FIRE 2.0 (Guénolé et al. 2020) with LAMMPS' min_style fire defaults (docs/theory.md §4):
/// semi-implicit Euler, delaystep 20, dtgrow 1.1, dtshrink 0.5, α0 0.25, αshrink 0.99,
/// Δt_max = 10 Δt, Δt_min = 0.02 Δt, half step back, initial delay.
struct FireSettings {
    double dt = 0;           ///< the stable dynamic step
    /// Converged when max|f + b| <= tolerance × max|b|; the defaults are the scene's
    /// (solver.fire_tolerance, solver.fire_max_iterations), which every run passes in.
    double tolerance = Solver{}.fire_tolerance;
    long max_iterations = Solver{}.fire_max_iterations;
    int delay = 20;
    double dt_grow = 1.1, dt_shrink = 0.5, alpha0 = 0.25, alpha_shrink = 0.99;
    double dt_max_factor = 10, dt_min_factor = 0.02;
};
struct FireResult {
    bool converged = false;
    long iterations = 0;
    double residual = 0; ///< max|f + b| / max|b| at the end
    long bonds_broken = 0;
    bool finite = true;
};
/// Minimises the energy at the loads currently in m.b (constrained components held).
FireResult fire_minimize(Model& m, const LoadSet& loads, const FireSettings& s);

/// The linear-elastic predictor of a quasi-static step: conjugate gradients on K u = b with the
/// operator linearised about the undeformed state (matrix-free: one force evaluation per
/// iteration, bonds as they are now), from the current u. FIRE then corrects the nonlinear part
/// (large rotations, bond breaking) from a start that is already close. Returns iterations.
struct PredictorResult {
    int iterations = 0;
    double relative_residual = 0;
};
PredictorResult linear_predictor(Model& m, const LoadSet& loads, double tolerance = 1e-6,
                                 int max_iterations = 5000);

/// FIRE's settings of a scene: its tolerance and iteration limit, at the step `dt`.
FireSettings fire_settings(const Solver& solver, double dt);

/// One quasi-static load step, from the equilibrium at load factor `previous` to `factor`.
struct LoadStep {
    double previous = 0, factor = 0;
    bool linear_start = true; ///< from rest (previous = 0): start FIRE from the linear predictor
};
struct LoadStepResult {
    FireResult fire;
    int predictor_iterations = 0;
};
/// The predictor scales the last equilibrium to the new load (exact while the response is
/// linear) or, from rest, solves the linear problem; FIRE then corrects the nonlinear part
/// (large rotations, bond breaking). The one quasi-static step of every run and case.
LoadStepResult solve_load_step(Model& m, const LoadSet& loads, const LoadStep& step,
                               const FireSettings& fs);

} // namespace perisif
