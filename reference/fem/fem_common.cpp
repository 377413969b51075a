// Shared deal.II machinery: slit mesh, load bookkeeping, elasticity, interaction integral, output.
#include "fem_common.hpp"

#include "williams.hpp"

#include <deal.II/base/hdf5.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <stdexcept>

namespace perisif::fem {

using namespace dealii;

// ---------------------------------------------------------------------------------------------
// Mesh

namespace {

/// The break points of [a, c] strictly inside it, with `tip`, sorted and without repeats.
std::vector<double> breakpoints(double a, double c, double tip, std::vector<double> breaks,
                                double tol) {
    breaks.push_back(tip);
    std::vector<double> out{a};
    std::sort(breaks.begin(), breaks.end());
    for (const double b : breaks)
        if (b > a + tol && b < c - tol && b > out.back() + tol) out.push_back(b);
    out.push_back(c);
    return out;
}

/// Uniform: every piece between break points split into ≈ equal cells of edge ≈ h.
std::vector<double> uniform_lines(const std::vector<double>& points, double h) {
    std::vector<double> x{points.front()};
    for (std::size_t k = 0; k + 1 < points.size(); ++k) {
        const double from = points[k], to = points[k + 1];
        const long n = std::max(1L, std::lround((to - from) / h));
        for (long i = 1; i <= n; ++i)
            x.push_back(i == n ? to : from + (to - from) * i / n);
    }
    return x;
}

/// Graded toward `tip` (one of the points): walking away from it piece by piece, the cell edges
/// continue the sequence h_tip, h_tip·growth, ... capped at h_max; each piece takes the number
/// of cells whose edges, scaled to fill it exactly, need the scale nearest to 1.
std::vector<double> graded_lines(const std::vector<double>& points, double tip,
                                 const CoarseGrid& grid) {
    const auto walk = [&](std::vector<double> pts) { // pts[0] = tip, away from it
        std::vector<double> x{pts.front()};
        double s = grid.h_tip;
        for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
            const double length = std::abs(pts[k + 1] - pts[k]);
            std::vector<double> sizes;
            double sum = 0, next = s;
            while (sum < length) {
                sizes.push_back(next);
                sum += next;
                next = std::min(next * grid.growth, grid.h_max);
            }
            // With the last cell, the scale is length/sum < 1; without it length/(sum − last).
            if (sizes.size() > 1) {
                const double without = sum - sizes.back();
                if (std::abs(std::log(length / without)) < std::abs(std::log(length / sum))) {
                    sizes.pop_back();
                    sum = without;
                }
            }
            const double scale = length / sum;
            const double dir = pts[k + 1] > pts[k] ? 1 : -1;
            double at = pts[k];
            for (std::size_t i = 0; i < sizes.size(); ++i) {
                at += dir * sizes[i] * scale;
                x.push_back(i + 1 == sizes.size() ? pts[k + 1] : at);
            }
            s = std::min(sizes.back() * scale * grid.growth, grid.h_max);
        }
        return x;
    };
    const auto it = std::min_element(points.begin(), points.end(), [tip](double a, double b) {
        return std::abs(a - tip) < std::abs(b - tip);
    });
    const std::vector<double> right = walk(std::vector<double>(it, points.end()));
    std::vector<double> left = walk(std::vector<double>(
        std::make_reverse_iterator(it + 1), std::make_reverse_iterator(points.begin())));
    std::reverse(left.begin(), left.end());
    left.pop_back(); // the tip, first of `right`
    left.insert(left.end(), right.begin(), right.end());
    return left;
}

} // namespace

double geometric_tolerance(const SlitRectangle& g) {
    return 1e-9 * std::max(g.Lx, g.Ly);
}

GridLines grid_lines(const SlitRectangle& g, const CoarseGrid& grid, std::vector<double> x_breaks,
                     std::vector<double> y_breaks) {
    const double tol = geometric_tolerance(g);
    const Point2 tip = g.tip();
    const std::vector<double> px = breakpoints(g.x0, g.x0 + g.Lx, tip[0], x_breaks, tol);
    const std::vector<double> py = breakpoints(g.y0, g.y0 + g.Ly, g.crack_y, y_breaks, tol);
    if (!grid.graded()) return {uniform_lines(px, grid.h), uniform_lines(py, grid.h)};
    if (!(grid.growth >= 1 && grid.h_max >= grid.h_tip))
        throw std::invalid_argument("grid_lines: expected growth >= 1 and h_max >= h_tip");
    return {graded_lines(px, tip[0], grid), graded_lines(py, g.crack_y, grid)};
}

void load_breaks(const SlitRectangle& g, const std::vector<TractionLoad>& tractions,
                 const std::vector<DirichletLoad>& dirichlet, std::vector<double>& xb,
                 std::vector<double>& yb) {
    const auto add = [&](const Region& r) {
        if (r.kind != Region::Kind::Box) return;
        for (const double x : {r.min[0], r.max[0]})
            if (x > g.x0 && x < g.x0 + g.Lx) xb.push_back(x);
        for (const double y : {r.min[1], r.max[1]})
            if (y > g.y0 && y < g.y0 + g.Ly) yb.push_back(y);
    };
    for (const auto& t : tractions)
        add(t.region);
    for (const auto& d : dirichlet)
        add(d.region);
}

void make_slit_rectangle(Triangulation<2>& tria, const SlitRectangle& g, const GridLines& lines) {
    const Point2 tip = g.tip();
    const double tol = geometric_tolerance(g);
    const bool inside = g.crack_y > g.y0 && g.crack_y < g.y0 + g.Ly;
    if (!(g.mirrored ? std::abs(g.crack_y - g.y0) < tol : inside) || !(g.crack_length > 0) ||
        !(g.crack_length < g.Lx))
        throw std::invalid_argument(
            "make_slit_rectangle: the crack must run inside the body (mirrored: on its bottom "
            "edge) from the left edge");
    const std::vector<double>& xs = lines.x;
    const std::vector<double>& ys = lines.y;
    const auto index_of = [tol](const std::vector<double>& v, double x) {
        for (unsigned i = 0; i < v.size(); ++i)
            if (std::abs(v[i] - x) < tol) return i;
        throw std::logic_error("make_slit_rectangle: no grid line through the crack or the tip");
    };
    const unsigned nx = xs.size() - 1, ny = ys.size() - 1;
    const unsigned ic = index_of(xs, tip[0]);
    const unsigned jc = index_of(ys, g.crack_y);

    std::vector<Point<2>> vertices;
    for (unsigned j = 0; j <= ny; ++j)
        for (unsigned i = 0; i <= nx; ++i)
            vertices.emplace_back(xs[i], ys[j]);
    // Lower copies of the crack-line vertices, from the crack mouth up to the tip (exclusive).
    const unsigned first_copy = vertices.size();
    if (!g.mirrored)
        for (unsigned i = 0; i < ic; ++i)
            vertices.emplace_back(xs[i], ys[jc]);

    auto vertex = [&](unsigned i, unsigned j, bool below_crack) {
        if (below_crack && j == jc && i < ic) return first_copy + i;
        return j * (nx + 1) + i;
    };
    std::vector<CellData<2>> cells;
    for (unsigned j = 0; j < ny; ++j)
        for (unsigned i = 0; i < nx; ++i) {
            CellData<2> c;
            const bool below = !g.mirrored && (j + 1 == jc); // top edge on the crack plane
            c.vertices = {vertex(i, j, below), vertex(i + 1, j, below), vertex(i, j + 1, below),
                          vertex(i + 1, j + 1, below)};
            cells.push_back(c);
        }
    tria.clear();
    tria.create_triangulation(vertices, cells, SubCellData());

    for (const auto& cell : tria.active_cell_iterators())
        for (const auto& face : cell->face_iterators()) {
            if (!face->at_boundary()) continue;
            const Point<2> c = face->center();
            if (std::abs(c[1] - g.crack_y) < tol && c[0] < tip[0])
                face->set_boundary_id(cell->center()[1] > g.crack_y ? boundary_id::crack_upper
                                                                    : boundary_id::crack_lower);
            else if (std::abs(c[0] - g.x0) < tol)
                face->set_boundary_id(boundary_id::left);
            else if (std::abs(c[0] - g.x0 - g.Lx) < tol)
                face->set_boundary_id(boundary_id::right);
            else if (std::abs(c[1] - g.y0) < tol)
                face->set_boundary_id(boundary_id::bottom);
            else if (std::abs(c[1] - g.y0 - g.Ly) < tol)
                face->set_boundary_id(boundary_id::top);
            else
                throw std::logic_error("make_slit_rectangle: a boundary face on no known edge");
        }
}

void refine_towards(Triangulation<2>& tria, const Point<2>& tip, unsigned cycles, double radius) {
    for (unsigned k = 0; k < cycles; ++k) {
        const double r = radius / std::pow(2.0, k);
        for (const auto& cell : tria.active_cell_iterators()) {
            // Distance from the tip to the cell's bounding box (the cells are rectangles).
            const BoundingBox<2> box = cell->bounding_box();
            double d2 = 0;
            for (unsigned a = 0; a < 2; ++a) {
                const double lo = box.get_boundary_points().first[a];
                const double hi = box.get_boundary_points().second[a];
                const double e = std::max({lo - tip[a], 0.0, tip[a] - hi});
                d2 += e * e;
            }
            if (d2 < r * r) cell->set_refine_flag();
        }
        tria.execute_coarsening_and_refinement();
    }
}

bool on_body_face(const Point<2>& c, const SlitRectangle& g, int axis, int sign) {
    const double lo = axis == 0 ? g.x0 : g.y0;
    const double len = axis == 0 ? g.Lx : g.Ly;
    return std::abs(c[axis] - (sign > 0 ? lo + len : lo)) < geometric_tolerance(g);
}

// ---------------------------------------------------------------------------------------------
// Loads and constraints

void assemble_traction(const DoFHandler<2>& dof, const SlitRectangle& g, const TractionLoad& load,
                       const AffineConstraints<double>& constraints, Vector<double>& rhs) {
    const FiniteElement<2>& fe = dof.get_fe();
    const QGauss<1> quadrature(fe.degree + 1);
    FEFaceValues<2> fv(fe, quadrature, update_values | update_JxW_values);
    Vector<double> cell_rhs(fe.n_dofs_per_cell());
    std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
    for (const auto& cell : dof.active_cell_iterators())
        for (const auto f : cell->face_indices()) {
            if (!cell->face(f)->at_boundary() || !traction_acts_on(cell->face(f), g, load))
                continue;
            fv.reinit(cell, f);
            cell_rhs = 0;
            for (unsigned i = 0; i < fe.n_dofs_per_cell(); ++i) {
                if (fe.system_to_component_index(i).first != unsigned(load.component)) continue;
                for (unsigned q = 0; q < quadrature.size(); ++q)
                    cell_rhs(i) += load.value * fv.shape_value(i, q) * fv.JxW(q);
            }
            cell->get_dof_indices(dofs);
            constraints.distribute_local_to_global(cell_rhs, dofs, rhs);
        }
}

std::vector<types::global_dof_index>
dirichlet_dofs(const DoFHandler<2>& dof, const SlitRectangle& g, const DirichletLoad& load) {
    const FiniteElement<2>& fe = dof.get_fe();
    const double tol = geometric_tolerance(g);
    std::vector<types::global_dof_index> out, face_dofs(fe.n_dofs_per_face());
    for (const auto& cell : dof.active_cell_iterators())
        for (const auto f : cell->face_indices()) {
            const auto face = cell->face(f);
            if (!face->at_boundary() || face->boundary_id() == boundary_id::crack_upper ||
                face->boundary_id() == boundary_id::crack_lower)
                continue;
            bool inside = true;
            for (const unsigned v : face->vertex_indices())
                inside =
                    inside && load.region.contains({face->vertex(v)[0], face->vertex(v)[1]}, tol);
            if (!inside) continue;
            face->get_dof_indices(face_dofs);
            for (unsigned i = 0; i < face_dofs.size(); ++i) {
                const unsigned c = fe.face_system_to_component_index(i).first;
                if (load.kind == DirichletLoad::Kind::Fixed || c == unsigned(load.component))
                    out.push_back(face_dofs[i]);
            }
        }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

types::global_dof_index vertex_dof(const DoFHandler<2>& dof, const Point<2>& p, unsigned component,
                                   double tol) {
    for (const auto& cell : dof.active_cell_iterators())
        for (const unsigned v : cell->vertex_indices())
            if (cell->vertex(v).distance(p) < tol) return cell->vertex_dof_index(v, component);
    throw std::logic_error("vertex_dof: no mesh vertex at the requested point");
}

// ---------------------------------------------------------------------------------------------
// Elasticity

SymmetricTensor<2, 2> stress(const Tensor<2, 2>& grad_u, const ElasticMaterial& m) {
    const SymmetricTensor<2, 2> eps = symmetrize(grad_u);
    return m.lambda_2d() * trace(eps) * unit_symmetric_tensor<2>() + 2 * m.mu() * eps;
}

void cell_stiffness(const FEValues<2>& fv, const ElasticMaterial& m, FullMatrix<double>& A) {
    const unsigned n = fv.get_fe().n_dofs_per_cell();
    const double lambda = m.lambda_2d(), mu = m.mu();
    const FEValuesExtractors::Vector displacement(0);
    std::vector<SymmetricTensor<2, 2>> eps(n);
    std::vector<double> div(n);
    A = 0;
    for (const unsigned q : fv.quadrature_point_indices()) {
        for (unsigned i = 0; i < n; ++i) {
            eps[i] = fv[displacement].symmetric_gradient(i, q);
            div[i] = trace(eps[i]);
        }
        const double w = fv.JxW(q);
        for (unsigned i = 0; i < n; ++i)
            for (unsigned j = 0; j <= i; ++j)
                A(i, j) += (lambda * div[i] * div[j] + 2 * mu * (eps[i] * eps[j])) * w;
    }
    for (unsigned i = 0; i < n; ++i)
        for (unsigned j = i + 1; j < n; ++j)
            A(i, j) = A(j, i);
}

// ---------------------------------------------------------------------------------------------
// Interaction integral

namespace {

/// Square plateau in the crack frame: 1 for |x|∞ <= r_in, 0 for |x|∞ >= r, linear between.
class Plateau : public Function<2> {
public:
    Plateau(const Point<2>& tip, const Tensor<2, 2>& R, double r, double r_in)
        : tip_(tip), R_(R), r_(r), r_in_(r_in) {}
    double value(const Point<2>& p, unsigned = 0) const override {
        const Tensor<1, 2> x = R_ * (p - tip_);
        const double d = std::max(std::abs(x[0]), std::abs(x[1]));
        return std::clamp((r_ - d) / (r_ - r_in_), 0.0, 1.0);
    }

private:
    Point<2> tip_;
    Tensor<2, 2> R_;
    double r_, r_in_;
};

} // namespace

IntegralOptions integral_options(const SlitRectangle& g, const std::vector<TractionLoad>& tractions,
                                 bool with_inertia) {
    IntegralOptions o;
    o.with_inertia = with_inertia;
    o.mirrored = g.mirrored;
    o.geometry = g;
    for (const auto& t : tractions)
        if (t.surface != TractionLoad::Surface::BodyFace) o.crack_face_loads.push_back(t);
    return o;
}

InteractionIntegral::InteractionIntegral(const DoFHandler<2>& dof, const ElasticMaterial& material,
                                         const Point<2>& tip, const Tensor<1, 2>& direction,
                                         const Rings& rings, const IntegralOptions& options)
    : dof_(dof), material_(material), rings_(rings), options_(options),
      // Two orders above the element's own rule: the auxiliary fields are not polynomials.
      quadrature_(dof.get_fe().degree + 3), face_quadrature_(dof.get_fe().degree + 3) {
    const Tensor<1, 2> e1 = direction / direction.norm();
    to_local_[0][0] = e1[0];
    to_local_[0][1] = e1[1];
    to_local_[1][0] = -e1[1];
    to_local_[1][1] = e1[0];
    const Tensor<2, 2>& R = to_local_;

    const FE_Q<2> fe_q(1);
    DoFHandler<2> q_dof(dof.get_triangulation());
    q_dof.distribute_dofs(fe_q);
    AffineConstraints<double> hanging;
    DoFTools::make_hanging_node_constraints(q_dof, hanging);
    hanging.close();
    FEValues<2> qv(fe_q, quadrature_,
                   update_values | update_gradients | update_quadrature_points | update_JxW_values);
    FEFaceValues<2> qf(fe_q, face_quadrature_,
                       update_values | update_quadrature_points | update_JxW_values);
    const unsigned nq = quadrature_.size(), nf = face_quadrature_.size();
    std::vector<double> q_value(nq), qf_value(nf);
    std::vector<Tensor<1, 2>> grad_q(nq);
    std::vector<types::global_dof_index> dofs(fe_q.n_dofs_per_cell());
    const double mu = material.mu(), kappa = material.kappa();

    for (const double side : rings.sides) {
        const double r = side / 2;
        Vector<double> q(q_dof.n_dofs());
        VectorTools::interpolate(q_dof, Plateau(tip, R, r, (1 - rings.ring_width) * r), q);
        hanging.distribute(q);
        // Cells that contribute: q varies on them (the q_,j terms), or, with the inertia term,
        // q > 0. Both handlers share the triangulation, so they walk the same cells in step.
        Ring ring;
        for (unsigned k = 0; k < options.crack_face_loads.size(); ++k)
            ring.faces.push_back(FaceData{k, {}, {}, {0, 0}});
        auto cell = dof.begin_active();
        for (const auto& qcell : q_dof.active_cell_iterators()) {
            qcell->get_dof_indices(dofs);
            double qmin = 1, qmax = 0;
            for (const auto i : dofs)
                qmin = std::min(qmin, q(i)), qmax = std::max(qmax, q(i));
            if (qmax > 0 && (options.with_inertia || qmin < qmax)) {
                ring.cells.push_back(cell);
                // The auxiliary fields, q and the weights at this cell's quadrature points do not
                // change during a run: computed once.
                qv.reinit(qcell);
                qv.get_function_values(q, q_value);
                qv.get_function_gradients(q, grad_q);
                for (unsigned p = 0; p < nq; ++p) {
                    AuxPoint a;
                    const Tensor<1, 2> x = R * (qv.quadrature_point(p) - tip);
                    const Tensor<1, 2> dq = R * grad_q[p];
                    a.JxW = qv.JxW(p);
                    a.q = q_value[p];
                    a.dq[0] = dq[0];
                    a.dq[1] = dq[1];
                    for (unsigned m = 0; m < 2; ++m) {
                        const auto aux =
                            williams::field(m == 0 ? williams::Mode::I : williams::Mode::II,
                                            {x[0], x[1]}, mu, kappa);
                        for (unsigned i = 0; i < 2; ++i) {
                            a.du1[m][i] = aux.grad[i][0];
                            for (unsigned j = 0; j < 2; ++j) {
                                a.eps[m][i][j] = 0.5 * (aux.grad[i][j] + aux.grad[j][i]);
                                a.sigma[m][i][j] = aux.stress[i][j];
                            }
                        }
                    }
                    ring.points.push_back(a);
                }
            }
            // Crack-face term: the boundary faces of every crack-face load where q > 0.
            if (qmax > 0)
                for (const auto f : qcell->face_indices()) {
                    if (!qcell->face(f)->at_boundary()) continue;
                    for (FaceData& fd : ring.faces) {
                        const TractionLoad& load = options.crack_face_loads[fd.load];
                        if (!traction_acts_on(qcell->face(f), options.geometry, load)) continue;
                        qf.reinit(qcell, f);
                        qf.get_function_values(q, qf_value);
                        bool any = false;
                        for (unsigned p = 0; p < nf; ++p)
                            any = any || qf_value[p] > 0;
                        if (!any) continue;
                        fd.faces.emplace_back(cell, f);
                        Tensor<1, 2> t_global;
                        t_global[load.component] = load.value;
                        const Tensor<1, 2> t = R * t_global;
                        const bool lower = load.surface == TractionLoad::Surface::CrackLower;
                        for (unsigned p = 0; p < nf; ++p) {
                            const FacePoint fp{qf_value[p] * qf.JxW(p), {t[0], t[1]}};
                            fd.points.push_back(fp);
                            Tensor<1, 2> x = R * (qf.quadrature_point(p) - tip);
                            // On the faces θ = +π (upper) or −π (lower): the sign of the zero.
                            x[1] = lower ? -0.0 : 0.0;
                            for (unsigned m = 0; m < 2; ++m) {
                                const auto aux =
                                    williams::field(m == 0 ? williams::Mode::I : williams::Mode::II,
                                                    {x[0], x[1]}, mu, kappa);
                                fd.I_unit[m] -=
                                    (fp.t[0] * aux.grad[0][0] + fp.t[1] * aux.grad[1][0]) * fp.qJxW;
                            }
                        }
                    }
                }
            ++cell;
        }
        std::erase_if(ring.faces, [](const FaceData& fd) { return fd.faces.empty(); });
        rings_data_.push_back(std::move(ring));
    }
}

std::vector<RingResult> InteractionIntegral::evaluate(const Vector<double>& u,
                                                      const Vector<double>* acceleration,
                                                      const std::vector<double>& factors) const {
    if (acceleration && !options_.with_inertia)
        throw std::logic_error("InteractionIntegral: built without the inertia term's cells");
    if (!factors.empty() && factors.size() != options_.crack_face_loads.size())
        throw std::logic_error("InteractionIntegral: one factor per crack-face load expected");
    const FiniteElement<2>& fe = dof_.get_fe();
    FEValues<2> fv(fe, quadrature_, update_values | update_gradients);
    FEFaceValues<2> ff(fe, face_quadrature_, update_gradients);
    const FEValuesExtractors::Vector displacement(0);
    const unsigned nq = quadrature_.size(), nf = face_quadrature_.size();
    std::vector<Tensor<2, 2>> grad(nq), face_grad(nf);
    std::vector<Tensor<1, 2>> acc(nq);
    const Tensor<2, 2>& R = to_local_;
    const Tensor<2, 2> Rt = transpose(R);
    const double rho = material_.rho, Ep = material_.E_prime();
    // The upper half of a mirror-symmetric ring carries half of each mode-I integral.
    const double half = options_.mirrored ? 2.0 : 1.0;

    std::vector<RingResult> out;
    for (unsigned k = 0; k < rings_data_.size(); ++k) {
        const Ring& ring = rings_data_[k];
        double I[2] = {0, 0}, J = 0;
        for (unsigned c = 0; c < ring.cells.size(); ++c) {
            fv.reinit(ring.cells[c]);
            fv[displacement].get_function_gradients(u, grad);
            if (acceleration) fv[displacement].get_function_values(*acceleration, acc);
            for (unsigned p = 0; p < nq; ++p) {
                const AuxPoint& x = ring.points[c * nq + p];
                // Everything in the crack frame: x1 along the crack, x2 normal to it.
                const Tensor<2, 2> G = R * grad[p] * Rt;
                const SymmetricTensor<2, 2> sigma = stress(G, material_);
                const Tensor<1, 2> a = acceleration ? Tensor<1, 2>(R * acc[p]) : Tensor<1, 2>();
                const double W = 0.5 * (sigma * symmetrize(G));
                double jp = -W * x.dq[0] + rho * (a[0] * G[0][0] + a[1] * G[1][0]) * x.q;
                for (unsigned i = 0; i < 2; ++i)
                    for (unsigned j = 0; j < 2; ++j)
                        jp += sigma[i][j] * G[i][0] * x.dq[j];
                J += jp * x.JxW;
                for (unsigned m = 0; m < 2; ++m) {
                    double W12 = 0, ip = 0;
                    for (unsigned i = 0; i < 2; ++i)
                        for (unsigned j = 0; j < 2; ++j) {
                            W12 += sigma[i][j] * x.eps[m][i][j];
                            ip +=
                                (sigma[i][j] * x.du1[m][i] + x.sigma[m][i][j] * G[i][0]) * x.dq[j];
                        }
                    ip -= W12 * x.dq[0];
                    ip += rho * (a[0] * x.du1[m][0] + a[1] * x.du1[m][1]) * x.q;
                    I[m] += ip * x.JxW;
                }
            }
        }
        // Crack-face terms: −∫ t_i u^aux_i,1 q ds (precomputed per unit load) and −∫ t_i u_i,1 q
        // ds.
        double I_face = 0;
        for (const FaceData& fd : ring.faces) {
            const double factor = factors.empty() ? 1.0 : factors[fd.load];
            for (unsigned m = 0; m < 2; ++m)
                I[m] += factor * fd.I_unit[m];
            I_face += factor * fd.I_unit[0];
            for (unsigned f = 0; f < fd.faces.size(); ++f) {
                ff.reinit(fd.faces[f].first, fd.faces[f].second);
                ff[displacement].get_function_gradients(u, face_grad);
                for (unsigned p = 0; p < nf; ++p) {
                    const FacePoint& fp = fd.points[f * nf + p];
                    const Tensor<2, 2> G = R * face_grad[p] * Rt;
                    J -= factor * (fp.t[0] * G[0][0] + fp.t[1] * G[1][0]) * fp.qJxW;
                }
            }
        }
        RingResult r;
        r.side = rings_.sides[k];
        r.K_I = 0.5 * Ep * I[0] * half;
        r.K_II = options_.mirrored ? 0.0 : 0.5 * Ep * I[1];
        r.J = J * half;
        r.K_from_J = std::sqrt(Ep * std::max(r.J, 0.0));
        r.reaches_loaded_face = !ring.faces.empty();
        r.K_I_face = 0.5 * Ep * I_face * half;
        out.push_back(r);
    }
    return out;
}

// ---------------------------------------------------------------------------------------------
// Output

namespace {

/// Stress tensor, σ_zz and von Mises from the displacement gradient.
class StressPostprocessor : public DataPostprocessor<2> {
public:
    explicit StressPostprocessor(const ElasticMaterial& m) : m_(m) {}
    void evaluate_vector_field(const DataPostprocessorInputs::Vector<2>& in,
                               std::vector<Vector<double>>& out) const override {
        for (unsigned p = 0; p < in.solution_gradients.size(); ++p) {
            Tensor<2, 2> G;
            for (unsigned c = 0; c < 2; ++c)
                G[c] = in.solution_gradients[p][c];
            const SymmetricTensor<2, 2> s = stress(G, m_);
            const double szz = m_.plane_stress ? 0.0 : m_.nu * (s[0][0] + s[1][1]);
            out[p](0) = s[0][0];
            out[p](1) = s[0][1];
            out[p](2) = s[1][0];
            out[p](3) = s[1][1];
            out[p](4) = szz;
            out[p](5) = std::sqrt(0.5 * ((s[0][0] - s[1][1]) * (s[0][0] - s[1][1]) +
                                         (s[1][1] - szz) * (s[1][1] - szz) +
                                         (szz - s[0][0]) * (szz - s[0][0])) +
                                  3 * s[0][1] * s[0][1]);
        }
    }
    std::vector<std::string> get_names() const override {
        return {"stress", "stress", "stress", "stress", "stress_zz", "von_mises"};
    }
    std::vector<DataComponentInterpretation::DataComponentInterpretation>
    get_data_component_interpretation() const override {
        using DCI = DataComponentInterpretation::DataComponentInterpretation;
        std::vector<DCI> v(4, DataComponentInterpretation::component_is_part_of_tensor);
        v.push_back(DataComponentInterpretation::component_is_scalar);
        v.push_back(DataComponentInterpretation::component_is_scalar);
        return v;
    }
    UpdateFlags get_needed_update_flags() const override { return update_gradients; }

private:
    ElasticMaterial m_;
};

} // namespace

void write_fields(const std::filesystem::path& file, const DoFHandler<2>& dof,
                  const Vector<double>& u, const ElasticMaterial& material, unsigned subdivisions,
                  const Vector<double>* velocity, double time, unsigned cycle) {
    std::filesystem::create_directories(file.parent_path());
    const StressPostprocessor stress_out(material);
    DataOut<2> data_out;
    data_out.attach_dof_handler(dof);
    const std::vector<DataComponentInterpretation::DataComponentInterpretation> vec(
        2, DataComponentInterpretation::component_is_part_of_vector);
    data_out.add_data_vector(u, std::vector<std::string>(2, "displacement"),
                             DataOut<2>::type_dof_data, vec);
    if (velocity)
        data_out.add_data_vector(*velocity, std::vector<std::string>(2, "velocity"),
                                 DataOut<2>::type_dof_data, vec);
    data_out.add_data_vector(u, stress_out);
    data_out.build_patches(subdivisions);
    DataOutBase::VtkFlags flags(time, cycle);
    flags.compression_level = DataOutBase::VtkFlags::ZlibCompressionLevel::best_speed;
    data_out.set_flags(flags);
    std::ofstream out(file);
    data_out.write_vtu(out);
}

// ---------------------------------------------------------------------------------------------
// History files (HDF5 through deal.II's wrapper, i.e. the HDF5 library deal.II itself links)

namespace {
FullMatrix<double> as_matrix(const std::vector<std::vector<double>>& rows) {
    FullMatrix<double> m(rows.size(), rows.empty() ? 0 : rows.front().size());
    for (unsigned i = 0; i < m.m(); ++i)
        for (unsigned j = 0; j < m.n(); ++j)
            m(i, j) = rows[i][j];
    return m;
}
} // namespace

void write_history(const std::filesystem::path& file, const StaticResult& result) {
    HDF5::File h5(file.string(), HDF5::File::FileAccessMode::create);
    h5.set_attribute("content",
                     std::string("static crack: one row per mesh level, one column per ring"));
    std::vector<double> dofs, cells, hmin, F, spread, K_I, seconds;
    std::vector<std::vector<double>> rK_I, rK_II, rJ, rKJ;
    for (const auto& l : result.levels) {
        dofs.push_back(l.n_dofs);
        cells.push_back(l.n_cells);
        hmin.push_back(l.h_min);
        F.push_back(l.F);
        spread.push_back(l.ring_spread);
        K_I.push_back(l.K_I);
        seconds.push_back(l.seconds);
        std::vector<double> a, b, c, d;
        for (const auto& r : l.rings) {
            a.push_back(r.K_I);
            b.push_back(r.K_II);
            c.push_back(r.J);
            d.push_back(r.K_from_J);
        }
        rK_I.push_back(a);
        rK_II.push_back(b);
        rJ.push_back(c);
        rKJ.push_back(d);
    }
    h5.write_dataset("n_dofs", dofs);
    h5.write_dataset("n_cells", cells);
    h5.write_dataset("h_min", hmin);
    h5.write_dataset("F", F);
    h5.write_dataset("K_I", K_I);
    h5.write_dataset("ring_spread", spread);
    h5.write_dataset("seconds", seconds);
    h5.write_dataset("ring_K_I", as_matrix(rK_I));
    h5.write_dataset("ring_K_II", as_matrix(rK_II));
    h5.write_dataset("ring_J", as_matrix(rJ));
    h5.write_dataset("ring_K_from_J", as_matrix(rKJ));
    if (!result.levels.empty()) {
        std::vector<double> sides;
        for (const auto& r : result.levels.front().rings)
            sides.push_back(r.side);
        h5.write_dataset("ring_sides", sides);
    }
}

void write_history(const std::filesystem::path& file, const DynamicResult& result) {
    HDF5::File h5(file.string(), HDF5::File::FileAccessMode::create);
    h5.set_attribute("content", std::string("elastodynamic crack: one group per run; K arrays are "
                                            "[ring][sample], SI units"));
    for (const auto& run : result.runs) {
        auto g = h5.create_group(run.label);
        g.set_attribute("h", run.h);
        g.set_attribute("dt", run.dt);
        g.set_attribute("n_dofs", static_cast<double>(run.n_dofs));
        g.write_dataset("t", run.t);
        g.write_dataset("K_I", as_matrix(run.K_I));
        g.write_dataset("K_II", as_matrix(run.K_II));
        g.write_dataset("J", as_matrix(run.J));
        g.write_dataset("kinetic_energy", run.kinetic);
        g.write_dataset("strain_energy", run.strain);
        g.write_dataset("external_work", run.work);
    }
}

// ---------------------------------------------------------------------------------------------
// Check on an exact field

void set_thread_limit(unsigned n) {
    MultithreadInfo::set_thread_limit(n == 0 ? numbers::invalid_unsigned_int : n);
}
unsigned n_threads() {
    return MultithreadInfo::n_threads();
}

std::vector<RingResult> check_exact_williams_field(const ExactFieldCheck& c) {
    // A square patch centred on the tip with the crack along the negative x axis.
    SlitRectangle g{-c.half_width,    -c.half_width, 2 * c.half_width,
                    2 * c.half_width, 0.0,           c.half_width};
    Triangulation<2> tria;
    make_slit_rectangle(tria, g,
                        grid_lines(g, CoarseGrid{2 * c.half_width / c.cells_per_side}, {}, {}));
    tria.refine_global(c.refinements);
    refine_towards(tria, Point<2>(0, 0), c.tip_refinements, c.half_width / 4);
    const FESystem<2> fe(FE_Q<2>(QGaussLobatto<1>(c.degree + 1)), 2);
    DoFHandler<2> dof(tria);
    dof.distribute_dofs(fe);

    // The exact displacement K_I u^I + K_II u^II; on the crack faces θ = ±π is decided by the
    // side of the cell the point belongs to, so evaluate per cell at the support points.
    Vector<double> u(dof.n_dofs());
    const auto& unit_points = fe.get_unit_support_points();
    std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
    const double mu = c.material.mu(), kappa = c.material.kappa();
    const MappingQ1<2> mapping;
    for (const auto& cell : dof.active_cell_iterators()) {
        cell->get_dof_indices(dofs);
        const bool upper = cell->center()[1] > 0;
        for (unsigned i = 0; i < fe.n_dofs_per_cell(); ++i) {
            const Point<2> p = mapping.transform_unit_to_real_cell(cell, unit_points[i]);
            williams::Vec x{p[0], p[1]};
            if (std::abs(x[1]) < 1e-14 && x[0] < 0) x[1] = upper ? 0.0 : -0.0;
            const unsigned comp = fe.system_to_component_index(i).first;
            double value = 0;
            if (std::hypot(x[0], x[1]) > 0) {
                value = c.K_I * williams::field(williams::Mode::I, x, mu, kappa).u[comp] +
                        c.K_II * williams::field(williams::Mode::II, x, mu, kappa).u[comp];
            }
            u(dofs[i]) = value;
        }
    }

    AffineConstraints<double> hanging;
    DoFTools::make_hanging_node_constraints(dof, hanging);
    hanging.close();
    hanging.distribute(u); // the conforming interpolant

    if (c.solve) {
        // Keep the exact values on the outer boundary only; solve K u = 0 inside.
        AffineConstraints<double> constraints;
        DoFTools::make_hanging_node_constraints(dof, constraints);
        for (const auto& cell : dof.active_cell_iterators())
            for (const auto f : cell->face_indices()) {
                const auto face = cell->face(f);
                if (!face->at_boundary() || face->boundary_id() == boundary_id::crack_upper ||
                    face->boundary_id() == boundary_id::crack_lower)
                    continue;
                std::vector<types::global_dof_index> fd(fe.n_dofs_per_face());
                face->get_dof_indices(fd);
                for (const auto i : fd)
                    if (!constraints.is_constrained(i)) {
                        constraints.add_line(i);
                        constraints.set_inhomogeneity(i, u(i));
                    }
            }
        constraints.close();
        DynamicSparsityPattern dsp(dof.n_dofs());
        DoFTools::make_sparsity_pattern(dof, dsp, constraints, false);
        SparsityPattern sp;
        sp.copy_from(dsp);
        SparseMatrix<double> A(sp);
        Vector<double> rhs(dof.n_dofs());
        const QGauss<2> quadrature(c.degree + 1);
        FEValues<2> fv(fe, quadrature, update_gradients | update_JxW_values);
        FullMatrix<double> cell_matrix(fe.n_dofs_per_cell(), fe.n_dofs_per_cell());
        Vector<double> cell_rhs(fe.n_dofs_per_cell());
        for (const auto& cell : dof.active_cell_iterators()) {
            fv.reinit(cell);
            cell_stiffness(fv, c.material, cell_matrix);
            cell_rhs = 0;
            cell->get_dof_indices(dofs);
            constraints.distribute_local_to_global(cell_matrix, cell_rhs, dofs, A, rhs);
        }
        SparseDirectUMFPACK direct;
        direct.initialize(A);
        direct.vmult(u, rhs);
        constraints.distribute(u);
    }

    Rings rings{c.ring_sides, 0.5};
    InteractionIntegral integral(dof, c.material, Point<2>(0, 0), Tensor<1, 2>({1.0, 0.0}), rings,
                                 IntegralOptions{});
    return integral.evaluate(u);
}

} // namespace perisif::fem
