// The programs as a user runs them: exit status 2 with the SceneError on bad input, result.json
// with provenance, and no recomputation of a scene whose result is already there.
#include "fem_test_support.hpp"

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
    EXPECT_TRUE(fs::exists(out / "scene.toml"));
    const auto j = read_json(out / "result.json");
    EXPECT_EQ(j.at("status"), "ok");
    EXPECT_EQ(j.at("scene"), "edge_crack");
    EXPECT_EQ(j.at("scene_hash").get<std::string>().size(), 16u);
    EXPECT_TRUE(j.contains("git_commit"));
    EXPECT_GE(j.at("threads").get<int>(), 1);
    EXPECT_EQ(j.at("levels").size(), 1u);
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
}

} // namespace
} // namespace perisif::fem
