// perisif_lammps_input: writes the LAMMPS input of a scene (verification/lammps/README.md).
//   perisif_lammps_input SCENE [--set key=value]... --out DIR [--dump-interval N]
// Exit status 0, or 2 for bad input (the scene, a --set, what peri/lps cannot represent).
#include <cstdio>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "verification/lammps/lammps_input.hpp"

int main(int argc, char** argv) {
    CLI::App app{"Writes a LAMMPS (atom_style peri, pair_style peri/lps) input for a scene: "
                 "DIR/in.lammps, DIR/particles.data, DIR/generated.json; run it in DIR with "
                 "`lmp -in in.lammps` (or mpirun -np N lmp -in in.lammps); the dumps land in "
                 "DIR/dumps for `perisif post --lammps`"};
    std::string scene, out;
    std::vector<std::string> sets;
    perisif::lammps::GeneratorOptions opt;
    app.add_option("scene", scene, "Scene file (TOML)")->required();
    app.add_option("--set", sets, "Override a scene key, as for perisif run (repeatable)");
    app.add_option("--out", out, "Directory for the LAMMPS input")->required();
    app.add_option("--dump-interval", opt.dump_interval,
                   "Steps between dumps (default: the scene's jintegral.interval)")
        ->check(CLI::Range(1L, 1000000000L));
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }
    try {
        for (const auto& s : sets) {
            const auto eq = s.find('=');
            if (eq == std::string::npos || eq == 0)
                throw perisif::SceneError("--set", 0, s, "expected section.key=value");
            opt.overrides.push_back({s.substr(0, eq), s.substr(eq + 1)});
        }
        opt.scene_label = scene;
        const perisif::Scene sc = perisif::load_scene(scene, opt.overrides);
        const auto j = perisif::lammps::write_lammps_input(sc, opt, out);
        fmt::print("{}: {} particles, {} bonds, {} types ({} cut type pairs), dt = {:.6g} s, {} "
                   "steps, dumps every {} steps\n",
                   out, j["particles"].get<long>(), j["bonds"].get<long>(), j["types"].get<int>(),
                   j["cut_type_pairs"].get<long>(), j["dt"].get<double>(), j["steps"].get<long>(),
                   j["dump_interval"].get<long>());
    } catch (const perisif::SceneError& e) {
        fmt::print(stderr, "perisif_lammps_input: error: {}\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        fmt::print(stderr, "perisif_lammps_input: internal error: {}\n", e.what());
        return 3;
    }
    return 0;
}
