// Explicit elastodynamics of a slit rectangle with a stationary crack, and K_I(t), K_II(t) by the
// dynamic interaction integral (the Kalthoff–Winkler reference, docs/scenes.md §2;
// docs/theory.md §7).
//
// Skeleton as in deal.II's step-48/step-62: run() builds the mesh, setup_system(),
// assemble_system() (stiffness, lumped mass, one load vector per traction), picks the time step,
// then solve() integrates in time, calling postprocess() on every sample and output_results() on
// every field frame.
//
// Discretisation choices, and why:
//  - Central differences (velocity Verlet) with a lumped mass: explicit, second order, and the
//    accelerations the dynamic interaction integral needs come for free at every full step.
//  - Lumped mass from Gauss–Lobatto quadrature on the Gauss–Lobatto nodes of the Q2 element (as
//    step-48): the nodal quadrature makes the mass diagonal with positive entries; it keeps the
//    element's order of accuracy for waves.
//  - K u by a matrix-free operator (deal.II MatrixFree/FEEvaluation, sum factorisation and SIMD
//    across cells, as step-37/step-48) instead of an assembled sparse matrix: the product is the
//    whole cost of a time step, and streaming a 40M-entry matrix through memory every step was
//    several times slower than recomputing the cell integrals.
//  - Tensor-grid meshes without hanging nodes: uniform (Kalthoff–Winkler: the stable step is set
//    by the smallest cell anyway, and a uniform mesh scatters no spurious waves at refinement
//    interfaces; the smallest ring, 2r = 3.75 mm, still spans several cells at the study's finer
//    levels), or graded geometrically toward the tip where the body is large against the rings
//    (the 30 m box of the pressurised crack), refined globally level by level.
//  - Δt from the element eigenvalue bound (Irons: λ_max(M⁻¹K) <= max over cells of the element
//    λ_max), times a safety factor, then shortened so that it divides the sampling interval: every
//    mesh level and the Δt/2 run sample K at the same instants.
//  - No contact on the crack faces: as in the SIF studies the paper compares with (Batra & Ching
//    2002, Guo & Nairn 2004), K_I < 0 means the faces would press together.
#include "fem_common.hpp"

#include <deal.II/base/multithread_info.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/lapack_full_matrix.h>
#include <deal.II/matrix_free/fe_evaluation.h>
#include <deal.II/matrix_free/matrix_free.h>
#include <deal.II/numerics/data_out.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>

namespace perisif::fem {

using namespace dealii;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// K u without a matrix: ∫ σ(u_h) : ε(φ_i) dA cell by cell, with the element degree as a template
/// parameter so that FEEvaluation can use sum factorisation (degrees 1–4 are instantiated).
class ElasticityOperator {
public:
    void reinit(const DoFHandler<2>& dof, const ElasticMaterial& material) {
        lambda_ = material.lambda_2d();
        mu_ = material.mu();
        degree_ = dof.get_fe().degree;
        typename MatrixFree<2, double>::AdditionalData data;
        data.mapping_update_flags = update_gradients | update_JxW_values;
        AffineConstraints<double> none;
        none.close();
        matrix_free_.reinit(MappingQ1<2>(), dof, none, QGauss<1>(degree_ + 1), data);
    }
    void vmult(Vector<double>& dst, const Vector<double>& src) const {
        switch (degree_) {
        case 1:
            matrix_free_.cell_loop(&ElasticityOperator::apply<1>, this, dst, src, true);
            break;
        case 2:
            matrix_free_.cell_loop(&ElasticityOperator::apply<2>, this, dst, src, true);
            break;
        case 3:
            matrix_free_.cell_loop(&ElasticityOperator::apply<3>, this, dst, src, true);
            break;
        case 4:
            matrix_free_.cell_loop(&ElasticityOperator::apply<4>, this, dst, src, true);
            break;
        default:
            throw std::invalid_argument("ElasticityOperator: degree 1 to 4 only");
        }
    }

private:
    template <int degree>
    void apply(const MatrixFree<2, double>& data, Vector<double>& dst, const Vector<double>& src,
               const std::pair<unsigned, unsigned>& cells) const {
        FEEvaluation<2, degree, degree + 1, 2, double> phi(data);
        for (unsigned cell = cells.first; cell < cells.second; ++cell) {
            phi.reinit(cell);
            phi.gather_evaluate(src, EvaluationFlags::gradients);
            for (const unsigned q : phi.quadrature_point_indices()) {
                const auto eps = phi.get_symmetric_gradient(q);
                phi.submit_symmetric_gradient(
                    lambda_ * trace(eps) * unit_symmetric_tensor<2>() + 2 * mu_ * eps, q);
            }
            phi.integrate_scatter(EvaluationFlags::gradients, dst);
        }
    }

    MatrixFree<2, double> matrix_free_;
    double lambda_ = 0, mu_ = 0;
    unsigned degree_ = 2;
};

/// One run of the study: the coarse grid refined `level` times, and a time step dt_factor × the
/// chosen one.
struct RunSpec {
    CoarseGrid grid;
    unsigned level = 0;
    double dt_factor = 1;
    std::string label;
    bool write_fields = false;
};

class ExplicitElastodynamics {
public:
    ExplicitElastodynamics(const DynamicProblem& problem, const DynamicOptions& options,
                           const RunOutput& output, const RunSpec& spec);
    DynamicRunResult run();

private:
    void make_grid();
    void setup_system();
    void assemble_system();
    double stable_time_step() const;
    void solve();
    void postprocess(double t);
    void output_results(double t, unsigned frame);

    void external_force(double t, Vector<double>& f) const;
    void accelerations(double t); ///< a = M⁻¹ (f(t) − K u), with the Dirichlet dofs' own values
    void impose_velocities(double t);

    const DynamicProblem& problem;
    const DynamicOptions& options;
    const RunOutput& output;
    const RunSpec spec;

    Triangulation<2> triangulation;
    const FESystem<2> fe;
    DoFHandler<2> dof_handler;

    ElasticityOperator stiffness;
    Vector<double> lumped_mass, inverse_mass;
    std::vector<Vector<double>> traction_vectors; ///< one per traction load, at unit profile

    std::vector<types::global_dof_index> fixed_dofs;
    struct VelocityDofs {
        std::vector<types::global_dof_index> dofs;
        double value;
        TimeProfile profile;
    };
    std::vector<VelocityDofs> velocity_dofs;

    Vector<double> u, v, a, f, Ku;
    double dt = 0, dt_stable = 0;
    double work = 0, power = 0;
    std::unique_ptr<InteractionIntegral> integral;
    std::vector<TimeProfile> face_profiles; ///< of the crack-face loads, in the integral's order
    DynamicRunResult result;
    std::vector<std::pair<double, std::string>> frames;
};

ExplicitElastodynamics::ExplicitElastodynamics(const DynamicProblem& problem,
                                               const DynamicOptions& options,
                                               const RunOutput& output, const RunSpec& spec)
    : problem(problem), options(options), output(output), spec(spec),
      fe(FE_Q<2>(QGaussLobatto<1>(options.degree + 1)), 2), dof_handler(triangulation) {}

void ExplicitElastodynamics::make_grid() {
    std::vector<double> xb, yb;
    load_breaks(problem.geometry, problem.tractions, problem.dirichlet, xb, yb);
    make_slit_rectangle(triangulation, problem.geometry,
                        grid_lines(problem.geometry, spec.grid, xb, yb));
    triangulation.refine_global(spec.level);
}

void ExplicitElastodynamics::setup_system() {
    dof_handler.distribute_dofs(fe);
    stiffness.reinit(dof_handler, problem.material);
    for (Vector<double>* x : {&lumped_mass, &inverse_mass, &u, &v, &a, &f, &Ku})
        x->reinit(dof_handler.n_dofs());

    fixed_dofs.clear();
    velocity_dofs.clear();
    for (const auto& d : problem.dirichlet) {
        auto dofs = dirichlet_dofs(dof_handler, problem.geometry, d);
        if (d.kind == DirichletLoad::Kind::Velocity)
            velocity_dofs.push_back({std::move(dofs), d.value, d.profile});
        else
            fixed_dofs.insert(fixed_dofs.end(), dofs.begin(), dofs.end());
    }
    const Point2 tip = problem.geometry.tip();
    integral = std::make_unique<InteractionIntegral>(
        dof_handler, problem.material, Point<2>(tip[0], tip[1]), Tensor<1, 2>({1.0, 0.0}),
        problem.rings, integral_options(problem.geometry, problem.tractions, true));
    for (const auto& t : problem.tractions)
        if (t.surface != TractionLoad::Surface::BodyFace) face_profiles.push_back(t.profile);
}

// The stiffness is applied matrix-free (ElasticityOperator); what is assembled here is the lumped
// mass and one load vector per traction.
void ExplicitElastodynamics::assemble_system() {
    // Nodal (Gauss–Lobatto) quadrature: φ_i(x_q) = δ_iq, so the mass is diagonal.
    const QGaussLobatto<2> nodal_quadrature(fe.degree + 1);
    FEValues<2> mass_values(fe, nodal_quadrature, update_values | update_JxW_values);
    const unsigned n = fe.n_dofs_per_cell();
    Vector<double> cell_mass(n);
    std::vector<types::global_dof_index> dofs(n);
    const double rho = problem.material.rho;
    for (const auto& cell : dof_handler.active_cell_iterators()) {
        mass_values.reinit(cell);
        cell_mass = 0;
        for (unsigned i = 0; i < n; ++i)
            for (const unsigned q : mass_values.quadrature_point_indices())
                cell_mass(i) += rho * mass_values.shape_value(i, q) *
                                mass_values.shape_value(i, q) * mass_values.JxW(q);
        cell->get_dof_indices(dofs);
        for (unsigned i = 0; i < n; ++i)
            lumped_mass(dofs[i]) += cell_mass(i);
    }
    for (unsigned i = 0; i < lumped_mass.size(); ++i)
        inverse_mass(i) = 1.0 / lumped_mass(i);

    const AffineConstraints<double> none; // uniform mesh: no hanging nodes
    traction_vectors.clear();
    for (const auto& load : problem.tractions) {
        Vector<double> fk(dof_handler.n_dofs());
        assemble_traction(dof_handler, problem.geometry, load, none, fk);
        traction_vectors.push_back(std::move(fk));
    }
}

// Irons' bound: the largest eigenvalue of M⁻¹K is at most the largest element eigenvalue of
// M_e^{-1/2} K_e M_e^{-1/2}. Cells of equal extents share it, so it is computed once per shape.
double ExplicitElastodynamics::stable_time_step() const {
    const QGauss<2> quadrature(fe.degree + 1);
    const QGaussLobatto<2> nodal_quadrature(fe.degree + 1);
    FEValues<2> fe_values(fe, quadrature, update_gradients | update_JxW_values);
    FEValues<2> mass_values(fe, nodal_quadrature, update_values | update_JxW_values);
    const unsigned n = fe.n_dofs_per_cell();
    FullMatrix<double> K(n, n);
    std::map<std::pair<long, long>, double> by_shape;
    double lambda_max = 0;
    for (const auto& cell : dof_handler.active_cell_iterators()) {
        const auto box = cell->bounding_box();
        const auto key = std::make_pair(std::lround(box.side_length(0) * 1e9),
                                        std::lround(box.side_length(1) * 1e9));
        if (by_shape.count(key)) continue;
        fe_values.reinit(cell);
        mass_values.reinit(cell);
        cell_stiffness(fe_values, problem.material, K);
        std::vector<double> m(n, 0.0);
        for (unsigned i = 0; i < n; ++i)
            for (const unsigned q : mass_values.quadrature_point_indices())
                m[i] += problem.material.rho * std::pow(mass_values.shape_value(i, q), 2) *
                        mass_values.JxW(q);
        LAPACKFullMatrix<double> A(n, n);
        for (unsigned i = 0; i < n; ++i)
            for (unsigned j = 0; j < n; ++j)
                A(i, j) = K(i, j) / std::sqrt(m[i] * m[j]);
        A.compute_eigenvalues();
        double l = 0;
        for (unsigned i = 0; i < n; ++i)
            l = std::max(l, A.eigenvalue(i).real());
        by_shape[key] = l;
        lambda_max = std::max(lambda_max, l);
    }
    return 2.0 / std::sqrt(lambda_max);
}

void ExplicitElastodynamics::external_force(double t, Vector<double>& out) const {
    out = 0;
    for (unsigned k = 0; k < traction_vectors.size(); ++k)
        out.add(problem.tractions[k].profile(t), traction_vectors[k]);
}

void ExplicitElastodynamics::impose_velocities(double t) {
    for (const auto& vd : velocity_dofs) {
        const double value = vd.value * vd.profile(t);
        for (const auto i : vd.dofs)
            v(i) = value;
    }
}

void ExplicitElastodynamics::accelerations(double t) {
    external_force(t, f);
    stiffness.vmult(Ku, u);
    for (unsigned i = 0; i < a.size(); ++i)
        a(i) = inverse_mass(i) * (f(i) - Ku(i));
    for (const auto i : fixed_dofs)
        a(i) = 0;
    // A prescribed velocity that is piecewise constant in time has no acceleration; the support
    // supplies the force R = K u − f.
    for (const auto& vd : velocity_dofs)
        for (const auto i : vd.dofs)
            a(i) = 0;
}

void ExplicitElastodynamics::postprocess(double t) {
    std::vector<double> factors;
    for (const auto& profile : face_profiles)
        factors.push_back(profile(t));
    const std::vector<RingResult> rings = integral->evaluate(u, &a, factors);
    result.t.push_back(t);
    for (unsigned k = 0; k < rings.size(); ++k) {
        result.K_I[k].push_back(rings[k].K_I);
        result.K_II[k].push_back(rings[k].K_II);
        result.J[k].push_back(rings[k].J);
    }
    double kinetic = 0;
    for (unsigned i = 0; i < v.size(); ++i)
        kinetic += 0.5 * lumped_mass(i) * v(i) * v(i);
    result.kinetic.push_back(kinetic);
    result.strain.push_back(0.5 * (u * Ku));
    result.work.push_back(work);
}

void ExplicitElastodynamics::output_results(double t, unsigned frame) {
    if (output.dir.empty() || !output.write_fields || !spec.write_fields) return;
    const std::string name = spec.label + "_" + Utilities::int_to_string(frame, 4) + ".vtu";
    // Vertex values only: a 0.25 mm frame at Q2 resolution would be 70 MB.
    write_fields(output.dir / "fields" / name, dof_handler, u, problem.material, 1, &v, t, frame);
    frames.emplace_back(t, name);
    std::ofstream pvd(output.dir / "fields" / (spec.label + ".pvd"));
    DataOutBase::write_pvd_record(pvd, frames);
}

// The time loop: velocity Verlet (central differences) from rest.
void ExplicitElastodynamics::solve() {
    const unsigned long steps_per_sample =
        std::max(1.0, std::ceil(options.sample_interval / (options.dt_safety * dt_stable)));
    dt = options.sample_interval / steps_per_sample * spec.dt_factor;
    const unsigned long substeps = std::lround(options.sample_interval / dt);
    const unsigned long n_samples = std::lround(options.end_time / options.sample_interval);
    const unsigned long frame_every =
        options.field_interval > 0
            ? std::max(1L, std::lround(options.field_interval / options.sample_interval))
            : n_samples;

    double t = 0;
    impose_velocities(t);
    accelerations(t);
    auto total_power = [&] {
        // External power of the tractions plus that of the velocity supports (R = K u − f).
        double p = f * v;
        for (const auto& vd : velocity_dofs)
            for (const auto i : vd.dofs)
                p += (Ku(i) - f(i)) * v(i);
        return p;
    };
    power = total_power();
    work = 0;
    postprocess(t);
    unsigned frame = 0;
    output_results(t, frame++);
    for (unsigned long s = 1; s <= n_samples; ++s) {
        for (unsigned long k = 0; k < substeps; ++k) {
            v.add(0.5 * dt, a);
            impose_velocities(t + 0.5 * dt);
            u.add(dt, v);
            t += dt;
            accelerations(t);
            v.add(0.5 * dt, a);
            impose_velocities(t);
            const double new_power = total_power();
            work += 0.5 * dt * (power + new_power);
            power = new_power;
            ++result.n_steps;
        }
        t = s * options.sample_interval; // no drift of the sample instants
        postprocess(t);
        if (s % frame_every == 0 || s == n_samples) output_results(t, frame++);
    }
}

DynamicRunResult ExplicitElastodynamics::run() {
    const auto t0 = Clock::now();
    make_grid();
    setup_system();
    assemble_system();
    dt_stable = stable_time_step();
    const unsigned n_rings = problem.rings.sides.size();
    result.label = spec.label;
    result.h = (spec.grid.graded() ? spec.grid.h_tip : spec.grid.h) / std::pow(2.0, spec.level);
    result.level = spec.level;
    result.h_min = 1e300;
    result.h_max = 0;
    for (const auto& cell : triangulation.active_cell_iterators()) {
        const auto box = cell->bounding_box();
        for (unsigned d = 0; d < 2; ++d) {
            result.h_min = std::min(result.h_min, box.side_length(d));
            result.h_max = std::max(result.h_max, box.side_length(d));
        }
    }
    result.n_cells = triangulation.n_active_cells();
    result.n_dofs = dof_handler.n_dofs();
    result.K_I.assign(n_rings, {});
    result.K_II.assign(n_rings, {});
    result.J.assign(n_rings, {});
    solve();
    result.dt = dt;
    result.dt_stable = dt_stable;

    // Ring-mean K at the report times, interpolated linearly on the sample grid.
    for (const double tr : options.report_times) {
        const auto it = std::lower_bound(result.t.begin(), result.t.end(), tr - 1e-15);
        const unsigned j = std::min<std::size_t>(it - result.t.begin(), result.t.size() - 1);
        const unsigned i = j == 0 ? 0 : j - 1;
        const double w =
            result.t[j] == result.t[i] ? 1 : (tr - result.t[i]) / (result.t[j] - result.t[i]);
        double kI = 0, kII = 0;
        for (unsigned k = 0; k < n_rings; ++k) {
            kI += (1 - w) * result.K_I[k][i] + w * result.K_I[k][j];
            kII += (1 - w) * result.K_II[k][i] + w * result.K_II[k][j];
        }
        result.K_I_at.push_back(kI / n_rings);
        result.K_II_at.push_back(kII / n_rings);
    }
    result.seconds = seconds_since(t0);
    return result;
}

std::string label_of(double h, double dt_factor) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "h%.4gmm%s", h * 1e3, dt_factor == 1 ? "" : "_dt_half");
    return buf;
}

std::string level_label(unsigned level, double dt_factor) {
    return "level" + std::to_string(level) + (dt_factor == 1 ? "" : "_dt_half");
}

} // namespace

DynamicResult solve_elastodynamic_crack(const DynamicProblem& problem,
                                        const DynamicOptions& options, const RunOutput& output) {
    const auto t0 = Clock::now();
    DynamicResult result;
    result.threads = MultithreadInfo::n_threads();
    result.report_times = options.report_times;
    std::vector<RunSpec> specs;
    if (options.graded.graded())
        for (const unsigned level : options.levels)
            specs.push_back({options.graded, level, 1.0, level_label(level, 1.0), false});
    else
        for (const double h : options.cell_sizes)
            specs.push_back({CoarseGrid{h}, 0, 1.0, label_of(h, 1.0), false});
    specs.back().write_fields = true;
    if (options.dt_halving) {
        RunSpec half = specs.back();
        half.dt_factor = 0.5;
        half.write_fields = false;
        half.label =
            options.graded.graded() ? level_label(half.level, 0.5) : label_of(half.grid.h, 0.5);
        specs.push_back(half);
    }
    if (output.verbose) {
        std::printf("%-16s %8s %9s %10s %10s %8s", "run", "cells", "dofs", "dt [s]", "dt/dt_crit",
                    "steps");
        // The dominant mode: K_I in a mirrored (mode-I) model, K_II otherwise.
        const char* mode = problem.geometry.mirrored ? "K_I" : "K_II";
        for (const double tr : options.report_times)
            std::printf("  %4s(%.4gs)", mode, tr);
        std::printf(" %8s\n", "time [s]");
    }
    for (const auto& spec : specs) {
        ExplicitElastodynamics solver(problem, options, output, spec);
        DynamicRunResult r = solver.run();
        if (output.verbose) {
            std::printf("%-16s %8u %9u %10.3e %10.3f %8lu", r.label.c_str(), r.n_cells, r.n_dofs,
                        r.dt, r.dt / r.dt_stable, r.n_steps);
            for (const double k : problem.geometry.mirrored ? r.K_I_at : r.K_II_at)
                std::printf("  %12.5e", k);
            std::printf(" %8.2f\n", r.seconds);
            std::fflush(stdout);
        }
        result.runs.push_back(std::move(r));
    }
    result.seconds = seconds_since(t0);
    return result;
}

} // namespace perisif::fem
