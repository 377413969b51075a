#pragma once
// LAMMPS inputs written from a scene file (verification/lammps/README.md): the scene's own
// particles (perisif's model: lattice, notches, sets, loads) as a LAMMPS data file for
// atom_style peri, and an input script for pair_style peri/lps that solves the same discrete
// equations as perisif — the same bonds, influence function ω = 1/|ξ|, LAMMPS' partial-volume
// rule, LPS forces, velocity Verlet with the same Δt, the same body forces and constraints —
// dumping reference positions, displacements and velocities every J-integral interval for
// `perisif post --lammps`.
//
// Bonds: peri/lps bonds every pair within the horizon of its type pair. The scene's notches cut
// some of those pairs; the generator gives the particles types such that each type pair is
// either all bonded or all cut (cut pairs get a horizon below dx), and checks that the bonds
// LAMMPS will form are exactly the model's.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lps/model.hpp"
#include "scene/scene.hpp"

namespace perisif::lammps {

/// The particle types: type[i] (0-based, for existing particles) and, per type pair, whether
/// their pairs within the horizon are bonded, and the critical stretch LAMMPS' s00 takes.
struct TypePartition {
    std::vector<int> type; ///< per lattice site, -1 for deleted particles
    int types = 0;
    std::vector<uint8_t> bonded; ///< [a * types + b]: 1 bonded, 0 cut (symmetric)
    std::vector<double> s0;      ///< per type: the particles' critical stretch (∞: none)
    long cut_pairs = 0;          ///< type pairs whose horizon is set below dx
    int refinements = 0;         ///< classes split by position to remove conflicts
};

/// Types from the model's bond table: particles with the same cut pattern (the stencil offsets
/// whose partner exists but whose bond the notches cut) and critical stretch share a type;
/// classes whose pairs disagree are split by in-plane site, then by site.
TypePartition partition_types(const Model& m);

/// The bonds LAMMPS forms with these types (pairs within the horizon whose type pair is
/// bonded), each pair counted from both ends; equal to m.bond_count() when the types are right.
long lammps_bond_count(const Model& m, const TypePartition& t);

/// m_i as LAMMPS' peri/lps computes it (FixPeriNeigh::setup, LAMMPS 29 Sep 2021): Σ ω |Δx0|² β V
/// over the bonds with Δx0 = x0_i − x0_j, the stored reference positions, taken without the
/// periodic image — a bond across the periodic z boundary counts |Δx0| with Δx0_z ≈ ∓(L_z −
/// |ξ_z|) instead of |ξ| (the force and dilatation loops do take the image). Equal to m.mvol
/// where no bond crosses the boundary; larger within δ of it. ω = 1/|Δx0| (inverse_length).
Field lammps_weighted_volume(const Model& m);
/// Puts those weighted volumes into the model (m_i and the per-particle LPS coefficients), so
/// that perisif solves the equations LAMMPS solves; for the cross-check's term-by-term account.
void use_lammps_weighted_volume(Model& m);

struct GeneratorOptions {
    std::string scene_label;         ///< how the scene is named in the files' headers
    std::vector<Override> overrides; ///< recorded in generated.json
    long dump_interval = 0;          ///< steps between dumps (0: the J-integral's interval)
};

/// Writes DIR/in.lammps, DIR/particles.data, DIR/generated.json and creates DIR/dumps. Throws
/// SceneError for what LAMMPS' peri/lps cannot represent (2D, another partial-volume rule or
/// influence function, a surface correction, absorbing layers, a prescribed velocity that is not
/// a step). Returns generated.json's content.
nlohmann::json write_lammps_input(const Scene& scene, const GeneratorOptions& opt,
                                  const std::filesystem::path& dir);

} // namespace perisif::lammps
