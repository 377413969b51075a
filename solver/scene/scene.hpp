#pragma once
// The scene: one TOML file describes every run (docs/scene-format.md documents each key).
// load_scene() parses, applies --set overrides, fills defaults and validates everything before a
// single particle exists; every problem is a SceneError naming the file, line, key and what was
// expected. The same Scene is read by the peridynamic solver and the deal.II references.
#include <array>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <memory>
#include <string>
#include <vector>

namespace perisif {

/// A user-input error: reported as "file:line: key: message" and mapped to exit status 2.
class SceneError : public std::runtime_error {
public:
    SceneError(std::string file, int line, std::string key, std::string message);
    const std::string& file() const { return file_; }
    int line() const { return line_; } ///< 0 when the key is absent from the file
    const std::string& key() const { return key_; }
    const std::string& reason() const { return reason_; }

private:
    std::string file_, key_, reason_;
    int line_;
};

using Vec2 = std::array<double, 2>;
using Vec3 = std::array<double, 3>;

struct SceneInfo {
    std::string name;
    std::string description;
};

/// A straight pre-notch from `start` to `end` (2D segment; in 3D it spans the whole thickness).
struct Notch {
    std::string name;
    Vec2 start{}, end{};
    enum class Mode { DeleteAndCut, CutOnly } mode = Mode::DeleteAndCut;
    /// Which ends are crack tips (an edge notch has one tip: `end`).
    bool tip_at_start = false, tip_at_end = true;
};

struct Geometry {
    Vec3 origin{0, 0, 0};
    Vec3 size{0, 0, 0}; ///< Lx, Ly (and Lz in 3D), m
    std::vector<Notch> notches;
};

struct Discretization {
    int dimension = 2;
    double dx = 0;    ///< lattice spacing, m
    double m = 3;     ///< horizon over spacing (exactly one of m, delta given; the other derived)
    double delta = 0; ///< horizon, m
    enum class Plane { Strain, Stress } plane = Plane::Strain; ///< 2D only
    bool periodic_z = true;                                    ///< 3D slab, periodic out of plane
    int layers_z = 0; ///< 3D: particle layers through the thickness (0: derive from size[2])
};

enum class Influence { InverseLength, Constant }; ///< ω = 1/|ξ| (LAMMPS) or ω = 1
/// How the cells cut by the horizon count: None (whole or nothing by the centre), Lammps (the
/// linear rule on |ξ| ≤ δ) or Exact (the area/volume of each cell inside the ball, cells whose
/// centre lies beyond δ included) or Isotropic (the linear rule with the horizon shell's factors
/// adjusted so that the lattice's fourth moment is isotropic; lattice.cpp).
enum class PartialVolume { None, Lammps, Exact, Isotropic };
enum class SurfaceCorrection { None, BondCount, Volume };

struct Material {
    double E = 0, nu = 0, rho = 0;
    double K_f = 0, G_c = 0; ///< one given, the other derived (plane-strain relation)
    Influence influence = Influence::InverseLength;
    PartialVolume partial_volume = PartialVolume::Lammps;
    SurfaceCorrection surface_correction = SurfaceCorrection::None;
    bool position_aware = false; ///< dilatation = "position_aware" (docs/solver.md)
    bool position_aware_deviatoric = false; ///< deviatoric = "position_aware" (2D; docs/solver.md)
    /// kinematics = "linear": bond extension ξ·η/|ξ|, force along ξ (small strain; docs/solver.md)
    bool linear_kinematics = false;
};

enum class StretchRule { Paper, BondBased2D, OSB2D, OSB3D, Given };

struct Fracture {
    bool enabled = false;
    StretchRule rule = StretchRule::Paper;
    double s0 = 0;              ///< resolved critical stretch (given when rule == Given)
    double tip_weakening = 1.0; ///< S0*/S0 on the particle ahead of every notch tip
    /// A factor on the rule's critical stretch (1: the rule itself), for studies that fit a rule
    /// to a target (verification/studies/critical_stretch.cpp).
    double stretch_scale = 1.0;
    std::vector<std::string> no_fail_sets;
};

/// A named particle set. Box: min/max corners; half-plane: point + outward normal (particles with
/// (x - point)·normal >= 0); face: the first `layers` particle layers at a face of the body
/// whatever dx is, optionally within the min/max box; notch face: the layer of particles next
/// to one face of a notch, optionally restricted to |s - s_mid| <= half_length along the notch.
struct ParticleSet {
    std::string name;
    enum class Kind { Box, HalfPlane, Face, NotchFace } kind = Kind::Box;
    Vec3 min{}, max{};
    int face_axis = 0, face_sign = -1; ///< face: axis 0–2 and the side (−1: "-x", +1: "+x")
    int layers = 1;
    Vec3 point{}, normal{};
    std::string notch;
    enum class Side { Upper, Lower, Both } side = Side::Both;
    std::optional<std::array<double, 2>> range; ///< [s_from, s_to] along the notch from start, m
};

/// Time profile f(t) multiplying a load's value.
struct Profile {
    enum class Kind { Step, Ramp, RampHold, Table } kind = Kind::Step;
    double t0 = 0;                            ///< ramp duration, s
    std::vector<std::array<double, 2>> table; ///< (t, f) pairs, t strictly increasing
    double operator()(double t) const;
};

struct Load {
    std::string set;
    enum class Kind { Velocity, Traction, Pressure, Symmetry, Fixed } kind = Load::Kind::Velocity;
    int component = 0; ///< 0,1,2 = x,y,z (velocity, traction, symmetry normal)
    double value = 0;  ///< m/s (velocity), Pa (traction, pressure)
    /// Traction: the body face the set lies on ("+y" = the face y = max); the total force is
    /// value × (face length or area covered by the set), spread over the set's particles.
    int face_axis = 1, face_sign = 1;
    Profile profile;
};

struct Solver {
    enum class Mode { Dynamic, QuasiStatic } mode = Mode::Dynamic;
    double end_time = 0; ///< dynamic: simulated time, s (or steps)
    long steps = 0;
    double safety = 0.7;      ///< Δt = safety × computed stable limit
    std::optional<double> dt; ///< explicit Δt (checked against the limit)
    // quasi-static load stepping: the load factor multiplies every load value
    double load_increment = 0; ///< per load step, in units of the load values (fraction)
    long load_steps = 0;
    bool stop_at_initiation = true;
    double fire_tolerance = 1e-6; ///< max residual force / max applied force
    long fire_max_iterations = 20000;
};

struct JIntegral {
    bool enabled = false;
    std::vector<double> contours;   ///< square side lengths 2r, m
    double min_side_over_delta = 2; ///< smallest accepted side, in δ (studies may use 1)
    long interval = 100;            ///< steps between evaluations (dynamic)
    double damage_threshold = 0.35; ///< damage of a crack-face particle (the paper, §2.2)
    Vec2 reference_point{0, 0}; ///< loading region: the tip is the damaged particle furthest
    bool skin_correction = true;
    bool align_with_crack = false;
    std::string notch; ///< the notch whose tip starts the tracked crack
};

/// Absorbing layers (dynamic runs): a viscous damping −ρ c(x) v in a band of the given
/// thickness along the named faces, c rising as (depth/thickness)² to c_max = 3 c_d ln(1/R) /
/// thickness, so that a normal-incidence wave returns from the band with amplitude ratio R
/// (viscous attenuation c/(2 c_d) per metre each way; the quadratic profile as in Collino &
/// Tsogka 2001). The material in the band stays elastic: the box stays finite for statics.
struct Absorbing {
    bool enabled = false;
    /// graded: c = c_max (depth/thickness)², the same for every component, sized by
    /// `reflection`; impedance: a uniform band whose integrated damping is the elastic
    /// impedance, c = c_d/thickness on the component normal to the face and c_s/thickness on
    /// the others (Lysmer & Kuhlemeyer's viscous boundary, spread over the band).
    enum class Profile { Graded, Impedance } profile = Profile::Graded;
    double thickness = 0;                                   ///< m
    std::vector<std::string> faces{"-x", "+x", "-y", "+y"}; ///< in-plane faces only
    double reflection = 1e-3;                               ///< graded only
};

struct Output {
    long field_interval = 0; ///< steps between field frames (0: first and last only)
    long history_interval = 10;
    std::vector<std::string> fields;
    long checkpoint_interval = 0;
};

/// A scene file as parsed (scene/section.hpp defines it: the TOML tree is the reader's business).
struct SceneSource;

struct Scene {
    std::string file; ///< path it was read from
    SceneInfo info;
    Geometry geometry;
    Discretization discretization;
    Material material;
    Fracture fracture;
    std::vector<ParticleSet> sets;
    std::vector<Load> loads;
    Solver solver;
    JIntegral jintegral;
    Absorbing absorbing;
    Output output;
    std::string resolved_toml; ///< the whole scene with every default filled in
    /// The parsed file after the --set overrides: the tables the solver passes through ([fem],
    /// [verification]) are read from it by the programs that own them, with the scene's own
    /// reader (scene/section.hpp: scene_reader::OwnedTable). Null for a scene built in code.
    std::shared_ptr<const SceneSource> source;
    const ParticleSet* find_set(const std::string& name) const;
    const Notch* find_notch(const std::string& name) const;
};

/// "section.key=value" from the command line; value parsed as a TOML value.
struct Override {
    std::string key, value;
};

Scene load_scene(const std::filesystem::path& file, const std::vector<Override>& overrides = {});
Scene parse_scene(const std::string& text, const std::string& file_label,
                  const std::vector<Override>& overrides = {});

/// Derived material constants (plane strain/stress per the scene).
struct Elastic {
    double K, mu, lambda; ///< 3D bulk, shear, Lamé
    double kappa2d;       ///< κ' (2D): K + μ/3 plane strain, E/(2(1-ν)) plane stress
    double E_prime;       ///< E/(1-ν²) plane strain, E plane stress
    double c_d, c_s, c_R; ///< dilatational, shear, Rayleigh speeds (2D sense for the plane)
};
Elastic elastic_constants(const Material& mat, const Discretization& disc);

} // namespace perisif
