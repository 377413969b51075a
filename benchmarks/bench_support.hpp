#pragma once
// Shared pieces of the benchmark programs: the benchmark scenes (built from TOML text through the
// same parser as every run, see solver/tests/test_support.hpp), the allocation counter and the
// machine facts written beside every measurement.
#include <chrono>
#include <cstdint>
#include <ctime>
#include <fstream>
#include <string>

#include <fmt/format.h>

#include "scene/scene.hpp"
#include "tests/test_support.hpp"

namespace perisif::bench {

/// Calls of any global operator new (all forms) since the program started; alloc_counter.cpp
/// replaces them in the benchmark binary. C-level malloc calls are not counted.
std::uint64_t allocation_count();

/// The benchmark block: nx × ny (× nz, periodic in z) particles at dx = 1 mm, horizon m·dx,
/// the LAMMPS PERI example's steel, and its load: the particles with x < 10 mm, y < 25 mm
/// driven at 16.5 m/s in x (a sustained prescribed velocity), Δt = 10 ns (well below the stable
/// limit, about 0.1 µs at dx = 1 mm). The same scene in every benchmark, driver and script;
/// `material_extra` adds [material] keys (kinematics = "linear").
inline std::string impact_block(int dim, int nx, int ny, int nz, double m,
                                const std::string& material_extra = "") {
    const std::string box = dim == 2 ? "min = [-1.0, -1.0]\nmax = [0.010, 0.025]\n"
                                     : "min = [-1.0, -1.0, -1.0]\nmax = [0.010, 0.025, 1.0]\n";
    const std::string extra = "[[set]]\nname = \"impact\"\nkind = \"box\"\n" + box +
                              "[[load]]\nset = \"impact\"\nkind = \"velocity\"\ncomponent = \"x\"\n"
                              "value = 16.5\n[solver]\nsteps = 1\ndt = 1.0e-8\n";
    return test::block_scene(dim, nx, ny, nz, 1.0e-3, m, extra, material_extra);
}

/// The same block pulled by a traction of 1 MPa on its top edge (y = max), bottom edge fixed:
/// a quasi-static scene for the FIRE benchmark.
inline std::string traction_block(int nx, int ny, double m) {
    const double dx = 1.0e-3, Ly = ny * dx;
    const std::string extra = fmt::format(
        "[[set]]\nname = \"top\"\nkind = \"box\"\nmin = [-1.0, {}]\nmax = [1.0, 1.0]\n"
        "[[set]]\nname = \"bottom\"\nkind = \"box\"\nmin = [-1.0, -1.0]\nmax = [1.0, {}]\n"
        "[[load]]\nset = \"top\"\nkind = \"traction\"\nface = \"+y\"\ncomponent = \"y\"\nvalue = "
        "1.0e6\n"
        "[[load]]\nset = \"bottom\"\nkind = \"fixed\"\n"
        "[solver]\nmode = \"quasi_static\"\nload_increment = 1.0\nload_steps = 1\n",
        Ly - dx, dx);
    return test::block_scene(2, nx, ny, 1, dx, m, extra);
}

/// Taken just before a benchmark's timed loop: heap allocations, process CPU time and wall time,
/// so that the loop's allocations and its CPU share can be reported. cpu_share() is the process
/// CPU time over (wall time × threads): close to 1 on a quiet machine, well below it when other
/// work took the cores (the timing is then not trustworthy).
struct Meter {
    std::uint64_t allocs0 = allocation_count();
    double cpu0 = process_cpu_s();
    std::chrono::steady_clock::time_point wall0 = std::chrono::steady_clock::now();
    static double process_cpu_s() {
        timespec ts{};
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
        return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
    }
    std::uint64_t allocations() const { return allocation_count() - allocs0; }
    double cpu_share(int threads) const {
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
        return wall > 0 ? (process_cpu_s() - cpu0) / (wall * threads) : 0.0;
    }
};

/// One line of /proc/loadavg ("1.54 2.15 1.48 ..."): the first three numbers.
inline std::string load_average() {
    std::ifstream in("/proc/loadavg");
    std::string a, b, c;
    in >> a >> b >> c;
    return a + " " + b + " " + c;
}

/// VmHWM (peak resident set) or VmRSS of this process, bytes; 0 if /proc is unreadable.
inline double proc_status_bytes(const std::string& key) {
    std::ifstream in("/proc/self/status");
    for (std::string line; std::getline(in, line);)
        if (line.rfind(key + ":", 0) == 0) return std::stod(line.substr(key.size() + 1)) * 1024.0;
    return 0;
}

} // namespace perisif::bench
