#include "simulation/run_output.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "fracture/fracture.hpp"
#include "io/h5_file.hpp"
#include "lps/kernel.hpp"

namespace perisif {

namespace {
std::array<double, 6> at(const std::array<Field, 6>& s, std::size_t i) {
    return {s[0][i], s[1][i], s[2][i], s[3][i], s[4][i], s[5][i]};
}
} // namespace

io::FieldFrame make_frame(const Model& m, const Scene& scene, const std::array<double, 2>& tip) {
    io::FieldFrame fr;
    fr.time = m.time;
    // A slab of a decomposed model: its own rows only (the halo rows are its neighbours').
    std::vector<std::size_t> ids;
    const std::size_t nx = std::size_t(m.lat.nx), ny = std::size_t(m.lat.ny);
    for (std::size_t i = 0; i < m.size(); ++i) {
        const int iy = int((i / nx) % ny);
        if (m.exists[i] && (m.whole() || (iy >= m.own_y0 && iy < m.own_y1))) ids.push_back(i);
    }
    for (std::size_t i : ids)
        fr.points.push_back(m.lat.position(i));
    auto want = [&](const char* f) {
        return std::find(scene.output.fields.begin(), scene.output.fields.end(), f) !=
               scene.output.fields.end();
    };
    auto vec = [&](const VecField& v) {
        std::vector<std::array<double, 3>> out;
        for (std::size_t i : ids)
            out.push_back({v[0][i], v[1][i], v[2][i]});
        return out;
    };
    if (want("displacement")) fr.vectors.push_back({"displacement", vec(m.u)});
    if (want("velocity")) fr.vectors.push_back({"velocity", vec(m.v)});
    if (want("damage")) {
        Field phi;
        fracture::damage(m, phi);
        io::FieldFrame::Scalar s{"damage", {}};
        for (std::size_t i : ids)
            s.v.push_back(phi[i]);
        fr.scalars.push_back(std::move(s));
    }
    if (want("bond_ratio")) {
        io::FieldFrame::Scalar s{"bond_ratio", {}};
        const std::vector<int> intact = fracture::intact_bonds(m);
        for (std::size_t i : ids)
            s.v.push_back(double(intact[i]) / double(m.stencil.offsets.size()));
        fr.scalars.push_back(std::move(s));
    }
    if (want("stress") || want("von_mises") || want("pressure") || want("hoop_stress")) {
        std::array<Field, 6> sig;
        lps::partial_stress(m, sig);
        if (want("stress")) {
            io::FieldFrame::Tensor t{"stress", {}};
            for (std::size_t i : ids)
                t.v.push_back(at(sig, i));
            fr.tensors.push_back(std::move(t));
        }
        io::FieldFrame::Scalar vm{"von_mises", {}}, p{"pressure", {}}, hoop{"hoop_stress", {}};
        for (std::size_t i : ids) {
            const auto s = at(sig, i);
            const double pr = -(s[0] + s[1] + s[2]) / 3;
            const double j2 =
                (std::pow(s[0] - s[1], 2) + std::pow(s[1] - s[2], 2) + std::pow(s[2] - s[0], 2)) /
                    6 +
                s[3] * s[3] + s[4] * s[4] + s[5] * s[5];
            vm.v.push_back(std::sqrt(3 * j2));
            p.v.push_back(pr);
            // σ_θθ about the tip: e_θ = (−sin θ, cos θ).
            const auto x = m.lat.position(i);
            const double th = std::atan2(x[1] - tip[1], x[0] - tip[0]);
            const double c = std::cos(th), sn = std::sin(th);
            hoop.v.push_back(s[0] * sn * sn + s[1] * c * c - 2 * s[3] * sn * c);
        }
        if (want("von_mises")) fr.scalars.push_back(std::move(vm));
        if (want("pressure")) fr.scalars.push_back(std::move(p));
        if (want("hoop_stress")) fr.scalars.push_back(std::move(hoop));
    }
    return fr;
}

void FieldWriter::write(const Model& m, const Scene& scene, const std::array<double, 2>& tip) {
    const std::string name = fmt::format("fields/frame_{:05d}.vtu", entries.size());
    std::filesystem::create_directories(dir.file("fields"));
    io::write_vtu(dir.file(name), make_frame(m, scene, tip));
    entries.push_back({m.time, name});
    io::write_pvd(dir.file("fields.pvd"), entries);
}

HistoryRecorder::HistoryRecorder(const Scene& scene) {
    // 2D quantities are per unit thickness.
    const std::string J = scene.discretization.dimension == 2 ? "J/m" : "J";
    h.add_column("step", "1");
    h.add_column("time", "s");
    h.add_column("load_factor", "1");
    h.add_column("energy/kinetic", J);
    h.add_column("energy/strain", J);
    h.add_column("energy/external_work", J);
    h.add_column("energy/dissipated", J);
    h.add_column("energy/absorbed", J);
    h.add_column("bonds_broken", "1");
    h.add_column("fire/iterations", "1");
    h.add_column("fire/residual", "1");
    h.add_column("fire/converged", "1");
    if (scene.jintegral.enabled) {
        n_contours = scene.jintegral.contours.size();
        h.add_column("tip/x", "m");
        h.add_column("tip/y", "m");
        h.add_column("tip/found", "1");
        h.add_column("tip/angle", "rad");
        h.add_column("tip/speed", "m/s");
        h.add_column("tip/length", "m");
        h.add_column("tip/branched", "1");
        for (std::size_t c = 0; c < n_contours; ++c) {
            const std::string p = fmt::format("J/contour{}/", c);
            for (const char* k : {"J1", "J2", "G"})
                h.add_column(p + k, "J/m^2");
            h.add_column(p + "K_I", "Pa m^0.5");
            h.add_column(p + "K_II", "Pa m^0.5");
            h.add_column(p + "area_term", "J/m^2");
            h.add_column(p + "valid", "1");
        }
    }
}

void HistoryRecorder::record_state(const Model& m, double load_factor, const Energies& en) {
    h.set("step", double(m.step));
    h.set("time", m.time);
    h.set("load_factor", load_factor);
    h.set("energy/kinetic", en.kinetic);
    h.set("energy/strain", en.strain);
    h.set("energy/external_work", en.external_work);
    h.set("energy/dissipated", en.dissipated());
    h.set("energy/absorbed", en.absorbed);
    h.set("bonds_broken", double(m.bonds_broken));
}

void HistoryRecorder::record_j(const jint::Evaluation& e) {
    h.set("tip/x", e.tip.position[0]);
    h.set("tip/y", e.tip.position[1]);
    h.set("tip/found", e.tip.found);
    h.set("tip/angle", e.tip.angle);
    h.set("tip/speed", e.tip.speed);
    h.set("tip/length", e.tip.length);
    h.set("tip/branched", e.tip.branched);
    for (std::size_t c = 0; c < e.contours.size() && c < n_contours; ++c) {
        const auto& r = e.contours[c];
        const std::string p = fmt::format("J/contour{}/", c);
        h.set(p + "J1", r.J1);
        h.set(p + "J2", r.J2);
        h.set(p + "G", r.G);
        h.set(p + "K_I", r.K_I);
        h.set(p + "K_II", r.K_II);
        h.set(p + "area_term", r.area_term);
        h.set(p + "valid", r.valid);
    }
}

nlohmann::json model_json(const Model& m, const Scene& scene) {
    const double bonds = double(m.bond_count());
    return {{"dimension", m.dim()},
            {"nx", m.lat.nx},
            {"ny", m.lat.ny},
            {"nz", m.lat.nz},
            {"dx", m.lat.dx},
            {"delta", scene.discretization.delta},
            {"m", scene.discretization.m},
            {"particles", m.size()},
            {"offsets", m.stencil.offsets.size()},
            {"bonds_initial", bonds + double(m.bonds_broken)},
            {"bonds", bonds},
            {"body_size", {m.lat.nx * m.lat.dx, m.lat.ny * m.lat.dx}}};
}

nlohmann::json j_summary(const std::vector<jint::Evaluation>& hist, const Scene& scene) {
    nlohmann::json out = nlohmann::json::object();
    if (hist.empty()) return out;
    const auto& last = hist.back();
    out["tip"] = {{"x", last.tip.position[0]},    {"y", last.tip.position[1]},
                  {"found", last.tip.found},      {"angle_deg", last.tip.angle * 180 / M_PI},
                  {"speed", last.tip.speed},      {"length", last.tip.length},
                  {"branched", last.tip.branched}};
    nlohmann::json contours = nlohmann::json::array();
    for (std::size_t c = 0; c < last.contours.size(); ++c)
        contours.push_back({{"side", scene.jintegral.contours[c]},
                            {"K_I", last.contours[c].K_I},
                            {"K_II", last.contours[c].K_II},
                            {"J1", last.contours[c].J1},
                            {"valid", last.contours[c].valid}});
    out["last"] = contours;
    return out;
}

void write_final_state(const Model& m, const std::filesystem::path& path) {
    std::vector<double> x, y, z, ux, uy, uz, dmg;
    Field phi;
    fracture::damage(m, phi);
    for (std::size_t i = 0; i < m.size(); ++i) {
        if (!m.exists[i]) continue;
        const auto p = m.lat.position(i);
        x.push_back(p[0]), y.push_back(p[1]), z.push_back(p[2]);
        ux.push_back(m.u[0][i]), uy.push_back(m.u[1][i]), uz.push_back(m.u[2][i]);
        dmg.push_back(phi[i]);
    }
    io::H5Writer w(path);
    w.write_dataset("x", x);
    w.write_dataset("y", y);
    w.write_dataset("z", z);
    w.write_dataset("ux", ux);
    w.write_dataset("uy", uy);
    w.write_dataset("uz", uz);
    w.write_dataset("damage", dmg);
    w.write_attribute("/", "time", m.time);
    w.write_attribute("/", "dx", m.lat.dx);
    w.commit();
}

} // namespace perisif
