#pragma once
// Fracture set-up: the critical-stretch rules (docs/theory.md §2), pre-notches, tip weakening and
// no-fail sets, and the damage field.
#include "lps/model.hpp"

namespace perisif::fracture {

/// The critical stretch s0 of the scene's rule for a horizon δ (docs/theory.md §2), times the
/// scene's fracture.stretch_scale:
///   paper           s0 = sqrt(5 G_c / (9 K δ))   (3D bond-based, Silling & Askari 2005; the
///                   paper's Eq. 3)
///   bond_based_2d   s0 = sqrt(π G_c / (3 κ' δ))   (derived)
///   osb_2d          s0 = sqrt(G_c / ([(6/π) μ + (16/(9π²)) (κ' − 2μ)] δ))   (unconfirmed)
///   osb_3d          s0 = sqrt(G_c / ([3μ + (3/4)⁴ (K − 5μ/3)] δ))   (Madenci & Oterkus)
///   given           the scene's fracture.s0
double critical_stretch(const Scene& scene);

/// Does the bond from p to p + ξ cross the notch segment (2D segment test in the x–y plane)?
bool crosses(const Notch& n, const double p[2], const double q[2]);

struct NotchStats {
    long deleted = 0;   ///< particles removed from the notch plane
    long bonds_cut = 0; ///< bonds cut (each pair counted twice)
};
/// Applies one notch to the model's reference bonds (delete-and-cut or cut-only).
NotchStats apply_notch(Model& m, const Notch& n);

/// Intact bonds of every particle.
std::vector<int> intact_bonds(const Model& m);

/// φ_i = 1 − intact/reference bonds (0 for particles without bonds).
void damage(const Model& m, Field& phi);

/// The particles "just ahead of" a notch tip: the existing particles nearest to the point half a
/// spacing beyond the tip on the notch line (two when the notch runs between lattice rows; in 3D
/// one per layer).
std::vector<std::size_t> particles_ahead_of_tip(const Model& m, const Notch& n, bool at_end);

} // namespace perisif::fracture
