#pragma once
// The deal.II references seen from outside: plain parameter structs in, plain result structs
// out. Nothing here includes deal.II, so the programs' main(), the scene adapter and the tests
// compile quickly; the finite-element work lives in fem_common.cpp, static_crack.cpp and
// elastodynamics.cpp.
//
// Every reference solves the same kind of body: the rectangle [x0, x0 + Lx] × [y0, y0 + Ly] with
// one straight crack from the left edge (x = x0) along y = crack_y to the tip at
// x = x0 + crack_length. Either the crack is a zero-width slit inside the body (the edge-crack
// plate, docs/scenes.md §1; the Kalthoff–Winkler half model, docs/scenes.md §2), or the crack plane
// is the bottom edge (crack_y = y0) of a model that is mirror-symmetric about it: the upper half,
// with the crack face on the bottom edge up to the tip and u_y = 0 on the ligament beyond (the
// quarter model of the pressurised centre crack, docs/scenes.md §3). scene_adapter.cpp maps the
// scenes onto these bodies and rejects any other notch.
#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "mechanics/elastic.hpp"

namespace perisif::fem {

using Point2 = std::array<double, 2>;

/// Isotropic linear elasticity under the 2D assumption of the scene.
struct ElasticMaterial {
    double E = 0, nu = 0, rho = 0;
    bool plane_stress = false;

    /// The constants of the 2D assumption, from mechanics/elastic.hpp.
    mechanics::ElasticPlane plane() const { return {E, nu, !plane_stress}; }
    double mu() const { return mechanics::in_plane_lame(plane()).mu; }
    /// The Lamé λ of the 2D constitutive law: λ (plane strain) or 2λμ/(λ + 2μ) = Eν/(1 − ν²)
    /// (plane stress).
    double lambda_2d() const { return mechanics::in_plane_lame(plane()).lambda; }
    double kappa() const { return mechanics::kolosov(plane()); }
    double E_prime() const { return mechanics::effective_modulus(plane()); }
    /// Wave speeds of the 2D problem: c_d = sqrt((λ_2d + 2μ)/ρ), c_s = sqrt(μ/ρ), c_R.
    mechanics::WaveSpeeds wave_speeds() const { return mechanics::wave_speeds({plane(), rho}); }
    double c_d() const { return wave_speeds().c_d; }
};

struct SlitRectangle {
    double x0 = 0, y0 = 0, Lx = 0, Ly = 0;
    double crack_y = 0;      ///< height of the slit
    double crack_length = 0; ///< from the left edge to the tip
    /// The crack plane is the bottom edge (crack_y = y0): the upper half of a body symmetric
    /// about it. K_II = 0 by symmetry, the interaction integral over the upper half of each ring
    /// is doubled (its integrand is even in x2 for a mode-I field), and the model needs u_y = 0
    /// on the ligament (a symmetry load the adapter adds).
    bool mirrored = false;
    Point2 tip() const { return {x0 + crack_length, crack_y}; }
};

/// The coarse mesh, before the global refinements of a study: a tensor grid of rectangles with
/// lines through the crack plane, the tip and the ends of every load's region (no hanging
/// nodes). Uniform: cells of edge ≈ h. Graded (h_tip > 0): cells of edge h_tip at the tip,
/// growing by `growth` from cell to cell away from it up to h_max; a global refinement halves
/// every cell, so the grading ratio between neighbours is kept and the tip cells halve.
struct CoarseGrid {
    double h = 0;        ///< uniform: target cell edge, m
    double h_tip = 0;    ///< graded, when > 0: cell edge next to the tip, m
    double growth = 1.2; ///< graded: ratio of neighbouring cell edges (> 1)
    double h_max = 0;    ///< graded: largest cell edge, m
    bool graded() const { return h_tip > 0; }
};

/// A part of the boundary, chosen like the scene's particle sets: a box or a half-plane.
struct Region {
    enum class Kind { Box, HalfPlane } kind = Kind::Box;
    Point2 min{}, max{};      ///< box corners
    Point2 point{}, normal{}; ///< half-plane: (x − point)·normal >= 0
    bool contains(const Point2& p, double tol) const {
        if (kind == Kind::Box)
            return p[0] >= min[0] - tol && p[0] <= max[0] + tol && p[1] >= min[1] - tol &&
                   p[1] <= max[1] + tol;
        return (p[0] - point[0]) * normal[0] + (p[1] - point[1]) * normal[1] >= -tol;
    }
};

using TimeProfile = std::function<double(double)>;

/// Traction t_component = value × profile(t) on the boundary faces whose centres lie inside
/// `region`: of body face (face_axis, face_sign), or of one face of the crack. A pressure p on
/// the crack faces is the traction +p e_y on the upper face and −p e_y on the lower one (it
/// pushes them apart).
struct TractionLoad {
    enum class Surface { BodyFace, CrackUpper, CrackLower } surface = Surface::BodyFace;
    std::string set;
    Region region;
    int face_axis = 1, face_sign = 1; ///< body face only
    int component = 1;
    double value = 0; ///< Pa
    TimeProfile profile = [](double) { return 1.0; };
};

/// A Dirichlet condition on the boundary faces lying wholly inside `region`:
/// symmetry (u_component = 0), fixed (u = 0) or a prescribed velocity
/// (u̇_component = value × profile(t); dynamic runs only).
struct DirichletLoad {
    enum class Kind { Symmetry, Fixed, Velocity } kind = Kind::Symmetry;
    std::string set;
    Region region;
    int component = 1;
    double value = 0;
    TimeProfile profile = [](double) { return 1.0; };
};

/// The near-tip domains of the interaction integral: q = 1 inside the square of half-width
/// (1 − ring_width)·r, q = 0 outside the square of half-width r (r = contour side / 2).
/// A ring whose q reaches a loaded crack face gets the face term −∫ t_i u^aux_i,1 q ds
/// (fem_common.hpp), so every ring is valid.
struct Rings {
    std::vector<double> sides; ///< 2r, m (the scene's [jintegral] contours)
    double ring_width = 0.5;   ///< fraction of r over which q falls from 1 to 0
};

/// What every run writes and where.
struct RunOutput {
    std::filesystem::path dir; ///< empty: write nothing (tests)
    bool write_fields = true;  ///< .vtu of displacement, stress, von Mises
    bool verbose = true;       ///< progress on stdout
};

// ----------------------------------------------------------------------------------------------
// Static edge crack (quasi-static, linear: one solve per mesh level at load factor 1).

struct StaticOptions {
    unsigned degree = 2;
    CoarseGrid coarse{0.01};               ///< the level-0 mesh before the tip cycles
    std::vector<unsigned> levels{0, 1, 2}; ///< global refinements, one solve each
    unsigned tip_refinements = 6;          ///< local refinement cycles around the tip
    double tip_radius = 0.02; ///< radius refined by the first cycle (halved each cycle), m
    enum class LinearSolver { Direct, CG } linear_solver = LinearSolver::Direct;
    double cg_tolerance = 1e-12; ///< relative residual
};

struct StaticProblem {
    std::string name;
    SlitRectangle geometry;
    ElasticMaterial material;
    std::vector<TractionLoad> tractions;
    std::vector<DirichletLoad> dirichlet; ///< empty: the minimal rigid-body gauge is used
    Rings rings;
    double sigma_nominal = 0; ///< σ of F = K_I / (σ sqrt(π a))
};

struct RingResult {
    double side = 0;          ///< 2r, m
    double K_I = 0, K_II = 0; ///< interaction integral, Pa m^½
    double J = 0;             ///< domain J integral, J/m²
    double K_from_J = 0;      ///< sqrt(E' J), Pa m^½
    /// q > 0 on a loaded part of a crack face: the face term −∫ t_i u^aux_i,1 q ds enters K,
    /// and K_I_face is its share of K_I (0 for a ring that does not reach a loaded face).
    bool reaches_loaded_face = false;
    double K_I_face = 0;
};

struct StaticLevelResult {
    unsigned level = 0;
    unsigned n_cells = 0, n_dofs = 0;
    double h_min = 0, h_max = 0; ///< smallest and largest cell diameter, m
    std::vector<RingResult> rings;
    double K_I = 0; ///< mean over the rings
    double K_II = 0;
    double ring_spread = 0; ///< (max − min)/|mean| of K_I over the rings
    double F = 0;           ///< K_I / (σ sqrt(π a))
    double reaction = 0;    ///< |force| carried by the gauge constraints / |applied force|
    double seconds = 0;     ///< wall time of this level
};

struct StaticResult {
    std::vector<StaticLevelResult> levels;
    double seconds = 0;
    unsigned threads = 1;
};

StaticResult solve_static_crack(const StaticProblem& problem, const StaticOptions& options,
                                const RunOutput& output);

// ----------------------------------------------------------------------------------------------
// Elastodynamic stationary crack (Kalthoff–Winkler).

struct DynamicOptions {
    unsigned degree = 2;
    /// The meshes of the study, coarse to fine: uniform meshes of these cell sizes, or (when
    /// `graded` is set) the graded grid refined globally `levels` times.
    std::vector<double> cell_sizes{2e-3, 1e-3, 5e-4}; ///< uniform meshes, m
    CoarseGrid graded;                                ///< graded.graded(): use `levels`
    std::vector<unsigned> levels;
    double end_time = 30e-6;
    double sample_interval = 0.1e-6; ///< K(t) is evaluated on this grid; Δt divides it
    double dt_safety = 0.9;          ///< fraction of the element (Irons) stability bound
    bool dt_halving = true;          ///< rerun the finest mesh with Δt/2
    std::vector<double> report_times{20e-6, 25e-6};
    double field_interval = 0; ///< s between .vtu frames of the finest run (0: last frame only)
};

struct DynamicProblem {
    std::string name;
    SlitRectangle geometry;
    ElasticMaterial material;
    std::vector<TractionLoad> tractions;
    std::vector<DirichletLoad> dirichlet;
    Rings rings;
};

struct DynamicRunResult {
    std::string label;
    double h = 0;                ///< uniform cell size, or the graded grid's tip cell, m
    unsigned level = 0;          ///< graded: global refinements of the coarse grid
    double h_min = 0, h_max = 0; ///< smallest and largest cell edge, m
    double dt = 0, dt_stable = 0;
    unsigned n_cells = 0, n_dofs = 0;
    unsigned long n_steps = 0;
    std::vector<double> t;
    /// [ring][sample]
    std::vector<std::vector<double>> K_I, K_II, J;
    std::vector<double> kinetic, strain, work; ///< energies per unit thickness, J/m
    double seconds = 0;
    /// Ring-mean K at the report times (linear interpolation in the sample grid).
    std::vector<double> K_I_at, K_II_at;
};

struct DynamicResult {
    std::vector<DynamicRunResult> runs; ///< the mesh levels, then the Δt/2 run
    std::vector<double> report_times;
    double seconds = 0;
    unsigned threads = 1;
};

DynamicResult solve_elastodynamic_crack(const DynamicProblem& problem,
                                        const DynamicOptions& options, const RunOutput& output);

// ----------------------------------------------------------------------------------------------
// Check of the interaction integral on an imposed exact field (unit test, no solve).

struct ExactFieldCheck {
    double K_I = 1e6, K_II = 0.5e6;
    ElasticMaterial material{30.2e9, 0.25, 2500, false};
    double half_width = 0.05;    ///< the square patch around the tip
    unsigned cells_per_side = 8; ///< coarse cells across the patch
    unsigned refinements = 2;
    unsigned tip_refinements = 0; ///< geometric cycles toward the tip (refine_towards)
    unsigned degree = 2;
    std::vector<double> ring_sides{0.02, 0.04, 0.06};
    /// false: interpolate the Williams displacement everywhere; true: impose it on the outer
    /// boundary only and solve the static problem inside (tests the assembly too).
    bool solve = false;
};
std::vector<RingResult> check_exact_williams_field(const ExactFieldCheck& check);

// ----------------------------------------------------------------------------------------------
// History files: history.h5 (HDF5, written through deal.II's wrapper of the HDF5 library that
// deal.II links, so the programs never load two HDF5 builds).

void write_history(const std::filesystem::path& file, const StaticResult& result);
void write_history(const std::filesystem::path& file, const DynamicResult& result);

/// deal.II's worker threads (TBB): limit them (0: deal.II's default, all cores) and read back.
void set_thread_limit(unsigned n);
unsigned n_threads();

} // namespace perisif::fem
