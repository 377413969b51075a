#pragma once
// The 1D P-wave strip shared by the wave-speed tests.
#include "integrate/integrate.hpp"
#include "loads/loads.hpp"
#include "test_support.hpp"

namespace perisif::test {

/// A strip along x, impacted at x = 0 with v0 (a velocity step), lateral motion held on the
/// long edges so the wave is one-dimensional (plane strain): its front moves at
/// c_d = sqrt((λ + 2μ)/ρ) (docs/theory.md §6).
inline std::string strip_scene(int dim, int nx, int ny, double dx, double v0) {
    const double H = ny * dx;
    const std::string zmin = dim == 3 ? ", -1" : "", zmax = dim == 3 ? ", 1" : "";
    return block_scene(dim, nx, ny, 7, dx, 3.0,
                       fmt::format(R"(
[[set]]
name = "impact"
kind = "box"
min = [-1, -1{}]
max = [{}, 1{}]
[[set]]
name = "edges"
kind = "half_plane"
point = [0, {}{}]
normal = [0, 1{}]
[[set]]
name = "bottom"
kind = "box"
min = [-1, -1{}]
max = [1, {}{}]
[[load]]
set = "impact"
kind = "velocity"
component = "x"
value = {}
[[load]]
set = "edges"
kind = "symmetry"
component = "y"
[[load]]
set = "bottom"
kind = "symmetry"
component = "y"
[solver]
steps = 1
)",
                                   zmin, 1.01 * dx, zmax, H - 1.01 * dx, dim == 3 ? ", 0" : "",
                                   dim == 3 ? ", 0" : "", zmin, 1.01 * dx, zmax, v0));
}

/// Front position: where the centre-line velocity first falls below v0/2 (searching from the
/// impacted end).
inline double front_position(const Model& m, double v0) {
    const int jy = m.lat.ny / 2;
    for (int ix = 0; ix < m.lat.nx; ++ix) {
        const std::size_t i = m.lat.index(ix, jy, 0);
        if (m.v[0][i] < 0.5 * v0) {
            if (ix == 0) return 0;
            const std::size_t p = m.lat.index(ix - 1, jy, 0);
            const double t = (m.v[0][p] - 0.5 * v0) / (m.v[0][p] - m.v[0][i]);
            return m.lat.position(p)[0] + t * m.lat.dx;
        }
    }
    return m.lat.nx * m.lat.dx;
}

inline double wave_speed(int dim, double& c_d) {
    const double dx = 1e-3, v0 = 1.0;
    // 30 rows: the near-surface rows of an LPS strip carry the front faster (measured: 3.9 %
    // fast at 12 rows, 1.3 % at 30, 0.6 % at 60 — the surface layer's stiffness, not the bulk's).
    Scene sc = scene_from(strip_scene(dim, 300, 30, dx, v0));
    Model m = build_model(sc);
    LoadSet loads = bind_loads(m, sc);
    const StableStep lim = stable_time_step(m, loads);
    Verlet vv(m, loads, 0.7 * lim.dt_limit);
    vv.initialize();
    c_d = m.elastic.c_d;
    // Two times after the front has formed; the speed is the slope between them (removes the
    // start-up offset of the step's rise).
    const double t1 = 0.08 / c_d, t2 = 0.22 / c_d;
    double x1 = 0;
    while (m.time < t1)
        vv.step();
    x1 = front_position(m, v0);
    const double tt1 = m.time;
    while (m.time < t2)
        vv.step();
    return (front_position(m, v0) - x1) / (m.time - tt1);
}

} // namespace perisif::test
