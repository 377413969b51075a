#pragma once
// The per-bond maths of the LPS forms, apart from the loops that apply them (the loops are in
// kernel.cpp, the stress and energy passes in kernel.cpp and jintegral/fields.cpp). Each form
// is a small struct over the model's per-particle arrays that says, for one bond i → j along
// offset o (docs/theory.md §1):
//   end():  what end i carries, t_ij = ω (D_ij |ξ| + B_ij e^d_ij), e^d_ij = e − θ_i |ξ| / d
//           (the partial stress and the strain energy);
//   pair(): what the pair carries, t_ij + t_ji per unit ω (the force pass), from the folded
//           per-particle coefficients P_i = θ_i (c_dil/m_i − B_i/d) that the dilatation pass
//           writes (model.hpp).
// `at(o)` holds what a form needs of the offset (its tensor and deviatoric weights): the force
// loop forms it once per offset, the stress and energy passes once per bond. The forms:
//   LpsForm:                     D = c_dil θ_i / m_i, B = g_i c_dev / m_i;
//   PositionAwareForm:           D = c_ik Q_i = Σ_c G_c,i q_c (model.hpp), B as LPS;
//   PositionAwareDeviatoricForm: D as position-aware, B = B_i h_ik = Σ_c E_c,i b_c.
// The LPS fast path (kernel.cpp, AVX-512 or AVX2 rows) applies LpsForm::pair in vector
// operations.
#include <array>
#include <cmath>
#include <cstddef>

#include "lps/model.hpp"

namespace perisif::lps {

/// The deviatoric weight basis of the position-aware deviatoric part (model.hpp): 1, cos 4φ and
/// sin 4φ of the bond's direction in the xy plane, even in ξ (a bond and its reverse agree).
inline std::array<double, 3> deviatoric_basis(const Offset& o) {
    const double x2 = o.xi[0] * o.xi[0], y2 = o.xi[1] * o.xi[1], r4 = (x2 + y2) * (x2 + y2);
    return {1.0, (x2 * x2 - 6 * x2 * y2 + y2 * y2) / r4,
            4 * o.xi[0] * o.xi[1] * (x2 - y2) / r4};
}

/// q_c = ξ_a ξ_b / |ξ|² (twice that off the diagonal), so that c_ik = Σ_c A_c q_c = ξᵀAξ/|ξ|²
/// (components xx yy zz xy yz xz, as model.hpp).
inline std::array<double, 6> tensor_weights(const Offset& o) {
    const double x2 = o.length * o.length;
    return {o.xi[0] * o.xi[0] / x2,     o.xi[1] * o.xi[1] / x2,     o.xi[2] * o.xi[2] / x2,
            2 * o.xi[0] * o.xi[1] / x2, 2 * o.xi[1] * o.xi[2] / x2, 2 * o.xi[0] * o.xi[2] / x2};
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

/// D_ij and B_ij of one end (see the top of this file).
struct EndCoefficients {
    double D, B;
};

/// The LPS form: t_ij + t_ji = ω [(P_i + P_j)|ξ| + (B_i + B_j) e].
struct LpsForm {
    const double *P, *B, *cdil, *theta;
    explicit LpsForm(const Model& m)
        : P(m.coef_force.data()), B(m.coef_dev.data()), cdil(m.coef_dil.data()),
          theta(m.theta.data()) {}
    struct At {};
    At at(const Offset&) const { return {}; }
    template <int D>
    double pair(const At&, std::size_t i, std::size_t j, double x, double e) const {
        return (P[i] + P[j]) * x + (B[i] + B[j]) * e;
    }
    EndCoefficients end(const At&, std::size_t i) const { return {cdil[i] * theta[i], B[i]}; }
};

/// The position-aware dilatation: the |ξ| term gains Σ_c (G_c,i + G_c,j) q_c (c_ji has c_ij's
/// form with A_j: the quadratic form is even in ξ).
struct PositionAwareForm {
    const double *P, *B;
    const double* G[6];
    explicit PositionAwareForm(const Model& m) : P(m.coef_force.data()), B(m.coef_dev.data()) {
        for (int c = 0; c < 6; ++c)
            G[c] = m.pa->G[c].data();
    }
    struct At {
        std::array<double, 6> q;
    };
    At at(const Offset& o) const { return {tensor_weights(o)}; }
    /// Σ_c (G_c,i + G_c,j) q_c over the components a dimension has (2D: xx yy xy).
    template <int D>
    double dilatational_pair(const At& a, std::size_t i, std::size_t j) const {
        const auto& q = a.q;
        double g = (G[0][i] + G[0][j]) * q[0] + (G[1][i] + G[1][j]) * q[1] + (G[3][i] + G[3][j]) * q[3];
        if constexpr (D == 3)
            g += (G[2][i] + G[2][j]) * q[2] + (G[4][i] + G[4][j]) * q[4] + (G[5][i] + G[5][j]) * q[5];
        return g;
    }
    template <int D>
    double pair(const At& a, std::size_t i, std::size_t j, double x, double e) const {
        return (dilatational_pair<D>(a, i, j) + P[i] + P[j]) * x + (B[i] + B[j]) * e;
    }
    /// Σ_c G_c,i q_c over all six slots (those a 2D model lacks hold zeros).
    double dilatational_end(const At& a, std::size_t i) const {
        double g = 0;
        for (int c = 0; c < 6; ++c)
            g += G[c][i] * a.q[c];
        return g;
    }
    EndCoefficients end(const At& a, std::size_t i) const { return {dilatational_end(a, i), B[i]}; }
};

/// The position-aware dilatation with the position-aware deviatoric part (2D):
/// t_ij + t_ji = ω [Σ_c (G_c,i + G_c,j) q_c |ξ| + h_i e^d_i + h_j e^d_j], h_i = Σ_c E_c,i b_c,
/// e^d_i = e − θ_i |ξ|/2 (P and B are not used).
struct PositionAwareDeviatoricForm {
    PositionAwareForm dil;
    const double *E[3], *theta;
    explicit PositionAwareDeviatoricForm(const Model& m) : dil(m), theta(m.theta.data()) {
        for (int c = 0; c < 3; ++c)
            E[c] = m.pa->E[c].data();
    }
    struct At {
        PositionAwareForm::At dil;
        std::array<double, 3> b;
    };
    At at(const Offset& o) const { return {dil.at(o), deviatoric_basis(o)}; }
    double h(const At& a, std::size_t i) const {
        return E[0][i] * a.b[0] + E[1][i] * a.b[1] + E[2][i] * a.b[2];
    }
    template <int D>
    double pair(const At& a, std::size_t i, std::size_t j, double x, double e) const {
        static_assert(D == 2, "the position-aware deviatoric part is 2D");
        const double xh = 0.5 * x;
        return dil.dilatational_pair<D>(a.dil, i, j) * x + h(a, i) * (e - theta[i] * xh) +
               h(a, j) * (e - theta[j] * xh);
    }
    EndCoefficients end(const At& a, std::size_t i) const {
        return {dil.dilatational_end(a.dil, i), h(a, i)};
    }
};

/// Calls fn with the form struct of the model's LPS form.
template <class Fn>
decltype(auto) with_form(const Model& m, Fn&& fn) {
    if (m.position_aware_deviatoric()) return fn(PositionAwareDeviatoricForm(m));
    if (m.position_aware()) return fn(PositionAwareForm(m));
    return fn(LpsForm(m));
}

/// One end of an intact bond in the deformed state b: t_ij, e^d_ij and B_ij.
struct EndForce {
    double t, ed, B;
    /// The bond's share of the deviatoric energy density, ½ B ω (e^d)² β V.
    double deviatoric_energy(const Offset& o, double V) const {
        return 0.5 * B * o.omega * ed * ed * o.beta * V;
    }
};
template <class Form>
inline EndForce end_force(const Model& m, const Form& form, const typename Form::At& at,
                          std::size_t i, const Offset& o, double e) {
    const EndCoefficients c = form.end(at, i);
    const double ed = e - m.theta[i] * o.length * (1.0 / m.lps.theta_norm);
    return {o.omega * (c.D * o.length + c.B * ed), ed, c.B};
}

/// The partial stress of one end, t_ij M ⊗ ξ β V with M = yv / y (xx yy zz xy yz xz).
inline std::array<double, 6> bond_stress(const EndForce& f, const Offset& o, const BondState& b,
                                         double V) {
    const double s = f.t * o.beta * V / b.y;
    return {s * b.yv[0] * o.xi[0], s * b.yv[1] * o.xi[1], s * b.yv[2] * o.xi[2],
            s * b.yv[0] * o.xi[1], s * b.yv[1] * o.xi[2], s * b.yv[0] * o.xi[2]};
}

} // namespace perisif::lps
