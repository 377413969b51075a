// The 2D plane-strain model against the 3D periodic slab (the paper's own setting: LAMMPS, a
// simple cubic lattice, 2m + 1 layers, periodic in z), on the Kalthoff–Winkler SIF scene at
// dx = 1 mm, fracture off, 0–30 µs: the same K_II(t) within 2 %, and what the 2D
// saves (wall time, particles and bonds). The 3D run is the one-key change a user makes, so it
// takes the 3D default of isotropic partial volumes (2D keeps LAMMPS' rule; docs/solver.md).
//   K_II difference: RMS over 10–25 µs of |K_II(3D)| − |K_II(2D)| over the peak |K_II(2D)|, on
//   each contour, the 2D history interpolated at the 3D times; both also against deal.II
//   (kalthoff_kii_error).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "verification/cases/case_support.hpp"
#include "verification/cases/cases.hpp"
#include "verification/studies/studies.hpp"

namespace perisif::verification {
namespace {

constexpr double kDx = 1e-3;

RunSpec slab_run(int dim) {
    return kalthoff_sif_run(dim == 3 ? PdModel::Slab : PdModel::PlaneStrain, kDx);
}

double kii_difference(const RunOutcome& a, const RunOutcome& ref, std::size_t k) {
    return rms_difference(pd_k(a, "K_II", k), pd_k(ref, "K_II", k), kKalthoffWindow);
}

} // namespace

Case dimension_study() {
    Case c;
    c.name = "plane_strain_vs_slab";
    c.description = "Kalthoff–Winkler K_II(t): 2D plane strain against the 3D periodic slab";
    c.levels = {Level::Full};
    c.runs = [](Level) {
        return std::vector<RunSpec>{
            slab_run(2),
            slab_run(3),
            kalthoff_fem_run(Level::Full)};
    };
    c.checks = [](const Runs& runs, Level) {
        std::vector<Check> out;
        const std::string n2 = pd_name("kw_sif", kDx, 3),
                          n3 = pd_name_in(PdModel::Slab, "kw_sif", kDx, 3);
        const RunOutcome *r2 = get(runs, n2), *r3 = get(runs, n3);
        if (!r2 || !r3)
            return std::vector<Check>{missing({"kii_3d_vs_2d", "2D vs 3D", CheckKind::Consistency}, !r2 ? n2 : n3)};
        const auto sides = contour_sides(*r2);
        for (std::size_t k = 0; k < sides.size(); ++k) {
            const std::string side = fmt::format("{:g}", sides[k] * 1e3);
            Check ch = at_most(
                {"kii_3d_vs_2d.2r" + side + "mm",
                 "|K_II| 3D slab vs 2D, RMS 10–25 µs / peak, 2r = " + side + " mm",
                 CheckKind::Consistency, n3},
                kii_difference(*r3, *r2, k), 0.02, "the 2D plane-strain run (kw_sif)",
                "2D stands for the slab when they differ by under a third of the 7.4 % K_II "
                "error tolerated against deal.II at dx = 1 mm; measured 0.48 / 0.82 %");
            // Peak RSS is per process (a campaign runs many scenes in one): bonds and wall time
            // measure what the 2D saves.
            ch.note = fmt::format(
                "3D/2D: wall time {:.0f}×, bonds {:.0f}×",
                r3->result.value("wall_time_s", NAN) / r2->result.value("wall_time_s", NAN),
                r3->result["model"].value("bonds", NAN) / r2->result["model"].value("bonds", NAN));
            ch.resolution = "dx = 1 mm, m = 3; 3D slab of 7 layers";
            out.push_back(ch);
        }
        return out;
    };
    c.tables = [](const Runs& runs, Level) {
        StudyTable t{"plane_strain_vs_slab",
                     "2D plane strain and the 3D periodic slab (Kalthoff–Winkler, dx = 1 mm)",
                     "PD J-integral",
                     "model",
                     {"particles", "bonds", "wall time (s)",
                      "|K_II| error vs deal.II, 2r = 7.5 mm (%)", "|K_II| 3D vs 2D (%)"},
                     {},
                     "|K_II| within 10 % of deal.II; 3D within 2 % of 2D"};
        const RunOutcome* fem = get(runs, kKalthoffFem);
        const RunOutcome* r2 = get(runs, pd_name("kw_sif", kDx, 3));
        for (int dim : {2, 3}) {
            const std::string n =
                pd_name_in(dim == 3 ? PdModel::Slab : PdModel::PlaneStrain, "kw_sif", kDx, 3);
            StudyTable::Row row{dim == 3 ? "3D slab (7 layers)" : "2D plane strain", {}, false, ""};
            if (const RunOutcome* r = get(runs, n)) {
                const double ef = fem ? kalthoff_kii_error(*r, *fem, 0) : NAN;
                const double e2 = dim == 2 ? 0.0 : r2 ? kii_difference(*r, *r2, 0) : NAN;
                row.values = {r->result["model"].value("particles", NAN),
                              r->result["model"].value("bonds", NAN),
                              r->result.value("wall_time_s", NAN), 100 * ef, 100 * e2};
                row.works = ef < 0.10 && e2 < 0.02;
            } else {
                row.values.assign(5, NAN);
                row.note = "run missing or failed";
            }
            t.rows.push_back(row);
        }
        return std::vector<StudyTable>{t};
    };
    return c;
}

} // namespace perisif::verification
