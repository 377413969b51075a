#include "verification/cases/plate_tension.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "perisif/build_info.hpp"
#include "integrate/integrate.hpp"
#include "loads/loads.hpp"

namespace perisif::verification {

Scene plate_tension_scene(const std::vector<Override>& overrides) {
    return load_scene(std::filesystem::path(build_info::source_dir) / "verification" / "scenes" /
                          "plate_tension.toml",
                      overrides);
}

std::vector<Override> surface_accurate_material() {
    return {{"material.dilatation", "position_aware"},
            {"material.deviatoric", "position_aware"},
            {"material.partial_volume", "isotropic"}};
}

PlateTension solve_plate_tension(const Scene& scene, bool predictor) {
    const auto t0 = std::chrono::steady_clock::now();
    PlateTension out;
    out.model = build_model(scene);
    Model& m = out.model;
    if (m.dim() != 2) throw std::invalid_argument("the plate under tension is a 2D scene");
    LoadSet loads = bind_loads(m, scene);
    // σ: the +x traction of the scene (the −x one is its mirror).
    double sigma = 0;
    for (const auto& l : scene.loads)
        if (l.kind == Load::Kind::Traction && l.face_axis == 0 && l.face_sign > 0 &&
            l.component == 0) {
            if (sigma != 0)
                throw std::invalid_argument("plate_tension: more than one x traction on +x");
            sigma = l.value;
        }
    if (sigma == 0) throw std::invalid_argument("plate_tension: no x traction on the +x face");
    const StableStep lim = stable_time_step(m, loads);
    sigma *= scene.solver.load_increment;
    // One load step from rest, as every quasi-static run takes it.
    const LoadStepResult step =
        solve_load_step(m, loads, {0.0, scene.solver.load_increment, predictor},
                        fire_settings(scene.solver, scene.solver.safety * lim.dt_limit));
    out.predictor_iterations = step.predictor_iterations;
    const FireResult& r = step.fire;
    out.converged = r.converged;
    out.fire_iterations = r.iterations;
    out.fire_residual = r.residual;

    const double E = scene.material.E, nu = scene.material.nu;
    const double exx = sigma * (1 - nu * nu) / E, eyy = -sigma * nu * (1 + nu) / E;
    const int n = m.lat.nx, ny = m.lat.ny;
    const int xa = n / 4, xb = 3 * n / 4, ya = ny / 4, yb = 3 * ny / 4;
    const double dx = m.lat.dx;
    const std::size_t c = m.lat.index(n / 2, ny / 2, 0);
    out.exx = (m.u[0][m.lat.index(xb, ny / 2, 0)] - m.u[0][m.lat.index(xa, ny / 2, 0)]) /
                  ((xb - xa) * dx) / exx -
              1;
    out.eyy = (m.u[1][m.lat.index(n / 2, yb, 0)] - m.u[1][m.lat.index(n / 2, ya, 0)]) /
                  ((yb - ya) * dx) / eyy -
              1;
    const auto xc = m.lat.position(c);
    double err = 0, ref = 0;
    for (int j = ya; j <= yb; ++j)
        for (int i = xa; i <= xb; ++i) {
            const std::size_t p = m.lat.index(i, j, 0);
            const auto x = m.lat.position(p);
            const double cx = exx * (x[0] - xc[0]), cy = eyy * (x[1] - xc[1]);
            err = std::max(err, std::hypot(m.u[0][p] - m.u[0][c] - cx, m.u[1][p] - m.u[1][c] - cy));
            ref = std::max(ref, std::hypot(cx, cy));
        }
    out.u_error = err / ref;
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

} // namespace perisif::verification
