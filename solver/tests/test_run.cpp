// A whole run of the trivial elastic scene: every output is written and reads back with VTK's
// and HDF5's own readers; bad input exits with status 2 and leaves an earlier run untouched.
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "app/run.hpp"
#include "io/history.hpp"
#include "io/json_result.hpp"
#include "io/vtk_fields.hpp"

namespace fs = std::filesystem;

namespace perisif {
namespace {

const fs::path kScene = fs::path(PERISIF_SOURCE_DIR) / "verification/scenes/elastic_block.toml";
const fs::path kScratch = fs::path(PERISIF_BINARY_DIR) / "test-scratch/run";
const fs::path kPerisif = fs::path(PERISIF_BINARY_DIR) / "solver/app/perisif";

TEST(Run, ElasticBlockWritesEveryOutput) {
    fs::remove_all(kScratch / "block");
    RunOptions o;
    o.scene_file = kScene;
    o.out_dir = kScratch / "block";
    o.quiet = true;
    const RunSummary s = run_scene(o);
    ASSERT_TRUE(s.ok) << s.failure;
    for (const char* f : {"scene.resolved.toml", "result.json", "history.h5", "fields.pvd"})
        EXPECT_TRUE(fs::exists(o.out_dir / f)) << f;
    const nlohmann::json r = io::read_json(o.out_dir / "result.json");
    EXPECT_EQ(r["status"], "completed");
    EXPECT_EQ(r["model"]["particles"], 60 * 30);
    EXPECT_GT(r["particle_steps_per_s"].get<double>(), 0);
    EXPECT_EQ(r["provenance"]["threads"].get<int>() > 0, true);

    // History: the time column is increasing, the last row is the end time, the external work
    // equals the kinetic + strain energy up to the integration error of a velocity step (< 5 %).
    const io::History h = io::History::read_h5(o.out_dir / "history.h5");
    const auto& t = h.column("time");
    ASSERT_GE(t.size(), 3u);
    for (std::size_t i = 1; i < t.size(); ++i) EXPECT_GT(t[i], t[i - 1]);
    EXPECT_NEAR(t.back(), r["time"].get<double>(), 1e-15);
    const double W = h.column("energy/external_work").back();
    const double E = h.column("energy/kinetic").back() + h.column("energy/strain").back();
    EXPECT_GT(W, 0);
    EXPECT_NEAR(E / W, 1.0, 0.05);

    // Fields: the last frame holds the left edge's prescribed velocity (1 m/s) and no damage.
    const fs::path last = o.out_dir / "fields" / "frame_00002.vtu";
    ASSERT_TRUE(fs::exists(last));
    const io::FieldFrame fr = io::read_vtu(last);
    EXPECT_EQ(fr.points.size(), 1800u);
    EXPECT_NEAR(fr.time, r["time"].get<double>(), 1e-15);
    const auto vel = std::find_if(fr.vectors.begin(), fr.vectors.end(), [](auto& v) { return v.name == "velocity"; });
    ASSERT_NE(vel, fr.vectors.end());
    EXPECT_DOUBLE_EQ(vel->v[0][0], 1.0); // particle (0,0) is on the left edge
    const auto dmg = std::find_if(fr.scalars.begin(), fr.scalars.end(), [](auto& v) { return v.name == "damage"; });
    ASSERT_NE(dmg, fr.scalars.end());
    for (double d : dmg->v) EXPECT_EQ(d, 0.0);
}

int run_cli(const std::string& args) {
    const std::string cmd = kPerisif.string() + " run " + args + " > /dev/null 2>&1";
    const int rc = std::system(cmd.c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(Run, BadInputExitsTwoAndLeavesEarlierRunUntouched) {
    ASSERT_TRUE(fs::exists(kPerisif)) << "build the perisif target";
    const fs::path dir = kScratch / "earlier";
    fs::remove_all(dir);
    ASSERT_EQ(run_cli(kScene.string() + " --quiet --out " + dir.string()), 0);
    const auto stamp = fs::last_write_time(dir / "result.json");
    const std::string before = io::read_json(dir / "result.json").dump();
    // A misspelt override, an override that names no key, an out-of-range value, a missing file,
    // and a completed run directory without --force: each is exit status 2.
    for (const char* extra : {"--set material.nuu=0.2", "--set solver.bogus=1", "--set material.nu=0.6",
                              "--set discretization.dx=1.0", "--set solver.dt=1.0", ""}) {
        EXPECT_EQ(run_cli(kScene.string() + " --quiet --out " + dir.string() + " " + extra), 2) << extra;
        EXPECT_EQ(fs::last_write_time(dir / "result.json"), stamp) << extra;
        EXPECT_EQ(io::read_json(dir / "result.json").dump(), before) << extra;
    }
    EXPECT_EQ(run_cli("/nonexistent/scene.toml --quiet"), 2);
    EXPECT_EQ(run_cli(kScene.string() + " --quiet --out /proc/perisif-cannot-write"), 2);
}

} // namespace
} // namespace perisif
