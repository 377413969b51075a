#pragma once
// The plate under uniform tension of issue 3 (FIRE's requirement; test_fire): a 2D plane-strain plate of
// n × ny particles (dx = 1 mm, m = 3) with traction σ on ±x and free elsewhere, solved
// quasi-statically, and its displacement against the classical one. Classical plane strain
// under uniaxial stress: ε_xx = σ(1 − ν²)/E, ε_yy = −σ ν (1 + ν)/E, uniform, so u is linear.
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "integrate/integrate.hpp"
#include "loads/loads.hpp"
#include "lps/kernel.hpp"
#include "test_support.hpp"

namespace perisif::test {

struct PlateResult {
    double exx = NAN, eyy = NAN; ///< gauge strains' relative errors against classical
    double u_error = NAN;        ///< max |u − u_classical| / max |u_classical| over the gauge
    bool converged = false;
    long fire_iterations = 0;
    double fire_residual = NAN;
    Model model;
};

/// The gauge region: the middle half of the plate in x and in y, i.e. at least n/4 spacings from
/// the loaded ends and ny/4 from the free surfaces (≥ 5δ for ny = 60). Strains are displacement
/// differences between the gauge's ends; u is compared after removing the centre particle's
/// displacement (the rigid translation; the rotation is zero by symmetry).
/// `cg_first`: the production quasi-static step (linear CG predictor, then FIRE); otherwise FIRE
/// alone from rest.
inline PlateResult plate(int n, int ny, const std::string& material, bool cg_first = true) {
    const double dx = 1e-3, sigma = 10e6;
    Scene sc = scene_from(block_scene(2, n, ny, 1, dx, 3.0,
                                      fmt::format(R"(
[[set]]
name = "left"
kind = "face"
face = "-x"
[[set]]
name = "right"
kind = "face"
face = "+x"
[[load]]
set = "left"
kind = "traction"
face = "-x"
component = "x"
value = {0}
[[load]]
set = "right"
kind = "traction"
face = "+x"
component = "x"
value = {1}
[solver]
mode = "quasi_static"
load_increment = 1.0
load_steps = 1
)",
                                                  -sigma, sigma),
                                      material));
    PlateResult out;
    out.model = build_model(sc);
    Model& m = out.model;
    LoadSet loads = bind_loads(m, sc);
    EXPECT_NEAR(loads.loads[1].total_force_per_value, ny * dx, 1e-12); // the edge's length
    const StableStep lim = stable_time_step(m, loads);
    loads.body_force(m, 0.0, 1.0);
    if (cg_first) {
        const PredictorResult pr = linear_predictor(m, loads, 1e-10, 20000);
        EXPECT_LE(pr.relative_residual, 1e-10);
    }
    FireSettings fs;
    fs.dt = 0.7 * lim.dt_limit;
    fs.tolerance = 1e-6; // max|f + b| ≤ 1e-6 max|b|
    fs.max_iterations = 400000;
    const FireResult r = fire_minimize(m, loads, fs);
    out.converged = r.converged;
    out.fire_iterations = r.iterations;
    out.fire_residual = r.residual;
    if (!r.converged) return out;

    const double E = m.elastic.mu * 2 * 1.3, nu = 0.3;
    const double exx = sigma * (1 - nu * nu) / E, eyy = -sigma * nu * (1 + nu) / E;
    const int xa = n / 4, xb = 3 * n / 4, ya = ny / 4, yb = 3 * ny / 4;
    const std::size_t c = m.lat.index(n / 2, ny / 2, 0);
    const double mx =
        (m.u[0][m.lat.index(xb, ny / 2, 0)] - m.u[0][m.lat.index(xa, ny / 2, 0)]) / ((xb - xa) * dx);
    const double my =
        (m.u[1][m.lat.index(n / 2, yb, 0)] - m.u[1][m.lat.index(n / 2, ya, 0)]) / ((yb - ya) * dx);
    out.exx = mx / exx - 1;
    out.eyy = my / eyy - 1;
    const auto xc = m.lat.position(c);
    double err = 0, ref = 0;
    for (int j = ya; j <= yb; ++j)
        for (int i = xa; i <= xb; ++i) {
            const std::size_t p = m.lat.index(i, j, 0);
            const auto x = m.lat.position(p);
            const double cx = exx * (x[0] - xc[0]), cy = eyy * (x[1] - xc[1]);
            const double ux = m.u[0][p] - m.u[0][c], uy = m.u[1][p] - m.u[1][c];
            err = std::max(err, std::hypot(ux - cx, uy - cy));
            ref = std::max(ref, std::hypot(cx, cy));
        }
    out.u_error = err / ref;
    std::string label = material;
    for (char& ch : label)
        if (ch == '\n') ch = ';';
    std::printf("plate %d x %d [%s]%s: FIRE %ld iterations, residual %.2e (criterion 1e-6); "
                "eps_xx err %.3f %%, eps_yy err %.3f %%, max |u - u_classical| %.3f %%\n",
                n, ny, label.c_str(), cg_first ? " CG + FIRE" : " FIRE from rest",
                r.iterations, r.residual, 100 * out.exx, 100 * out.eyy, 100 * out.u_error);
    return out;
}

} // namespace perisif::test
