#pragma once
// What the case definitions (cases.cpp) and the studies (verification/studies/) share: run
// naming and lookup, and every metric written once (initiation, K/σ, crack path angle and
// speed, the K_II(t) error against deal.II). docs/verification.md repeats the definitions.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "verification/cases/campaign.hpp"

namespace perisif::verification {

constexpr double kPi = 3.14159265358979323846;

/// The run if it completed, else null.
const RunOutcome* get(const Runs& runs, const std::string& name);
std::vector<double> col(const RunOutcome& r, const std::string& name);
/// Least-squares slope of y against x (through the origin when `origin`).
double slope(const std::vector<double>& x, const std::vector<double>& y, bool origin);
/// Least-squares line y = a + b x: the slope b and its standard error (from the residuals).
struct LineFit {
    double slope = NAN, slope_error = NAN;
};
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

// The scene constants a check uses, read from a run's resolved scene (RunOutcome::scene()).
/// The value of the first load of this kind (a traction's σ, a pressure's P0); throws if none.
double load_value(const Scene& s, Load::Kind kind);
/// The length of the first notch, |end − start|.
double notch_length(const Scene& s);
/// The elastic constants and wave speeds of the scene's material (2D sense; the 3D slab is in
/// plane strain).
Elastic elastic(const Scene& s);

std::string pd_name(const std::string& base, double dx, double m);

/// The model a peridynamic run uses: the scene's 2D plane strain, or the paper's own, the 3D
/// periodic slab (simple cubic lattice, 2 floor(m) + 1 layers through a periodic thickness;
/// the paper's LAMMPS set-up, 122 bonds at m = 3).
enum class PdModel { PlaneStrain, Slab };
const char* model_name(PdModel model);
/// The overrides that turn a 2D scene into its slab at (dx, m): dimension 3, periodic in z,
/// 2 floor(m) + 1 layers, the thickness they fill, and every box and half-plane set extended
/// through the thickness.
/// The scene is read at (dx, m) with the run's own 2D overrides `extra` (its contours, geometry),
/// so a setting the scene's default makes invalid at this dx (a contour below 2δ) is the run's.
std::vector<Override> slab_overrides(const std::string& scene, double dx, double m,
                                     const std::vector<Override>& extra = {});
/// A peridynamic run of `scene` at spacing dx and horizon ratio m, named pd_name(base, dx, m).
RunSpec pd(const std::string& base, const std::string& scene, double dx, double m,
           std::vector<Override> extra = {});
/// The same run in `model`: PlaneStrain is pd(); Slab appends slab_overrides and "_3d" to the
/// base name.
RunSpec pd_in(PdModel model, const std::string& base, const std::string& scene, double dx, double m,
              std::vector<Override> extra = {});
/// The run name pd_in gives.
std::string pd_name_in(PdModel model, const std::string& base, double dx, double m);

/// Initiation: the first history row at which the tracked tip has advanced at least one lattice
/// spacing beyond the notch tip.
std::optional<std::size_t> initiation_row(const RunOutcome& r, double dx);

/// The contour sides 2r (m) of a run, in history order (contour0, contour1, …).
std::vector<double> contour_sides(const RunOutcome& r);

/// The overrides that keep a scene's loaded edge rows at a coarser dx: its boxes reach a little
/// way into the plate (1 mm for the edge crack, 0.1 mm for the centre crack), which holds the
/// outermost particle row (half a spacing in) up to some dx. Beyond it each box on the top or
/// bottom edge whose row falls outside it is moved in to hold that row, three quarters of a
/// spacing deep, so that the same edge row carries the traction.
std::vector<Override> edge_row_sets(const std::string& scene, double dx);

/// `more` appended to `out`.
void append(std::vector<CostPoint>& out, std::vector<CostPoint> more);
/// One accuracy-against-cost point per contour of run `run`: family + ", 2r = <side>", the
/// contour as the point's option, the error error_of(k) of contour k.
std::vector<CostPoint> contour_points(const RunOutcome& r, const std::string& run,
                                      const std::string& quantity, const std::string& family,
                                      const Reference& ref, double ref_error,
                                      const std::function<double(std::size_t)>& error_of);

/// Quasi-static edge crack: K_I/σ of contour k, the least-squares slope through the origin of
/// K_I against σ = load_factor × sigma_unit over the valid load steps before any bond breaks.
double k_over_sigma(const RunOutcome& r, std::size_t k, double sigma_unit);

/// Kalthoff–Winkler crack path (fracture on), each quantity defined here once:
///   initiation: initiation_row;
///   angle:      from the notch direction (+x), of the principal axis of the tip positions over
///               the first 20 mm of growth;
///   speed:      least-squares slope of tip path length against time from initiation, leaving
///               out the samples with the tip within 6 dx of the boundary (box = 0.1 m);
///   branched:   the tracker flagged a second front.
struct CrackPath {
    double t_init = NAN, angle_deg = NAN, speed = NAN;
    bool branched = false;
};
CrackPath kalthoff_path(const RunOutcome& r, double dx);

/// LEFM initiation of a deal.II elastodynamic run with a stationary crack (perisif_fem_kalthoff,
/// "initiation"): when the maximum-hoop-stress K_eq(t) first reaches K_f, and the kink angle
/// there from the notch line (folded into [0°, 90°], as the PD path angle). NaN when K_eq never
/// reaches K_f in the run.
struct LefmInitiation {
    double t = NAN, angle_deg = NAN;
};
LefmInitiation lefm_initiation(const RunOutcome& fem);
/// The maximum-hoop-stress kink angle (mechanics/kink.hpp) of the same run's ring-mean K_I, K_II
/// at time t, folded as above; NaN outside its samples (the run's fem.end_time) or where no
/// direction is in tension.
double lefm_kink_angle_at(const RunOutcome& fem, double t);

/// One history of a K component; `valid` empty: every sample valid (the deal.II histories).
struct KHistory {
    std::vector<double> t, K, valid;
};
/// A PD run's K_I or K_II ("K_I", "K_II") on contour k, with its validity flags.
KHistory pd_k(const RunOutcome& r, const std::string& component, std::size_t k);
/// A deal.II Kalthoff–Winkler run's K_II on the first ring of its finest mesh.
KHistory fem_kii(const RunOutcome& fem);
/// A deal.II elastodynamic run's K component ("K_I", "K_II") on ring `ring` of its finest mesh
/// (perisif_fem_kalthoff, either load).
KHistory fem_k(const RunOutcome& fem, const std::string& component, std::size_t ring);
/// The deal.II pressurised-crack K_I(t) under the ramp t0 (perisif_fem_pressurized_ramps), ring
/// `ring` of the finest mesh, up to that ramp's comparison window; empty when t0 is not in it.
KHistory fem_ramp_k(const RunOutcome& fem, double t0, std::size_t ring);
/// The ring of a deal.II result ("fem.ring_sides") nearest in size to a PD contour side 2r.
std::size_t fem_ring_near(const RunOutcome& fem, double side);

/// Which samples an RMS difference uses and what it is divided by.
struct RmsWindow {
    double t0 = -INFINITY, t1 = INFINITY; ///< samples of `a` with t0 ≤ t ≤ t1
    double peak_until = INFINITY;         ///< the peak |ref| over ref's samples with t ≤ this
    bool magnitudes = false;              ///< compare |K| (the sign of K_II depends on the axes)
};
/// RMS over the window of K(a) − K(ref), ref linearly interpolated at a's times, over the peak
/// |K(ref)|. NaN when a sample it uses (of a, or the two of ref around it) is invalid: an invalid
/// J is never silently used; NaN too when nothing is compared.
double rms_difference(const KHistory& a, const KHistory& ref, const RmsWindow& w);

/// RMS over [10, 25] µs of |K_II(PD, contour k)| − |K_II(deal.II finest, first ring)|, over the
/// peak |K_II(deal.II)| up to 25 µs (the sign of K_II depends on the crack axes).
double kalthoff_kii_error(const RunOutcome& pd, const RunOutcome& fem, std::size_t k);
/// That window: 10–25 µs, magnitudes, the peak up to 25 µs.
inline constexpr RmsWindow kKalthoffWindow{10e-6, 25e-6, 25e-6, true};

} // namespace perisif::verification

namespace perisif::verification {

/// Pressurized crack (docs/scenes.md §3), each quantity defined here once:
///   first bond:  the first history row with a broken bond;
///   initiation:  initiation_row; Δt_f = t_i − t_first bond;
///   K_Icr:       the peak K_I (contour 0, valid evaluations) up to and including t_i (the peak
///                that the initiation drop follows; the paper: "K_Icr, then a drop");
///   window:      the running phase, from t_i + 0.2 ms to the first branching flag (or the end),
///                valid contours only;
///   K_Id:        mean K_I over the window; speed: least-squares slope of the tip path length
///                against time over the window;
///   branched:    the tracker flagged a second front (first time: t_branch).
struct PressurizedMetrics {
    double t_first_bond = NAN, t_init = NAN, dt_f = NAN, K_Icr = NAN, K_Id = NAN, speed = NAN;
    double speed_error = NAN; ///< the standard error of the speed fit
    /// K_Icr as first defined: K_I (contour 0) at the initiation output itself, where the
    /// contour is already centred on the advanced tip (kept to be shown beside K_Icr).
    double K_at_init = NAN;
    double t_branch = NAN;
    bool branched = false;
};
PressurizedMetrics pressurized_metrics(const RunOutcome& r, double dx);

} // namespace perisif::verification

namespace perisif::verification {

/// The pressurized-crack runs shared by the case and its studies (one definition each).
/// The J contour: the scene's 0.75 m, or 2δ where that is wider (dx > 0.125 m); either stays
/// clear of the loaded part of the faces, which ends 0.75 m before the tip.
std::string pressurized_contours(double dx);
/// The dynamic run at t0 = 10 ms to 4 ms with J every 2 steps in 2D (the dip before the Rayleigh
/// arrival at 0.37 ms needs samples), every 5 in the slab.
RunSpec pressurized_dynamic_run(PdModel model, double dx, std::vector<Override> extra = {},
                                const std::string& base = "pc_t0_10ms");
/// A rate run: a ramp over t0 to P0, run to 0.3 t0 + 3 ms (past initiation: K_I ≈ 0.72 P(t)
/// reaches K_Icr ≈ 1.5 MPa√m near P = 2 MPa, i.e. t ≈ 0.2 t0), J every 5 steps. `variant`
/// names a study's variant of the scene ("" the scene itself) and `extra` its overrides.
struct PressurizedRun {
    PdModel model = PdModel::PlaneStrain;
    double dx = 0.05, t0 = 10e-3;
    std::string variant;
    std::vector<Override> extra;
};
/// The loading-rate study's ramp times t0 (paper Fig. 18, Table 2: P0/t0 = 0.1 … 10 MPa/ms),
/// slowest first; the deal.II ramps of the scene's [fem.dynamic] ramp_times are the same.
extern const std::vector<double> kPressurizedRateT0;
RunSpec pressurized_rate_run(const PressurizedRun& r);
/// Its run name: "<variant or pc_rate>_t0_<t0 in ms>ms[_3d]_dx<dx in mm>mm_m3".
std::string pressurized_rate_name(const PressurizedRun& r);

} // namespace perisif::verification
