#pragma once
// The state of one peridynamic body: structure-of-arrays per particle, one byte per
// (offset, particle) for the bond state. Built once from a Scene (build_model), advanced by the
// integrators, read by the J-integral and the writers. The per-bond maths lives in lps/forms.hpp,
// the loops in lps/kernel.cpp.
#include <array>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <optional>
#include <vector>

#include "lattice/lattice.hpp"
#include "scene/scene.hpp"

namespace perisif {

using Field = std::vector<double>;
using VecField = std::array<Field, 3>; ///< x, y, z components (z unused in 2D)

/// LPS constants, pre-folded so that the kernel reads t_ij = ω (A_i x + B_i e^d_i) with
/// A_i = c_dil θ_i / m_i and B_i = g_i c_dev / m_i (docs/theory.md §1):
/// 3D: c_dil = 3K, c_dev = 15μ, θ = (3/m) Σ ω x e V;  2D: c_dil = 2κ', c_dev = 8μ, θ = (2/m) Σ ...
struct LpsConstants {
    double c_dil = 0, c_dev = 0; ///< see above
    double theta_norm = 0;       ///< d (3 or 2): θ = (d/m) Σ ω x e V, e^d = e − θ x / d
    double bulk = 0;             ///< K (3D) or κ' (2D): W = (bulk/2) θ² + ...
};

struct Model;

/// A model cut into slabs along y (parallel/decomposition.hpp) holds its own rows of particles
/// and, on each side, the rows of its neighbours that its bonds reach (one horizon); the force
/// passes compute only its own rows, once the halo rows of what they read are filled in.
struct HaloExchange {
    virtual ~HaloExchange() = default;
    /// Copies the neighbours' values of these per-particle fields into the halo rows.
    virtual void fill(Model& m, std::initializer_list<Field*> fields) const = 0;
};

/// Position-aware dilatation (material.dilatation = "position_aware"): θ_i = Σ ω β V c_ik |ξ| e
/// with c_ik = ξᵀA_iξ/|ξ|² and A_i solving Σ_k ω β V c_ik ξ⊗ξ = I over the reference family, so
/// that θ = tr ε under any homogeneous strain whatever the family's shape (the aim of Mitchell,
/// Silling & Littlewood 2015); A = (d/m) I in the bulk gives LPS back. Components xx, yy, zz,
/// xy, yz, xz (2D: xx, yy, xy in slots 0, 1, 3).
///
/// Position-aware deviatoric part (material.deviatoric = "position_aware", 2D, with the
/// position-aware dilatation): W_i = (bulk/2) θ² + (B_i/2) Σ ω h_ik β V e_d² with the bond
/// weight h_ik = Σ_c H_c,i b_c(ξ), b = (1, cos 4φ, sin 4φ) of the bond's direction φ, and H_i
/// fitted to the reference family so that the deviatoric energy of every homogeneous strain is
/// the bulk's (H = (1, 0, 0) in the bulk: LPS again). The force state is
/// t_ij = ω [Q_i c_ij |ξ| + B_i h_ij e_d], e_d = e − θ_i|ξ|/d, and S_i = Σ ω h β V |ξ| e_d.
struct PositionAware {
    std::array<Field, 6> A; ///< A_i
    std::array<Field, 6> T; ///< Σ ω β V |ξ| e q_c over intact bonds (last evaluation)
    std::array<Field, 6> G; ///< Q_i A_i, Q_i = bulk θ_i − B_i S_i/d (force pass)
    bool deviatoric = false; ///< the position-aware deviatoric part is on (its fields below)
    /// Families that keep h = 1: a singular fit, or fitted weights h_ik ≤ 0 on an intact bond.
    long deviatoric_fallbacks = 0;
    std::array<Field, 3> H; ///< H_i
    std::array<Field, 3> R; ///< Σ ω β V |ξ|² b_c over the reference family (S_i's θ term)
    std::array<Field, 3> E; ///< B_i H_i: t ∋ ω (Σ_c E_c b_c) e_d
    std::array<Field, 3> U; ///< Σ ω β V |ξ| e b_c over intact bonds, c = 1, 2 (c = 0 is θ's E1)
};

struct Model {
    Lattice lat;
    Stencil stencil;
    Elastic elastic{};
    LpsConstants lps;
    double rho = 0;
    bool plane_strain = true; ///< 2D: plane strain (σ_zz = λθ) or plane stress
    /// material.kinematics = "linear": the bond extension is e = ξ·η/|ξ| and the force acts
    /// along ξ (small strain, small rotation); otherwise e = |ξ + η| − |ξ| along ξ + η.
    bool linear_kinematics = false;

    // Per particle.
    std::vector<uint8_t> exists; ///< 0: deleted (on a notch plane) — no bonds, no output
    VecField u, v, f, b; ///< displacement, velocity, internal force density, body force density
    Field mvol;          ///< weighted volume m_i (reference family)
    Field theta;         ///< dilatation θ_i (last force evaluation)
    Field coef_dil, coef_dev; ///< A_i / θ_i factor c_dil/m_i and B_i = g_i c_dev/m_i
    /// P_i = θ_i (c_dil/m_i − B_i/d), so that t_ij = ω (P_i |ξ| + B_i e): the force pass reads
    /// two numbers per partner instead of three (set by bonds_and_dilatation).
    Field coef_force;
    Field surface_factor; ///< g_i (surface correction of the deviatoric stiffness)
    /// The position-aware forms' per-particle state: present only with material.dilatation =
    /// "position_aware" (the LPS form carries none of it).
    std::optional<PositionAware> pa;
    bool position_aware() const { return pa.has_value(); }
    bool position_aware_deviatoric() const { return pa && pa->deviatoric; }
    Field s0; ///< per-particle critical stretch (∞ for no-fail particles)
    std::vector<int> bonds0;   ///< bonds in the reference configuration (after the notches)
    std::vector<uint8_t> bond; ///< bond[k·N + i]: 1 intact, 0 broken or absent

    /// The rows y in [own_y0, own_y1) of every z layer are this model's own (own_y1 < 0: all);
    /// the others are halo, filled by `halo` before each pass that reads them.
    int own_y0 = 0, own_y1 = -1;
    std::shared_ptr<const HaloExchange> halo;
    bool whole() const { return own_y1 < 0; }

    double time = 0;
    long step = 0;
    long bonds_broken = 0; ///< since the start
    bool fracture = false; ///< bonds may break

    std::size_t size() const { return lat.size(); }
    int dim() const { return lat.dim; }
    std::size_t bond_count() const; ///< intact bonds (each pair counted twice)
};

/// Lattice, stencil, notches, per-particle constants and the weighted volumes; throws
/// SceneError for what the scene file could not show (an empty set, a notch that deletes all).
Model build_model(const Scene& scene);

} // namespace perisif
