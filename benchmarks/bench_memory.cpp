// perisif_bench_memory: memory per particle, one process per size (so each peak is its own).
//   perisif_bench_memory DIM SIDE [M [STEPS [THREADS]]]
// builds the benchmark block (bench_support.hpp: SIDE × SIDE, × 7 periodic layers in 3D, horizon
// M·dx), binds its load, runs STEPS velocity-Verlet steps, then stable_time_step with 3
// iterations (it holds extra vector fields while it runs, as every `perisif run` does before
// its loop), and prints one JSON line:
//   vmhwm_base_bytes      peak RSS before the model exists (program, libraries, OpenMP)
//   vmhwm_steps_bytes     peak RSS after the Verlet steps (model + loads + integrator)
//   vmhwm_bytes           peak RSS at the end (with the stable-time-step computation)
//   bytes_per_particle    vmhwm_bytes / particles (the whole process)
//   model_bytes_per_particle (vmhwm_steps_bytes − vmhwm_base_bytes) / particles
//   particle_steps_per_s  of the Verlet steps (one process, one size: a cross-check of the
//                         Google Benchmark numbers, not a replacement)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>
#include <omp.h>

#include "bench_support.hpp"
#include "integrate/integrate.hpp"
#include "loads/loads.hpp"
#include "lps/model.hpp"
#include "perisif/build_info.hpp"

int main(int argc, char** argv) {
    using namespace perisif;
    if (argc < 3) {
        std::fprintf(stderr, "usage: %s DIM SIDE [M [STEPS [THREADS]]]\n", argv[0]);
        return 2;
    }
    const int dim = std::atoi(argv[1]), side = std::atoi(argv[2]);
    const double mh = argc > 3 ? std::atof(argv[3]) : 3.0;
    const long steps = argc > 4 ? std::atol(argv[4]) : 10;
    if (argc > 5) omp_set_num_threads(std::atoi(argv[5]));
    if ((dim != 2 && dim != 3) || side < 8 || mh <= 0 || steps < 1) {
        std::fprintf(stderr, "bad arguments\n");
        return 2;
    }
    const double base = bench::proc_status_bytes("VmHWM");
    const Scene scene =
        parse_scene(bench::impact_block(dim, side, side, dim == 3 ? 7 : 1, mh), "bench_block.toml");
    Model m = build_model(scene);
    const LoadSet loads = bind_loads(m, scene);
    Verlet verlet(m, loads, *scene.solver.dt);
    verlet.initialize();
    const auto t0 = std::chrono::steady_clock::now();
    for (long s = 0; s < steps; ++s)
        if (!verlet.step()) {
            std::fprintf(stderr, "non-finite state at step %ld\n", s);
            return 1;
        }
    const double loop =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double hwm_steps = bench::proc_status_bytes("VmHWM");
    stable_time_step(m, loads, 3); // the allocation pattern of the real computation, 3 rounds
    const double hwm = bench::proc_status_bytes("VmHWM");
    const double N = double(m.size());
    nlohmann::json r = {{"dim", dim},
                        {"nx", m.lat.nx},
                        {"ny", m.lat.ny},
                        {"nz", m.lat.nz},
                        {"m", mh},
                        {"particles", m.size()},
                        {"offsets", m.stencil.offsets.size()},
                        {"bonds", m.bond_count()},
                        {"threads", omp_get_max_threads()},
                        {"steps", steps},
                        {"loop_time_s", loop},
                        {"particle_steps_per_s", N * double(steps) / loop},
                        {"vmhwm_base_bytes", base},
                        {"vmhwm_steps_bytes", hwm_steps},
                        {"vmhwm_bytes", hwm},
                        {"bytes_per_particle", hwm / N},
                        {"model_bytes_per_particle", (hwm_steps - base) / N},
                        {"commit", build_info::git_commit},
                        {"load_average", bench::load_average()}};
    std::printf("%s\n", r.dump().c_str());
    return 0;
}
