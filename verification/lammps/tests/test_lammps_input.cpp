// The LAMMPS input generator without LAMMPS: the particle types reproduce the model's bonds
// pair by pair (the notch's cut bonds are exactly the cut type pairs), LAMMPS' weighted volume
// differs from perisif's only where a bond crosses the periodic boundary, the files hold what
// the scene says, and what peri/lps cannot represent is refused with the key to change.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "io/json_result.hpp"
#include "verification/lammps/lammps_input.hpp"

namespace fs = std::filesystem;

namespace perisif::lammps {
namespace {

const fs::path kScratch = fs::path(PERISIF_BINARY_DIR) / "test-scratch/lammps_input";

std::string slab(bool periodic, const std::string& extra = "") {
    return fmt::format(R"([scene]
name = "lammps_slab"
[geometry]
size = [0.03, 0.03, 0.007]
[[geometry.notch]]
start = [0.0, 0.015]
end = [0.0125, 0.0155]
tips = "end"
[discretization]
dimension = 3
dx = 1e-3
m = 3
periodic_z = {}
layers_z = 7
[material]
E = 190e9
nu = 0.3
rho = 8000
partial_volume = "lammps"
{}
[[set]]
name = "symmetry"
kind = "face"
face = "-y"
[[set]]
name = "impact"
kind = "face"
face = "-x"
max = [1.0, 0.015, 1.0]
[[load]]
set = "symmetry"
kind = "symmetry"
component = "y"
[[load]]
set = "impact"
kind = "traction"
face = "-x"
component = "x"
value = 200e6
profile = "ramp_hold"
t0 = 1e-6
[solver]
steps = 20
[jintegral]
enabled = true
contours = [0.007]
interval = 5
)",
                       periodic, extra);
}

TEST(LammpsInput, TypesReproduceEveryBondOfTheModel) {
    // A slanted notch whose tip lies between lattice sites: the cut pattern varies along it.
    const Model m = build_model(parse_scene(slab(true), "slab.toml"));
    const TypePartition t = partition_types(m);
    EXPECT_GT(t.types, 2);
    EXPECT_GT(t.cut_pairs, 0);
    const std::size_t N = m.size();
    long checked = 0, cut = 0;
    for (std::size_t i = 0; i < N; ++i)
        for (std::size_t k = 0; k < m.stencil.offsets.size(); ++k) {
            std::size_t j;
            if (!m.exists[i] || !partner(m.lat, i, m.stencil.offsets[k], j) || !m.exists[j])
                continue;
            ASSERT_EQ(t.bonded[std::size_t(t.type[i]) * t.types + t.type[j]], m.bond[k * N + i])
                << "particle " << i << " offset " << k;
            ++checked;
            cut += !m.bond[k * N + i];
        }
    EXPECT_GT(cut, 0);
    EXPECT_EQ(lammps_bond_count(m, t), long(m.bond_count()));
    // Without the cut pairs LAMMPS would bond across the notch.
    TypePartition all = t;
    std::fill(all.bonded.begin(), all.bonded.end(), 1);
    EXPECT_EQ(lammps_bond_count(m, all), long(m.bond_count()) + cut);
    EXPECT_GT(checked, long(m.bond_count()));
}

TEST(LammpsInput, LammpsWeightedVolumeDiffersOnlyAcrossThePeriodicBoundary) {
    const Model p = build_model(parse_scene(slab(true), "slab.toml"));
    const Field mp = lammps_weighted_volume(p);
    // Layer 3 of 7: its bonds reach layers 0..6 without crossing; layer 0's cross.
    const std::size_t mid = p.lat.index(15, 20, 3), edge = p.lat.index(15, 20, 0);
    EXPECT_NEAR(mp[mid] / p.mvol[mid], 1.0, 1e-13);
    // Layer 0: its dk = −1 … −3 bonds count |Δx0| with Δz = 6, 5, 4 dx instead of 1, 2, 3.
    EXPECT_GT(mp[edge] / p.mvol[edge], 1.3);
    const Model n = build_model(parse_scene(slab(false), "slab.toml"));
    const Field mn = lammps_weighted_volume(n);
    for (std::size_t i = 0; i < n.size(); ++i)
        if (n.exists[i]) {
            ASSERT_NEAR(mn[i] / n.mvol[i], 1.0, 1e-13) << i;
        }
}

TEST(LammpsInput, FilesHoldTheScenesParticlesLoadsAndStep) {
    const Scene s = parse_scene(slab(true), (kScratch / "slab.toml").string());
    GeneratorOptions o;
    o.scene_label = "slab.toml";
    const fs::path dir = kScratch / "input";
    fs::remove_all(dir);
    const nlohmann::json j = write_lammps_input(s, o, dir);
    const Model m = build_model(s);
    long particles = 0;
    for (std::size_t i = 0; i < m.size(); ++i)
        particles += m.exists[i];
    EXPECT_LT(particles, 30 * 30 * 7); // the notch deletes the sites within dx/2 of it
    EXPECT_EQ(j["particles"].get<long>(), particles);
    EXPECT_EQ(j["bonds"].get<long>(), long(m.bond_count()));
    EXPECT_LE(j["partial_volume_max_difference"].get<double>(), 1e-11);
    EXPECT_TRUE(fs::is_directory(dir / "dumps"));
    std::ifstream in(dir / "in.lammps");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    for (const std::string& want :
         {std::string("boundary        s s p"), std::string("pair_style      peri/lps"),
          std::string("lattice         sc 0.001"),
          fmt::format("timestep        {:.17g}", j["dt"].get<double>()),
          std::string("run             20"),
          // The ramp: LAMMPS' time in the body force, 200 MPa / dx up to t0.
          std::string("equal \"199999999999.99997*min(time/9.9999999999999995e-07,1.0)\""),
          std::string("setforce NULL 0.0 NULL"),
          std::string("dump            states all custom 5 dumps/dump.*.txt id type v_x0 v_y0 "
                      "v_z0 c_u[1] c_u[2] c_u[3] vx vy vz")})
        EXPECT_NE(text.find(want), std::string::npos) << "missing: " << want;
    // One pair_coeff for all pairs plus one per cut type pair.
    long coeffs = 0;
    for (std::size_t p = text.find("pair_coeff"); p != std::string::npos;
         p = text.find("pair_coeff", p + 1))
        ++coeffs;
    EXPECT_EQ(coeffs, 1 + j["cut_type_pairs"].get<long>());
    // The data file: a header line per item and one line per particle.
    std::ifstream data(dir / "particles.data");
    long atoms = 0;
    bool in_atoms = false;
    for (std::string line; std::getline(data, line);) {
        if (line.rfind("Atoms", 0) == 0)
            in_atoms = true;
        else if (in_atoms && !line.empty())
            ++atoms;
    }
    EXPECT_EQ(atoms, particles);
}

TEST(LammpsInput, RefusesWhatPeriLpsCannotRepresent) {
    struct Case {
        std::string scene, key;
    };
    std::string two_d = slab(true);
    two_d.replace(two_d.find("dimension = 3"), 13, "dimension = 2");
    two_d.replace(two_d.find("size = [0.03, 0.03, 0.007]"), 26, "size = [0.03, 0.03]");
    two_d.replace(two_d.find("max = [1.0, 0.015, 1.0]"), 23, "max = [1.0, 0.015]");
    for (const std::string k : {"periodic_z = true\n", "layers_z = 7\n"})
        two_d.erase(two_d.find(k), k.size());
    std::string isotropic = slab(true);
    isotropic.replace(isotropic.find("partial_volume = \"lammps\""), 25,
                      "partial_volume = \"isotropic\"");
    const std::vector<Case> cases = {
        {two_d, "discretization.dimension"},
        {isotropic, "material.partial_volume"},
        {slab(true, "surface_correction = \"volume\""), "material.surface_correction"},
        {slab(true, "influence = \"constant\""), "material.influence"},
    };
    for (const auto& c : cases) {
        try {
            write_lammps_input(parse_scene(c.scene, "slab.toml"), {}, kScratch / "refused");
            ADD_FAILURE() << "accepted: " << c.key;
        } catch (const SceneError& e) {
            EXPECT_EQ(e.key(), c.key) << e.what();
        }
    }
}

} // namespace
} // namespace perisif::lammps
