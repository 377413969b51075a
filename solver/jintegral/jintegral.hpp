#pragma once
// The peridynamic dynamic J-integral (docs/theory.md §5–6, the paper's Eq. 6): particle fields from
// bond data, crack-tip tracking, J_1 and J_2 over square contours around the current tip with
// the crack-face and area terms, and mixed-mode K_I, K_II for stationary and running cracks.
// Called by the run driver every jintegral.interval steps (or every load step).
//
// 2D (plane strain or plane stress). In a 3D slab everything is evaluated on the middle z-layer
// with the in-plane components (exact for a plane-strain state, which a periodic slab holds):
// J is then per unit thickness of that layer.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "lps/model.hpp"
#include "scene/scene.hpp"

namespace perisif::jint {

/// A box of lattice sites [i0, i1) × [j0, j1) × [k0, k1) in which fields are evaluated; the
/// fields hold the sites in lattice order (i fastest), so the whole lattice stores them by the
/// model's own particle index.
struct Window {
    int i0 = 0, i1 = 0, j0 = 0, j1 = 0, k0 = 0, k1 = 1;
    std::size_t size() const { return std::size_t(i1 - i0) * (j1 - j0) * (k1 - k0); }
    bool contains(int i, int j, int k) const {
        return i >= i0 && i < i1 && j >= j0 && j < j1 && k >= k0 && k < k1;
    }
    std::size_t local(int i, int j, int k) const {
        return std::size_t(i - i0) +
               std::size_t(i1 - i0) * ((j - j0) + std::size_t(j1 - j0) * (k - k0));
    }
};
Window whole_lattice(const Lattice& lat);
/// The sites of one z-layer within the square |x − c|∞ ≤ half_side, clipped to the lattice.
Window window_around(const Lattice& lat, Vec2 centre, double half_side, int layer);
/// The z-layer the J-integral uses: 0 in 2D, nz/2 in 3D.
int evaluation_layer(const Lattice& lat);
/// The longest bond of the stencil (δ, or just below it for a non-integer m), m.
double horizon_reach(const Model& m);

/// Particle fields computed on demand from the current state (2D, in-plane components), for the
/// sites of `window` (index with window.local(i, j, k)); deleted particles hold zeros.
struct ParticleFields {
    std::array<Field, 6> stress; ///< partial stress, xx yy zz xy yz xz
    std::array<Field, 4> grad_u; ///< ∂u_a/∂x_b: xx, xy, yx, yy (a = row, b = column)
    std::array<Field, 4> grad_v; ///< velocity gradient, same layout
    Field W;                     ///< strain energy density
    Field kinetic;               ///< ½ ρ v·v
    std::array<Field, 2> accel;  ///< (f + b)/ρ from the last force evaluation
    Field damage;
    Field bond_ratio; ///< intact bonds / bonds of a bulk particle
    Window window;    ///< the sites these fields cover
};

struct FieldOptions {
    /// The paper's skin-effect compensation: W and σ of particles near crack faces scaled by
    /// their bond-count ratio (intact / bulk). Tests: without it K_II of a Williams field is
    /// 3 % high on the 5δ contour, with it 0.4 % low.
    bool skin_correction = true;
    /// σ and W at every site; false leaves them zero. (The J-integral gives compute_fields the
    /// list of sites it reads them at instead: the contour lines and the crack faces, not the
    /// area, whose integrand needs the gradients, velocities and accelerations only.)
    bool stress_and_energy = true;
    /// ∇u, ∇u̇, ½ρv·v and a at every site of the window (the area term's integrand). False,
    /// with a list of σ/W sites: at the listed sites only (the static J reads nothing else);
    /// the damage and the bond ratio are still formed everywhere, the other fields elsewhere are
    /// left as they were.
    bool gradients_everywhere = true;
};
/// Every site of the lattice (the writers' use).
ParticleFields compute_fields(const Model& m, const FieldOptions& opt);
/// Only the sites of `w` (the J-integral's use: a window around the tip keeps the cost of an
/// evaluation below that of one time step).
ParticleFields compute_fields(const Model& m, const FieldOptions& opt, const Window& w);
/// The same into f, reusing its storage (an evaluator's fields from one evaluation to the next).
void compute_fields(const Model& m, const FieldOptions& opt, const Window& w, ParticleFields& f);
/// The same with σ and W at the given sites of w only (window indices, ascending, no
/// repeats: a site out of order is skipped; opt.stress_and_energy is not read), each formed in
/// the pass over its row while the row's bonds and partners are in cache; with
/// opt.gradients_everywhere false, the gradients there only too. Fields not formed at a site
/// are left as f held them (zero in a new ParticleFields).
void compute_fields(const Model& m, const FieldOptions& opt, const Window& w, ParticleFields& f,
                    const std::vector<std::size_t>& stress_sites);

struct ContourResult {
    double side = 0;                   ///< 2r, m
    double J1 = 0, J2 = 0;             ///< global axes, J/m²
    double J1_crack = 0, J2_crack = 0; ///< crack axes
    double G = 0;                      ///< J_1 cos θ + J_2 sin θ
    double K_I = 0, K_II = 0;          ///< Pa m^½
    double area_term = 0;              ///< the inertia (area) part of J_1, for the report
    bool valid = false;
    std::string invalid_reason; ///< contour leaves the body, crosses another crack, tip lost
    // Extensions (diagnostics for the tests and the report).
    double side_used = 0;            ///< the side after snapping the lines to particle rows/columns
    double face_J1 = 0, face_J2 = 0; ///< the crack-face parts (global axes), included in J1, J2
    std::array<double, 2> opening{}; ///< mean face jump (Δu_1', Δu_2') in crack axes
    bool moving = false;             ///< K from the running-crack relations (speed above threshold)
};

struct TipState {
    bool found = false; ///< a tracked notch exists (the tip is the notch tip until it grows)
    std::array<double, 2> position{};
    /// Crack direction (rad, from +x): total least-squares line through the tip positions within
    /// 4δ of the current tip (the notch direction until they spread over δ).
    double angle = 0;
    /// m/s: least-squares slope of the length against time over the evaluations of the last
    /// 10δ/c_R (the time to cross 10δ at c_R), at least the last three.
    double speed = 0;
    double length = 0;     ///< path length from the notch tip (vertices ≥ δ apart), m
    bool branched = false; ///< two or more fronts (find_crack)
};

/// The crack in one evaluation: where the contours go and how fast the tip runs.
struct CrackFrame {
    Vec2 tip{};
    double angle = 0; ///< rad from +x (crack axes: x1' along the crack, x2' normal)
    double speed = 0; ///< m/s
};

/// How K_I and K_II are separated (docs/theory.md §6).
enum class ModeSeparation {
    /// J_1' = (A_I K_I² + A_II K_II²)/(2μ) (stationary: A_I = A_II, J_1' = (K_I² + K_II²)/E')
    /// with K_II/K_I = (Δu_1'/Δu_2')(A_I/A_II) from the face jump: free of J_2', whose
    /// crack-face term a lattice cannot sample near the tip (see contour.cpp). The default.
    Opening,
    /// Stationary: (K_I ± K_II)² = E'(J_1' ∓ J_2'), the signs of K_I ± K_II those of
    /// Δu_2' ± Δu_1'. Running cracks fall back to Opening (no closed form of A_IV).
    J2,
};

/// The terms of Eq. 6 that may be switched, for the tests and the reports.
struct ContourOptions {
    /// κ in the contour integrand and the area (inertia) term; off gives the static J.
    bool inertia = true;
    /// Sign of ρ u̇_i u̇_i,k in the area integrand: − as derived (docs/theory.md §6), or the
    /// paper's +.
    bool paper_area_sign = false;
    /// Square aligned with the crack axes (sampled by the nearest particle) instead of the lattice.
    bool align_with_crack = false;
    /// Running-crack relations (Nishioka–Atluri A_I, A_II) above this fraction of c_s: at
    /// 0.05 c_s (ν = 0.3) A_I is 0.18 % above 1 − ν and A_I/A_II 0.09 % above 1, so the static
    /// relations below it err by < 0.1 % in K.
    double moving_fraction = 0.05;
    ModeSeparation separation = ModeSeparation::Opening;
    /// Ω_ε of the paper's Eq. 6: particles closer than this many δ to the tip are left out of
    /// the area term. Its integrand ρ(ü·u,k − u̇·u̇,k) cancels to leading order near the tip
    /// (exactly for a steady field), but the non-local gradients within δ of the tip do not
    /// reproduce that cancellation of two r⁻² terms (tests: 29 % of J at 0.6 c_s without it).
    double area_exclusion = 1.0;
};

/// The J-integral over one square of side `side` centred on frame.tip, from fields whose window
/// covers the square. Marks the result invalid when the square (with a margin δ) leaves the
/// body or the window; the evaluator adds the crack checks.
ContourResult evaluate_contour(const Model& m, const ParticleFields& f, const CrackFrame& frame,
                               double side, const ContourOptions& opt);

/// Appends the sites of window w (window indices) whose σ and W evaluate_contour reads for this
/// square: its lines and the crack-face particles (the area term reads neither). They depend on
/// the geometry only, so the J-integral finds them first and forms σ and W there only.
void contour_line_sites(const Model& m, const Window& w, const CrackFrame& frame, double side,
                        const ContourOptions& opt, std::vector<std::size_t>& sites);

/// K_I, K_II from the crack-axis J components and the face jump (Δu_1', Δu_2') behind the tip.
struct ModeSplit {
    double K_I = 0, K_II = 0;
    bool moving = false; ///< the running-crack relations were used
};
ModeSplit split_modes(const Model& m, double J1c, double J2c, std::array<double, 2> opening,
                      double speed, const ContourOptions& opt);

/// The tracked crack of one evaluation: the damaged particles connected to the notch tip.
struct CrackCluster {
    std::vector<std::size_t> particles; ///< damaged (> threshold), connected to the notch tip
    std::vector<uint8_t> member;        ///< member[p] = 1 for p in particles (size N)
    std::vector<uint8_t> damaged;       ///< damaged[p] = 1 for every damaged particle (size N; the
                                        ///< lazy find_crack: for those it examined)
    std::vector<std::array<double, 2>> fronts; ///< the extremities (branch tips)
};

struct TrackerSettings {
    /// Damage of a crack-face particle: the scene's jintegral.damage_threshold (0.35, the paper;
    /// Ha & Bobaru 2010).
    double threshold = JIntegral{}.damage_threshold;
    Vec2 reference{};        ///< the loading region: the tip is the damaged particle furthest
    Vec2 notch_tip{};
    Vec2 notch_direction{1, 0};
    int layer = 0;
};
/// Flood fill over damaged particles (neighbours within 2dx) from those within δ of the notch
/// tip, on the layer s.layer. Fronts: the members with the largest geodesic distance from the
/// notch tip within 2δ of themselves, at least 3δ from it (geodesically) and ahead of it.
CrackCluster find_crack(const Model& m, const Field& damage, const TrackerSettings& s);
/// The same cluster with the damage formed only for the particles the walk reaches (from the
/// bond states, as fracture::damage forms it): c.damaged is then set for those only.
CrackCluster find_crack(const Model& m, const TrackerSettings& s);
/// The paper's tip: the member furthest from s.reference, averaged with the members within dx/2
/// of that distance and 2dx of it (the two face particles of a crack between lattice rows); the
/// notch tip while no member lies further than it.
Vec2 locate_tip(const Model& m, const CrackCluster& c, const TrackerSettings& s);

struct Evaluation {
    double time = 0;
    TipState tip;
    std::vector<ContourResult> contours;
};

/// Keeps the tip history between evaluations (one tracked crack per evaluator).
class Evaluator {
public:
    Evaluator(const Model& m, const Scene& scene);
    Evaluation evaluate(const Model& m, double time);
    const std::vector<Evaluation>& history() const { return history_; }
    /// The rows y in [first, second) whose u, v, f, b and θ the next evaluate() reads (the
    /// contour window around the tip the bond states give now, and its partners); the tip search
    /// itself reads the bond states only. A run cut into slabs gathers just these rows.
    std::array<int, 2> rows_read(const Model& m) const;
    /// Checkpoint support: the tip path and the tip history, which the angle, speed and length
    /// of later evaluations read (the contours of past evaluations are not kept).
    std::vector<double> save_state() const;
    void restore_state(const std::vector<double>& state);
    /// Switches for the tests (the scene's skin_correction and align_with_crack are copied in).
    ContourOptions& contour_options() { return contour_opt_; }
    FieldOptions& field_options() { return field_opt_; }

private:
    const Scene& scene_;
    std::vector<Evaluation> history_;
    std::array<double, 2> notch_tip_{};
    /// In-plane positions of the particles that carry a crack-face load (pressure or traction
    /// on a notch_face set): the contour integral has no term for the work of loads inside it.
    std::vector<std::array<double, 2>> loaded_faces_;
    std::array<double, 2> notch_direction_{};
    ContourOptions contour_opt_;
    FieldOptions field_opt_;
    TrackerSettings tracker_settings(int layer) const;
    /// The window whose fields the contours read: the largest square around the tip (its
    /// bounding box when aligned with the crack) and 2dx.
    Window contour_window(const Lattice& lat, Vec2 tip, int layer) const;
    std::vector<Vec2> path_; ///< tip path vertices, at least δ apart, from the notch tip
    /// The tip positions of the past evaluations whose crack had grown (length > 0), in time
    /// order: the angle fit's candidates, without a walk over the whole history.
    std::vector<Vec2> grown_tips_;
    /// The last evaluation's fields: their storage is reused by the next one (none of their
    /// values is: compute_fields writes every entry it is read for).
    ParticleFields fields_;
    std::vector<std::size_t> stress_sites_; ///< the window sites whose σ and W are read (reused)
    std::vector<Vec2> stray_damage_; ///< damaged window sites outside the tracked crack (reused)
    std::vector<std::size_t> contour_order_; ///< the contours by falling side (evaluated so)
};

} // namespace perisif::jint
