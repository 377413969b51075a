// A whole run of the trivial elastic scene: every output is written and reads back with VTK's
// and HDF5's own readers; bad input exits with status 2 and leaves an earlier run untouched.
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <cmath>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "simulation/run.hpp"
#include "io/h5_file.hpp"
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
    for (std::size_t i = 1; i < t.size(); ++i)
        EXPECT_GT(t[i], t[i - 1]);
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
    const auto vel = std::find_if(fr.vectors.begin(), fr.vectors.end(),
                                  [](auto& v) { return v.name == "velocity"; });
    ASSERT_NE(vel, fr.vectors.end());
    EXPECT_DOUBLE_EQ(vel->v[0][0], 1.0); // particle (0,0) is on the left edge
    const auto dmg = std::find_if(fr.scalars.begin(), fr.scalars.end(),
                                  [](auto& v) { return v.name == "damage"; });
    ASSERT_NE(dmg, fr.scalars.end());
    for (double d : dmg->v)
        EXPECT_EQ(d, 0.0);
}

int run_cli(const std::string& args) {
    const std::string cmd = kPerisif.string() + " run " + args + " > /dev/null 2>&1";
    const int rc = std::system(cmd.c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// A load far beyond any physical value drives the energies to inf and NaN while every
// velocity stays finite: the run must fail, not complete with NaN energies.
TEST(Run, NonFiniteEnergyFailsTheRun) {
    fs::remove_all(kScratch / "huge_load");
    RunOptions o;
    // The Kalthoff-Winkler impact, coarse: its impacted face cannot fail, the bonds around it
    // break at once, and the face flies off at 1e300 m/s without a non-finite velocity.
    o.scene_file = fs::path(PERISIF_SOURCE_DIR) / "verification/scenes/kalthoff_winkler_impact.toml";
    o.overrides = {{"discretization.dx", "2e-3"},
                   {"jintegral.contours", "[15e-3]"},
                   {"solver.end_time", "10e-6"},
                   {"load[1].value", "1e300"}};
    o.out_dir = kScratch / "huge_load";
    o.quiet = true;
    const RunSummary s = run_scene(o);
    EXPECT_FALSE(s.ok);
    EXPECT_NE(s.failure.find("non-finite energy at step"), std::string::npos) << s.failure;
    const nlohmann::json r = io::read_json(s.dir / "result.json");
    EXPECT_EQ(r["status"], "failed");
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
    for (const char* extra :
         {"--set material.nuu=0.2", "--set solver.bogus=1", "--set material.nu=0.6",
          "--set discretization.dx=1.0", "--set solver.dt=1.0",
          // a set between lattice points: it selects no particle
          "--set set[0].min=[0.0001,0.0] --set set[0].max=[0.0002,1.0]", ""}) {
        EXPECT_EQ(run_cli(kScene.string() + " --quiet --out " + dir.string() + " " + extra), 2)
            << extra;
        EXPECT_EQ(fs::last_write_time(dir / "result.json"), stamp) << extra;
        EXPECT_EQ(io::read_json(dir / "result.json").dump(), before) << extra;
    }
    EXPECT_EQ(run_cli("/nonexistent/scene.toml --quiet"), 2);
    EXPECT_EQ(run_cli(kScene.string() + " --quiet --out /proc/perisif-cannot-write"), 2);
}

/// A small dynamic scene that exercises everything a checkpoint must carry: fracture, a
/// prescribed velocity, the J-integral's tip history and field frames.
fs::path fracturing_scene() {
    const fs::path p = kScratch / "fracturing.toml";
    fs::create_directories(kScratch);
    std::ofstream(p) << R"([scene]
name = "fracturing_strip"
[geometry]
size = [0.06, 0.03]
[[geometry.notch]]
name = "notch"
start = [0.0, 0.015]
end = [0.015, 0.015]
[discretization]
dimension = 2
dx = 1e-3
m = 3
[material]
E = 190e9
nu = 0.3
rho = 8000.0
G_c = 200.0
[fracture]
enabled = true
no_fail = ["top", "bottom"]
[[set]]
name = "top"
kind = "box"
min = [-1, 0.029]
[[set]]
name = "bottom"
kind = "box"
max = [1, 0.001]
[[load]]
set = "top"
kind = "velocity"
component = "y"
value = 20.0
[[load]]
set = "bottom"
kind = "velocity"
component = "y"
value = -20.0
[solver]
steps = 120
[jintegral]
enabled = true
contours = [0.012]
interval = 10
[output]
field_interval = 30
history_interval = 10
)";
    return p;
}

TEST(Run, RestartFromCheckpointIsBitwiseIdentical) {
    const fs::path scene = fracturing_scene();
    const fs::path a = kScratch / "uninterrupted", b = kScratch / "interrupted";
    fs::remove_all(a);
    fs::remove_all(b);
    RunOptions o;
    o.scene_file = scene;
    o.quiet = true;
    o.threads = 2;
    o.out_dir = a;
    ASSERT_TRUE(run_scene(o).ok);
    o.out_dir = b;
    o.stop_after_step = 50; // as if SIGINT arrived after step 50
    const RunSummary s = run_scene(o);
    EXPECT_FALSE(s.ok);
    EXPECT_EQ(io::read_json(b / "result.json")["status"], "interrupted");
    ASSERT_TRUE(fs::exists(b / "checkpoint.h5"));
    RunOptions r;
    r.restart = b;
    r.quiet = true;
    r.threads = 2;
    ASSERT_TRUE(run_scene(r).ok);
    const nlohmann::json ra = io::read_json(a / "result.json"),
                         rb = io::read_json(b / "result.json");
    EXPECT_GT(ra["bonds_broken"].get<long>(), 0) << "the scene should fracture";
    EXPECT_EQ(ra["bonds_broken"], rb["bonds_broken"]);
    EXPECT_EQ(ra["energy"], rb["energy"]); // bit for bit (JSON prints doubles round-trip)
    const io::History ha = io::History::read_h5(a / "history.h5"),
                      hb = io::History::read_h5(b / "history.h5");
    ASSERT_EQ(ha.rows(), hb.rows());
    for (const auto& c : ha.columns()) {
        const auto& other = hb.column(c.name);
        for (std::size_t i = 0; i < c.values.size(); ++i)
            if (!(std::isnan(c.values[i]) && std::isnan(other[i])))
                ASSERT_EQ(c.values[i], other[i]) << c.name << " row " << i;
    }
    io::H5Reader fa(a / "final_state.h5"), fb(b / "final_state.h5");
    for (const char* d : {"ux", "uy", "damage"})
        EXPECT_EQ(fa.read_dataset<double>(d), fb.read_dataset<double>(d)) << d;
    // The restarted directory has the whole field series.
    EXPECT_EQ(io::read_vtu(b / "fields" / "frame_00001.vtu").time,
              io::read_vtu(a / "fields" / "frame_00001.vtu").time);
}

TEST(Run, OneAndTwoThreadsAgree) {
    const fs::path scene = fracturing_scene();
    std::vector<double> u[2];
    for (int t : {1, 2}) {
        RunOptions o;
        o.scene_file = scene;
        o.quiet = true;
        o.threads = t;
        o.out_dir = kScratch / fmt::format("threads{}", t);
        o.force = true;
        ASSERT_TRUE(run_scene(o).ok);
        u[t - 1] = io::H5Reader(o.out_dir / "final_state.h5").read_dataset<double>("ux");
    }
    ASSERT_EQ(u[0].size(), u[1].size());
    double scale = 0;
    for (double x : u[0])
        scale = std::max(scale, std::abs(x));
    for (std::size_t i = 0; i < u[0].size(); ++i)
        EXPECT_NEAR(u[0][i], u[1][i], 1e-12 * scale); // thread-count independence
}

} // namespace
} // namespace perisif
