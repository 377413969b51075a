// The programs as a user runs them: exit status 2 with the SceneError on bad input, the run
// directory of the peridynamic runs (status "completed", provenance with this build's results
// fingerprint, scene.resolved.toml), no recomputation of a scene whose result this build already
// wrote, and no earlier result lost to a failed run.
#include "fem_test_support.hpp"
#include "perisif/build_info.hpp"
#include "run_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace perisif::fem {
namespace {

namespace fs = std::filesystem;
using testing::read_json;
using testing::run;
using testing::scene_path;

const std::string edge_crack = PERISIF_FEM_EDGE_CRACK;
const std::string kalthoff = PERISIF_FEM_KALTHOFF;
const std::string pressurized = PERISIF_FEM_PRESSURIZED;
const std::string pressurized_ramps = PERISIF_FEM_PRESSURIZED_RAMPS;

// A deliberately tiny mesh: these tests check the program around the solve, not the numbers.
const std::string tiny =
    " --set 'fem.levels=[0]' --set fem.coarse_cell=0.02 --set fem.tip_refinements=2"
    " --no-fields --quiet";

fs::path fresh_dir(const std::string& name) {
    const fs::path d = fs::path(PERISIF_BINARY_DIR) / "fem-test-runs" / name;
    fs::remove_all(d);
    return d;
}

TEST(FemProgram, BadInputExitsWithStatusTwoAndNamesTheKey) {
    const fs::path out = fresh_dir("bad_input");
    std::string log;
    EXPECT_EQ(run(edge_crack + " --scene " + scene_path("edge_crack.toml") + " --out " +
                      out.string() + " --set fem.tip_refinements=-1",
                  &log),
              2);
    EXPECT_NE(log.find("fem.tip_refinements"), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(out / "result.json"));
    EXPECT_EQ(run(kalthoff + " --scene " + scene_path("kalthoff_winkler.toml") + " --out " +
                      out.string() + " --set material.nu=0.7",
                  &log),
              2);
    EXPECT_NE(log.find("material.nu"), std::string::npos) << log;
    EXPECT_EQ(run(edge_crack + " --scene /nonexistent.toml --out " + out.string(), &log), 2);
    EXPECT_EQ(run(edge_crack + " --out " + out.string(), &log), 2); // --scene missing
    // Either pressurised-crack program rejects a misspelt key of the other's table.
    for (const std::string& program : {pressurized, pressurized_ramps}) {
        EXPECT_EQ(run(program + " --scene " + scene_path("pressurized_crack.toml") + " --out " +
                          out.string() + " --set fem.static.levelz=[0]",
                      &log),
                  2)
            << program;
        EXPECT_NE(log.find("fem.static.levelz"), std::string::npos) << log;
    }
    // A non-empty --out that is not a run directory is never touched.
    const fs::path foreign = fresh_dir("foreign");
    fs::create_directories(foreign);
    std::ofstream(foreign / "notes.txt") << "mine\n";
    EXPECT_EQ(run(edge_crack + " --scene " + scene_path("edge_crack.toml") + " --out " +
                      foreign.string() + tiny,
                  &log),
              2);
    EXPECT_NE(log.find("not a run directory"), std::string::npos) << log;
    EXPECT_TRUE(fs::exists(foreign / "notes.txt"));
    EXPECT_FALSE(fs::exists(foreign / "result.json"));
}

TEST(FemProgram, WritesResultHistoryAndSkipsAnUnchangedScene) {
    const fs::path out = fresh_dir("cache_out"), cache = fresh_dir("cache_store");
    const std::string cmd = edge_crack + " --scene " + scene_path("edge_crack.toml") + " --out " +
                            out.string() + " --cache " + cache.string() + tiny;
    ASSERT_EQ(run(cmd), 0);
    ASSERT_TRUE(fs::exists(out / "result.json"));
    {
        // An HDF5 file: the format signature of the HDF5 specification, §2.2.
        std::ifstream h5(out / "history.h5", std::ios::binary);
        std::string signature(8, '\0');
        h5.read(signature.data(), 8);
        EXPECT_EQ(signature, std::string("\x89HDF\r\n\x1a\n", 8));
    }
    EXPECT_TRUE(fs::exists(out / "scene.resolved.toml"));
    EXPECT_FALSE(fs::exists(out / "scene.toml"));
    // Written as <out>.partial-<pid> and renamed: nothing of the partial directory is left.
    for (const auto& e : fs::directory_iterator(out.parent_path()))
        EXPECT_EQ(e.path().filename().string().find(out.filename().string() + ".partial-"),
                  std::string::npos)
            << e.path();
    const auto j = read_json(out / "result.json");
    EXPECT_EQ(j.at("status"), "completed");
    EXPECT_EQ(j.at("results_format"), results_format);
    EXPECT_EQ(j.at("scene"), "edge_crack");
    EXPECT_EQ(j.at("scene_hash").get<std::string>().size(), 16u);
    const auto& prov = j.at("provenance");
    EXPECT_EQ(prov.at("results_fingerprint"), build_info::results_fingerprint);
    EXPECT_EQ(prov.at("git_commit"), build_info::git_commit);
    EXPECT_GE(prov.at("threads").get<int>(), 1);
    EXPECT_FALSE(prov.at("cpu_model").get<std::string>().empty());
    EXPECT_EQ(j.at("levels").size(), 1u);
    // The resolved scene is the one the hash was taken of.
    {
        const Scene sc = load_scene(out / "scene.resolved.toml");
        EXPECT_EQ(j.at("scene_hash"),
                  scene_hash("perisif_fem_edge_crack", build_info::results_fingerprint, sc));
    }
    const auto written = fs::last_write_time(out / "result.json");

    // Same scene again: nothing is recomputed.
    std::string log;
    ASSERT_EQ(run(cmd, &log), 0);
    EXPECT_NE(log.find("up to date"), std::string::npos) << log;
    EXPECT_EQ(fs::last_write_time(out / "result.json"), written);

    // Another output directory: served from the cache.
    const fs::path other = fresh_dir("cache_other");
    ASSERT_EQ(run(edge_crack + " --scene " + scene_path("edge_crack.toml") + " --out " +
                      other.string() + " --cache " + cache.string() + tiny,
                  &log),
              0);
    EXPECT_NE(log.find("cache"), std::string::npos) << log;
    EXPECT_EQ(read_json(other / "result.json").at("scene_hash"), j.at("scene_hash"));

    // A changed scene is a different hash: recomputed.
    ASSERT_EQ(run(cmd + " --set fem.tip_refinements=3", &log), 0);
    EXPECT_NE(read_json(out / "result.json").at("scene_hash"), j.at("scene_hash"));

    // Bad input leaves the earlier result as it was.
    const auto before = read_json(out / "result.json");
    EXPECT_EQ(run(cmd + " --set fem.tip_refinements=-3", &log), 2);
    EXPECT_EQ(read_json(out / "result.json"), before);
}

TEST(FemProgram, AResultOfAnotherBuildIsRecomputed) {
    // The hash includes the results fingerprint: a result.json written by a build whose sources,
    // compiler or flags differ (here: its hash and fingerprint replaced by another build's) is not
    // up to date, and the run replaces it.
    const fs::path out = fresh_dir("other_build");
    const std::string cmd =
        edge_crack + " --scene " + scene_path("edge_crack.toml") + " --out " + out.string() + tiny;
    ASSERT_EQ(run(cmd), 0);
    auto j = read_json(out / "result.json");
    const Scene sc = load_scene(out / "scene.resolved.toml");
    const std::string other = "0123456789abcdef";
    ASSERT_NE(other, build_info::results_fingerprint);
    const std::string other_hash = scene_hash("perisif_fem_edge_crack", other, sc);
    EXPECT_NE(other_hash, j.at("scene_hash").get<std::string>());
    j["scene_hash"] = other_hash;
    j["provenance"]["results_fingerprint"] = other;
    std::ofstream(out / "result.json") << j.dump(2);
    std::string log;
    ASSERT_EQ(run(cmd, &log), 0);
    EXPECT_EQ(log.find("up to date"), std::string::npos) << log;
    const auto again = read_json(out / "result.json");
    EXPECT_EQ(again.at("provenance").at("results_fingerprint"), build_info::results_fingerprint);
    EXPECT_EQ(again.at("scene_hash"),
              scene_hash("perisif_fem_edge_crack", build_info::results_fingerprint, sc));
}

} // namespace
} // namespace perisif::fem
