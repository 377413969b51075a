// `perisif post`: another code's particle states through the same post-processing as a run.
// A small notched 3D slab is run by perisif; its own field frames (the exchange format) and
// LAMMPS text dumps written from them must give back the run's J-integral and energies to
// round-off, in any particle order; bad dumps (truncated, a column missing, a particle off the
// lattice, another scene) exit with status 2, name the file and line, and leave an earlier run
// directory untouched.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "simulation/post.hpp"
#include "simulation/run.hpp"
#include "io/history.hpp"
#include "io/json_result.hpp"
#include "io/particle_frames.hpp"
#include "io/vtk_fields.hpp"

namespace fs = std::filesystem;

namespace perisif {
namespace {

const fs::path kScratch = fs::path(PERISIF_BINARY_DIR) / "test-scratch/post";
const fs::path kPerisif = fs::path(PERISIF_BINARY_DIR) / "solver/app/perisif";

/// A Kalthoff–Winkler-like slab: 30 × 30 mm, 7 periodic layers of 1 mm, an edge notch to the
/// middle, a traction step on the face below it, symmetry on y = 0, J on one contour.
const char* kSlab = R"([scene]
name = "post_slab"
[geometry]
size = [0.03, 0.03, 0.007]
[[geometry.notch]]
start = [0.0, 0.015]
end = [0.012, 0.015]
tips = "end"
[discretization]
dimension = 3
dx = 1e-3
m = 3
periodic_z = true
layers_z = 7
[material]
E = 190e9
nu = 0.3
rho = 8000
partial_volume = "lammps"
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
[solver]
steps = 30
[jintegral]
enabled = true
contours = [0.007]
interval = 5
reference_point = [0.0, 0.0075]
[output]
field_interval = 5
history_interval = 5
fields = ["displacement", "velocity", "damage"]
)";

fs::path write_scene(const fs::path& dir, const std::string& name, const std::string& text) {
    fs::create_directories(dir);
    const fs::path p = dir / name;
    std::ofstream(p) << text;
    return p;
}

/// The reference run, made once for all tests.
const fs::path& reference_run() {
    static const fs::path dir = [] {
        const fs::path scene = write_scene(kScratch, "slab.toml", kSlab);
        RunOptions o;
        o.scene_file = scene;
        o.out_dir = kScratch / "run";
        o.quiet = true;
        o.force = true;
        const RunSummary s = run_scene(o);
        EXPECT_TRUE(s.ok) << s.failure;
        return o.out_dir;
    }();
    return dir;
}

const io::FieldFrame::Vector& vec(const io::FieldFrame& f, const char* name) {
    for (const auto& v : f.vectors)
        if (v.name == name) return v;
    throw std::runtime_error(std::string("no ") + name);
}

struct DumpOptions {
    bool shuffle = false;
    bool drop_velocity = false;
    long off_lattice_row = -1; ///< shift this row's x0 by 0.3 dx (in the first frame)
};

/// LAMMPS text dumps of the run's field frames (one file, every frame; the columns the
/// generated LAMMPS input writes), timestep = 5 × frame index.
fs::path write_dump(const fs::path& path, const DumpOptions& opt) {
    const fs::path& run = reference_run();
    std::ofstream out(path);
    std::vector<fs::path> frames;
    for (const auto& e : fs::directory_iterator(run / "fields"))
        frames.push_back(e.path());
    std::sort(frames.begin(), frames.end());
    std::mt19937 rng(7);
    for (std::size_t n = 0; n < frames.size(); ++n) {
        const io::FieldFrame f = io::read_vtu(frames[n]);
        const auto& u = vec(f, "displacement");
        const auto& v = vec(f, "velocity");
        std::vector<std::size_t> order(f.points.size());
        std::iota(order.begin(), order.end(), 0);
        if (opt.shuffle) std::shuffle(order.begin(), order.end(), rng);
        out << fmt::format("ITEM: UNITS\nsi\nITEM: TIME\n{:.17g}\nITEM: TIMESTEP\n{}\n", f.time,
                           5 * n);
        out << fmt::format("ITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS ss ss pp\n0 0.03\n0 "
                           "0.03\n0 0.007\n",
                           f.points.size());
        out << "ITEM: ATOMS id type v_x0 v_y0 v_z0 c_u[1] c_u[2] c_u[3]"
            << (opt.drop_velocity ? "" : " vx vy vz") << "\n";
        for (std::size_t r = 0; r < order.size(); ++r) {
            const std::size_t p = order[r];
            const double shift = (n == 0 && long(r) == opt.off_lattice_row) ? 0.3e-3 : 0.0;
            out << fmt::format("{} 1 {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}", p + 1,
                               f.points[p][0] + shift, f.points[p][1], f.points[p][2], u.v[p][0],
                               u.v[p][1], u.v[p][2]);
            if (!opt.drop_velocity)
                out << fmt::format(" {:.17g} {:.17g} {:.17g}", v.v[p][0], v.v[p][1], v.v[p][2]);
            out << "\n";
        }
    }
    return path;
}

void expect_same_history(const fs::path& a, const fs::path& b, double tol) {
    const io::History ha = io::History::read_h5(a / "history.h5");
    const io::History hb = io::History::read_h5(b / "history.h5");
    ASSERT_EQ(ha.rows(), hb.rows());
    for (const char* c : {"time", "J/contour0/J1", "J/contour0/K_I", "J/contour0/K_II",
                          "energy/kinetic", "energy/strain", "tip/x"}) {
        const auto& x = ha.column(c);
        const auto& y = hb.column(c);
        double scale = 0;
        for (double v : y)
            scale = std::max(scale, std::abs(v));
        for (std::size_t i = 0; i < x.size(); ++i)
            EXPECT_LE(std::abs(x[i] - y[i]), tol * scale) << c << " row " << i;
    }
}

TEST(Post, ExchangeFormatGivesBackTheRunsJIntegral) {
    const fs::path& run = reference_run();
    const io::History h = io::History::read_h5(run / "history.h5");
    ASSERT_EQ(h.rows(), 7u); // steps 0, 5, ..., 30
    double kmax = 0;
    for (double v : h.column("J/contour0/K_I"))
        kmax = std::max(kmax, std::abs(v));
    ASSERT_GT(kmax, 1e5) << "the wave must reach the tip for the comparison to mean anything";
    PostOptions o;
    o.scene_file = kScratch / "slab.toml";
    o.field_files = {run / "fields.pvd"};
    o.out_dir = kScratch / "post_fields";
    o.quiet = true;
    o.force = true;
    post_process(o);
    // The states are the run's own: the same forces, fields and J to round-off.
    expect_same_history(o.out_dir, run, 1e-12);
    const nlohmann::json r = io::read_json(o.out_dir / "result.json");
    EXPECT_EQ(r["source"]["format"], "exchange_vtu");
    EXPECT_EQ(r["source"]["frames"], 7);
    EXPECT_DOUBLE_EQ(r["source"]["damage_max_difference"].get<double>(), 0.0);
    for (const char* f : {"scene.resolved.toml", "history.h5", "final_state.h5", "fields.pvd"})
        EXPECT_TRUE(fs::exists(o.out_dir / f)) << f;
}

TEST(Post, LammpsDumpsInAnyParticleOrderGiveTheSameResult) {
    const fs::path& run = reference_run();
    const fs::path sorted = write_dump(kScratch / "sorted.txt", {});
    const fs::path shuffled = write_dump(kScratch / "shuffled.txt", {.shuffle = true});
    for (const auto& [dump, out] : {std::pair{sorted, kScratch / "post_sorted"},
                                    std::pair{shuffled, kScratch / "post_shuffled"}}) {
        PostOptions o;
        o.scene_file = kScratch / "slab.toml";
        o.lammps_dumps = {dump};
        o.out_dir = out;
        o.quiet = true;
        o.force = true;
        post_process(o);
        expect_same_history(out, run, 1e-12);
    }
    // The order of the rows changes nothing: bit for bit.
    expect_same_history(kScratch / "post_shuffled", kScratch / "post_sorted", 0.0);
}

struct Cli {
    int status;
    std::string err;
};

Cli post_cli(const std::string& args) {
    const fs::path err = kScratch / "stderr.txt";
    const std::string cmd =
        fmt::format("{} post {} --quiet 2> {}", kPerisif.string(), args, err.string());
    const int rc = std::system(cmd.c_str());
    std::ifstream in(err);
    std::stringstream ss;
    ss << in.rdbuf();
    return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, ss.str()};
}

TEST(Post, BadDumpsExitTwoWithFileLineAndWhatWasExpected) {
    ASSERT_TRUE(fs::exists(kPerisif)) << "build the perisif target";
    const fs::path scene = kScratch / "slab.toml";
    const fs::path good = write_dump(kScratch / "good.txt", {});
    // An earlier completed post-processing that no failure may touch.
    const fs::path keep = kScratch / "post_keep";
    ASSERT_EQ(post_cli(fmt::format("--lammps {} --scene {} --out {} --force", good.string(),
                                   scene.string(), keep.string()))
                  .status,
              0);
    const auto stamp = fs::last_write_time(keep / "result.json");

    // Truncated: the file ends inside a frame.
    {
        std::ifstream in(good);
        std::stringstream ss;
        ss << in.rdbuf();
        const std::string text = ss.str();
        // Inside a line, and at the end of a line inside a frame.
        std::ofstream(kScratch / "truncated.txt") << text.substr(0, text.size() * 3 / 5);
        const std::size_t cut = text.rfind('\n', text.size() * 2 / 5) + 1;
        std::ofstream(kScratch / "truncated_at_line.txt") << text.substr(0, cut);
    }
    const fs::path missing = write_dump(kScratch / "no_velocity.txt", {.drop_velocity = true});
    const fs::path off = write_dump(kScratch / "off_lattice.txt", {.off_lattice_row = 41});
    // Another scene: the same lattice spacing, a wider body.
    std::string wide = kSlab;
    wide.replace(wide.find("size = [0.03, 0.03, 0.007]"), 26, "size = [0.04, 0.03, 0.007]");
    const fs::path other = write_scene(kScratch, "wide.toml", wide);

    struct Bad {
        std::string name, args;
        std::vector<std::string> message; // parts the message must hold
    };
    const std::vector<Bad> bad = {
        {"truncated",
         fmt::format("--lammps {} --scene {}", (kScratch / "truncated.txt").string(),
                     scene.string()),
         {"truncated.txt:", "the file ends inside atom", "truncated file"}},
        {"truncated at a line end",
         fmt::format("--lammps {} --scene {}", (kScratch / "truncated_at_line.txt").string(),
                     scene.string()),
         {"truncated_at_line.txt:", "ends after", "atoms: truncated file"}},
        {"missing column",
         fmt::format("--lammps {} --scene {}", missing.string(), scene.string()),
         {"no_velocity.txt:", "expected the columns vx vy vz"}},
        {"off-lattice particle",
         fmt::format("--lammps {} --scene {}", off.string(), scene.string()),
         {"off_lattice.txt:", "off the lattice", "expected a particle of that scene's lattice"}},
        {"wrong scene",
         fmt::format("--lammps {} --scene {}", good.string(), other.string()),
         {"good.txt", "scene 'post_slab' has", "is this the scene the run was made from?"}},
    };
    for (const auto& b : bad) {
        const Cli c = post_cli(b.args + " --force --out " + keep.string());
        EXPECT_EQ(c.status, 2) << b.name << ": " << c.err;
        for (const auto& part : b.message)
            EXPECT_NE(c.err.find(part), std::string::npos)
                << b.name << ": '" << part << "' not in: " << c.err;
        EXPECT_EQ(fs::last_write_time(keep / "result.json"), stamp) << b.name;
    }
    // The off-lattice message names the line of that particle: 13 header lines + row 41 + 1.
    const Cli c = post_cli(fmt::format("--lammps {} --scene {}", off.string(), scene.string()));
    EXPECT_NE(c.err.find("off_lattice.txt:55:"), std::string::npos) << c.err;
}

TEST(Post, DumpColumnsByNameAndDisplacementFromPositions) {
    // Current positions (periodic in z) with reference positions, columns in another order: the
    // displacement is the nearest periodic image of x - x0.
    const fs::path p = kScratch / "positions.txt";
    std::ofstream(p) << "ITEM: TIMESTEP\n3\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ss ss pp\n"
                        "0 1\n0 1\n0 0.007\nITEM: ATOMS vz vy vx z0 y0 x0 z y x\n"
                        "0 0 1 0.0005 0.0005 0.0005 0.0069999 0.0005 0.0005\n"
                        "0 2 0 0.0065 0.0015 0.0005 0.0065 0.0016 0.0005\n";
    io::LammpsDumpReader r({p});
    io::ParticleFrame f;
    ASSERT_TRUE(r.next(f));
    EXPECT_EQ(f.step, 3);
    EXPECT_FALSE(f.time.has_value());
    ASSERT_EQ(f.size(), 2u);
    EXPECT_NEAR(f.displacement[0][2], -0.5001e-3, 1e-12); // through the periodic boundary
    EXPECT_NEAR(f.displacement[1][1], 1e-4, 1e-15);
    EXPECT_EQ(f.velocity[0][0], 1.0);
    EXPECT_EQ(f.velocity[1][1], 2.0);
    EXPECT_EQ(f.line[1], 11);
    EXPECT_FALSE(r.next(f));
}

TEST(Post, DumpTimestepsMustIncreaseOverAllFiles) {
    const std::string frame = "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ss "
                              "ss pp\n0 1\n0 1\n0 1\nITEM: ATOMS x0 y0 z0 ux uy uz\n0 0 0 0 0 0\n";
    std::ofstream(kScratch / "a.txt")
        << fmt::format(fmt::runtime(frame), 10) << fmt::format(fmt::runtime(frame), 20);
    std::ofstream(kScratch / "b.txt")
        << fmt::format(fmt::runtime(frame), 0) << fmt::format(fmt::runtime(frame), 10);
    io::LammpsDumpReader r({kScratch / "a.txt", kScratch / "b.txt"});
    io::ParticleFrame f;
    ASSERT_TRUE(r.next(f));
    EXPECT_EQ(f.step, 0);
    ASSERT_TRUE(r.next(f));
    EXPECT_EQ(f.step, 10);
    try {
        r.next(f); // a.txt's first frame repeats timestep 10
        FAIL() << "a repeated timestep was accepted";
    } catch (const io::DataFileError& e) {
        EXPECT_NE(std::string(e.what()).find("a.txt:2:"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("timestep 10 follows timestep 10"), std::string::npos)
            << e.what();
    }
}

} // namespace
} // namespace perisif
