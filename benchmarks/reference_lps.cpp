// perisif_reference_check: perisif's kinetic energy after N velocity-Verlet steps against a
// plain scalar LPS written from the formulas alone (docs/theory.md §1, §3, §4), with none of the
// solver's lattice machinery: particles are points read off the scene, the bond family is an
// explicit neighbour list found by a distance search (minimum image through a periodic z), and
// the force is LAMMPS pair_peri_lps's form
//   3D  t_ij + t_ji = (3K − 5G)(ω θ_i/m_i + ω θ_j/m_j) |ξ| + 15G (ω/m_i + ω/m_j) e
//   2D  t_ij + t_ji = (2κ' − 4μ)(ω θ_i/m_i + ω θ_j/m_j) |ξ| + 8μ (ω/m_i + ω/m_j) e
// (the second from t = (2κ'θ/m) ω x + (8μ/m) ω e^d, e^d = e − θx/2), times β V along the deformed
// bond, with LAMMPS' linear partial-volume rule β = 1 for |ξ| ≤ δ − dx/2, (δ + dx/2 − |ξ|)/dx
// above. Same velocity Verlet and the same prescribed (sustained) velocity as perisif.
//
//   perisif_reference_check [SCENE.toml] [--set key=value]... [--steps N] [--threads T]
//                           [--result result.json]
//
// SCENE defaults to verification/scenes/lammps_peri_example.toml; N to the scene's solver.steps.
// --result also checks the kinetic energy that a `perisif run` of the same scene wrote.
// Prints both numbers; exit 0 when they agree to 1e-9 relative, 1 when not, 2 for bad input.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <omp.h>

#include "integrate/integrate.hpp"
#include "loads/loads.hpp"
#include "lps/kernel.hpp"
#include "lps/model.hpp"
#include "scene/scene.hpp"

namespace {

constexpr double kTolerance = 1e-9;

using V3 = std::array<double, 3>;

/// The whole reference: state, neighbour list and the two loops, serial and unoptimised.
struct Reference {
    int D = 3;
    double dx = 0, delta = 0, V = 0, rho = 0;
    double c_theta = 0, c_e = 0, d_norm = 0; ///< see the header formulas; d_norm = 3 or 2
    bool periodic_z = false;
    double Lz = 0;
    std::vector<V3> x, u, v, f;
    std::vector<double> mvol, theta;
    // Neighbour list (compressed rows): the bonds of i are first[i] .. first[i+1].
    std::vector<std::size_t> first, partner;
    std::vector<V3> xi;
    std::vector<double> length, omega, beta;
    // Prescribed velocities.
    struct Driven {
        std::vector<std::size_t> particles;
        int component;
        double value;
    };
    std::vector<Driven> driven;

    std::size_t size() const { return x.size(); }

    void forces() {
        const std::size_t N = size();
        for (std::size_t i = 0; i < N; ++i) {
            double s = 0;
            for (std::size_t b = first[i]; b < first[i + 1]; ++b) {
                const std::size_t j = partner[b];
                V3 Y;
                for (int c = 0; c < 3; ++c)
                    Y[c] = xi[b][c] + u[j][c] - u[i][c];
                const double y = std::sqrt(Y[0] * Y[0] + Y[1] * Y[1] + Y[2] * Y[2]);
                s += omega[b] * length[b] * (y - length[b]) * beta[b] * V;
            }
            theta[i] = d_norm * s / mvol[i];
        }
        for (std::size_t i = 0; i < N; ++i) {
            V3 fi{0, 0, 0};
            for (std::size_t b = first[i]; b < first[i + 1]; ++b) {
                const std::size_t j = partner[b];
                V3 Y;
                for (int c = 0; c < 3; ++c)
                    Y[c] = xi[b][c] + u[j][c] - u[i][c];
                const double y = std::sqrt(Y[0] * Y[0] + Y[1] * Y[1] + Y[2] * Y[2]);
                const double e = y - length[b];
                const double w = omega[b];
                const double rk =
                    c_theta * (w * theta[i] / mvol[i] + w * theta[j] / mvol[j]) * length[b] +
                    c_e * (w / mvol[i] + w / mvol[j]) * e;
                for (int c = 0; c < 3; ++c)
                    fi[c] += rk * beta[b] * V * Y[c] / y;
            }
            f[i] = fi;
        }
    }

    void prescribe() {
        for (const auto& d : driven)
            for (std::size_t p : d.particles)
                v[p][d.component] = d.value;
    }

    /// Velocity Verlet: kick, prescribe, drift, forces, kick, prescribe (docs/theory.md §4).
    void step(double dt) {
        const double h = 0.5 * dt;
        for (std::size_t i = 0; i < size(); ++i)
            for (int c = 0; c < D; ++c)
                v[i][c] += h * f[i][c] / rho;
        prescribe();
        for (std::size_t i = 0; i < size(); ++i)
            for (int c = 0; c < D; ++c)
                u[i][c] += dt * v[i][c];
        forces();
        for (std::size_t i = 0; i < size(); ++i)
            for (int c = 0; c < D; ++c)
                v[i][c] += h * f[i][c] / rho;
        prescribe();
    }

    double kinetic_energy() const {
        double s = 0;
        for (const auto& vi : v)
            for (int c = 0; c < D; ++c)
                s += vi[c] * vi[c];
        return 0.5 * rho * s * V;
    }
};

[[noreturn]] void refuse(const std::string& what) {
    std::fprintf(stderr, "perisif_reference_check: the reference does not model %s\n",
                 what.c_str());
    std::exit(2);
}

Reference make_reference(const perisif::Scene& sc) {
    using namespace perisif;
    const auto& d = sc.discretization;
    const auto& mat = sc.material;
    if (!sc.geometry.notches.empty()) refuse("notches");
    if (sc.fracture.enabled) refuse("fracture");
    if (mat.surface_correction != SurfaceCorrection::None) refuse("surface corrections");
    if (mat.partial_volume == PartialVolume::Exact || mat.partial_volume == PartialVolume::Isotropic)
        refuse("exact or isotropic partial volumes (set partial_volume = \"lammps\")");
    if (mat.position_aware || mat.position_aware_deviatoric)
        refuse("the position-aware dilatation or deviatoric part");
    if (mat.linear_kinematics) refuse("linear kinematics (the reference is peri/lps' nonlinear stretch)");
    if (!sc.solver.dt) refuse("a computed time step (give solver.dt)");
    Reference r;
    r.D = d.dimension;
    r.dx = d.dx;
    r.delta = d.delta;
    r.V = std::pow(d.dx, r.D);
    r.rho = mat.rho;
    // Elastic constants from E and ν (not from the solver's elastic_constants()).
    const double K = mat.E / (3 * (1 - 2 * mat.nu)), G = mat.E / (2 * (1 + mat.nu));
    if (r.D == 3) {
        r.c_theta = 3 * K - 5 * G;
        r.c_e = 15 * G;
        r.d_norm = 3;
    } else {
        const double kappa =
            d.plane == Discretization::Plane::Strain ? K + G / 3 : mat.E / (2 * (1 - mat.nu));
        r.c_theta = 2 * kappa - 4 * G;
        r.c_e = 8 * G;
        r.d_norm = 2;
    }
    // Particles: one per cell of spacing dx, at the cell centres of the body's box (the scene
    // format's rule, docs/scene-format.md).
    const int nx = int(std::lround(sc.geometry.size[0] / d.dx)),
              ny = int(std::lround(sc.geometry.size[1] / d.dx));
    const int nz = r.D == 3 ? d.layers_z : 1;
    r.periodic_z = r.D == 3 && d.periodic_z;
    r.Lz = nz * d.dx;
    if (r.periodic_z && r.Lz <= 2 * d.delta * (1 + 1e-9)) refuse("a periodic thickness below 2δ");
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i)
                r.x.push_back({sc.geometry.origin[0] + (i + 0.5) * d.dx,
                               sc.geometry.origin[1] + (j + 0.5) * d.dx,
                               r.D == 3 ? sc.geometry.origin[2] + (k + 0.5) * d.dx : 0.0});
    const std::size_t N = r.x.size();

    // Neighbour search: square bins of side ≥ the cutoff in x and y, every z (the slabs are thin).
    const double cutoff = d.delta * (1 + 1e-9); // |ξ| ≤ δ, with round-off room for δ = m·dx
    const double x0 = sc.geometry.origin[0], y0 = sc.geometry.origin[1];
    const int bx = std::max(1, int(nx * d.dx / cutoff)), by = std::max(1, int(ny * d.dx / cutoff));
    const double wx = nx * d.dx / bx, wy = ny * d.dx / by; // ≥ cutoff
    std::vector<std::vector<std::size_t>> bins(std::size_t(bx) * by);
    auto bin_of = [&](const V3& p, int& ix, int& iy) {
        ix = std::clamp(int((p[0] - x0) / wx), 0, bx - 1);
        iy = std::clamp(int((p[1] - y0) / wy), 0, by - 1);
    };
    for (std::size_t p = 0; p < N; ++p) {
        int ix, iy;
        bin_of(r.x[p], ix, iy);
        bins[std::size_t(iy) * bx + ix].push_back(p);
    }
    r.first.assign(N + 1, 0);
    for (std::size_t p = 0; p < N; ++p) {
        int ix, iy;
        bin_of(r.x[p], ix, iy);
        for (int jy = std::max(0, iy - 1); jy <= std::min(by - 1, iy + 1); ++jy)
            for (int jx = std::max(0, ix - 1); jx <= std::min(bx - 1, ix + 1); ++jx)
                for (std::size_t q : bins[std::size_t(jy) * bx + jx]) {
                    if (q == p) continue;
                    V3 e{r.x[q][0] - r.x[p][0], r.x[q][1] - r.x[p][1], r.x[q][2] - r.x[p][2]};
                    if (r.periodic_z) e[2] -= r.Lz * std::round(e[2] / r.Lz);
                    const double len = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
                    if (len > cutoff) continue;
                    r.partner.push_back(q);
                    r.xi.push_back(e);
                    r.length.push_back(len);
                    r.omega.push_back(mat.influence == Influence::InverseLength ? 1.0 / len : 1.0);
                    double beta = 1.0;
                    if (mat.partial_volume == PartialVolume::Lammps && len > d.delta - 0.5 * d.dx)
                        beta = (d.delta + 0.5 * d.dx - len) / d.dx;
                    r.beta.push_back(beta);
                }
        r.first[p + 1] = r.partner.size();
    }
    r.mvol.assign(N, 0.0);
    for (std::size_t p = 0; p < N; ++p)
        for (std::size_t b = r.first[p]; b < r.first[p + 1]; ++b)
            r.mvol[p] += r.omega[b] * r.length[b] * r.length[b] * r.beta[b] * r.V;
    r.theta.assign(N, 0.0);
    r.u.assign(N, {0, 0, 0});
    r.v.assign(N, {0, 0, 0});
    r.f.assign(N, {0, 0, 0});

    // Loads: only prescribed velocities (step profile) on box sets.
    for (const Load& l : sc.loads) {
        if (l.kind != Load::Kind::Velocity) refuse("loads other than prescribed velocities");
        if (l.profile.kind != Profile::Kind::Step) refuse("velocity profiles other than a step");
        const ParticleSet* s = sc.find_set(l.set);
        if (!s || s->kind != ParticleSet::Kind::Box) refuse("sets other than boxes");
        Reference::Driven dv{{}, l.component, l.value};
        const double tol = 1e-9 * d.dx;
        for (std::size_t p = 0; p < N; ++p) {
            bool in = true;
            for (int a = 0; a < r.D; ++a)
                in = in && r.x[p][a] >= s->min[a] - tol && r.x[p][a] <= s->max[a] + tol;
            if (in) dv.particles.push_back(p);
        }
        r.driven.push_back(std::move(dv));
    }
    return r;
}

double rel_diff(double a, double b) {
    return std::abs(a - b) / std::max(std::abs(a), std::abs(b));
}

} // namespace

int main(int argc, char** argv) {
    using namespace perisif;
    std::string scene_file =
        std::string(PERISIF_SOURCE_DIR) + "/verification/scenes/lammps_peri_example.toml";
    std::string result_file;
    std::vector<Override> overrides;
    long steps = -1;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--steps" && i + 1 < argc)
            steps = std::atol(argv[++i]);
        else if (a == "--threads" && i + 1 < argc)
            omp_set_num_threads(std::atoi(argv[++i]));
        else if (a == "--result" && i + 1 < argc)
            result_file = argv[++i];
        else if (a == "--set" && i + 1 < argc) {
            const std::string kv = argv[++i];
            const auto eq = kv.find('=');
            if (eq == std::string::npos || eq == 0) {
                std::fprintf(stderr, "--set %s: expected section.key=value\n", kv.c_str());
                return 2;
            }
            overrides.push_back({kv.substr(0, eq), kv.substr(eq + 1)});
        }
        else if (!a.empty() && a[0] != '-')
            scene_file = a;
        else {
            std::fprintf(
                stderr,
                "usage: %s [SCENE.toml] [--set key=value]... [--steps N] [--threads T] "
                "[--result result.json]\n",
                argv[0]);
            return 2;
        }
    }
    Scene scene;
    try {
        scene = load_scene(scene_file, overrides);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 2;
    }
    if (steps < 0) steps = scene.solver.steps;
    if (steps <= 0) {
        std::fprintf(stderr, "give --steps (the scene has no solver.steps)\n");
        return 2;
    }
    const double dt = scene.solver.dt ? *scene.solver.dt : 0.0;
    using Clock = std::chrono::steady_clock;

    // perisif: the library path of `perisif run` (build_model, bind_loads, Verlet).
    auto t0 = Clock::now();
    Model m = build_model(scene);
    const LoadSet loads = bind_loads(m, scene);
    Verlet verlet(m, loads, dt);
    verlet.initialize();
    for (long s = 0; s < steps; ++s)
        if (!verlet.step()) {
            std::fprintf(stderr, "perisif: non-finite state at step %ld\n", s + 1);
            return 1;
        }
    const double ke_perisif = lps::total_kinetic_energy(m);
    const double t_perisif = std::chrono::duration<double>(Clock::now() - t0).count();

    // The reference.
    t0 = Clock::now();
    Reference ref = make_reference(scene);
    ref.prescribe();
    ref.forces();
    for (long s = 0; s < steps; ++s)
        ref.step(dt);
    const double ke_ref = ref.kinetic_energy();
    const double t_ref = std::chrono::duration<double>(Clock::now() - t0).count();

    // Displacements, for the record (the check is the kinetic energy).
    double du = 0, umax = 0;
    for (std::size_t i = 0; i < m.size(); ++i)
        for (int c = 0; c < m.dim(); ++c) {
            du = std::max(du, std::abs(m.u[c][i] - ref.u[i][c]));
            umax = std::max(umax, std::abs(ref.u[i][c]));
        }

    const std::size_t bonds_perisif = m.bond_count(), bonds_ref = ref.partner.size();
    const double rel = rel_diff(ke_perisif, ke_ref);
    bool ok = bonds_perisif == bonds_ref && m.size() == ref.size() && rel <= kTolerance;
    std::printf("scene            %s (%s)\n", scene.info.name.c_str(), scene_file.c_str());
    std::printf("particles        perisif %zu, reference %zu\n", m.size(), ref.size());
    std::printf("bonds            perisif %zu, reference %zu (each pair twice)\n", bonds_perisif,
                bonds_ref);
    std::printf("steps            %ld of dt = %.6g s\n", steps, dt);
    std::printf("kinetic energy   perisif   %.17g J\n", ke_perisif);
    std::printf("kinetic energy   reference %.17g J\n", ke_ref);
    std::printf("relative diff    %.3e (tolerance %.0e)\n", rel, kTolerance);
    std::printf("max |u| diff     %.3e m of max |u| %.3e m\n", du, umax);
    std::printf(
        "time             perisif %.3f s (%d threads, incl. set-up), reference %.3f s (serial)\n",
        t_perisif, omp_get_max_threads(), t_ref);
    if (!result_file.empty()) {
        std::ifstream in(result_file);
        if (!in) {
            std::fprintf(stderr, "cannot read %s\n", result_file.c_str());
            return 2;
        }
        const nlohmann::json r = nlohmann::json::parse(in);
        const double ke_run = r.at("energy").at("kinetic").get<double>();
        const long run_steps = r.at("steps").get<long>();
        const double rel_run = rel_diff(ke_run, ke_ref);
        std::printf("kinetic energy   perisif run (%s, %ld steps) %.17g J, relative diff %.3e\n",
                    result_file.c_str(), run_steps, ke_run, rel_run);
        ok = ok && run_steps == steps && rel_run <= kTolerance;
    }
    std::printf("%s\n", ok ? "REFERENCE CHECK PASSED" : "REFERENCE CHECK FAILED");
    return ok ? 0 : 1;
}
