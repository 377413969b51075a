#pragma once
// Shared deal.II machinery of the two references (internal header: only the deal.II translation
// units fem_common.cpp, static_crack.cpp and elastodynamics.cpp include it).
//
//  - the slit mesh: a tensor grid cut along the crack with create_triangulation;
//  - boundary bookkeeping: which boundary faces a scene load acts on;
//  - the plane elasticity cell matrix and stress;
//  - the interaction integral with Williams auxiliary fields (static and dynamic);
//  - field output (displacement, stress tensor, von Mises).
#include "fem_problem.hpp"

#include <deal.II/base/point.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <string>
#include <vector>

namespace perisif::fem {

/// Boundary ids set by make_slit_rectangle (kept by every refinement). In a mirrored model the
/// bottom edge is the upper crack face up to the tip and `bottom` (the ligament) beyond it.
namespace boundary_id {
inline constexpr dealii::types::boundary_id left = 0, right = 1, bottom = 2, top = 3,
                                            crack_upper = 4, crack_lower = 5;
}

/// The lines of a tensor-grid coarse mesh.
struct GridLines {
    std::vector<double> x, y;
};

/// The coarse grid's lines: through the crack plane, the tip and every break point inside the
/// body (the ends of the loads' regions, see load_breaks), uniform or graded toward the tip as
/// `grid` says (fem_problem.hpp, CoarseGrid).
GridLines grid_lines(const SlitRectangle& g, const CoarseGrid& grid, std::vector<double> x_breaks,
                     std::vector<double> y_breaks);

/// The x and y coordinates where a load's region begins or ends inside the body: the mesh needs
/// lines there so that every load acts on whole faces.
void load_breaks(const SlitRectangle& g, const std::vector<TractionLoad>& tractions,
                 const std::vector<DirichletLoad>& dirichlet, std::vector<double>& x_breaks,
                 std::vector<double>& y_breaks);

/// The slit rectangle as a coarse tensor-grid mesh on `lines`. Slit (not mirrored): the
/// vertices on the crack line (left edge up to, not including, the tip) are duplicated: cells
/// below the crack use the copies, cells above the originals, so the two faces are independent
/// and the tip vertex is shared. (GridGenerator::merge_triangulations would merge the copies and
/// close the crack.) Mirrored: a plain rectangle whose bottom edge is the crack face up to the
/// tip.
void make_slit_rectangle(dealii::Triangulation<2>& tria, const SlitRectangle& g,
                         const GridLines& lines);

/// Geometric refinement toward `tip`: cycle k refines every cell that comes closer than
/// radius / 2^k to the tip, so each cycle halves the tip cells and keeps the number of cells
/// across each annulus roughly constant.
void refine_towards(dealii::Triangulation<2>& tria, const dealii::Point<2>& tip, unsigned cycles,
                    double radius);

/// Tolerance for "lies on" tests: a billionth of the body size.
double geometric_tolerance(const SlitRectangle& g);

/// Is this boundary face part of the body face (axis, sign), e.g. (1, +1) = the edge y = y0 + Ly?
bool on_body_face(const dealii::Point<2>& face_center, const SlitRectangle& g, int axis, int sign);

/// Boundary faces a traction load acts on: on its body face (crack faces excluded) or its crack
/// face, centre inside its region.
template <class FaceIterator>
bool traction_acts_on(const FaceIterator& face, const SlitRectangle& g, const TractionLoad& load) {
    const auto c = face->center();
    const auto id = face->boundary_id();
    const bool crack = id == boundary_id::crack_upper || id == boundary_id::crack_lower;
    bool on = false;
    switch (load.surface) {
    case TractionLoad::Surface::BodyFace:
        on = !crack && on_body_face(c, g, load.face_axis, load.face_sign);
        break;
    case TractionLoad::Surface::CrackUpper:
        on = id == boundary_id::crack_upper;
        break;
    case TractionLoad::Surface::CrackLower:
        on = id == boundary_id::crack_lower;
        break;
    }
    return on && load.region.contains({c[0], c[1]}, geometric_tolerance(g));
}

/// Assemble ∫ t·v ds of one traction load at unit profile into `rhs` (through `constraints`).
void assemble_traction(const dealii::DoFHandler<2>& dof, const SlitRectangle& g,
                       const TractionLoad& load,
                       const dealii::AffineConstraints<double>& constraints,
                       dealii::Vector<double>& rhs);

/// The degrees of freedom a Dirichlet load constrains: the selected component(s) on every
/// boundary face lying wholly inside its region (crack faces excluded).
std::vector<dealii::types::global_dof_index>
dirichlet_dofs(const dealii::DoFHandler<2>& dof, const SlitRectangle& g, const DirichletLoad& load);

/// The global dof of `component` at the vertex at point p (throws if no vertex lies there).
dealii::types::global_dof_index vertex_dof(const dealii::DoFHandler<2>& dof,
                                           const dealii::Point<2>& p, unsigned component,
                                           double tol);

/// σ from the displacement gradient under the scene's 2D assumption.
dealii::SymmetricTensor<2, 2> stress(const dealii::Tensor<2, 2>& grad_u, const ElasticMaterial& m);

/// The element stiffness ∫ ε(φ_i) : C : ε(φ_j) dA on the cell fe_values was reinitialised on.
void cell_stiffness(const dealii::FEValues<2>& fe_values, const ElasticMaterial& m,
                    dealii::FullMatrix<double>& cell_matrix);

/// What the interaction integral needs to know about the problem besides the mesh.
struct IntegralOptions {
    /// Keep every cell where q > 0 (the dynamic term ∫ ρ ü u^aux_,1 q dA needs them); otherwise
    /// only the cells where q varies.
    bool with_inertia = false;
    /// The mesh is the upper half of a body mirror-symmetric about the crack plane (mode I):
    /// the integrals over the upper half of each ring are doubled, K_II is 0.
    bool mirrored = false;
    /// Tractions on the crack faces: the face term of every ring whose q reaches them.
    std::vector<TractionLoad> crack_face_loads;
    SlitRectangle geometry; ///< for the crack-face bookkeeping (traction_acts_on)
};

/// The options for a problem: its mirror flag, and its tractions on the crack faces.
IntegralOptions integral_options(const SlitRectangle& g, const std::vector<TractionLoad>& tractions,
                                 bool with_inertia);

/// Interaction integral with Williams auxiliary fields (docs/theory.md §7) and the domain J
/// integral over the rings of one crack tip. The q function of each ring is the Q1 interpolant of
/// the square plateau (1 inside (1 − w) r, 0 outside r, linear between, in the crack frame), made
/// conforming across hanging nodes; on every cell it is smooth, so Gauss quadrature integrates
/// the (regular) integrand on the annulus accurately.
///
///   I = ∫ [σ_ij u^aux_i,1 + σ^aux_ij u_i,1 − σ_kl ε^aux_kl δ_1j] q_,j dA  + ∫ ρ ü_i u^aux_i,1 q dA
///       − ∫_faces t_i u^aux_i,1 q ds
///   J = ∫ [σ_ij u_i,1 − W δ_1j] q_,j dA + ∫ ρ ü_i u_i,1 q dA − ∫_faces t_i u_i,1 q ds
///
/// The inertia terms (dynamic, stationary crack) are included when an acceleration is given.
/// The face terms follow from the divergence theorem on the ring's area, whose boundary runs
/// along the crack faces where q ≠ 0: there n_1 = 0 and σ_ij n_j = t_i, the applied traction
/// (the Williams fields are traction free, so the auxiliary traction adds nothing). They vanish
/// unless a ring's q reaches a loaded part of a face. K = E' I / 2 for unit auxiliary K;
/// J = (K_I² + K_II²)/E'.
class InteractionIntegral {
public:
    InteractionIntegral(const dealii::DoFHandler<2>& dof, const ElasticMaterial& material,
                        const dealii::Point<2>& tip, const dealii::Tensor<1, 2>& crack_direction,
                        const Rings& rings, const IntegralOptions& options);
    /// face_factors[k]: the current factor (profile value) of crack_face_loads[k]; empty: 1.
    std::vector<RingResult> evaluate(const dealii::Vector<double>& u,
                                     const dealii::Vector<double>* acceleration = nullptr,
                                     const std::vector<double>& face_factors = {}) const;

private:
    /// What does not change during a run, at one quadrature point (crack frame).
    struct AuxPoint {
        double JxW, q, dq[2];
        double du1[2][2];      ///< [mode][i]: u^aux_i,1
        double eps[2][2][2];   ///< [mode]: ε^aux
        double sigma[2][2][2]; ///< [mode]: σ^aux
    };
    /// A crack-face quadrature point of one load: q ds and the unit-value traction (crack frame).
    struct FacePoint {
        double qJxW, t[2];
    };
    /// The boundary faces of one load inside a ring's support.
    struct FaceData {
        unsigned load = 0;
        std::vector<std::pair<dealii::DoFHandler<2>::active_cell_iterator, unsigned>> faces;
        std::vector<FacePoint> points; ///< faces × face quadrature points
        double I_unit[2] = {0, 0};     ///< −∫ t̂_i u^aux_i,1 q ds per mode, at unit load value
    };
    struct Ring {
        std::vector<dealii::DoFHandler<2>::active_cell_iterator> cells;
        std::vector<AuxPoint> points; ///< cells × quadrature points
        std::vector<FaceData> faces;  ///< one per crack-face load that q reaches
    };

    const dealii::DoFHandler<2>& dof_;
    ElasticMaterial material_;
    dealii::Tensor<2, 2> to_local_; ///< rows: the crack-frame axes e1, e2
    Rings rings_;
    IntegralOptions options_;
    dealii::QGauss<2> quadrature_;
    dealii::QGauss<1> face_quadrature_;
    std::vector<Ring> rings_data_;
};

/// One .vtu of displacement (and velocity), the stress tensor, σ_zz and von Mises. Each cell is
/// written as subdivisions² patches: the element degree keeps the Q2 fields' shape, 1 writes
/// vertex values only (4× smaller; used for the many frames of the dynamic runs).
void write_fields(const std::filesystem::path& file, const dealii::DoFHandler<2>& dof,
                  const dealii::Vector<double>& u, const ElasticMaterial& material,
                  unsigned subdivisions, const dealii::Vector<double>* velocity = nullptr,
                  double time = 0, unsigned cycle = 0);

} // namespace perisif::fem
