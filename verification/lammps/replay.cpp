// perisif_lammps_replay: runs perisif's own time integration on the scene a LAMMPS input was
// generated from (DIR/generated.json: scene file, overrides, Δt, steps) and compares its
// displacements and velocities with every LAMMPS dump frame, particle by particle — optionally
// with LAMMPS' weighted volumes put into the model (--lammps-weighted-volume, see
// lammps_input.hpp), so that each difference between the two codes is accounted for by a named
// term: what remains with every term included is round-off.
//   perisif_lammps_replay DIR [--lammps-weighted-volume] [--json FILE] [--threads N]
// Exit status 0, 2 for bad input.
#include <cmath>
#include <cstdio>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <omp.h>

#include "simulation/post.hpp"
#include "integrate/integrate.hpp"
#include "io/json_result.hpp"
#include "io/particle_frames.hpp"
#include "loads/loads.hpp"
#include "verification/lammps/lammps_input.hpp"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
    CLI::App app{"perisif's time integration against a LAMMPS run's dumps, frame by frame"};
    std::string dir, json;
    bool lammps_volume = false;
    int threads = 0;
    app.add_option("dir", dir, "Directory written by perisif_lammps_input, with its dumps/")
        ->required();
    app.add_flag("--lammps-weighted-volume", lammps_volume,
                 "Use LAMMPS' weighted volumes (no periodic image in its reference separations)");
    app.add_option("--json", json, "Write the numbers to this file");
    app.add_option("--threads", threads, "OpenMP threads")->check(CLI::Range(1, 1024));
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }
    try {
        if (threads > 0) omp_set_num_threads(threads);
        const nlohmann::json gen = perisif::io::read_json(fs::path(dir) / "generated.json");
        std::vector<perisif::Override> ov;
        for (const auto& o : gen["overrides"]) {
            const std::string s = o.get<std::string>();
            ov.push_back({s.substr(0, s.find('=')), s.substr(s.find('=') + 1)});
        }
        const perisif::Scene scene = perisif::load_scene(gen["scene_path"].get<std::string>(), ov);
        if (scene.solver.mode != perisif::Solver::Mode::Dynamic)
            throw perisif::SceneError(scene.file, 0, "solver.mode",
                                      "the replay integrates in time: expected a dynamic scene");
        perisif::Model m = perisif::build_model(scene);
        const perisif::LoadSet loads = perisif::bind_loads(m, scene);
        double m_change = 0;
        if (lammps_volume) {
            const perisif::Field before = m.mvol;
            perisif::lammps::use_lammps_weighted_volume(m);
            for (std::size_t i = 0; i < m.size(); ++i)
                if (before[i] > 0)
                    m_change = std::max(m_change, std::abs(m.mvol[i] / before[i] - 1));
        }
        const double dt = gen["dt"].get<double>();
        std::vector<fs::path> files;
        for (const auto& e : fs::directory_iterator(fs::path(dir) / "dumps"))
            if (e.path().extension() == ".txt") files.push_back(e.path());
        perisif::io::LammpsDumpReader reader(files);
        perisif::Verlet verlet(m, loads, dt);
        verlet.initialize();
        perisif::io::ParticleFrame f;
        nlohmann::json frames = nlohmann::json::array();
        double worst_u = 0, worst_v = 0;
        fmt::print("{}: LAMMPS dumps against perisif's Verlet{}{}\n", dir,
                   lammps_volume ? " with LAMMPS' weighted volumes" : "",
                   lammps_volume
                       ? fmt::format(" (they differ from perisif's by up to {:.3g})", m_change)
                       : std::string());
        while (reader.next(f)) {
            while (m.step < f.step)
                if (!verlet.step()) throw std::runtime_error(fmt::format("NaN at step {}", m.step));
            const auto site = perisif::frame_sites(f, m, scene);
            double umax = 0, vmax = 0, du = 0, dv = 0;
            for (std::size_t p = 0; p < f.size(); ++p) {
                double a = 0, b = 0, c = 0, d = 0;
                for (int k = 0; k < 3; ++k) {
                    const double uk = m.u[k][site[p]], vk = m.v[k][site[p]];
                    a += uk * uk;
                    b += (f.displacement[p][k] - uk) * (f.displacement[p][k] - uk);
                    c += vk * vk;
                    d += (f.velocity[p][k] - vk) * (f.velocity[p][k] - vk);
                }
                umax = std::max(umax, std::sqrt(a));
                du = std::max(du, std::sqrt(b));
                vmax = std::max(vmax, std::sqrt(c));
                dv = std::max(dv, std::sqrt(d));
            }
            const double ru = umax > 0 ? du / umax : 0, rv = vmax > 0 ? dv / vmax : 0;
            worst_u = std::max(worst_u, ru);
            worst_v = std::max(worst_v, rv);
            fmt::print("  step {:6d}  t = {:.6g} s: max |u_LAMMPS - u| / max |u| = {:.3e}, "
                       "velocities {:.3e}\n",
                       m.step, m.time, ru, rv);
            frames.push_back({{"step", m.step},
                              {"time", m.time},
                              {"u_max", umax},
                              {"u_max_rel_difference", ru},
                              {"v_max_rel_difference", rv}});
        }
        nlohmann::json out = {{"dir", dir},
                              {"lammps_weighted_volume", lammps_volume},
                              {"weighted_volume_max_change", m_change},
                              {"frames", frames},
                              {"u_max_rel_difference", worst_u},
                              {"v_max_rel_difference", worst_v}};
        if (!json.empty()) perisif::io::write_json_atomic(json, out);
    } catch (const perisif::SceneError& e) {
        fmt::print(stderr, "perisif_lammps_replay: error: {}\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        fmt::print(stderr, "perisif_lammps_replay: error: {}\n", e.what());
        return 2;
    }
    return 0;
}
