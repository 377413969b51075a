// Static plane elasticity of a slit rectangle and the stress intensity factors of its tip
// (the edge-crack reference, docs/scenes.md §1).
//
// The program follows the deal.II tutorial skeleton (step-8): for every mesh level of the study
// run() builds the mesh, then setup_system(), assemble_system(), solve(), postprocess() and
// output_results(). The quasi-static peridynamic run raises the load in steps; the problem is
// linear, so one solve at load factor 1 gives K_I at the scene's load and K_I/σ for every step.
//
// Discretisation choices, and why:
//  - Q2 elements on a mesh refined geometrically toward the tip (refine_towards): the tip
//    singularity pollutes the whole solution on a uniform mesh; halving the tip cells in every
//    cycle keeps that error local, so the interaction integral, evaluated on rings well away from
//    the tip, converges quickly with the global level.
//  - No singular (quarter-point) elements: the domain integrals do not need them, and a plain
//    mesh is easier to check.
//  - Rigid-body modes: an edge-cracked plate loaded by equal and opposite tractions on its top
//    and bottom edges has no support. The loads are self-equilibrated (the consistent nodal
//    forces of a uniform traction balance exactly), so three displacement components are fixed
//    only to remove the rigid motions: both components at the ligament end on the right edge,
//    (x0 + Lx, crack_y), and u_y at the crack tip. With the scene's mirror symmetry about the
//    crack plane the exact solution has u_y = 0 all along the ligament, so these constraints
//    agree with it; in any case a statically determinate support under an equilibrated load
//    carries no force. postprocess() computes the support reactions and reports them relative
//    to the applied force, as a check (round-off level expected).
#include "fem_common.hpp"

#include <deal.II/base/multithread_info.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/precondition.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>

#include <chrono>
#include <cstdio>
#include <numbers>

namespace perisif::fem {

using namespace dealii;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

class StaticCrackSolver {
public:
    StaticCrackSolver(const StaticProblem& problem, const StaticOptions& options,
                      const RunOutput& output);
    StaticResult run();

private:
    void make_grid(unsigned level);
    void setup_system();
    void assemble_system();
    void solve();
    StaticLevelResult postprocess(unsigned level);
    void output_results(unsigned level) const;

    const StaticProblem& problem;
    const StaticOptions& options;
    const RunOutput& output;

    Triangulation<2> triangulation;
    const FESystem<2> fe;
    DoFHandler<2> dof_handler;

    AffineConstraints<double> hanging_node_constraints; ///< the mesh's own constraints only
    AffineConstraints<double> constraints;              ///< hanging nodes + supports
    std::vector<types::global_dof_index> supported_dofs;

    SparsityPattern sparsity_pattern;
    SparseMatrix<double> system_matrix;
    Vector<double> solution;
    Vector<double> system_rhs;  ///< C^T f, supported rows zeroed
    Vector<double> load_vector; ///< C^T f (for the reactions)
    double applied_force = 0;   ///< Σ |resultant| over the traction loads, N/m
};

StaticCrackSolver::StaticCrackSolver(const StaticProblem& problem, const StaticOptions& options,
                                     const RunOutput& output)
    : problem(problem), options(options), output(output),
      // Support points at the Gauss–Lobatto nodes (the equidistant ones for Q2): the same
      // element as the explicit dynamic reference, whose lumped mass needs them.
      fe(FE_Q<2>(QGaussLobatto<1>(options.degree + 1)), 2), dof_handler(triangulation) {}

// The coarse grid puts lines through the crack plane and the tip; the global level refines it
// uniformly, then the tip cycles grade it toward the tip.
void StaticCrackSolver::make_grid(unsigned level) {
    std::vector<double> xb, yb;
    load_breaks(problem.geometry, problem.tractions, problem.dirichlet, xb, yb);
    make_slit_rectangle(triangulation, problem.geometry,
                        grid_lines(problem.geometry, options.coarse, xb, yb));
    triangulation.refine_global(level);
    const Point2 tip = problem.geometry.tip();
    refine_towards(triangulation, Point<2>(tip[0], tip[1]), options.tip_refinements,
                   options.tip_radius);
}

void StaticCrackSolver::setup_system() {
    dof_handler.distribute_dofs(fe);

    hanging_node_constraints.clear();
    DoFTools::make_hanging_node_constraints(dof_handler, hanging_node_constraints);
    hanging_node_constraints.close();

    supported_dofs.clear();
    const SlitRectangle& g = problem.geometry;
    const double tol = geometric_tolerance(g);
    if (problem.dirichlet.empty()) {
        const Point<2> ligament_end(g.x0 + g.Lx, g.crack_y);
        const Point<2> tip(g.tip()[0], g.tip()[1]);
        supported_dofs = {vertex_dof(dof_handler, ligament_end, 0, tol),
                          vertex_dof(dof_handler, ligament_end, 1, tol),
                          vertex_dof(dof_handler, tip, 1, tol)};
    } else {
        for (const auto& d : problem.dirichlet) {
            const auto dofs = dirichlet_dofs(dof_handler, g, d);
            supported_dofs.insert(supported_dofs.end(), dofs.begin(), dofs.end());
        }
    }
    constraints.clear();
    constraints.merge(hanging_node_constraints);
    for (const auto i : supported_dofs)
        if (!constraints.is_constrained(i)) constraints.add_line(i);
    constraints.close();

    DynamicSparsityPattern dsp(dof_handler.n_dofs());
    DoFTools::make_sparsity_pattern(dof_handler, dsp, constraints, false);
    sparsity_pattern.copy_from(dsp);
    system_matrix.reinit(sparsity_pattern);
    solution.reinit(dof_handler.n_dofs());
    system_rhs.reinit(dof_handler.n_dofs());
    load_vector.reinit(dof_handler.n_dofs());
}

void StaticCrackSolver::assemble_system() {
    const QGauss<2> quadrature(fe.degree + 1);
    FEValues<2> fe_values(fe, quadrature, update_gradients | update_JxW_values);
    FullMatrix<double> cell_matrix(fe.n_dofs_per_cell(), fe.n_dofs_per_cell());
    std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
    for (const auto& cell : dof_handler.active_cell_iterators()) {
        fe_values.reinit(cell);
        cell_stiffness(fe_values, problem.material, cell_matrix);
        cell->get_dof_indices(dofs);
        constraints.distribute_local_to_global(cell_matrix, dofs, system_matrix);
    }

    // Loads at factor 1, each assembled on its own so that its resultant can be reported.
    applied_force = 0;
    for (const auto& load : problem.tractions) {
        Vector<double> f(dof_handler.n_dofs());
        assemble_traction(dof_handler, problem.geometry, load, hanging_node_constraints, f);
        double resultant = 0;
        for (unsigned i = 0; i < f.size(); ++i)
            resultant += f(i);
        applied_force += std::abs(resultant);
        load_vector += f;
    }
    system_rhs = load_vector;
    for (const auto i : supported_dofs)
        system_rhs(i) = 0; // homogeneous supports
}

void StaticCrackSolver::solve() {
    if (options.linear_solver == StaticOptions::LinearSolver::Direct) {
        SparseDirectUMFPACK direct;
        direct.initialize(system_matrix);
        direct.vmult(solution, system_rhs);
    } else {
        SolverControl control(20 * dof_handler.n_dofs(),
                              options.cg_tolerance * system_rhs.l2_norm());
        SolverCG<Vector<double>> cg(control);
        PreconditionSSOR<SparseMatrix<double>> ssor;
        ssor.initialize(system_matrix, 1.2);
        cg.solve(system_matrix, solution, system_rhs, ssor);
    }
    constraints.distribute(solution);
}

StaticLevelResult StaticCrackSolver::postprocess(unsigned level) {
    StaticLevelResult r;
    r.level = level;
    r.n_cells = triangulation.n_active_cells();
    r.n_dofs = dof_handler.n_dofs();
    r.h_min = GridTools::minimal_cell_diameter(triangulation);
    r.h_max = GridTools::maximal_cell_diameter(triangulation);

    // Support reactions: the condensed residual C^T (K u − f) at the supported dofs.
    {
        const QGauss<2> quadrature(fe.degree + 1);
        FEValues<2> fe_values(fe, quadrature, update_gradients | update_JxW_values);
        FullMatrix<double> cell_matrix(fe.n_dofs_per_cell(), fe.n_dofs_per_cell());
        Vector<double> cell_u(fe.n_dofs_per_cell()), cell_r(fe.n_dofs_per_cell());
        std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
        Vector<double> residual(dof_handler.n_dofs());
        for (const auto& cell : dof_handler.active_cell_iterators()) {
            fe_values.reinit(cell);
            cell_stiffness(fe_values, problem.material, cell_matrix);
            cell->get_dof_values(solution, cell_u);
            cell_matrix.vmult(cell_r, cell_u);
            cell->get_dof_indices(dofs);
            hanging_node_constraints.distribute_local_to_global(cell_r, dofs, residual);
        }
        residual -= load_vector;
        double reaction = 0;
        for (const auto i : supported_dofs)
            reaction += residual(i) * residual(i);
        r.reaction = applied_force > 0 ? std::sqrt(reaction) / applied_force : 0;
    }

    const Point2 tip = problem.geometry.tip();
    const InteractionIntegral integral(
        dof_handler, problem.material, Point<2>(tip[0], tip[1]), Tensor<1, 2>({1.0, 0.0}),
        problem.rings, integral_options(problem.geometry, problem.tractions, false));
    r.rings = integral.evaluate(solution);
    double lo = r.rings.front().K_I, hi = lo, sum = 0, sum2 = 0;
    for (const auto& ring : r.rings) {
        lo = std::min(lo, ring.K_I);
        hi = std::max(hi, ring.K_I);
        sum += ring.K_I;
        sum2 += ring.K_II;
    }
    r.K_I = sum / r.rings.size();
    r.K_II = sum2 / r.rings.size();
    r.ring_spread = (hi - lo) / std::abs(r.K_I);
    const double a = problem.geometry.crack_length;
    r.F = r.K_I / (problem.sigma_nominal * std::sqrt(std::numbers::pi * a));
    return r;
}

void StaticCrackSolver::output_results(unsigned level) const {
    if (output.dir.empty() || !output.write_fields) return;
    write_fields(output.dir / "fields" / ("level_" + std::to_string(level) + ".vtu"), dof_handler,
                 solution, problem.material, fe.degree, nullptr, 0, level);
}

StaticResult StaticCrackSolver::run() {
    const auto t_run = Clock::now();
    StaticResult result;
    result.threads = MultithreadInfo::n_threads();
    if (output.verbose)
        std::printf("%-5s %8s %9s %10s %12s %10s %10s %9s %8s\n", "level", "cells", "dofs",
                    "h_min [m]", "K_I [Pa√m]", "F", "spread", "reaction", "time [s]");
    for (const unsigned level : options.levels) {
        const auto t0 = Clock::now();
        make_grid(level);
        setup_system();
        assemble_system();
        solve();
        StaticLevelResult r = postprocess(level);
        // Fields of the finest level only: the coarse ones add nothing but disk use.
        if (level == options.levels.back()) output_results(level);
        r.seconds = seconds_since(t0);
        if (output.verbose)
            std::printf("%-5u %8u %9u %10.3e %12.6e %10.6f %10.2e %9.1e %8.2f\n", level, r.n_cells,
                        r.n_dofs, r.h_min, r.K_I, r.F, r.ring_spread, r.reaction, r.seconds);
        result.levels.push_back(std::move(r));
    }
    result.seconds = seconds_since(t_run);
    return result;
}

} // namespace

StaticResult solve_static_crack(const StaticProblem& problem, const StaticOptions& options,
                                const RunOutput& output) {
    StaticCrackSolver solver(problem, options, output);
    return solver.run();
}

} // namespace perisif::fem
