#pragma once
// The LPS hot loops, all in one place (kernel.cpp). Each pass walks rows of particles; for each
// stencil offset it runs a contiguous, vectorisable loop over the row (partner = i + shift).
// Rows are shared among OpenMP threads; every particle's sum is formed in the same order
// whatever the thread count, so results do not depend on it.
#include <array>
#include <cmath>

#include "lps/model.hpp"

namespace perisif::lps {

/// The deviatoric weight basis of the position-aware deviatoric part (model.hpp): 1, cos 4φ and
/// sin 4φ of the bond's direction in the xy plane, even in ξ (a bond and its reverse agree).
inline std::array<double, 3> deviatoric_basis(const Offset& o) {
    const double x2 = o.xi[0] * o.xi[0], y2 = o.xi[1] * o.xi[1], r4 = (x2 + y2) * (x2 + y2);
    return {1.0, (x2 * x2 - 6 * x2 * y2 + y2 * y2) / r4,
            4 * o.xi[0] * o.xi[1] * (x2 - y2) / r4};
}

/// One bond's deformed state as the force state sees it (the post-processing passes' form of
/// the kernel's per-bond maths): η = u_j − u_i and
///   nonlinear kinematics: yv = ξ + η, y = |yv|, e = y − |ξ|;
///   linear kinematics:    yv = ξ,     y = |ξ|,  e = (ξ/|ξ|)·η;
/// the force acts along yv / y.
struct BondState {
    double yv[3];
    double y, e;
};
inline BondState bond_state(const Model& m, const Offset& o, std::size_t i, std::size_t j) {
    const double eta[3] = {m.u[0][j] - m.u[0][i], m.u[1][j] - m.u[1][i], m.u[2][j] - m.u[2][i]};
    BondState b;
    if (m.linear_kinematics) {
        for (int a = 0; a < 3; ++a)
            b.yv[a] = o.xi[a];
        b.y = o.length;
        b.e =
            o.xi[0] / o.length * eta[0] + o.xi[1] / o.length * eta[1] + o.xi[2] / o.length * eta[2];
    } else {
        for (int a = 0; a < 3; ++a)
            b.yv[a] = o.xi[a] + eta[a];
        b.y = std::sqrt(b.yv[0] * b.yv[0] + b.yv[1] * b.yv[1] + b.yv[2] * b.yv[2]);
        b.e = b.y - o.length;
    }
    return b;
}

/// m_i = Σ_j ω x² β V over the intact bonds (docs/theory.md §1); done once, after the notches.
void weighted_volume(Model& m);

/// Breaks the bonds whose stretch exceeds the critical stretch (if m.fracture; compared as
/// squared lengths, no sqrt) and computes θ_i and the per-particle force coefficients.
/// Returns the number of bonds broken (each pair counted twice).
long bonds_and_dilatation(Model& m);

/// f_i = Σ_j (t_ij + t_ji) M_ij β V (gather form, race-free). Needs bonds_and_dilatation first.
void internal_force(Model& m);

/// Which loops evaluate this model: "AVX-512 rows" or "AVX2 rows" (the LPS fast path, as the
/// build's instruction set allows) or "span loops" (every other form, or no AVX2 target).
const char* kernel_path(const Model& m);

/// Both passes: the force evaluation of one step. Returns the bonds broken (of the own rows).
/// A model cut into slabs fills its halo rows first with what each pass reads of its partners:
/// u for the stretches and θ; then the dilatation pass's per-particle results.
inline long evaluate(Model& m) {
    if (m.halo) m.halo->fill(m, {&m.u[0], &m.u[1], &m.u[2]});
    const long broken = bonds_and_dilatation(m);
    if (m.halo) {
        m.halo->fill(m, {&m.coef_force});
        if (m.position_aware())
            for (auto& g : m.pa->G)
                m.halo->fill(m, {&g});
        if (m.position_aware_deviatoric()) m.halo->fill(m, {&m.theta});
    }
    internal_force(m);
    return broken;
}

/// Strain energy density W_i = (bulk/2) θ² + (g c_dev / 2m) Σ ω (e^d)² β V (docs/theory.md §1).
/// The dilatational part of particle i's force state along offset o, per unit ω |ξ| (t_ij =
/// ω (this · |ξ| + B_i e^d)): c_dil θ_i / m_i, or Q_i c_ik with the position-aware dilatation.
double position_aware_dilatational_coefficient(const Model& m, std::size_t i, const Offset& o);
inline double dilatational_coefficient(const Model& m, std::size_t i, const Offset& o) {
    return m.position_aware() ? position_aware_dilatational_coefficient(m, i, o)
                            : m.coef_dil[i] * m.theta[i];
}
/// The deviatoric part's coefficient, t_ij ∋ ω (this · e^d_i): B_i, or B_i h_ik with the
/// position-aware deviatoric part.
inline double deviatoric_coefficient(const Model& m, std::size_t i, const Offset& o) {
    if (!m.position_aware_deviatoric()) return m.coef_dev[i];
    const auto b = deviatoric_basis(o);
    return m.pa->E[0][i] * b[0] + m.pa->E[1][i] * b[1] + m.pa->E[2][i] * b[2];
}
void strain_energy(const Model& m, Field& W);

/// Partial stress σ_i = Σ_j t_ij M_ij ⊗ ξ β V (docs/theory.md §5), components xx yy zz xy yz xz;
/// in 2D plane strain σ_zz = λ θ (plane stress 0).
void partial_stress(const Model& m, std::array<Field, 6>& sigma);

/// Σ_i W_i V_i and Σ_i ½ ρ v² V_i.
double total_strain_energy(const Model& m);
double total_kinetic_energy(const Model& m);

} // namespace perisif::lps
