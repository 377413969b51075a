#pragma once
// Small scenes for the solver tests, built from TOML text so that they exercise the same parser
// as every real run.
#include <string>

#include <fmt/format.h>

#include "scene/scene.hpp"

namespace perisif::test {

/// A block of nx × ny (× nz) particles, spacing dx, horizon m·dx, steel-like constants
/// (E = 190 GPa, ν = 0.3, ρ = 8000 kg/m³; the LAMMPS PERI example's material). `extra` is
/// appended verbatim (sets, loads, solver...). Dynamic 1-step solver section unless given.
inline std::string block_scene(int dim, int nx, int ny, int nz, double dx, double m,
                               const std::string& extra = "",
                               const std::string& material_extra = "", bool periodic_z = true) {
    std::string size = dim == 2 ? fmt::format("[{}, {}]", nx * dx, ny * dx)
                                : fmt::format("[{}, {}, {}]", nx * dx, ny * dx, nz * dx);
    std::string z = dim == 3 ? fmt::format("periodic_z = {}\nlayers_z = {}\n", periodic_z, nz) : "";
    const std::string& mat = material_extra;
    std::string solver = extra.find("[solver]") == std::string::npos ? "[solver]\nsteps = 1\n" : "";
    return fmt::format(R"([scene]
name = "test_block"
[geometry]
size = {}
[discretization]
dimension = {}
dx = {}
m = {}
{}[material]
E = 190e9
nu = 0.3
rho = 8000.0
{}
{}
{})",
                       size, dim, dx, m, z, mat, solver, extra);
}

inline Scene scene_from(const std::string& text) {
    return parse_scene(text, "test.toml");
}

} // namespace perisif::test
