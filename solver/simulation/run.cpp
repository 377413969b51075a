#include "simulation/run.hpp"
#include "simulation/run_output.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <unistd.h>

#include <fmt/format.h>
#include <omp.h>

#include "fracture/fracture.hpp"
#include "integrate/integrate.hpp"
#include "io/atomic_file.hpp"
#include "io/h5_file.hpp"
#include "io/history.hpp"
#include "io/json_result.hpp"
#include "io/run_dir.hpp"
#include "io/vtk_fields.hpp"
#include "jintegral/jintegral.hpp"
#include "loads/loads.hpp"
#include "lps/kernel.hpp"
#include "io/this_build.hpp"
#include "perisif/build_info.hpp"

namespace perisif {
namespace {

using Clock = std::chrono::steady_clock;

/// Progress on stderr: one refreshed line on a terminal, sparse plain lines otherwise.
class Progress {
public:
    explicit Progress(bool quiet) : quiet_(quiet), tty_(isatty(fileno(stderr))) {}
    void update(long step, long total, double time, double rate) {
        if (quiet_) return;
        const auto now = Clock::now();
        const double since = std::chrono::duration<double>(now - last_).count();
        if (since < (tty_ ? 0.25 : 10.0) && step != total) return;
        last_ = now;
        const double frac = total > 0 ? double(step) / total : 0;
        const double elapsed = std::chrono::duration<double>(now - start_).count();
        const double eta = frac > 0 ? elapsed * (1 - frac) / frac : 0;
        fmt::print(stderr,
                   "{}step {}/{}  t = {:.4g} s  {:5.1f} %  ETA {:.0f} s  {:.3g} particle-steps/s{}",
                   tty_ ? "\r" : "", step, total, time, 100 * frac, eta, rate, tty_ ? "   " : "\n");
        if (tty_ && step == total) fmt::print(stderr, "\n");
    }
    void line(const std::string& s) {
        if (!quiet_) fmt::print(stderr, "{}\n", s);
    }

private:
    bool quiet_, tty_;
    Clock::time_point start_ = Clock::now(), last_ = Clock::time_point{};
};

/// Everything a run needs to continue bit for bit (the model's derived fields — forces,
/// dilatation — are recomputed from u and the bond states, deterministically).
struct Checkpoint {
    long steps_done = 0, step = 0, bonds_broken = 0;
    double time = 0, work = 0, absorbed = 0, initial_energy = 0, dt = 0, dt_limit = 0;
    VecField u, v;
    std::vector<uint8_t> bond;
    std::vector<double> jstate;
    std::vector<io::PvdEntry> frames;
    std::string load_steps_json = "[]";
};

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c,
                      const io::History& h) {
    io::H5Writer w(path);
    for (int d = 0; d < 3; ++d) {
        w.write_dataset(fmt::format("state/u{}", d), c.u[d]);
        w.write_dataset(fmt::format("state/v{}", d), c.v[d]);
    }
    w.write_dataset("state/bond", c.bond);
    w.write_dataset("state/jintegral", c.jstate);
    std::vector<double> ft;
    std::vector<std::string> fn;
    for (const auto& e : c.frames)
        ft.push_back(e.time), fn.push_back(e.file);
    w.write_dataset("frames/time", ft);
    w.write_attribute("frames/time", "files", fn);
    std::vector<std::string> names;
    for (std::size_t k = 0; k < h.columns().size(); ++k) {
        w.write_dataset(fmt::format("history/c{}", k), h.columns()[k].values);
        names.push_back(h.columns()[k].name);
    }
    w.write_attribute("history", "columns", names);
    w.write_attribute("/", "steps_done", std::int64_t{c.steps_done});
    w.write_attribute("/", "step", std::int64_t{c.step});
    w.write_attribute("/", "bonds_broken", std::int64_t{c.bonds_broken});
    w.write_attribute("/", "time", c.time);
    w.write_attribute("/", "external_work", c.work);
    w.write_attribute("/", "absorbed_energy", c.absorbed);
    w.write_attribute("/", "initial_energy", c.initial_energy);
    w.write_attribute("/", "dt", c.dt);
    w.write_attribute("/", "dt_limit", c.dt_limit);
    w.write_attribute("/", "load_steps", c.load_steps_json);
    w.commit();
}

Checkpoint read_checkpoint(const std::filesystem::path& path, io::History& h) {
    io::H5Reader r(path);
    Checkpoint c;
    for (int d = 0; d < 3; ++d) {
        c.u[d] = r.read_dataset<double>(fmt::format("state/u{}", d));
        c.v[d] = r.read_dataset<double>(fmt::format("state/v{}", d));
    }
    c.bond = r.read_dataset<uint8_t>("state/bond");
    c.jstate = r.read_dataset<double>("state/jintegral");
    const auto ft = r.read_dataset<double>("frames/time");
    const auto fn = r.read_strings_attribute("frames/time", "files");
    for (std::size_t i = 0; i < ft.size(); ++i)
        c.frames.push_back({ft[i], fn[i]});
    const auto names = r.read_strings_attribute("history", "columns");
    std::vector<std::vector<double>> cols;
    for (std::size_t k = 0; k < names.size(); ++k)
        cols.push_back(r.read_dataset<double>(fmt::format("history/c{}", k)));
    for (std::size_t row = 0; !cols.empty() && row < cols[0].size(); ++row) {
        for (std::size_t k = 0; k < names.size(); ++k)
            h.set(names[k], cols[k][row]);
        h.end_row();
    }
    c.steps_done = r.read_int_attribute("/", "steps_done");
    c.step = r.read_int_attribute("/", "step");
    c.bonds_broken = r.read_int_attribute("/", "bonds_broken");
    c.time = r.read_double_attribute("/", "time");
    c.work = r.read_double_attribute("/", "external_work");
    // Checkpoints written before absorbing layers existed carry no absorbed energy.
    c.absorbed = r.has_attribute("/", "absorbed_energy")
                     ? r.read_double_attribute("/", "absorbed_energy")
                     : 0.0;
    c.initial_energy = r.read_double_attribute("/", "initial_energy");
    c.dt = r.read_double_attribute("/", "dt");
    c.dt_limit = r.read_double_attribute("/", "dt_limit");
    c.load_steps_json = r.read_string_attribute("/", "load_steps");
    return c;
}

std::atomic<int> g_signal{0};
extern "C" void on_signal(int sig) {
    g_signal = sig;
}

} // namespace

RunSummary run_scene(const RunOptions& opt) {
    const auto t_start = Clock::now();
    const bool restarting = !opt.restart.empty();
    if (restarting) {
        if (!std::filesystem::exists(opt.restart / "checkpoint.h5"))
            throw SceneError(
                (opt.restart / "checkpoint.h5").string(), 0, "--restart",
                "no checkpoint in this run directory (set output.checkpoint_interval, or interrupt "
                "the run with SIGINT/SIGTERM, to write one)");
        if (io::inspect_run_dir(opt.restart) == io::RunDirState::succeeded)
            throw SceneError(opt.restart.string(), 0, "--restart",
                             "this run completed; there is nothing to continue");
    }
    Scene scene = restarting ? load_scene(opt.restart / "scene.resolved.toml")
                             : load_scene(opt.scene_file, opt.overrides);
    const std::filesystem::path out = restarting ? opt.restart
                                      : opt.out_dir.empty()
                                          ? std::filesystem::path("runs") / scene.info.name
                                          : opt.out_dir;
    // Refuses an unwritable or completed DIR before any work (a restart replaces its own
    // interrupted directory, only once the continued run is complete).
    io::RunDirectory dir(out, opt.force || restarting);
    if (opt.threads > 0) omp_set_num_threads(opt.threads);
    const int threads = omp_get_max_threads();
    Progress progress(opt.quiet);

    Model model = build_model(scene);
    LoadSet loads = bind_loads(model, scene);
    const bool quasi_static = scene.solver.mode == Solver::Mode::QuasiStatic;
    if (quasi_static && loads.has_velocity)
        throw SceneError(scene.file, 0, "load",
                         "a prescribed velocity has no meaning in a quasi-static run; "
                         "use traction, pressure, fixed or symmetry loads");

    StableStep limit = stable_time_step(model, loads);
    double dt = scene.solver.safety * limit.dt_limit;
    if (scene.solver.dt) {
        dt = *scene.solver.dt;
        if (dt > limit.dt_limit * scene.solver.safety)
            throw SceneError(
                scene.file, 0, "solver.dt",
                fmt::format("Δt = {:.4g} s exceeds safety × the stable limit = {} × {:.4g} s "
                            "(largest eigenvalue {:.4g} 1/s², {} Lanczos iterations); the run "
                            "would blow up",
                            dt, scene.solver.safety, limit.dt_limit, limit.lambda_max,
                            limit.iterations));
    }
    progress.line(
        fmt::format("perisif: {} — {}D, {}×{}×{} lattice, {} particles, {} offsets, {} bonds; "
                    "stable Δt limit {:.4g} s ({} Lanczos iterations), Δt = {:.4g} s; {} threads",
                    scene.info.name, model.dim(), model.lat.nx, model.lat.ny, model.lat.nz,
                    model.size(), model.stencil.offsets.size(), model.bond_count(), limit.dt_limit,
                    limit.iterations, dt, threads));
    if (model.pa_deviatoric && model.pa_deviatoric_fallbacks > 0)
        progress.line(fmt::format("perisif: position-aware deviatoric part: {} families keep h = 1 "
                                  "(a singular fit, or fitted bond weights not all positive)",
                                  model.pa_deviatoric_fallbacks));

    io::write_file_atomic(dir.file("scene.resolved.toml"), scene.resolved_toml);
    HistoryRecorder rec(scene);
    FieldWriter fields{dir, {}};
    std::optional<jint::Evaluator> jeval;
    if (scene.jintegral.enabled) jeval.emplace(model, scene);
    std::array<double, 2> tip{scene.geometry.origin[0], scene.geometry.origin[1]};
    if (const Notch* n = scene.find_notch(scene.jintegral.notch)) tip = n->end;

    // A restart takes the state, Δt, history, tip history and field frames of the checkpoint.
    std::optional<Checkpoint> resumed;
    if (restarting) {
        resumed = read_checkpoint(opt.restart / "checkpoint.h5", rec.h);
        model.u = resumed->u;
        model.v = resumed->v;
        model.bond = resumed->bond;
        model.time = resumed->time;
        model.step = resumed->step;
        model.bonds_broken = resumed->bonds_broken;
        dt = resumed->dt;
        limit.dt_limit = resumed->dt_limit;
        if (jeval) jeval->restore_state(resumed->jstate);
        std::filesystem::create_directories(dir.file("fields"));
        for (const auto& e : resumed->frames)
            std::filesystem::copy_file(opt.restart / e.file, dir.file(e.file),
                                       std::filesystem::copy_options::overwrite_existing);
        fields.entries = resumed->frames;
        progress.line(fmt::format("perisif: restarting {} from step {} (t = {:.6g} s)",
                                  scene.info.name, resumed->steps_done, resumed->time));
    }

    auto prev_int = std::signal(SIGINT, on_signal);
    auto prev_term = std::signal(SIGTERM, on_signal);
    g_signal = 0;

    std::string failure;
    long steps_done = resumed ? resumed->steps_done : 0;
    const long first_step = steps_done + 1;
    double load_factor = 0;
    const Damping damping = absorbing_layers(model, scene.absorbing);
    const std::size_t damped_particles = damping.particles.size();
    const double damping_max =
        damping.rate.empty() ? 0.0 : *std::max_element(damping.rate.begin(), damping.rate.end());
    Verlet verlet(model, loads, dt, damping);
    if (resumed) verlet.set_external_work(resumed->work), verlet.set_absorbed(resumed->absorbed);
    long total_steps = 0;
    const auto t_loop = Clock::now();
    auto evaluate_j = [&]() {
        if (!jeval) return;
        const jint::Evaluation e = jeval->evaluate(model, model.time);
        rec.record_j(e);
        if (e.tip.found) tip = e.tip.position;
    };
    // The energy bound of a dynamic run: from step 20 on, kinetic + strain energy may exceed the
    // external work (plus the initial energy) by at most 25 %. Verlet's energy error for a step
    // load is a few per cent (measured 2 % on elastic_block), larger only in the first steps of a
    // ramp (15 % at step 2 of pressurized_crack); a blow-up grows by orders of magnitude within a
    // few steps, so the margin costs nothing in detection.
    constexpr double kEnergyBound = 0.25;
    constexpr long kEnergyCheckFrom = 20;
    double initial_energy = resumed ? resumed->initial_energy : 0;
    struct Snapshot {
        VecField u, v;
        double time = 0;
        long step = 0;
    } good;
    std::string energy_failure;
    auto record = [&](double factor, const FireResult* fr) {
        const Energies en{lps::total_kinetic_energy(model), lps::total_strain_energy(model),
                          verlet.external_work(), verlet.absorbed()};
        if (!quasi_static) {
            if (model.step == 0) initial_energy = en.kinetic + en.strain;
            const double allowed =
                (1 + kEnergyBound) * std::max(en.external_work, 0.0) + initial_energy;
            if (model.step >= kEnergyCheckFrom &&
                en.kinetic + en.strain > allowed * (1 + 1e-12) + 1e-300) {
                energy_failure =
                    fmt::format("energy bound exceeded at step {} (t = {:.6g} s): kinetic + strain "
                                "= {:.6g} J > (1 + {}) × "
                                "external work {:.6g} J + initial {:.6g} J — the solution is "
                                "diverging (Δt = {:.4g} s, computed "
                                "limit {:.4g} s)",
                                model.step, model.time, en.kinetic + en.strain, kEnergyBound,
                                en.external_work, initial_energy, dt, limit.dt_limit);
                return;
            }
            good = {model.u, model.v, model.time, model.step};
        }
        rec.record_state(model, factor, en);
        if (fr) {
            rec.h.set("fire/iterations", double(fr->iterations));
            rec.h.set("fire/residual", fr->residual);
            rec.h.set("fire/converged", fr->converged);
        }
        evaluate_j();
        rec.h.end_row();
    };
    nlohmann::json qs =
        resumed ? nlohmann::json::parse(resumed->load_steps_json) : nlohmann::json::array();
    auto checkpoint = [&]() {
        Checkpoint c;
        c.steps_done = steps_done;
        c.step = model.step;
        c.bonds_broken = model.bonds_broken;
        c.time = model.time;
        c.work = verlet.external_work();
        c.absorbed = verlet.absorbed();
        c.initial_energy = initial_energy;
        c.dt = dt;
        c.dt_limit = limit.dt_limit;
        c.u = model.u;
        c.v = model.v;
        c.bond = model.bond;
        if (jeval) c.jstate = jeval->save_state();
        c.frames = fields.entries;
        c.load_steps_json = qs.dump();
        write_checkpoint(dir.file("checkpoint.h5"), c, rec.h);
    };
    auto interrupted = [&](long s) {
        return g_signal != 0 || (opt.stop_after_step > 0 && s >= opt.stop_after_step);
    };

    if (!quasi_static) {
        total_steps = scene.solver.steps > 0 ? scene.solver.steps
                                             : long(std::ceil(scene.solver.end_time / dt - 1e-9));
        verlet.initialize();
        if (!resumed) {
            record(1.0, nullptr);
            fields.write(model, scene, tip);
        }
        for (long s = first_step; s <= total_steps; ++s) {
            if (!verlet.step()) {
                std::size_t bad = 0;
                for (std::size_t i = 0; i < model.size(); ++i)
                    if (!std::isfinite(model.v[0][i]) || !std::isfinite(model.v[1][i]) ||
                        !std::isfinite(model.v[2][i])) {
                        bad = i;
                        break;
                    }
                const auto x = model.lat.position(bad);
                failure = fmt::format(
                    "NaN or Inf in the velocity at step {} (t = {:.6g} s), first at particle {} "
                    "({:.4g}, {:.4g}, {:.4g}) m; Δt = {:.4g} s against a computed limit of {:.4g} "
                    "s "
                    "— likely an unstable time step or a load too large for the lattice",
                    model.step, model.time, bad, x[0], x[1], x[2], dt, limit.dt_limit);
                break;
            }
            steps_done = s;
            if (s % scene.output.history_interval == 0 ||
                (jeval && s % scene.jintegral.interval == 0) || s == total_steps)
                record(1.0, nullptr);
            if (!energy_failure.empty()) {
                failure = energy_failure;
                break;
            }
            if ((scene.output.field_interval > 0 && s % scene.output.field_interval == 0) ||
                s == total_steps)
                fields.write(model, scene, tip);
            const double rate = double(s - first_step + 1) * model.size() /
                                std::chrono::duration<double>(Clock::now() - t_loop).count();
            progress.update(s, total_steps, model.time, rate);
            if (scene.output.checkpoint_interval > 0 && s % scene.output.checkpoint_interval == 0 &&
                s < total_steps)
                checkpoint();
            if (interrupted(s)) {
                failure = g_signal ? fmt::format("interrupted by signal {} at step {}",
                                                 int(g_signal), model.step)
                                   : fmt::format("stopped after step {} (test hook)", model.step);
                checkpoint();
                break;
            }
        }
    } else {
        FireSettings fs;
        fs.dt = dt;
        fs.tolerance = scene.solver.fire_tolerance;
        fs.max_iterations = scene.solver.fire_max_iterations;
        total_steps = scene.solver.load_steps;
        if (!resumed) record(0.0, nullptr);
        for (long s = first_step; s <= total_steps; ++s) {
            const double previous_factor =
                load_factor > 0 ? load_factor : (s - 1) * scene.solver.load_increment;
            load_factor = s * scene.solver.load_increment;
            // Predictor: scale the last equilibrium to the new load (exact while the response is
            // linear), or solve the linear problem on the first step; FIRE corrects from there.
            if (previous_factor > 0) {
                for (auto& c : model.u)
                    for (double& x : c)
                        x *= load_factor / previous_factor;
            }
            loads.body_force(model, 0.0, load_factor);
            if (previous_factor == 0) linear_predictor(model, loads, 1e-6);
            const long broken_before = model.bonds_broken;
            const FireResult fr = fire_minimize(model, loads, fs);
            model.step = s;
            steps_done = s;
            record(load_factor, &fr);
            qs.push_back({{"load_factor", load_factor},
                          {"fire_iterations", fr.iterations},
                          {"residual", fr.residual},
                          {"converged", fr.converged},
                          {"bonds_broken", model.bonds_broken - broken_before}});
            if ((scene.output.field_interval > 0 && s % scene.output.field_interval == 0) ||
                s == total_steps)
                fields.write(model, scene, tip);
            progress.line(fmt::format(
                "load step {}/{}: factor {:.4g}, FIRE {} iterations, residual {:.3g}{}, "
                "{} bonds broken",
                s, total_steps, load_factor, fr.iterations, fr.residual,
                fr.converged ? "" : " (NOT converged)", model.bonds_broken - broken_before));
            if (!fr.finite) {
                failure = fmt::format("NaN or Inf during FIRE at load step {}", s);
                break;
            }
            if (scene.solver.stop_at_initiation && jeval && !jeval->history().empty()) {
                const auto& e = jeval->history().back();
                if (e.tip.found && e.tip.length >= model.lat.dx) {
                    progress.line(
                        fmt::format("crack initiated at load step {} (tip advanced {:.3g} m)", s,
                                    e.tip.length));
                    if (s < total_steps) fields.write(model, scene, tip);
                    break;
                }
            }
            if (scene.output.checkpoint_interval > 0 && s % scene.output.checkpoint_interval == 0 &&
                s < total_steps)
                checkpoint();
            if (interrupted(s)) {
                failure = g_signal ? fmt::format("interrupted by signal {} at load step {}",
                                                 int(g_signal), s)
                                   : fmt::format("stopped after load step {} (test hook)", s);
                checkpoint();
                break;
            }
        }
    }
    std::signal(SIGINT, prev_int);
    std::signal(SIGTERM, prev_term);
    const bool diverged =
        !failure.empty() && !interrupted(steps_done) && !quasi_static && !good.u[0].empty();
    if (diverged) {
        // Keep the last good state (the last history record that passed the checks).
        model.u = good.u;
        model.v = good.v;
        model.time = good.time;
        model.step = good.step;
        fields.write(model, scene, tip);
    }

    const double wall = std::chrono::duration<double>(Clock::now() - t_start).count();
    const double loop = std::chrono::duration<double>(Clock::now() - t_loop).count();
    const double bonds = double(model.bond_count());
    const long force_evals = quasi_static ? -1 : steps_done;
    write_final_state(model, dir.file("final_state.h5"));
    rec.h.set_attribute("scene", scene.info.name);
    rec.h.set_attribute("git_commit", build_info::git_commit);
    rec.h.write_h5(dir.file("history.h5"));

    const Energies en = verlet.energies();
    nlohmann::json r;
    r["scene"] = scene.info.name;
    const bool was_interrupted = !failure.empty() && interrupted(steps_done);
    r["status"] = failure.empty() ? "completed" : (was_interrupted ? "interrupted" : "failed");
    if (was_interrupted) r["restart"] = fmt::format("perisif run --restart {}", out.string());
    if (restarting) r["restarted_from_step"] = first_step - 1;
    if (!failure.empty()) r["failure"] = failure;
    r["provenance"] = io::Provenance::collect(threads, io::this_build());
    r["model"] = {{"dimension", model.dim()},
                  {"nx", model.lat.nx},
                  {"ny", model.lat.ny},
                  {"nz", model.lat.nz},
                  {"dx", model.lat.dx},
                  {"delta", scene.discretization.delta},
                  {"m", scene.discretization.m},
                  {"particles", model.size()},
                  {"offsets", model.stencil.offsets.size()},
                  {"bonds_initial", bonds + double(model.bonds_broken)},
                  {"bonds", bonds},
                  {"body_size", {model.lat.nx * model.lat.dx, model.lat.ny * model.lat.dx}}};
    r["time_step"] = {{"dt", dt},
                      {"dt_limit", limit.dt_limit},
                      {"safety", scene.solver.safety},
                      {"lambda_max", limit.lambda_max},
                      {"lanczos_iterations", limit.iterations}};
    r["steps"] = steps_done;
    r["time"] = model.time;
    r["wall_time_s"] = wall;
    r["loop_time_s"] = loop;
    r["threads"] = threads;
    if (force_evals > 0 && loop > 0) {
        r["particle_steps_per_s"] = double(model.size()) * force_evals / loop;
        r["bond_updates_per_s"] = bonds * force_evals / loop;
    }
    r["peak_rss_bytes"] = io::peak_rss_bytes();
    r["energy"] = {{"kinetic", en.kinetic},
                   {"strain", en.strain},
                   {"external_work", en.external_work},
                   {"absorbed", en.absorbed},
                   {"dissipated", en.dissipated()}};
    r["bonds_broken"] = model.bonds_broken;
    if (scene.absorbing.enabled)
        r["absorbing"] = {{"thickness", scene.absorbing.thickness},
                          {"faces", scene.absorbing.faces},
                          {"reflection", scene.absorbing.reflection},
                          {"damped_particles", damped_particles},
                          {"max_rate_per_s", damping_max}};
    if (!quasi_static)
        r["energy_bound"] = fmt::format(
            "kinetic + strain <= (1 + {}) x external work + initial energy, from step {}",
            kEnergyBound, kEnergyCheckFrom);
    if (diverged) r["last_good_state"] = {{"step", good.step}, {"time", good.time}};
    if (quasi_static) {
        long unconverged = 0;
        for (const auto& q : qs)
            unconverged += q["converged"].get<bool>() ? 0 : 1;
        r["unconverged_load_steps"] = unconverged;
    }
    if (quasi_static) r["load_steps"] = qs;
    if (jeval) r["jintegral"] = j_summary(jeval->history(), scene);
    io::write_json_atomic(dir.file("result.json"), r);

    RunSummary sum;
    sum.ok = failure.empty();
    sum.failure = failure;
    sum.result = r;
    if (sum.ok) {
        dir.commit();
        sum.dir = dir.target();
    } else {
        sum.dir = dir.commit_failed();
    }
    progress.line(fmt::format("perisif: {} {} in {:.2f} s → {}", scene.info.name,
                              r["status"].get<std::string>(), wall, sum.dir.string()));
    return sum;
}

} // namespace perisif
