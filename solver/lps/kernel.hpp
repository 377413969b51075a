#pragma once
// The LPS hot loops, all in one place (kernel.cpp). Each pass walks rows of particles; for each
// stencil offset it runs a contiguous, vectorisable loop over the row (partner = i + shift).
// Rows are shared among OpenMP threads; every particle's sum is formed in the same order
// whatever the thread count, so results do not depend on it.
#include <array>
#include <cmath>

#include "lps/forms.hpp"
#include "lps/model.hpp"

namespace perisif::lps {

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

/// Strain energy density W_i = (bulk/2) θ² + ½ Σ B_ij ω (e^d)² β V (docs/theory.md §1; B_ij
/// per the model's form, lps/forms.hpp).
void strain_energy(const Model& m, Field& W);

/// Partial stress σ_i = Σ_j t_ij M_ij ⊗ ξ β V (docs/theory.md §5), components xx yy zz xy yz xz;
/// in 2D plane strain σ_zz = λ θ (plane stress 0).
void partial_stress(const Model& m, std::array<Field, 6>& sigma);

/// Σ_i W_i V_i and Σ_i ½ ρ v² V_i.
double total_strain_energy(const Model& m);
double total_kinetic_energy(const Model& m);

} // namespace perisif::lps
