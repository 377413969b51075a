#include "simulation/post.hpp"

#include <chrono>
#include <cmath>
#include <memory>
#include <optional>

#include <fmt/format.h>
#include <omp.h>

#include "simulation/run_output.hpp"
#include "fracture/fracture.hpp"
#include "io/this_build.hpp"
#include "io/atomic_file.hpp"
#include "io/json_result.hpp"
#include "io/particle_frames.hpp"
#include "io/run_dir.hpp"
#include "loads/loads.hpp"
#include "lps/kernel.hpp"
#include "perisif/build_info.hpp"

namespace perisif {
namespace {

using Clock = std::chrono::steady_clock;

/// A reference position within this fraction of dx of a lattice site is that site: far above
/// the round-off of a dump written with 17 digits (or of x − u), far below any other lattice's
/// offset (a scene with another dx or origin puts the particles ≥ 1e-3 dx away).
constexpr double kSiteTolerance = 1e-6;

std::string where(const io::ParticleFrame& f, std::size_t p) {
    return f.line.empty() || f.line[p] == 0 ? fmt::format("particle {}", p)
                                            : fmt::format("line {}", f.line[p]);
}

} // namespace

std::vector<std::size_t> frame_sites(const io::ParticleFrame& f, const Model& m,
                                     const Scene& scene) {
    const Lattice& lat = m.lat;
    const int n[3] = {lat.nx, lat.ny, lat.nz};
    const bool periodic[3] = {false, false, lat.periodic_z};
    std::vector<std::size_t> site(f.size());
    std::vector<long> seen(m.size(), -1);
    for (std::size_t p = 0; p < f.size(); ++p) {
        const auto& x = f.reference[p];
        int idx[3] = {0, 0, 0};
        for (int a = 0; a < lat.dim; ++a) {
            const double q = (x[a] - lat.origin[a]) / lat.dx - 0.5;
            const double r = std::nearbyint(q);
            const long line = f.line.empty() ? 0 : f.line[p];
            if (!std::isfinite(q) || std::abs(q - r) > kSiteTolerance)
                throw io::DataFileError(
                    f.file, line,
                    fmt::format("reference position ({:.9g}, {:.9g}, {:.9g}) m lies {:.3g} dx off "
                                "the lattice of scene '{}' (dx = {:.6g} m, sites at origin + (i + "
                                "1/2) dx): expected a particle of that scene's lattice",
                                x[0], x[1], x[2], std::abs(q - r), scene.info.name, lat.dx));
            long i = long(r);
            if (periodic[a]) i = ((i % n[a]) + n[a]) % n[a];
            if (i < 0 || i >= n[a])
                throw io::DataFileError(
                    f.file, line,
                    fmt::format("reference position ({:.9g}, {:.9g}, {:.9g}) m lies outside the "
                                "body of scene '{}' ({}×{}×{} sites of {:.6g} m from ({:.6g}, "
                                "{:.6g}, {:.6g}) m): expected a particle of that scene",
                                x[0], x[1], x[2], scene.info.name, lat.nx, lat.ny, lat.nz, lat.dx,
                                lat.origin[0], lat.origin[1], lat.origin[2]));
            idx[a] = int(i);
        }
        const std::size_t s = lat.index(idx[0], idx[1], idx[2]);
        if (!m.exists[s])
            throw io::DataFileError(
                f.file, f.line.empty() ? 0 : f.line[p],
                fmt::format("reference position ({:.9g}, {:.9g}, {:.9g}) m is a site scene '{}' "
                            "deletes (on a notch): expected only the scene's particles",
                            x[0], x[1], x[2], scene.info.name));
        if (seen[s] >= 0)
            throw io::DataFileError(
                f.file, f.line.empty() ? 0 : f.line[p],
                fmt::format("reference position ({:.9g}, {:.9g}, {:.9g}) m: site ({}, {}, {}) "
                            "appears twice in the frame (also at {}): expected each particle once",
                            x[0], x[1], x[2], idx[0], idx[1], idx[2],
                            where(f, std::size_t(seen[s]))));
        seen[s] = long(p);
        site[p] = s;
    }
    std::size_t expected = 0;
    for (std::size_t i = 0; i < m.size(); ++i)
        expected += m.exists[i];
    if (f.size() != expected) {
        std::size_t missing = 0;
        for (std::size_t i = 0; i < m.size(); ++i)
            if (m.exists[i] && seen[i] < 0) {
                missing = i;
                break;
            }
        const auto x = lat.position(missing);
        throw io::DataFileError(
            f.file, 0,
            fmt::format("the frame{} holds {} particles, scene '{}' has {} ({}×{}×{} lattice); "
                        "missing: the particle at ({:.9g}, {:.9g}, {:.9g}) m — is this the "
                        "scene the run was made from?",
                        f.step >= 0 ? fmt::format(" at timestep {}", f.step) : std::string(),
                        f.size(), scene.info.name, expected, lat.nx, lat.ny, lat.nz, x[0], x[1],
                        x[2]));
    }
    return site;
}

namespace {

/// The power of the loads on the body: b·v on the free components, and on the prescribed ones
/// the constraint's reaction −(f + b) plus b, i.e. −f·v (W, or W/m in 2D).
double load_power(const Model& m, const LoadSet& loads) {
    double p = 0;
    for (int c = 0; c < m.dim(); ++c)
        for (std::size_t i = 0; i < m.size(); ++i)
            p += loads.constrained[c][i] ? -m.f[c][i] * m.v[c][i] : m.b[c][i] * m.v[c][i];
    return p * m.lat.volume;
}

/// The frame's time (dynamic scenes) or load factor (quasi-static ones).
struct FrameClock {
    double time = 0, factor = 1;
};

/// A dynamic frame's time: its own (LAMMPS' ITEM: TIME, the exchange format's), else its
/// timestep × the scene's dt. A quasi-static frame's timestep is its load step (the generated
/// LAMMPS input resets it to n before writing load step n; docs/exchange-format.md).
FrameClock frame_clock(const io::ParticleFrame& f, const Scene& scene, long step) {
    FrameClock c;
    if (scene.solver.mode == Solver::Mode::QuasiStatic)
        c.factor = double(step) * scene.solver.load_increment;
    else if (f.time)
        c.time = *f.time;
    else if (scene.solver.dt)
        c.time = double(step) * *scene.solver.dt;
    else
        throw io::DataFileError(
            f.file, f.header_line,
            "the frame has no time (LAMMPS: dump_modify time yes writes ITEM: TIME) and the "
            "scene fixes no solver.dt to take it from the timestep");
    return c;
}

/// The frame's displacements and velocities on the model's sites (zero where it has none).
void set_state(Model& model, const io::ParticleFrame& f, const std::vector<std::size_t>& site) {
    for (auto* v : {&model.u, &model.v})
        for (auto& c : *v)
            std::fill(c.begin(), c.end(), 0.0);
    for (std::size_t p = 0; p < f.size(); ++p)
        for (int c = 0; c < model.dim(); ++c) {
            model.u[c][site[p]] = f.displacement[p][c];
            model.v[c][site[p]] = f.velocity[p][c];
        }
}

/// What the frames were: their count, first and last timestep and file, and the largest
/// difference between the damage they carry and this scene's.
struct FrameTally {
    long frames = 0, first_step = -1, last_step = -1;
    std::string first_file, last_file;
    double damage_difference = -1; ///< < 0: no frame carried damage
};

/// result.json's "source": the frames' format and code, and the LAMMPS log's counters.
nlohmann::json source_json(const PostOptions& opt, const FrameTally& t,
                           const std::optional<io::LammpsLog>& log) {
    const bool from_lammps = !opt.lammps_dumps.empty();
    nlohmann::json src = {{"format", from_lammps ? "lammps_dump" : "exchange_vtu"},
                          {"code", !opt.code.empty() ? opt.code
                                   : from_lammps     ? std::string("LAMMPS")
                                                     : std::string("other")},
                          {"frames", t.frames},
                          {"first_step", t.first_step},
                          {"last_step", t.last_step},
                          {"first_file", t.first_file},
                          {"last_file", t.last_file}};
    if (t.damage_difference >= 0) src["damage_max_difference"] = t.damage_difference;
    if (!log) return src;
    src["log"] = {{"file", opt.lammps_log.string()},
                  {"version", log->version},
                  {"loop_time_s", log->loop_time_s},
                  {"procs", log->procs},
                  {"steps", log->steps},
                  {"atoms", log->atoms},
                  {"bonds", log->bonds},
                  {"runs", log->runs},
                  {"cpu_use_percent", log->cpu_use_percent}};
    if (log->loop_time_s > 0 && log->steps > 0) {
        src["log"]["particle_steps_per_s"] = double(log->atoms) * log->steps / log->loop_time_s;
        if (log->bonds > 0)
            src["log"]["bond_updates_per_s"] = double(log->bonds) * log->steps / log->loop_time_s;
    }
    return src;
}

} // namespace

RunSummary post_process(const PostOptions& opt) {
    const auto t_start = Clock::now();
    Scene scene = load_scene(opt.scene_file, opt.overrides);
    const bool from_lammps = !opt.lammps_dumps.empty();
    // Both readers open and check their files before anything is written.
    std::unique_ptr<io::LammpsDumpReader> dumps;
    std::unique_ptr<io::VtuFrameReader> vtus;
    if (from_lammps)
        dumps = std::make_unique<io::LammpsDumpReader>(opt.lammps_dumps);
    else
        vtus = std::make_unique<io::VtuFrameReader>(opt.field_files);
    std::optional<io::LammpsLog> log;
    if (!opt.lammps_log.empty()) log = io::read_lammps_log(opt.lammps_log);

    const std::filesystem::path out =
        opt.out_dir.empty() ? std::filesystem::path("runs") / (scene.info.name + "-post")
                            : opt.out_dir;
    io::RunDirectory dir(out, opt.force);
    if (opt.threads > 0) omp_set_num_threads(opt.threads);
    const int threads = omp_get_max_threads();

    Model model = build_model(scene);
    LoadSet loads = bind_loads(model, scene);
    const bool quasi_static = scene.solver.mode == Solver::Mode::QuasiStatic;
    io::write_file_atomic(dir.file("scene.resolved.toml"), scene.resolved_toml);
    HistoryRecorder rec(scene);
    FieldWriter fields{dir, {}};
    std::optional<jint::Evaluator> jeval;
    if (scene.jintegral.enabled) jeval.emplace(model, scene);
    std::array<double, 2> tip{scene.geometry.origin[0], scene.geometry.origin[1]};
    if (const Notch* n = scene.find_notch(scene.jintegral.notch)) tip = n->end;
    if (!opt.quiet)
        fmt::print(stderr,
                   "perisif post: {} — {}D, {}×{}×{} lattice, {} particles, {} bonds; {} "
                   "{}\n",
                   scene.info.name, model.dim(), model.lat.nx, model.lat.ny, model.lat.nz,
                   model.size(), model.bond_count(), from_lammps ? dumps->files() : vtus->frames(),
                   from_lammps ? "LAMMPS dump file(s)" : "field frame(s)");

    io::ParticleFrame f;
    FrameTally tally;
    long& frames = tally.frames;
    bool last_written = false;
    double work = 0, power_prev = 0, time_prev = 0;
    const auto t_loop = Clock::now();
    while (from_lammps ? dumps->next(f) : vtus->next(f)) {
        const long line0 = f.header_line;
        if (!f.has_velocity && !quasi_static)
            throw io::DataFileError(
                f.file, line0,
                from_lammps ? "no velocity: expected the columns vx vy vz (a dynamic scene's "
                              "J-integral needs the velocities)"
                            : "no point array 'velocity' (3 components): a dynamic scene's "
                              "J-integral needs the velocities");
        const std::vector<std::size_t> site = frame_sites(f, model, scene);
        set_state(model, f, site);
        const long step = f.step >= 0 ? f.step : frames;
        const auto [time, factor] = frame_clock(f, scene, step);
        if (frames > 0 && !quasi_static && !(time > time_prev))
            throw io::DataFileError(f.file, line0,
                                    fmt::format("time {:.9g} s does not follow the previous "
                                                "frame's {:.9g} s: expected increasing times",
                                                time, time_prev));
        model.time = time;
        model.step = step;
        if (quasi_static)
            loads.body_force(model, 0.0, factor);
        else
            loads.body_force(model, time);
        // The forces and dilatation of this state (bonds break here if the scene's fracture is
        // on: a bond whose stretch in a frame exceeds s0 stays broken from that frame on).
        lps::evaluate(model);
        if (!f.damage.empty()) {
            Field phi;
            fracture::damage(model, phi);
            for (std::size_t p = 0; p < f.size(); ++p)
                tally.damage_difference =
                    std::max(tally.damage_difference, std::abs(phi[site[p]] - f.damage[p]));
        }
        // External work: the loads' power by the trapezoidal rule over the frames.
        const double power = load_power(model, loads);
        if (frames > 0) work += 0.5 * (power + power_prev) * (time - time_prev);
        power_prev = power;
        time_prev = time;
        const Energies en{lps::total_kinetic_energy(model), lps::total_strain_energy(model),
                          quasi_static ? std::nan("") : work, 0.0};
        rec.record_state(model, quasi_static ? factor : 1.0, en);
        if (jeval) {
            const jint::Evaluation e = jeval->evaluate(model, model.time);
            rec.record_j(e);
            if (e.tip.found) tip = e.tip.position;
        }
        rec.h.end_row();
        // Field frames as a run writes them: the first, every output.field_interval steps, the
        // last; every frame of the exchange format (each is an output frame already).
        last_written = frames == 0 || !from_lammps ||
                       (scene.output.field_interval > 0 && step % scene.output.field_interval == 0);
        if (last_written) fields.write(model, scene, tip);
        if (frames == 0) tally.first_step = step, tally.first_file = f.file;
        tally.last_step = step;
        tally.last_file = f.file;
        ++frames;
        if (!opt.quiet)
            fmt::print(stderr, "frame {}: step {}, {} = {:.6g}\n", frames, step,
                       quasi_static ? "load factor" : "t", quasi_static ? factor : time);
    }
    if (frames == 0)
        throw io::DataFileError(from_lammps ? opt.lammps_dumps.front().string()
                                            : opt.field_files.front().string(),
                                0, "no frame in the given files");
    if (!last_written) fields.write(model, scene, tip);

    const double wall = std::chrono::duration<double>(Clock::now() - t_start).count();
    const double loop = std::chrono::duration<double>(Clock::now() - t_loop).count();
    write_final_state(model, dir.file("final_state.h5"));
    rec.h.set_attribute("scene", scene.info.name);
    rec.h.set_attribute("git_commit", build_info::git_commit);
    rec.h.set_attribute("source", from_lammps ? "lammps_dump" : "exchange_vtu");
    rec.h.write_h5(dir.file("history.h5"));

    nlohmann::json r;
    r["scene"] = scene.info.name;
    r["status"] = "completed";
    r["kind"] = "post";
    r["provenance"] = io::Provenance::collect(threads, io::this_build());
    r["source"] = source_json(opt, tally, log);
    r["model"] = model_json(model, scene);
    r["steps"] = tally.last_step;
    r["time"] = model.time;
    r["wall_time_s"] = wall;
    r["loop_time_s"] = loop;
    r["threads"] = threads;
    r["peak_rss_bytes"] = io::peak_rss_bytes();
    const Energies en{lps::total_kinetic_energy(model), lps::total_strain_energy(model),
                      quasi_static ? std::nan("") : work, 0.0};
    r["energy"] = {{"kinetic", en.kinetic},
                   {"strain", en.strain},
                   {"external_work", en.external_work},
                   {"external_work_rule", "trapezoidal rule over the frames"},
                   {"absorbed", 0.0},
                   {"dissipated", en.dissipated()}};
    r["bonds_broken"] = model.bonds_broken;
    if (jeval) r["jintegral"] = j_summary(jeval->history(), scene);
    io::write_json_atomic(dir.file("result.json"), r);
    dir.commit();

    RunSummary sum;
    sum.ok = true;
    sum.result = r;
    sum.dir = dir.target();
    if (!opt.quiet)
        fmt::print(stderr, "perisif post: {} frames in {:.2f} s → {}\n", frames, wall,
                   sum.dir.string());
    return sum;
}

} // namespace perisif
