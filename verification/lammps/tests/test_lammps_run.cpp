// LAMMPS itself (ctest label `lammps`): the Kalthoff–Winkler SIF slab at dx = 2 mm written by
// perisif_lammps_input, run by Debian's LAMMPS on 1 and 2 MPI ranks, and perisif's own velocity
// Verlet replayed against every dump. With LAMMPS' weighted volumes in the model the two codes
// agree to round-off; with perisif's own they do not, by the size of that one term
// (verification/lammps/README.md). `perisif post --lammps` then reads every dump.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "io/json_result.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kSource = PERISIF_SOURCE_DIR;
const fs::path kBuild = PERISIF_BINARY_DIR;
const fs::path kScratch = kBuild / "test-scratch/lammps_run";

int sh(const std::string& cmd) {
    const int rc = std::system(cmd.c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

/// The cross-check's overrides (kw_sif_slab.set), coarsened to dx = 2 mm (7 layers of 2 mm;
/// δ = 6 mm: only the 15 mm contour is 2δ wide) and 10 µs.
std::string scene_args() {
    std::string args;
    std::istringstream in(read(kSource / "verification/lammps/kw_sif_slab.set"));
    for (std::string line; std::getline(in, line);)
        if (!line.empty() && line[0] != '#') args += " --set '" + line + "'";
    return args + " --set discretization.dx=2e-3 --set 'geometry.size=[0.1, 0.1, 0.014]'"
                  " --set 'jintegral.contours=[15e-3]' --set solver.end_time=10e-6";
}

double replay(const fs::path& dir, bool lammps_volume, const char* quantity) {
    const fs::path json = dir / (lammps_volume ? "replay_lammps_volume.json" : "replay.json");
    const std::string cmd =
        fmt::format("{} {} {} --json {} > {}.log 2>&1",
                    (kBuild / "verification/lammps/perisif_lammps_replay").string(), dir.string(),
                    lammps_volume ? "--lammps-weighted-volume" : "", json.string(), json.string());
    EXPECT_EQ(sh(cmd), 0) << cmd << "\n" << read(json.string() + ".log");
    return perisif::io::read_json(json)[quantity].get<double>();
}

TEST(LammpsCrossCheck, KalthoffWinklerSlabAgreesToRoundOffTermByTerm) {
    ASSERT_EQ(sh("command -v lmp > /dev/null"), 0)
        << "no lmp on PATH: this test runs LAMMPS (apt-get install lammps)";
    fs::remove_all(kScratch);
    const fs::path dir = kScratch / "np1";
    const std::string gen =
        fmt::format("{} {} {} --out {} > {}/../gen.log 2>&1",
                    (kBuild / "verification/lammps/perisif_lammps_input").string(),
                    (kSource / "verification/scenes/kalthoff_winkler.toml").string(), scene_args(),
                    dir.string(), dir.string());
    fs::create_directories(dir);
    ASSERT_EQ(sh(gen), 0) << gen << "\n" << read(kScratch / "gen.log");
    const nlohmann::json g = perisif::io::read_json(dir / "generated.json");

    ASSERT_EQ(
        sh(fmt::format("cd {} && lmp -in in.lammps -log lammps.log -screen none", dir.string())), 0)
        << read(dir / "lammps.log");
    std::smatch m;
    const std::string log = read(dir / "lammps.log");
    ASSERT_TRUE(std::regex_search(log, m, std::regex(R"(total # of bonds = (\d+))"))) << log;
    EXPECT_EQ(std::stol(m[1]), g["bonds"].get<long>()) << "LAMMPS formed other bonds";

    // The one term: LAMMPS' weighted volumes. With them, round-off: LAMMPS integrates absolute
    // positions (ulp 1.4e-17 m at 0.1 m) where perisif integrates displacements, and zeroes bond
    // extensions below 2.2204e-16 m; measured 5e-12 (u) and 3e-10 (v) at dx = 1 mm, 26 µs.
    EXPECT_LE(replay(dir, true, "u_max_rel_difference"), 1e-10);
    EXPECT_LE(replay(dir, true, "v_max_rel_difference"), 1e-8);
    // Without it the codes differ by far more than round-off (percent level, growing from the
    // periodic boundary layers): should this ever pass at round-off, LAMMPS has changed the term.
    EXPECT_GT(replay(dir, false, "u_max_rel_difference"), 1e-3);

    // Two MPI ranks: the same equations (partner order may change the round-off only).
    if (sh("command -v mpirun > /dev/null") == 0) {
        const fs::path d2 = kScratch / "np2";
        fs::create_directories(d2 / "dumps");
        for (const char* f : {"in.lammps", "particles.data", "generated.json"})
            fs::copy_file(dir / f, d2 / f);
        ASSERT_EQ(sh(fmt::format("cd {} && mpirun --allow-run-as-root --oversubscribe -np 2 lmp "
                                 "-in in.lammps -log lammps.log -screen none",
                                 d2.string())),
                  0)
            << read(d2 / "lammps.log");
        EXPECT_NE(read(d2 / "lammps.log").find("on 2 procs"), std::string::npos);
        EXPECT_LE(replay(d2, true, "u_max_rel_difference"), 1e-10);
    }

    // perisif post reads every dump into a run directory.
    const fs::path post = kScratch / "post";
    const std::string cmd = fmt::format(
        "{} post --lammps {}/dumps/*.txt --scene {} {} --lammps-log {}/lammps.log --out {} "
        "--quiet > {}.log 2>&1",
        (kBuild / "solver/app/perisif").string(), dir.string(),
        (kSource / "verification/scenes/kalthoff_winkler.toml").string(), scene_args(),
        dir.string(), post.string(), post.string());
    ASSERT_EQ(sh(cmd), 0) << cmd << "\n" << read(post.string() + ".log");
    const nlohmann::json r = perisif::io::read_json(post / "result.json");
    const long steps = g["steps"].get<long>(), every = g["dump_interval"].get<long>();
    EXPECT_EQ(r["source"]["frames"].get<long>(), steps / every + 1);
    EXPECT_EQ(r["source"]["log"]["bonds"].get<long>(), g["bonds"].get<long>());
    EXPECT_TRUE(r["jintegral"]["last"][0]["valid"].get<bool>());
}

} // namespace
