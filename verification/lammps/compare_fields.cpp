// perisif_compare_fields: the particle-by-particle difference of two run directories of the
// same scene (e.g. `perisif post --lammps` of a LAMMPS run against `perisif run`), at the field
// frame nearest a given time that both hold.
//   perisif_compare_fields RUN_A RUN_B --time T [--probe x,y,z]... [--json FILE]
// Reports max_i |u_A − u_B| / max_i |u_B| (and the same for v), the particle where the
// displacement difference is largest, and u at each probe (the particle nearest the point).
// The frames may hold their particles in different orders (a frame written as per-rank pieces,
// .pvtu), not different particles.
// Exit status 0, 2 for bad input (missing run directory, no common frame, other particles).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>
#include <fstream>
#include <limits>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "io/json_result.hpp"
#include "io/particle_frames.hpp"
#include "io/vtk_fields.hpp"

namespace fs = std::filesystem;
using perisif::io::DataFileError;

namespace {

struct Frame {
    perisif::io::FieldFrame f;
    const perisif::io::FieldFrame::Vector* u = nullptr;
    const perisif::io::FieldFrame::Vector* v = nullptr;
};

/// The .pvd entry of `run` nearest `time` (NaN: the last entry).
std::pair<fs::path, double> nearest_frame(const fs::path& run, double time) {
    const fs::path pvd = run / "fields.pvd";
    std::ifstream in(pvd);
    if (!in) throw DataFileError(pvd.string(), 0, "cannot open (expected a run directory)");
    std::string s, best_file;
    double best_t = std::numeric_limits<double>::quiet_NaN(), best_d = INFINITY;
    while (std::getline(in, s)) {
        const auto a = s.find("timestep=\""), b = s.find("file=\"");
        if (a == std::string::npos || b == std::string::npos) continue;
        const double t = std::stod(s.substr(a + 10));
        const std::string file = s.substr(b + 6, s.find('"', b + 6) - (b + 6));
        if (std::isnan(time) || std::abs(t - time) < best_d)
            best_d = std::abs(t - time), best_t = t, best_file = file;
    }
    if (best_file.empty()) throw DataFileError(pvd.string(), 0, "no field frame listed");
    return {run / best_file, best_t};
}

const perisif::io::FieldFrame::Vector* vec(const perisif::io::FieldFrame& f, const char* name) {
    for (const auto& v : f.vectors)
        if (v.name == name) return &v;
    return nullptr;
}

double norm(const std::array<double, 3>& a) {
    return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

/// Puts A's particles in B's order when both hold the same particles in another order (a run on
/// several ranks writes its frames as per-rank pieces); false when the particles differ.
bool reorder_like(perisif::io::FieldFrame& A, const perisif::io::FieldFrame& B) {
    const std::size_t n = A.points.size();
    if (B.points.size() != n) return false;
    auto order = [n](const perisif::io::FieldFrame& f) {
        std::vector<std::size_t> o(n);
        for (std::size_t i = 0; i < n; ++i)
            o[i] = i;
        std::sort(o.begin(), o.end(), [&](std::size_t a, std::size_t b) {
            const auto &p = f.points[a], &q = f.points[b];
            return std::tie(p[2], p[1], p[0]) < std::tie(q[2], q[1], q[0]);
        });
        return o;
    };
    const auto oa = order(A), ob = order(B);
    std::vector<std::size_t> from(n); // B's particle i is A's particle from[i]
    for (std::size_t k = 0; k < n; ++k) {
        if (A.points[oa[k]] != B.points[ob[k]]) return false;
        from[ob[k]] = oa[k];
    }
    auto permute = [&](auto& v) {
        auto w = v;
        for (std::size_t i = 0; i < n; ++i)
            w[i] = v[from[i]];
        v = std::move(w);
    };
    permute(A.points);
    for (auto& a : A.scalars)
        permute(a.v);
    for (auto& a : A.vectors)
        permute(a.v);
    for (auto& a : A.tensors)
        permute(a.v);
    return true;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"Particle-by-particle difference of two run directories of the same scene"};
    std::string a, b, json;
    double time = 0;
    std::vector<std::string> probes;
    app.add_option("run_a", a, "Run directory A (e.g. perisif post of a LAMMPS run)")->required();
    app.add_option("run_b", b, "Run directory B (the reference of the relative difference)")
        ->required();
    auto* time_opt = app.add_option("--time", time,
                                    "Compare the frames nearest this time, s "
                                    "(default: the last frame of each)");
    app.add_option("--probe", probes, "A point x,y,z (m): report u of the nearest particle");
    app.add_option("--json", json, "Write the numbers to this file");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }
    try {
        if (!*time_opt) time = std::numeric_limits<double>::quiet_NaN();
        const auto [fa, ta] = nearest_frame(a, time);
        const auto [fb, tb] = nearest_frame(b, time);
        if (std::abs(ta - tb) > 1e-9 * std::max(std::abs(ta), 1e-30) && !(ta == tb))
            throw DataFileError(b, 0,
                                fmt::format("no common frame near t = {:.6g} s: A's nearest is at "
                                            "{:.9g} s, B's at {:.9g} s",
                                            time, ta, tb));
        Frame A{perisif::io::read_vtu(fa)}, B{perisif::io::read_vtu(fb)};
        if (A.f.points != B.f.points && !reorder_like(A.f, B.f))
            throw DataFileError(fb.string(), 0,
                                "the frames hold other particles: expected two runs of the same "
                                "scene");
        for (Frame* F : {&A, &B}) {
            F->u = vec(F->f, "displacement");
            F->v = vec(F->f, "velocity");
        }
        if (!A.u || !B.u) throw DataFileError(fa.string(), 0, "no displacement in both frames");
        const std::size_t n = A.f.points.size();
        double umax = 0, du = 0, vmax = 0, dv = 0, uz_a = 0, uz_b = 0;
        std::size_t at = 0;
        for (std::size_t i = 0; i < n; ++i) {
            umax = std::max(umax, norm(B.u->v[i]));
            // Out of plane: zero in a plane-strain slab (uniform through its thickness).
            uz_a = std::max(uz_a, std::abs(A.u->v[i][2]));
            uz_b = std::max(uz_b, std::abs(B.u->v[i][2]));
            const std::array<double, 3> d{A.u->v[i][0] - B.u->v[i][0], A.u->v[i][1] - B.u->v[i][1],
                                          A.u->v[i][2] - B.u->v[i][2]};
            if (norm(d) > du) du = norm(d), at = i;
            if (A.v && B.v) {
                vmax = std::max(vmax, norm(B.v->v[i]));
                const std::array<double, 3> e{A.v->v[i][0] - B.v->v[i][0],
                                              A.v->v[i][1] - B.v->v[i][1],
                                              A.v->v[i][2] - B.v->v[i][2]};
                dv = std::max(dv, norm(e));
            }
        }
        nlohmann::json j = {{"run_a", a},
                            {"run_b", b},
                            {"time", ta},
                            {"particles", n},
                            {"u_max", umax},
                            {"u_max_abs_difference", du},
                            {"u_max_rel_difference", umax > 0 ? du / umax : 0.0},
                            {"u_difference_at", A.f.points[at]},
                            {"uz_max_a", uz_a},
                            {"uz_max_b", uz_b},
                            {"v_max", vmax},
                            {"v_max_abs_difference", dv},
                            {"v_max_rel_difference", vmax > 0 ? dv / vmax : 0.0}};
        fmt::print("t = {:.6g} s, {} particles: max |u_A - u_B| / max |u_B| = {:.3e} (max |u_B| = "
                   "{:.4g} m; largest at ({:.4g}, {:.4g}, {:.4g}) m), velocities {:.3e}\n",
                   ta, n, umax > 0 ? du / umax : 0.0, umax, A.f.points[at][0], A.f.points[at][1],
                   A.f.points[at][2], vmax > 0 ? dv / vmax : 0.0);
        fmt::print("  max |u_z|: A {:.3e} m, B {:.3e} m\n", uz_a, uz_b);
        nlohmann::json pj = nlohmann::json::array();
        for (const auto& p : probes) {
            std::array<double, 3> x{};
            if (std::sscanf(p.c_str(), "%lf,%lf,%lf", &x[0], &x[1], &x[2]) != 3)
                throw DataFileError("--probe", 0, fmt::format("'{}': expected x,y,z in m", p));
            std::size_t best = 0;
            double bd = INFINITY;
            for (std::size_t i = 0; i < n; ++i) {
                const double d = std::hypot(A.f.points[i][0] - x[0], A.f.points[i][1] - x[1],
                                            A.f.points[i][2] - x[2]);
                if (d < bd) bd = d, best = i;
            }
            const auto& ua = A.u->v[best];
            const auto& ub = B.u->v[best];
            const std::array<double, 3> d{ua[0] - ub[0], ua[1] - ub[1], ua[2] - ub[2]};
            fmt::print(
                "  probe ({:.4g}, {:.4g}, {:.4g}) m: u_A = ({:.10e}, {:.10e}) u_B = ({:.10e}, "
                "{:.10e}) m, |u_A - u_B| / |u_B| = {:.3e}\n",
                A.f.points[best][0], A.f.points[best][1], A.f.points[best][2], ua[0], ua[1], ub[0],
                ub[1], norm(ub) > 0 ? norm(d) / norm(ub) : 0.0);
            pj.push_back({{"point", A.f.points[best]},
                          {"u_a", ua},
                          {"u_b", ub},
                          {"rel_difference", norm(ub) > 0 ? norm(d) / norm(ub) : 0.0}});
        }
        j["probes"] = pj;
        if (!json.empty()) perisif::io::write_json_atomic(json, j);
    } catch (const std::exception& e) {
        fmt::print(stderr, "perisif_compare_fields: error: {}\n", e.what());
        return 2;
    }
    return 0;
}
