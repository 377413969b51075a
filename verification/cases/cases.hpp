#pragma once
// The paper's cases (one file each in verification/cases/) and the reference runs that several
// cases and studies share. A shared run is defined here once; the campaign refuses two different
// specs under one name.
#include <string>

#include "verification/cases/campaign.hpp"
#include "verification/cases/case_support.hpp"

namespace perisif::verification {

Case edge_crack();        ///< edge_crack.cpp
Case kalthoff_winkler();  ///< kalthoff_winkler.cpp
Case pressurized_crack(); ///< pressurized_crack.cpp
Case centre_crack();      ///< centre_crack.cpp

/// A PD edge-crack run in either model, with the level's load stepping (quick: 0.1 MPa steps,
/// FIRE capped at the initiation step; else the scene's 0.05 MPa).
RunSpec edge_crack_run(PdModel model, double dx, Level level);

/// The deal.II edge-crack reference: levels 0–2 in the quick campaign, the scene's 0–3 else.
inline const std::string kEdgeCrackFem = "edge_crack_fem";
RunSpec edge_crack_fem_run(Level level);

/// The deal.II Kalthoff–Winkler SIF reference (200 MPa step): 2.5, 1 and 0.5 mm cells in the quick
/// and stability campaigns (K_II at 20/25 µs within 0.3 % of the 0.25 mm mesh:
/// reference/fem/README.md), the scene's 1, 0.5, 0.25 mm and the Δt/2 run in the full one.
inline const std::string kKalthoffFem = "kw_fem";
RunSpec kalthoff_fem_run(Level level);
/// The deal.II reference of the impact scene itself (16.5 m/s, stationary crack): K_I(t),
/// K_II(t) and the LEFM initiation (maximum hoop stress, K_f = sqrt(E' G_c)); 2.5, 1 and 0.5 mm
/// cells in the quick campaign, the scene's 1, 0.5, 0.25 mm and Δt/2 in the full one.
inline const std::string kKalthoffImpactFem = "kw_impact_fem";
RunSpec kalthoff_impact_fem_run(Level level);

/// The deal.II pressurised-crack references (quarter model): the static K_I/p, and K_I(t) under
/// the rate study's ramps with the time t_f at which it reaches K_f. Quick: three levels, the
/// t0 = 10 ms ramp to 4 ms; full: the scene's levels, every ramp, Δt/2.
inline const std::string kPressurizedFemStatic = "pc_fem_static";
inline const std::string kPressurizedFemRamps = "pc_fem_ramps";
RunSpec pressurized_fem_static_run(Level level);
RunSpec pressurized_fem_ramps_run(Level level);

/// The deal.II reference of the centre crack: the pressurised-crack program on the centre
/// crack's plate with σ on the faces (superposition); levels 0–2 (quick), 0–3 (full).
inline const std::string kCentreCrackFem = "centre_crack_fem";
RunSpec centre_crack_fem_run(Level level);

/// The Kalthoff–Winkler PD runs, one definition each: the impact (16.5 m/s, fracture on, to 90 µs)
/// and the SIF run (200 MPa step, fracture off, to 30 µs), in either model.
RunSpec kalthoff_impact_run(PdModel model, double dx, double m);
RunSpec kalthoff_sif_run(PdModel model, double dx);

/// Accuracy-against-cost points of one PD run, shared by the cases and the studies' variants.
/// A family names the variant; the contour points append ", 2r = <side>" and carry the contour
/// as an option.
inline const std::string kEdgeKQuantity = "edge crack K_I/σ";
inline const std::string kKwInitiationQuantity = "Kalthoff–Winkler initiation time against LEFM";
inline const std::string kKwKiiQuantity = "Kalthoff–Winkler K_II(t), RMS 10–25 µs / peak";
/// K_I/σ of every contour of an edge-crack run against deal.II's finest level (kEdgeCrackFem).
std::vector<CostPoint> edge_k_points(const Runs& runs, const std::string& run,
                                     const std::string& family,
                                     const std::string& quantity = kEdgeKQuantity);
/// An impact run's initiation time against LEFM's (kKalthoffImpactFem).
std::vector<CostPoint> kw_initiation_points(const Runs& runs, const std::string& run, double dx,
                                            const std::string& family);
/// The K_II(t) RMS error of every contour of a SIF run against deal.II (kKalthoffFem).
std::vector<CostPoint> kw_kii_points(const Runs& runs, const std::string& run,
                                     const std::string& family);

/// The deal.II levels of the same quantities, each against its own finest level (the
/// reference itself, charted by its cost alone).
std::vector<CostPoint> edge_fem_points(const Runs& runs);
std::vector<CostPoint> kw_initiation_fem_points(const Runs& runs);
std::vector<CostPoint> kw_kii_fem_points(const Runs& runs);

} // namespace perisif::verification
