#include "verification/lammps/lammps_input.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <unordered_map>

#include <fmt/format.h>

#include "fracture/fracture.hpp"
#include "integrate/integrate.hpp"
#include "io/atomic_file.hpp"
#include "io/json_result.hpp"
#include "loads/loads.hpp"
#include "perisif/build_info.hpp"

namespace perisif::lammps {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// peri/lps' s00 for "never breaks": a stretch no elastic run reaches.
constexpr double kNoBreak = 1e10;

std::array<int, 3> site(const Lattice& lat, std::size_t p) {
    return {int(p % lat.nx), int((p / lat.nx) % lat.ny), int(p / (std::size_t(lat.nx) * lat.ny))};
}

} // namespace

TypePartition partition_types(const Model& m) {
    const Lattice& lat = m.lat;
    const std::size_t N = m.size(), K = m.stencil.offsets.size();
    // The cut pattern of each particle: the offsets whose partner exists but is not bonded.
    std::vector<std::vector<int>> pattern(N);
    for (std::size_t i = 0; i < N; ++i) {
        if (!m.exists[i]) continue;
        for (std::size_t k = 0; k < K; ++k) {
            std::size_t j;
            if (partner(lat, i, m.stencil.offsets[k], j) && m.exists[j] && !m.bond[k * N + i])
                pattern[i].push_back(int(k));
        }
    }
    std::vector<int> level(N, 0); // 0: pattern and s0; 1: also the in-plane site; 2: the site
    TypePartition t;
    for (int pass = 0;; ++pass) {
        using Key = std::tuple<double, std::vector<int>, int, int, int>;
        std::map<Key, int> classes;
        t.type.assign(N, -1);
        t.s0.clear();
        for (std::size_t i = 0; i < N; ++i) {
            if (!m.exists[i]) continue;
            const auto s = site(lat, i);
            const Key key{m.s0[i], pattern[i], level[i] >= 1 ? s[0] : -1, level[i] >= 1 ? s[1] : -1,
                          level[i] >= 2 ? s[2] : -1};
            auto [it, fresh] = classes.emplace(key, int(classes.size()));
            if (fresh) t.s0.push_back(m.s0[i]);
            t.type[i] = it->second;
        }
        t.types = int(classes.size());
        // Each type pair's bond state; 2 marks a pair whose particles disagree.
        std::unordered_map<long, uint8_t> state;
        for (std::size_t i = 0; i < N; ++i) {
            if (!m.exists[i]) continue;
            for (std::size_t k = 0; k < K; ++k) {
                std::size_t j;
                if (!partner(lat, i, m.stencil.offsets[k], j) || !m.exists[j]) continue;
                const long key = long(t.type[i]) * t.types + t.type[j];
                const uint8_t b = m.bond[k * N + i];
                auto [it, fresh] = state.emplace(key, b);
                if (!fresh && it->second != b) it->second = 2;
            }
        }
        std::set<int> conflicting;
        for (const auto& [key, s] : state)
            if (s == 2)
                conflicting.insert(int(key / t.types)), conflicting.insert(int(key % t.types));
        if (conflicting.empty()) {
            t.bonded.assign(std::size_t(t.types) * t.types, 1);
            t.cut_pairs = 0;
            for (const auto& [key, s] : state)
                if (s == 0) {
                    t.bonded[std::size_t(key)] = 0;
                    if (key / t.types <= key % t.types) ++t.cut_pairs;
                }
            t.refinements = pass;
            return t;
        }
        bool raised = false;
        for (std::size_t i = 0; i < N; ++i)
            if (m.exists[i] && conflicting.count(t.type[i]) && level[i] < 2) {
                ++level[i];
                raised = true;
            }
        // Single sites always agree (a pair of particles has one bond at most: the periodic
        // thickness holds the horizon once), so this cannot happen.
        if (!raised) throw std::logic_error("partition_types: conflicting single-site types");
    }
}

long lammps_bond_count(const Model& m, const TypePartition& t) {
    const std::size_t N = m.size(), K = m.stencil.offsets.size();
    long n = 0;
    for (std::size_t i = 0; i < N; ++i) {
        if (!m.exists[i]) continue;
        for (std::size_t k = 0; k < K; ++k) {
            std::size_t j;
            if (partner(m.lat, i, m.stencil.offsets[k], j) && m.exists[j])
                n += t.bonded[std::size_t(t.type[i]) * t.types + t.type[j]];
        }
    }
    return n;
}

Field lammps_weighted_volume(const Model& m) {
    const Lattice& lat = m.lat;
    const std::size_t N = m.size(), K = m.stencil.offsets.size();
    Field mv(N, 0.0);
    for (std::size_t i = 0; i < N; ++i) {
        if (!m.exists[i]) continue;
        const auto xi = lat.position(i);
        for (std::size_t k = 0; k < K; ++k) {
            const Offset& o = m.stencil.offsets[k];
            std::size_t j;
            if (!m.bond[k * N + i] || !partner(lat, i, o, j)) continue;
            const auto xj = lat.position(j);
            const double d[3] = {xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]};
            const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            mv[i] += (1.0 / r) * r * r * o.beta * lat.volume;
        }
    }
    return mv;
}

void use_lammps_weighted_volume(Model& m) {
    m.mvol = lammps_weighted_volume(m);
    for (std::size_t i = 0; i < m.size(); ++i)
        if (m.mvol[i] > 0) {
            m.coef_dil[i] = m.lps.c_dil / m.mvol[i];
            m.coef_dev[i] = m.surface_factor[i] * m.lps.c_dev / m.mvol[i];
        }
}

namespace {

std::string lmp_name(const std::string& s) {
    std::string out;
    for (char c : s)
        out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    return out;
}

/// "group NAME id a:b c:d ..." over the 1-based IDs (lattice index + 1), in lines of 16 ranges.
std::string group_command(const std::string& name, std::vector<std::size_t> ids) {
    std::sort(ids.begin(), ids.end());
    std::vector<std::string> ranges;
    for (std::size_t a = 0; a < ids.size();) {
        std::size_t b = a;
        while (b + 1 < ids.size() && ids[b + 1] == ids[b] + 1)
            ++b;
        ranges.push_back(a == b ? fmt::format("{}", ids[a] + 1)
                                : fmt::format("{}:{}", ids[a] + 1, ids[b] + 1));
        a = b + 1;
    }
    std::string s = fmt::format("group           {} id", name);
    for (std::size_t r = 0; r < ranges.size(); ++r) {
        if (r > 0 && r % 16 == 0) s += " &\n               ";
        s += " " + ranges[r];
    }
    return s + "\n";
}

/// A load's time profile as a LAMMPS equal-style formula in `time` (1 for a step).
std::string profile_formula(const Profile& p) {
    switch (p.kind) {
    case Profile::Kind::Step:
        return "1.0";
    case Profile::Kind::Ramp:
        return fmt::format("(time/{:.17g})", p.t0);
    case Profile::Kind::RampHold:
        return fmt::format("min(time/{:.17g},1.0)", p.t0);
    case Profile::Kind::Table: {
        // Constant outside the table, linear in between (scene.cpp's Profile).
        const auto& tb = p.table;
        std::string s = fmt::format("({:.17g})*(time<={:.17g})", tb.front()[1], tb.front()[0]);
        for (std::size_t k = 0; k + 1 < tb.size(); ++k) {
            const double slope = (tb[k + 1][1] - tb[k][1]) / (tb[k + 1][0] - tb[k][0]);
            s += fmt::format("+(time>{:.17g})*(time<{:.17g})*({:.17g}+(time-{:.17g})*{:.17g})",
                             tb[k][0], tb[k + 1][0], tb[k][1], tb[k][0], slope);
        }
        s += fmt::format("+({:.17g})*(time>={:.17g})", tb.back()[1], tb.back()[0]);
        return "(" + s + ")";
    }
    }
    return "1.0";
}

void refuse_unsupported(const Scene& scene) {
    const std::string& f = scene.file;
    if (scene.discretization.dimension != 3)
        throw SceneError(f, 0, "discretization.dimension",
                         "LAMMPS' peri/lps is three-dimensional: expected 3 (the periodic slab: "
                         "dimension = 3, periodic_z = true, layers_z = 2m + 1)");
    if (scene.material.partial_volume != PartialVolume::Lammps)
        throw SceneError(f, 0, "material.partial_volume",
                         "peri/lps uses its own linear horizon-edge rule: expected \"lammps\"");
    if (scene.material.influence != Influence::InverseLength)
        throw SceneError(f, 0, "material.influence",
                         "peri/lps' influence function is 1/|ξ|: expected \"inverse_length\"");
    if (scene.material.surface_correction != SurfaceCorrection::None)
        throw SceneError(f, 0, "material.surface_correction",
                         "peri/lps has no surface correction: expected \"none\"");
    if (scene.material.position_aware || scene.material.position_aware_deviatoric)
        throw SceneError(f, 0, "material.dilatation",
                         "peri/lps computes the LPS dilatation: expected \"lps\"");
    if (scene.absorbing.enabled)
        throw SceneError(f, 0, "absorbing.enabled",
                         "LAMMPS has no absorbing layers of this kind: expected false");
    for (std::size_t l = 0; l < scene.loads.size(); ++l)
        if (scene.loads[l].kind == Load::Kind::Velocity &&
            scene.loads[l].profile.kind != Profile::Kind::Step)
            throw SceneError(f, 0, fmt::format("load[{}].profile", l),
                             "a prescribed velocity becomes LAMMPS' velocity set + setforce 0, "
                             "which holds a constant velocity: expected \"step\"");
}

} // namespace

nlohmann::json write_lammps_input(const Scene& scene, const GeneratorOptions& opt,
                                  const std::filesystem::path& dir) {
    refuse_unsupported(scene);
    Model m = build_model(scene);
    const LoadSet loads = bind_loads(m, scene);
    const bool quasi_static = scene.solver.mode == Solver::Mode::QuasiStatic;
    if (quasi_static && loads.has_velocity)
        throw SceneError(scene.file, 0, "load",
                         "a prescribed velocity has no meaning in a quasi-static run");
    const Lattice& lat = m.lat;
    const double dx = lat.dx;
    const TypePartition types = partition_types(m);
    const long lmp_bonds = lammps_bond_count(m, types);
    if (lmp_bonds != long(m.bond_count()))
        throw std::logic_error(
            fmt::format("LAMMPS would form {} bonds, the model has {}", lmp_bonds, m.bond_count()));

    // The horizon LAMMPS compares r² with: just above the stencil's longest bond, so that the
    // bonds at exactly δ (3dx for m = 3) are in whatever the round-off of the positions; its
    // effect on the partial-volume factors is reported (β_LAMMPS − β, round-off size).
    double longest = 0;
    for (const auto& o : m.stencil.offsets)
        longest = std::max(longest, o.length);
    const double delta = scene.discretization.delta;
    const double delta_lmp = std::max(delta, longest) * (1 + 1e-12);
    double beta_difference = 0;
    for (const auto& o : m.stencil.offsets) {
        const double b = std::abs(o.length - delta_lmp) <= 0.5 * dx
                             ? (delta_lmp + 0.5 * dx - o.length) / dx
                             : 1.0;
        beta_difference = std::max(beta_difference, std::abs(b - o.beta));
    }

    // The fracture model: s00 per type pair = min of the two types' critical stretches, so that
    // peri/lps' per-particle s0 (the largest s00 over its partners, α = 0) is the particle's own.
    auto s00 = [&](int a, int b) {
        const double s = std::min(types.s0[std::size_t(a)], types.s0[std::size_t(b)]);
        return std::isfinite(s) ? s : kNoBreak;
    };
    if (m.fracture) {
        const std::size_t N = m.size();
        for (std::size_t i = 0; i < N; ++i) {
            if (!m.exists[i]) continue;
            double best = 0;
            for (std::size_t k = 0; k < m.stencil.offsets.size(); ++k) {
                std::size_t j;
                if (m.bond[k * N + i] && partner(lat, i, m.stencil.offsets[k], j))
                    best = std::max(best, s00(types.type[i], types.type[j]));
            }
            const double own = std::isfinite(m.s0[i]) ? m.s0[i] : kNoBreak;
            if (best != own)
                throw SceneError(scene.file, 0, "fracture",
                                 fmt::format("particle {} would take the critical stretch {} in "
                                             "peri/lps instead of its own {} (no partner as "
                                             "strong as itself)",
                                             i, best, own));
        }
    }

    // The time step: the scene's, or safety × the stable limit exactly as `perisif run`
    // computes it, so that both codes take the same steps.
    const StableStep limit = stable_time_step(m, loads);
    const double dt = scene.solver.dt ? *scene.solver.dt : scene.solver.safety * limit.dt_limit;
    const long steps = quasi_static ? 0
                       : scene.solver.steps > 0
                           ? scene.solver.steps
                           : long(std::ceil(scene.solver.end_time / dt - 1e-9));
    const long interval = opt.dump_interval > 0     ? opt.dump_interval
                          : scene.jintegral.enabled ? scene.jintegral.interval
                                                    : scene.output.history_interval;

    std::filesystem::create_directories(dir / "dumps");

    // --- the data file ----------------------------------------------------------------------
    {
        std::string d = fmt::format(
            "LAMMPS data file (atom_style peri) written by perisif_lammps_input from {}\n\n",
            opt.scene_label);
        std::size_t n = 0;
        for (std::size_t i = 0; i < m.size(); ++i)
            n += m.exists[i];
        d += fmt::format("{} atoms\n{} atom types\n\n", n, types.types);
        const double lo[3] = {lat.origin[0], lat.origin[1], lat.origin[2]};
        const int nn[3] = {lat.nx, lat.ny, lat.nz};
        const char* ax[3] = {"x", "y", "z"};
        for (int a = 0; a < 3; ++a)
            d +=
                fmt::format("{:.17g} {:.17g} {}lo {}hi\n", lo[a], lo[a] + nn[a] * dx, ax[a], ax[a]);
        d += "\nAtoms # peri\n\n";
        const double V = dx * dx * dx;
        for (std::size_t i = 0; i < m.size(); ++i) {
            if (!m.exists[i]) continue;
            const auto x = lat.position(i);
            d += fmt::format("{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", i + 1,
                             types.type[i] + 1, V, m.rho, x[0], x[1], x[2]);
        }
        io::write_file_atomic(dir / "particles.data", d);
    }

    // --- the input script -------------------------------------------------------------------
    const Elastic& el = m.elastic;
    std::string s;
    s += fmt::format(
        "# LAMMPS input written by perisif_lammps_input (perisif {}) from {}{}.\n"
        "# Do not edit: regenerate it from the scene (verification/lammps/README.md).\n"
        "# {} particles on a {}x{}x{} simple cubic lattice, dx = {:.6g} m, delta = {:.6g} m;\n"
        "# {} types so that the notches' cut bonds are the type pairs with a horizon below dx\n"
        "# ({} cut pairs); {} bonds, as perisif's model.\n",
        build_info::git_commit, opt.scene_label, opt.overrides.empty() ? "" : " with overrides",
        m.size(), lat.nx, lat.ny, lat.nz, dx, delta, types.types, types.cut_pairs, lmp_bonds);
    for (const auto& o : opt.overrides)
        s += fmt::format("#   --set {}={}\n", o.key, o.value);
    s += fmt::format("\nunits           si\ndimension       3\nboundary        s s {}\n"
                     "atom_style      peri\natom_modify     map array\n"
                     "read_data       particles.data\n"
                     "# peri/lps takes the lattice constant as the spacing of its partial-volume "
                     "rule.\nlattice         sc {:.17g}\n\n",
                     lat.periodic_z ? "p" : "s", dx);
    s += fmt::format("# K = E / (3 (1 - 2 nu)), G = E / (2 (1 + nu)); horizon {:.17g} m (delta "
                     "(1 + 1e-12): the bonds at exactly delta stay in\n# whatever the round-off "
                     "of the positions; partial volumes differ from perisif's by {:.2g}).\n",
                     delta_lmp, beta_difference);
    s += fmt::format(
        "pair_style      peri/lps\npair_coeff      * * {:.17g} {:.17g} {:.17g} {:.17g} 0.0\n", el.K,
        el.mu, delta_lmp, m.fracture ? s00(0, 0) : kNoBreak);
    for (int a = 0; a < types.types; ++a)
        for (int b = a; b < types.types; ++b) {
            const bool cut = !types.bonded[std::size_t(a) * types.types + b];
            const double s0 = m.fracture ? s00(a, b) : kNoBreak;
            if (!cut && s0 == (m.fracture ? s00(0, 0) : kNoBreak)) continue;
            s += fmt::format("pair_coeff      {} {} {:.17g} {:.17g} {:.17g} {:.17g} 0.0\n", a + 1,
                             b + 1, el.K, el.mu, cut ? 0.5 * dx : delta_lmp, s0);
        }
    // peri/lps also applies a short-range contact force to every neighbour-list pair closer
    // than min(0.9 |x0_i - x0_j|, 1.35 dx), with a stiffness ∝ 1/horizon⁴ of the pair's types:
    // across the notch (horizon dx/2) 1296 times the body's, and perisif has no contact. A
    // skin of 0.1 dx keeps the cut pairs (at least dx apart) out of the neighbour list (dx/2
    // + skin < dx), so the notch faces pass as in perisif; inside the body contact would need a
    // 10 % compression. (With the skin at dx, the 0.5 mm slab's notch faces close to 0.9 of
    // their spacing near the mouth at 13 µs and the contact blows the run up.)
    s += fmt::format("neighbor        {:.17g} bin\nneigh_modify    every 1 delay 0 check yes\n\n",
                     0.1 * dx);

    // Sets and loads. Body forces first, constraints after: the constraint zeroes its
    // component last, as perisif prescribes the velocity over any body force.
    struct QsForce {
        std::string fix, group;
        std::array<double, 3> b;
    };
    std::vector<QsForce> qs_forces;
    std::vector<std::string> constraint_ids;
    std::map<std::string, bool> grouped;
    std::string groups, force_fixes, constraint_fixes, velocities;
    for (std::size_t li = 0; li < loads.loads.size(); ++li) {
        const BoundLoad& bl = loads.loads[li];
        const Load& l = bl.load;
        const std::string g = "s_" + lmp_name(l.set);
        if (!grouped[g]) {
            groups += group_command(g, bl.particles);
            grouped[g] = true;
        }
        const char* comp[3] = {"x", "y", "z"};
        switch (l.kind) {
        case Load::Kind::Traction:
        case Load::Kind::Pressure: {
            // One addforce per distinct body-force density of the load's particles.
            std::map<std::array<double, 3>, std::vector<std::size_t>> by_force;
            for (std::size_t q = 0; q < bl.particles.size(); ++q)
                by_force[bl.unit_force[q]].push_back(bl.particles[q]);
            int part = 0;
            for (const auto& [uf, ids] : by_force) {
                const std::string gp = by_force.size() == 1 ? g : fmt::format("l{}_{}", li, part);
                if (by_force.size() > 1) groups += group_command(gp, ids);
                const std::string fid = fmt::format("load{}_{}", li, part++);
                const std::array<double, 3> b = {l.value * uf[0], l.value * uf[1], l.value * uf[2]};
                if (quasi_static) { // written per load step, scaled by its load factor
                    qs_forces.push_back({fid, gp, b});
                    continue;
                }
                const bool constant = l.profile.kind == Profile::Kind::Step;
                const std::string scale = profile_formula(l.profile);
                std::string args;
                for (int c = 0; c < 3; ++c) {
                    if (constant || b[std::size_t(c)] == 0.0) {
                        args += fmt::format(" {:.17g}", b[std::size_t(c)]);
                    } else {
                        force_fixes += fmt::format("variable        {}_{} equal \"{:.17g}*{}\"\n",
                                                   fid, comp[c], b[std::size_t(c)], scale);
                        args += fmt::format(" v_{}_{}", fid, comp[c]);
                    }
                }
                force_fixes += fmt::format("fix             {} {} addforce{}\n", fid, gp, args);
            }
            break;
        }
        case Load::Kind::Velocity: {
            std::array<std::string, 3> v{"NULL", "NULL", "NULL"}, f{"NULL", "NULL", "NULL"};
            v[std::size_t(l.component)] = fmt::format("{:.17g}", l.value);
            f[std::size_t(l.component)] = "0.0";
            velocities += fmt::format("velocity        {} set {} {} {} sum no units box\n", g, v[0],
                                      v[1], v[2]);
            constraint_fixes += fmt::format("fix             vel{} {} setforce {} {} {}\n", li, g,
                                            f[0], f[1], f[2]);
            constraint_ids.push_back(fmt::format("vel{}", li));
            break;
        }
        case Load::Kind::Symmetry: {
            std::array<std::string, 3> f{"NULL", "NULL", "NULL"};
            f[std::size_t(l.component)] = "0.0";
            constraint_fixes += fmt::format("fix             sym{} {} setforce {} {} {}\n", li, g,
                                            f[0], f[1], f[2]);
            constraint_ids.push_back(fmt::format("sym{}", li));
            break;
        }
        case Load::Kind::Fixed:
            constraint_fixes +=
                fmt::format("fix             fixed{} {} setforce 0.0 0.0 0.0\n", li, g);
            constraint_ids.push_back(fmt::format("fixed{}", li));
            break;
        }
    }
    s += "# The scene's particle sets (IDs = lattice index + 1).\n" + groups + "\n";
    s += "\n# Reference positions (x - u: perisif post snaps them to the lattice) and\n"
         "# displacements for the dumps.\n"
         "compute         u all displace/atom\n"
         "variable        x0 atom x-c_u[1]\nvariable        y0 atom y-c_u[2]\n"
         "variable        z0 atom z-c_u[3]\n";
    const bool damage = m.fracture;
    if (damage) s += "compute         dmg all damage/atom\n";
    const std::string columns = fmt::format(
        "id type v_x0 v_y0 v_z0 c_u[1] c_u[2] c_u[3] vx vy vz{}", damage ? " c_dmg" : "");
    s += "\n";
    if (!quasi_static) {
        s += velocities;
        s += force_fixes + constraint_fixes;
        s += "fix             integrate all nve\n";
        s += fmt::format("timestep        {:.17g}\n", dt);
        s += fmt::format("dump            states all custom {} dumps/dump.*.txt {}\n", interval,
                         columns);
        s += "dump_modify     states sort id format float %.17g time yes units yes\n";
        s += "thermo_style    custom step time ke\n";
        s += fmt::format("thermo          {}\n", std::max(1L, steps / 20));
        s += fmt::format("run             {}\n", steps);
    } else {
        // FIRE per load step, the residual as perisif's: max |f + b| <= tolerance x max |b|
        // (min_modify norm inf: the largest force component). The body forces are constants
        // of each load step (addforce with variables needs an energy variable to minimise),
        // defined again before the constraints, which must act after them.
        s += fmt::format("timestep        {:.17g}\n", dt);
        s += "min_style       fire\nmin_modify      norm inf\n";
        // A dump between runs needs its computes current: run 0 after each minimisation, with
        // c_u in the thermo output through a reduction, brings them to the load step's timestep.
        s += "compute         umax all reduce max c_u[4]\n";
        s += "thermo_style    custom step fnorm fmax c_umax\nthermo          1000\n";
        double bmax = 0;
        for (const auto& bl : loads.loads)
            for (const auto& uf : bl.unit_force)
                for (double c : uf)
                    bmax = std::max(bmax, std::abs(bl.load.value * c));
        for (long n = 1; n <= scene.solver.load_steps; ++n) {
            const double lambda = double(n) * scene.solver.load_increment;
            s += fmt::format("\n# load step {}: load factor {:.17g}\n", n, lambda);
            if (n > 1) {
                for (const auto& q : qs_forces)
                    s += fmt::format("unfix           {}\n", q.fix);
                for (const auto& c : constraint_ids)
                    s += fmt::format("unfix           {}\n", c);
            }
            for (const auto& q : qs_forces)
                s += fmt::format("fix             {} {} addforce {:.17g} {:.17g} {:.17g}\n", q.fix,
                                 q.group, lambda * q.b[0], lambda * q.b[1], lambda * q.b[2]);
            s += constraint_fixes;
            s += fmt::format(
                "minimize        0.0 {:.17g} {} {}\n", scene.solver.fire_tolerance * lambda * bmax,
                scene.solver.fire_max_iterations, 10 * scene.solver.fire_max_iterations);
            s += fmt::format("reset_timestep  {}\nrun             0 post no\n", n);
            s +=
                fmt::format("write_dump      all custom dumps/dump.qs.{:05d}.txt {} modify sort id "
                            "format float %.17g units yes\n",
                            n, columns);
        }
    }
    io::write_file_atomic(dir / "in.lammps", s);

    std::size_t particles = 0;
    for (std::size_t i = 0; i < m.size(); ++i)
        particles += m.exists[i];
    nlohmann::json j = {
        {"scene", scene.info.name},
        {"scene_file", opt.scene_label},
        {"scene_path", std::filesystem::absolute(scene.file).lexically_normal().string()},
        {"generator", {{"program", "perisif_lammps_input"}, {"commit", build_info::git_commit}}},
        {"mode", quasi_static ? "quasi_static" : "dynamic"},
        {"particles", particles},
        {"bonds", lmp_bonds},
        {"types", types.types},
        {"cut_type_pairs", types.cut_pairs},
        {"type_refinements", types.refinements},
        {"delta", delta},
        {"delta_lammps", delta_lmp},
        {"partial_volume_max_difference", beta_difference},
        {"dt", dt},
        {"dt_limit", limit.dt_limit},
        {"steps", steps},
        {"dump_interval", quasi_static ? 1 : interval},
        {"fracture", m.fracture}};
    nlohmann::json ov = nlohmann::json::array();
    for (const auto& o : opt.overrides)
        ov.push_back(o.key + "=" + o.value);
    j["overrides"] = ov;
    io::write_json_atomic(dir / "generated.json", j);
    return j;
}

} // namespace perisif::lammps
