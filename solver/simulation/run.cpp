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
#include "io/checkpoint.hpp"
#include "io/h5_file.hpp"
#include "io/history.hpp"
#include "io/json_result.hpp"
#include "io/run_dir.hpp"
#include "io/vtk_fields.hpp"
#include "jintegral/jintegral.hpp"
#include "loads/loads.hpp"
#include "lps/kernel.hpp"
#include "parallel/comm.hpp"
#include "parallel/decomposition.hpp"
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

std::atomic<int> g_signal{0};
extern "C" void on_signal(int sig) {
    g_signal = sig;
}


/// One run of a scene in deal.II's run() skeleton: setup (scene, run directory, model, loads,
/// Δt, the state of a restart), solve (the dynamic time loop or the quasi-static load loop),
/// record (one history row: energies, the energy bound, J), write (final state, history,
/// result.json, the run directory committed or failed).
///
/// On several ranks (parallel/decomposition.hpp) every rank builds the whole model, takes its
/// slab and steps it; rank 0 keeps the whole model, into which the slabs' own rows are gathered
/// before each record, field frame and checkpoint, and does all that reads it (the stable step,
/// energies, J, the tip, the files). Every decision that ends the loop is taken by all ranks
/// together, so that they leave it at the same step.
class Simulation {
public:
    explicit Simulation(const RunOptions& opt) : opt_(opt) {}
    RunSummary run() {
        setup();
        auto prev_int = std::signal(SIGINT, on_signal);
        auto prev_term = std::signal(SIGTERM, on_signal);
        g_signal = 0;
        if (quasi_static_)
            solve_quasi_static();
        else
            solve_dynamic();
        std::signal(SIGINT, prev_int);
        std::signal(SIGTERM, prev_term);
        return write();
    }

private:
    // The energy bound of a dynamic run: from step 20 on, kinetic + strain energy may exceed the
    // external work (plus the initial energy) by at most 25 %. Verlet's energy error for a step
    // load is a few per cent (measured 2 % on elastic_block), larger only in the first steps of a
    // ramp (15 % at step 2 of pressurized_crack); a blow-up grows by orders of magnitude within a
    // few steps, so the margin costs nothing in detection.
    static constexpr double kEnergyBound = 0.25;
    static constexpr long kEnergyCheckFrom = 20;

    void setup();
    /// The model the time loop advances: the rank's slab, or the whole model on one rank.
    Model& stepped() { return dec_ ? dec_->local() : model_; }
    /// The whole model's state on rank 0 (a collective on several ranks).
    void gather() {
        if (!dec_) return;
        const auto t0 = Clock::now();
        dec_->gather(model_);
        gather_s_ += std::chrono::duration<double>(Clock::now() - t0).count();
    }
    /// What a history row reads of the whole model on rank 0: the bond states (the tip search)
    /// and the rows of the J-integral's window (a collective on several ranks).
    void gather_for_record() {
        if (!dec_) return;
        const auto t0 = Clock::now();
        dec_->gather_bonds(model_);
        std::array<int, 2> rows{0, 0};
        if (comm_.root() && jeval_) rows = jeval_->rows_read(model_);
        comm_.broadcast(rows.data(), sizeof rows);
        dec_->gather_rows(model_, rows[0], rows[1]);
        gather_s_ += std::chrono::duration<double>(Clock::now() - t0).count();
    }
    double gather_s_ = 0, record_s_ = 0; ///< seconds in the gathers and the records
    /// Energies of the whole model: the work and absorbed energy summed over the ranks (a
    /// collective), kinetic and strain energy from the whole model (rank 0 only).
    Energies energies();
    void solve_dynamic();
    void solve_quasi_static();
    void record(double factor, const FireResult* fr);
    /// Sets energy_failure_ when kinetic + strain energy exceed the bound (rank 0).
    void check_energy_bound(const Energies& en);
    void evaluate_j();
    void checkpoint();
    /// One field frame: on one rank fields/frame_NNNNN.vtu; on several, every rank writes its
    /// slab's own rows as fields/frame_NNNNN/rank_RRRR.vtu and rank 0 the fields/frame_NNNNN.pvtu
    /// that ParaView opens as one dataset (a collective). fields.pvd indexes the frames.
    void write_fields();
    bool interrupted(long s) const {
        return g_signal != 0 || (opt_.stop_after_step > 0 && s >= opt_.stop_after_step);
    }
    /// Field frames at the field interval and at the last step.
    bool field_frame_due(long s) const {
        return (scene_.output.field_interval > 0 && s % scene_.output.field_interval == 0) ||
               s == total_steps_;
    }
    bool checkpoint_due(long s) const {
        return scene_.output.checkpoint_interval > 0 &&
               s % scene_.output.checkpoint_interval == 0 && s < total_steps_;
    }
    RunSummary write();

    const RunOptions& opt_;
    const par::Comm& comm_ = par::world();
    const Clock::time_point t_start_ = Clock::now();
    Clock::time_point t_loop_;
    bool restarting_ = false, quasi_static_ = false;
    Scene scene_;
    std::filesystem::path out_;
    std::optional<io::RunDirectory> dir_;
    int threads_ = 0;
    Progress progress_{opt_.quiet || !comm_.root()};

    Model model_;
    std::optional<LoadSet> loads_;
    StableStep limit_;
    double dt_ = 0;
    std::optional<HistoryRecorder> rec_;
    std::optional<FieldWriter> fields_;
    std::optional<jint::Evaluator> jeval_;
    std::array<double, 2> tip_{};
    std::optional<io::Checkpoint> resumed_;
    std::size_t damped_particles_ = 0;
    double damping_max_ = 0;
    std::optional<Verlet> verlet_;
    std::optional<par::Decomposition> dec_;
    bool stopped_ = false; ///< interrupted (signal or test hook), as all ranks agreed

    // The loop's state.
    std::string failure_, energy_failure_;
    long steps_done_ = 0, first_step_ = 1, total_steps_ = 0;
    double load_factor_ = 0, initial_energy_ = 0;
    struct Snapshot {
        VecField u, v;
        double time = 0;
        long step = 0;
    } good_; ///< the last state that passed the energy bound
    nlohmann::json qs_ = nlohmann::json::array(); ///< the quasi-static load steps
};

void Simulation::setup() {
    restarting_ = !opt_.restart.empty();
    if (restarting_) {
        if (!std::filesystem::exists(opt_.restart / "checkpoint.h5"))
            throw SceneError(
                (opt_.restart / "checkpoint.h5").string(), 0, "--restart",
                "no checkpoint in this run directory (set output.checkpoint_interval, or interrupt "
                "the run with SIGINT/SIGTERM, to write one)");
        if (io::inspect_run_dir(opt_.restart) == io::RunDirState::succeeded)
            throw SceneError(opt_.restart.string(), 0, "--restart",
                             "this run completed; there is nothing to continue");
    }
    scene_ = restarting_ ? load_scene(opt_.restart / "scene.resolved.toml")
                         : load_scene(opt_.scene_file, opt_.overrides);
    out_ = restarting_           ? opt_.restart
           : opt_.out_dir.empty() ? std::filesystem::path("runs") / scene_.info.name
                                  : opt_.out_dir;
    // Refuses an unwritable or completed DIR before any work (a restart replaces its own
    // interrupted directory, only once the continued run is complete).
    if (comm_.distributed() && scene_.solver.mode == Solver::Mode::QuasiStatic)
        throw SceneError(scene_.file, 0, "solver.mode",
                         fmt::format("quasi-static runs run on one rank (FIRE's global "
                                     "reductions are not decomposed); this run has {} ranks",
                                     comm_.size()));
    par::on_root(comm_, [&] { dir_.emplace(out_, opt_.force || restarting_); });
    if (opt_.threads > 0) omp_set_num_threads(opt_.threads);
    threads_ = omp_get_max_threads();

    model_ = build_model(scene_);
    loads_.emplace(bind_loads(model_, scene_));
    quasi_static_ = scene_.solver.mode == Solver::Mode::QuasiStatic;
    if (quasi_static_ && loads_->has_velocity)
        throw SceneError(scene_.file, 0, "load",
                         "a prescribed velocity has no meaning in a quasi-static run; "
                         "use traction, pressure, fixed or symmetry loads");

    // Rank 0's Lanczos on the whole model; one Δt for all ranks.
    if (comm_.root()) limit_ = stable_time_step(model_, *loads_);
    comm_.broadcast(&limit_, sizeof limit_);
    dt_ = scene_.solver.safety * limit_.dt_limit;
    if (scene_.solver.dt) {
        dt_ = *scene_.solver.dt;
        if (dt_ > limit_.dt_limit * scene_.solver.safety)
            throw SceneError(
                scene_.file, 0, "solver.dt",
                fmt::format("Δt = {:.4g} s exceeds safety × the stable limit = {} × {:.4g} s "
                            "(largest eigenvalue {:.4g} 1/s², {} Lanczos iterations); the run "
                            "would blow up",
                            dt_, scene_.solver.safety, limit_.dt_limit, limit_.lambda_max,
                            limit_.iterations));
    }
    progress_.line(
        fmt::format("perisif: {} — {}D, {}×{}×{} lattice, {} particles, {} offsets, {} bonds; "
                    "stable Δt limit {:.4g} s ({} Lanczos iterations), Δt = {:.4g} s; {} threads",
                    scene_.info.name, model_.dim(), model_.lat.nx, model_.lat.ny, model_.lat.nz,
                    model_.size(), model_.stencil.offsets.size(), model_.bond_count(),
                    limit_.dt_limit, limit_.iterations, dt_, threads_));
    if (model_.position_aware_deviatoric() && model_.pa->deviatoric_fallbacks > 0)
        progress_.line(fmt::format("perisif: position-aware deviatoric part: {} families keep h = "
                                   "1 (a singular fit, or fitted bond weights not all positive)",
                                   model_.pa->deviatoric_fallbacks));

    if (comm_.root()) {
        io::write_file_atomic(dir_->file("scene.resolved.toml"), scene_.resolved_toml);
        fields_.emplace(FieldWriter{*dir_, {}});
        if (scene_.jintegral.enabled) jeval_.emplace(model_, scene_);
    }
    rec_.emplace(scene_);
    tip_ = {scene_.geometry.origin[0], scene_.geometry.origin[1]};
    if (const Notch* n = scene_.find_notch(scene_.jintegral.notch)) tip_ = n->end;

    // A restart takes the state, Δt, history, tip history and field frames of the checkpoint.
    if (restarting_) {
        resumed_ = io::read_checkpoint(opt_.restart / "checkpoint.h5", rec_->h);
        model_.u = resumed_->u;
        model_.v = resumed_->v;
        model_.bond = resumed_->bond;
        model_.time = resumed_->time;
        model_.step = resumed_->step;
        model_.bonds_broken = resumed_->bonds_broken;
        dt_ = resumed_->dt;
        limit_.dt_limit = resumed_->dt_limit;
        if (jeval_) jeval_->restore_state(resumed_->jstate);
        if (comm_.root()) {
            std::filesystem::create_directories(dir_->file("fields"));
            for (const auto& e : resumed_->frames) {
                std::filesystem::copy_file(opt_.restart / e.file, dir_->file(e.file),
                                           std::filesystem::copy_options::overwrite_existing);
                // A frame written as pieces: its directory of per-rank .vtu files too.
                const std::filesystem::path pieces =
                    std::filesystem::path(e.file).replace_extension("");
                if (std::filesystem::path(e.file).extension() == ".pvtu")
                    std::filesystem::copy(opt_.restart / pieces, dir_->file(pieces.string()),
                                          std::filesystem::copy_options::recursive |
                                              std::filesystem::copy_options::overwrite_existing);
            }
            fields_->entries = resumed_->frames;
        }
        progress_.line(fmt::format("perisif: restarting {} from step {} (t = {:.6g} s)",
                                   scene_.info.name, resumed_->steps_done, resumed_->time));
        steps_done_ = resumed_->steps_done;
        initial_energy_ = resumed_->initial_energy;
        qs_ = nlohmann::json::parse(resumed_->load_steps_json);
    }
    first_step_ = steps_done_ + 1;

    const Damping damping = absorbing_layers(model_, scene_.absorbing);
    damped_particles_ = damping.particles.size();
    damping_max_ = damping.max_rate();
    if (comm_.distributed()) {
        dec_.emplace(model_, scene_, *loads_, damping, comm_);
        verlet_.emplace(dec_->local(), dec_->loads(), dt_, dec_->damping());
        // The other ranks keep the whole lattice's shape only (for positions in messages).
        if (!comm_.root()) {
            Model shape;
            shape.lat = model_.lat;
            model_ = std::move(shape);
        }
        progress_.line(fmt::format("perisif: {} ranks, slabs of {}–{} rows along y, halo {} rows "
                                   "({} threads each)",
                                   comm_.size(), model_.lat.ny / comm_.size(),
                                   (model_.lat.ny + comm_.size() - 1) / comm_.size(),
                                   par::halo_rows(dec_->local()), threads_));
    } else {
        verlet_.emplace(model_, *loads_, dt_, damping);
    }
    // The work and absorbed energy so far count once (on rank 0); the ranks add their own.
    if (resumed_ && comm_.root())
        verlet_->set_external_work(resumed_->work), verlet_->set_absorbed(resumed_->absorbed);
    t_loop_ = Clock::now();
}

void Simulation::evaluate_j() {
    if (!jeval_) return;
    const jint::Evaluation e = jeval_->evaluate(model_, model_.time);
    rec_->record_j(e);
    if (e.tip.found) tip_ = e.tip.position;
}

Energies Simulation::energies() {
    const double work = comm_.sum(verlet_->external_work());
    const double absorbed = comm_.sum(verlet_->absorbed());
    if (!dec_)
        return {lps::total_kinetic_energy(model_), lps::total_strain_energy(model_), work,
                absorbed};
    // Each rank its own particles: the slab's u (halo included) and θ are those of the last
    // force evaluation, which is the current state (the second half kick changes v only).
    const Model& l = dec_->local();
    Field W, v2(l.size(), 0.0);
    lps::strain_energy(l, W);
    for (int c = 0; c < l.dim(); ++c)
        for (std::size_t i = 0; i < l.size(); ++i)
            v2[i] += l.v[c][i] * l.v[c][i];
    const double V = l.lat.volume;
    return {0.5 * l.rho * V * dec_->sum_own(v2), V * dec_->sum_own(W), work, absorbed};
}

void Simulation::check_energy_bound(const Energies& en) {
    // A state beyond the range of doubles (a load of 1e300 m/s, say) makes the energies inf or
    // NaN, which the bound below never catches (every comparison with NaN is false): a failure
    // at any step.
    if (!std::isfinite(en.kinetic) || !std::isfinite(en.strain) ||
        !std::isfinite(en.external_work)) {
        energy_failure_ = fmt::format(
            "non-finite energy at step {} (t = {:.6g} s): kinetic {} J, strain {} J, external "
            "work {} J — the state has left the range of double precision (check the loads; "
            "Δt = {:.4g} s, computed limit {:.4g} s)",
            model_.step, model_.time, en.kinetic, en.strain, en.external_work, dt_,
            limit_.dt_limit);
        return;
    }
    if (model_.step == 0) initial_energy_ = en.kinetic + en.strain;
    const double allowed =
        (1 + kEnergyBound) * std::max(en.external_work, 0.0) + initial_energy_;
    if (model_.step >= kEnergyCheckFrom &&
        en.kinetic + en.strain > allowed * (1 + 1e-12) + 1e-300) {
        energy_failure_ =
            fmt::format("energy bound exceeded at step {} (t = {:.6g} s): kinetic + strain "
                        "= {:.6g} J > (1 + {}) × "
                        "external work {:.6g} J + initial {:.6g} J — the solution is "
                        "diverging (Δt = {:.4g} s, computed "
                        "limit {:.4g} s)",
                        model_.step, model_.time, en.kinetic + en.strain, kEnergyBound,
                        en.external_work, initial_energy_, dt_, limit_.dt_limit);
    }
}

void Simulation::record(double factor, const FireResult* fr) {
    const auto t0 = Clock::now();
    struct Timer {
        Clock::time_point t0;
        double& s;
        ~Timer() { s += std::chrono::duration<double>(Clock::now() - t0).count(); }
    } timer{t0, record_s_};
    const Energies en = energies();
    if (!quasi_static_) {
        // Rank 0 decides the energy bound; every rank keeps its part of the last good state.
        if (comm_.root()) check_energy_bound(en);
        comm_.broadcast(energy_failure_);
        if (!energy_failure_.empty()) return;
        const Model& g = stepped();
        good_ = {g.u, g.v, g.time, g.step};
    }
    if (!comm_.root()) return;
    rec_->record_state(model_, factor, en);
    if (fr) {
        rec_->h.set("fire/iterations", double(fr->iterations));
        rec_->h.set("fire/residual", fr->residual);
        rec_->h.set("fire/converged", fr->converged);
    }
    evaluate_j();
    rec_->h.end_row();
}

void Simulation::write_fields() {
    if (!dec_) {
        fields_->write(model_, scene_, tip_);
        return;
    }
    std::string dir = comm_.root() ? dir_->path().string() : std::string();
    comm_.broadcast(dir);
    long index = comm_.root() ? long(fields_->entries.size()) : 0;
    comm_.broadcast(&index, sizeof index);
    comm_.broadcast(tip_.data(), sizeof tip_);
    const std::string stem = fmt::format("fields/frame_{:05d}", index);
    const io::FieldFrame frame = make_frame(dec_->local(), scene_, tip_);
    // A rank that cannot write stops them all, with its reason, once all have tried.
    std::string error;
    try {
        std::filesystem::create_directories(std::filesystem::path(dir) / stem);
        io::write_vtu(std::filesystem::path(dir) / stem / fmt::format("rank_{:04d}.vtu", comm_.rank()),
                      frame);
    } catch (const std::exception& e) {
        error = fmt::format("rank {}: {}", comm_.rank(), e.what());
    }
    if (comm_.max(long(!error.empty()))) {
        if (!error.empty()) throw std::runtime_error(error);
        throw par::RootFailed("a field frame could not be written on another rank");
    }
    if (!comm_.root()) return;
    std::vector<std::string> pieces;
    for (int r = 0; r < comm_.size(); ++r)
        pieces.push_back(fmt::format("frame_{:05d}/rank_{:04d}.vtu", index, r));
    io::write_pvtu(dir_->file(stem + ".pvtu"), frame, pieces);
    fields_->entries.push_back({dec_->local().time, stem + ".pvtu"});
    io::write_pvd(dir_->file("fields.pvd"), fields_->entries);
}

void Simulation::checkpoint() {
    const double work = comm_.sum(verlet_->external_work());
    const double absorbed = comm_.sum(verlet_->absorbed());
    if (!comm_.root()) return;
    io::Checkpoint c;
    c.steps_done = steps_done_;
    c.step = model_.step;
    c.bonds_broken = model_.bonds_broken;
    c.time = model_.time;
    c.work = work;
    c.absorbed = absorbed;
    c.initial_energy = initial_energy_;
    c.dt = dt_;
    c.dt_limit = limit_.dt_limit;
    c.u = model_.u;
    c.v = model_.v;
    c.bond = model_.bond;
    if (jeval_) c.jstate = jeval_->save_state();
    c.frames = fields_->entries;
    c.load_steps_json = qs_.dump();
    io::write_checkpoint(dir_->file("checkpoint.h5"), c, rec_->h);
}

void Simulation::solve_dynamic() {
    total_steps_ = scene_.solver.steps > 0
                       ? scene_.solver.steps
                       : long(std::ceil(scene_.solver.end_time / dt_ - 1e-9));
    verlet_->initialize();
    if (!resumed_) {
        gather();
        record(1.0, nullptr);
        write_fields();
    }
    for (long s = first_step_; s <= total_steps_; ++s) {
        // What ends the loop at this step, agreed by all ranks (one reduction a step): bit 0, a
        // non-finite velocity on some rank; bit 1, an interruption.
        long stop = (verlet_->step() ? 0 : 1) | (interrupted(s) ? 2 : 0);
        stop = comm_.max(stop);
        if (stop & 1) {
            std::size_t bad = 0;
            if (dec_) {
                bad = std::size_t(std::max(0l, dec_->first_nonfinite()));
            } else {
                for (std::size_t i = 0; i < model_.size(); ++i)
                    if (!std::isfinite(model_.v[0][i]) || !std::isfinite(model_.v[1][i]) ||
                        !std::isfinite(model_.v[2][i])) {
                        bad = i;
                        break;
                    }
            }
            const auto x = model_.lat.position(bad);
            failure_ = fmt::format(
                "NaN or Inf in the velocity at step {} (t = {:.6g} s), first at particle {} "
                "({:.4g}, {:.4g}, {:.4g}) m; Δt = {:.4g} s against a computed limit of {:.4g} "
                "s "
                "— likely an unstable time step or a load too large for the lattice",
                stepped().step, stepped().time, bad, x[0], x[1], x[2], dt_, limit_.dt_limit);
            break;
        }
        steps_done_ = s;
        const bool record_due = s % scene_.output.history_interval == 0 ||
                                (scene_.jintegral.enabled && s % scene_.jintegral.interval == 0) ||
                                s == total_steps_;
        if (field_frame_due(s) || checkpoint_due(s) || (stop & 2))
            gather();
        else if (record_due)
            gather_for_record();
        if (record_due) record(1.0, nullptr);
        if (!energy_failure_.empty()) {
            failure_ = energy_failure_;
            break;
        }
        if (field_frame_due(s)) write_fields();
        const double rate = double(s - first_step_ + 1) * model_.size() /
                            std::chrono::duration<double>(Clock::now() - t_loop_).count();
        progress_.update(s, total_steps_, stepped().time, rate);
        if (checkpoint_due(s)) checkpoint();
        if (stop & 2) {
            stopped_ = true;
            failure_ = g_signal ? fmt::format("interrupted by signal {} at step {}",
                                              int(g_signal), stepped().step)
                                : fmt::format("stopped after step {} (test hook)", stepped().step);
            checkpoint();
            break;
        }
    }
}

void Simulation::solve_quasi_static() {
    const FireSettings fs = fire_settings(scene_.solver, dt_);
    total_steps_ = scene_.solver.load_steps;
    if (!resumed_) record(0.0, nullptr);
    for (long s = first_step_; s <= total_steps_; ++s) {
        const double previous_factor =
            load_factor_ > 0 ? load_factor_ : (s - 1) * scene_.solver.load_increment;
        load_factor_ = s * scene_.solver.load_increment;
        const long broken_before = model_.bonds_broken;
        const FireResult fr =
            solve_load_step(model_, *loads_, {previous_factor, load_factor_}, fs).fire;
        model_.step = s;
        steps_done_ = s;
        record(load_factor_, &fr);
        qs_.push_back({{"load_factor", load_factor_},
                       {"fire_iterations", fr.iterations},
                       {"residual", fr.residual},
                       {"converged", fr.converged},
                       {"bonds_broken", model_.bonds_broken - broken_before}});
        if (field_frame_due(s)) fields_->write(model_, scene_, tip_);
        progress_.line(fmt::format(
            "load step {}/{}: factor {:.4g}, FIRE {} iterations, residual {:.3g}{}, "
            "{} bonds broken",
            s, total_steps_, load_factor_, fr.iterations, fr.residual,
            fr.converged ? "" : " (NOT converged)", model_.bonds_broken - broken_before));
        if (!fr.finite) {
            failure_ = fmt::format("NaN or Inf during FIRE at load step {}", s);
            break;
        }
        if (scene_.solver.stop_at_initiation && jeval_ && !jeval_->history().empty()) {
            const auto& e = jeval_->history().back();
            if (e.tip.found && e.tip.length >= model_.lat.dx) {
                progress_.line(fmt::format("crack initiated at load step {} (tip advanced {:.3g} m)",
                                           s, e.tip.length));
                if (s < total_steps_) fields_->write(model_, scene_, tip_);
                break;
            }
        }
        if (checkpoint_due(s)) checkpoint();
        if (interrupted(s)) {
            stopped_ = true;
            failure_ = g_signal ? fmt::format("interrupted by signal {} at load step {}",
                                              int(g_signal), s)
                                : fmt::format("stopped after load step {} (test hook)", s);
            checkpoint();
            break;
        }
    }
}

RunSummary Simulation::write() {
    const bool diverged =
        !failure_.empty() && !stopped_ && !quasi_static_ && !good_.u[0].empty();
    // Keep the last good state (the last history record that passed the checks); on several
    // ranks each rank restores its slab's part before the gather.
    if (diverged && dec_) {
        Model& l = dec_->local();
        l.u = good_.u;
        l.v = good_.v;
        l.time = good_.time;
        l.step = good_.step;
    }
    gather();
    if (diverged && dec_) write_fields();
    // On several ranks the energies are the slabs' (a collective, before rank 0 goes on alone).
    Energies en;
    if (dec_) en = energies();
    const double halo_mean = dec_ ? comm_.sum(dec_->halo_seconds()) / comm_.size() : 0.0;
    if (!comm_.root()) {
        RunSummary sum;
        sum.ok = failure_.empty();
        sum.failure = failure_;
        return sum;
    }
    if (diverged && !dec_) {
        model_.u = good_.u;
        model_.v = good_.v;
        model_.time = good_.time;
        model_.step = good_.step;
        fields_->write(model_, scene_, tip_);
    }
    if (!dec_) en = energies();

    const double wall = std::chrono::duration<double>(Clock::now() - t_start_).count();
    const double loop = std::chrono::duration<double>(Clock::now() - t_loop_).count();
    const double bonds = double(model_.bond_count());
    const long force_evals = quasi_static_ ? -1 : steps_done_;
    write_final_state(model_, dir_->file("final_state.h5"));
    rec_->h.set_attribute("scene", scene_.info.name);
    rec_->h.set_attribute("git_commit", build_info::git_commit);
    rec_->h.write_h5(dir_->file("history.h5"));

    nlohmann::json r;
    r["scene"] = scene_.info.name;
    const bool was_interrupted = !failure_.empty() && stopped_;
    r["status"] = failure_.empty() ? "completed" : (was_interrupted ? "interrupted" : "failed");
    if (was_interrupted) r["restart"] = fmt::format("perisif run --restart {}", out_.string());
    if (restarting_) r["restarted_from_step"] = first_step_ - 1;
    if (!failure_.empty()) r["failure"] = failure_;
    r["provenance"] = io::Provenance::collect(threads_, io::this_build());
    r["model"] = model_json(model_, scene_);
    r["time_step"] = {{"dt", dt_},
                      {"dt_limit", limit_.dt_limit},
                      {"safety", scene_.solver.safety},
                      {"lambda_max", limit_.lambda_max},
                      {"lanczos_iterations", limit_.iterations}};
    r["steps"] = steps_done_;
    r["time"] = model_.time;
    r["wall_time_s"] = wall;
    r["loop_time_s"] = loop;
    r["threads"] = threads_;
    r["ranks"] = comm_.size();
    r["kernel_path"] = lps::kernel_path(model_);
    if (dec_) {
        r["parallel"] = {
            {"decomposition", "slabs along y"},
            {"ranks", comm_.size()},
            {"threads_per_rank", threads_},
            {"halo_rows", par::halo_rows(model_)},
            {"halo_bytes_per_step_rank0", dec_->halo_bytes_per_step()},
            {"halo_messages_per_step_rank0", dec_->halo_messages_per_step()},
            {"halo_s_rank0", dec_->halo_seconds()},
            {"halo_s_mean", halo_mean},
            {"gather_s_rank0", gather_s_},
            {"record_s_rank0", record_s_},
            {"rows_per_rank", [&] {
                 nlohmann::json a = nlohmann::json::array();
                 for (const auto& sl : dec_->slabs())
                     a.push_back(sl.y_end - sl.y_begin);
                 return a;
             }()}};
    }
    if (force_evals > 0 && loop > 0) {
        r["particle_steps_per_s"] = double(model_.size()) * force_evals / loop;
        r["bond_updates_per_s"] = bonds * force_evals / loop;
    }
    r["peak_rss_bytes"] = io::peak_rss_bytes();
    r["energy"] = {{"kinetic", en.kinetic},
                   {"strain", en.strain},
                   {"external_work", en.external_work},
                   {"absorbed", en.absorbed},
                   {"dissipated", en.dissipated()}};
    r["bonds_broken"] = model_.bonds_broken;
    if (scene_.absorbing.enabled) {
        const bool graded = scene_.absorbing.profile == Absorbing::Profile::Graded;
        r["absorbing"] = {{"profile", graded ? "graded" : "impedance"},
                          {"thickness", scene_.absorbing.thickness},
                          {"faces", scene_.absorbing.faces},
                          {"damped_particles", damped_particles_},
                          {"max_rate_per_s", damping_max_}};
        if (graded) r["absorbing"]["reflection"] = scene_.absorbing.reflection;
    }
    if (!quasi_static_)
        r["energy_bound"] = fmt::format(
            "kinetic + strain <= (1 + {}) x external work + initial energy, from step {}",
            kEnergyBound, kEnergyCheckFrom);
    if (diverged) r["last_good_state"] = {{"step", good_.step}, {"time", good_.time}};
    if (quasi_static_) {
        long unconverged = 0;
        for (const auto& q : qs_)
            unconverged += q["converged"].get<bool>() ? 0 : 1;
        r["unconverged_load_steps"] = unconverged;
        r["load_steps"] = qs_;
    }
    if (jeval_) r["jintegral"] = j_summary(jeval_->history(), scene_);
    io::write_json_atomic(dir_->file("result.json"), r);

    RunSummary sum;
    sum.ok = failure_.empty();
    sum.failure = failure_;
    sum.result = r;
    if (sum.ok) {
        dir_->commit();
        sum.dir = dir_->target();
    } else {
        sum.dir = dir_->commit_failed();
    }
    progress_.line(fmt::format("perisif: {} {} in {:.2f} s → {}", scene_.info.name,
                               r["status"].get<std::string>(), wall, sum.dir.string()));
    return sum;
}

} // namespace

RunSummary run_scene(const RunOptions& opt) {
    return Simulation(opt).run();
}

} // namespace perisif
