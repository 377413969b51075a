#include "loads/loads.hpp"

#include <cmath>
#include <set>

#include <fmt/format.h>

namespace perisif {

std::vector<std::size_t> select_set(const Model& m, const Scene& scene, const ParticleSet& set) {
    std::vector<std::size_t> out;
    const double tol = 1e-9 * m.lat.dx;
    const Notch* n =
        set.kind == ParticleSet::Kind::NotchFace ? scene.find_notch(set.notch) : nullptr;
    for (std::size_t i = 0; i < m.size(); ++i) {
        if (!m.exists[i]) continue;
        const auto x = m.lat.position(i);
        bool in = false;
        switch (set.kind) {
        case ParticleSet::Kind::Box:
            in = true;
            for (int a = 0; a < m.dim(); ++a)
                in = in && x[a] >= set.min[a] - tol && x[a] <= set.max[a] + tol;
            break;
        case ParticleSet::Kind::Face: {
            // The layer index from the face: 0 for the particles at (½)dx from it.
            const int a = set.face_axis;
            const int n = a == 0 ? m.lat.nx : a == 1 ? m.lat.ny : m.lat.nz;
            const long q = std::lround((x[a] - m.lat.origin[a]) / m.lat.dx - 0.5);
            const long from_face = set.face_sign < 0 ? q : n - 1 - q;
            in = from_face < set.layers;
            for (int b = 0; b < m.dim(); ++b)
                in = in && x[b] >= set.min[b] - tol && x[b] <= set.max[b] + tol;
            break;
        }
        case ParticleSet::Kind::HalfPlane: {
            double s = 0;
            for (int a = 0; a < m.dim(); ++a)
                s += (x[a] - set.point[a]) * set.normal[a];
            in = s >= -tol;
            break;
        }
        case ParticleSet::Kind::NotchFace: {
            // The layer of particles next to the face: signed distance in (0, dx] on the upper
            // side (the normal is the notch direction turned +90°), [−dx, 0) on the lower side.
            const double tx = n->end[0] - n->start[0], ty = n->end[1] - n->start[1];
            const double len = std::hypot(tx, ty);
            const double s = ((x[0] - n->start[0]) * tx + (x[1] - n->start[1]) * ty) / len;
            const double d = ((x[1] - n->start[1]) * tx - (x[0] - n->start[0]) * ty) / len;
            const double from = set.range ? (*set.range)[0] : 0.0,
                         to = set.range ? (*set.range)[1] : len;
            const bool along = s >= from - tol && s <= to + tol;
            const bool upper = d > tol && d <= m.lat.dx + tol,
                       lower = d < -tol && d >= -m.lat.dx - tol;
            in = along && ((set.side != ParticleSet::Side::Lower && upper) ||
                           (set.side != ParticleSet::Side::Upper && lower));
            break;
        }
        }
        if (in) out.push_back(i);
    }
    return out;
}

namespace {
std::string set_key(const Scene& scene, const std::string& name) {
    for (std::size_t i = 0; i < scene.sets.size(); ++i)
        if (scene.sets[i].name == name) return fmt::format("set[{}]", i);
    return "set";
}
} // namespace

LoadSet bind_loads(const Model& m, const Scene& scene) {
    LoadSet ls;
    const std::size_t N = m.size();
    for (auto& c : ls.constrained)
        c.assign(N, 0);
    const double V = m.lat.volume, dx = m.lat.dx;
    for (std::size_t li = 0; li < scene.loads.size(); ++li) {
        const Load& l = scene.loads[li];
        const ParticleSet& set = *scene.find_set(l.set);
        BoundLoad bl{l, select_set(m, scene, set), {}, 0};
        if (bl.particles.empty())
            throw SceneError(scene.file, 0, set_key(scene, l.set),
                             fmt::format("set '{}' (used by load[{}]) selects no particle of the "
                                         "{}×{}×{} lattice",
                                         l.set, li, m.lat.nx, m.lat.ny, m.lat.nz));
        switch (l.kind) {
        case Load::Kind::Velocity:
            ls.has_velocity = true;
            [[fallthrough]];
        case Load::Kind::Symmetry:
            for (std::size_t p : bl.particles)
                ls.constrained[l.component][p] = 1;
            break;
        case Load::Kind::Fixed:
            for (std::size_t p : bl.particles)
                for (int c = 0; c < m.dim(); ++c)
                    ls.constrained[c][p] = 1;
            break;
        case Load::Kind::Traction: {
            // Total force = value × the face measure the set covers: distinct lattice columns
            // transverse to the face × dx^(d−1); spread evenly over the set's particles.
            std::set<std::pair<int, int>> columns;
            for (std::size_t p : bl.particles) {
                const int idx[3] = {int(p % m.lat.nx), int((p / m.lat.nx) % m.lat.ny),
                                    int(p / (std::size_t(m.lat.nx) * m.lat.ny))};
                // The directions tangent to the face: the other in-plane axis in 2D, the other
                // two in 3D.
                const int a = m.dim() == 2 ? 1 - l.face_axis : (l.face_axis + 1) % 3;
                const int b = (l.face_axis + 2) % 3;
                columns.insert({idx[a], m.dim() == 3 ? idx[b] : 0});
            }
            const double measure = double(columns.size()) * (m.dim() == 3 ? dx * dx : dx);
            const double per = measure / (double(bl.particles.size()) * V);
            bl.unit_force.assign(bl.particles.size(), {0, 0, 0});
            for (auto& uf : bl.unit_force)
                uf[l.component] = per;
            bl.total_force_per_value = measure;
            break;
        }
        case Load::Kind::Pressure: {
            // Each loaded face carries p × (loaded length × thickness), pushing the faces apart.
            const Notch& n = *scene.find_notch(set.notch);
            const double tx = n.end[0] - n.start[0], ty = n.end[1] - n.start[1];
            const double len = std::hypot(tx, ty);
            const double nx = -ty / len, ny = tx / len;
            const double loaded = set.range ? (*set.range)[1] - (*set.range)[0] : len;
            const double thickness = m.dim() == 3 ? m.lat.nz * dx : 1.0;
            std::vector<int> side(bl.particles.size());
            long n_up = 0, n_lo = 0;
            for (std::size_t q = 0; q < bl.particles.size(); ++q) {
                const auto x = m.lat.position(bl.particles[q]);
                side[q] = ((x[1] - n.start[1]) * tx - (x[0] - n.start[0]) * ty) > 0 ? 1 : -1;
                (side[q] > 0 ? n_up : n_lo)++;
            }
            bl.unit_force.assign(bl.particles.size(), {0, 0, 0});
            for (std::size_t q = 0; q < bl.particles.size(); ++q) {
                const double count = side[q] > 0 ? n_up : n_lo;
                const double mag = loaded * thickness / (count * V);
                bl.unit_force[q] = {side[q] * nx * mag, side[q] * ny * mag, 0};
            }
            bl.total_force_per_value = loaded * thickness; // per face
            break;
        }
        }
        ls.loads.push_back(std::move(bl));
    }
    return ls;
}

void LoadSet::body_force(Model& m, double t, std::optional<double> factor) const {
    // b is zero away from the loaded sets (never written there): reset only those particles.
    for (const auto& bl : loads)
        if (!bl.unit_force.empty())
            for (std::size_t p : bl.particles)
                for (int c = 0; c < 3; ++c)
                    m.b[c][p] = 0.0;
    for (const auto& bl : loads) {
        if (bl.unit_force.empty()) continue;
        const double s = bl.load.value * (factor ? *factor : bl.load.profile(t));
        for (std::size_t q = 0; q < bl.particles.size(); ++q)
            for (int c = 0; c < 3; ++c)
                m.b[c][bl.particles[q]] += s * bl.unit_force[q][c];
    }
}

void LoadSet::prescribe_velocity(Model& m, double t) const {
    for (const auto& bl : loads) {
        const Load& l = bl.load;
        if (l.kind == Load::Kind::Velocity) {
            const double v = l.value * l.profile(t);
            for (std::size_t p : bl.particles)
                m.v[l.component][p] = v;
        } else if (l.kind == Load::Kind::Symmetry) {
            for (std::size_t p : bl.particles)
                m.v[l.component][p] = 0;
        } else if (l.kind == Load::Kind::Fixed) {
            for (std::size_t p : bl.particles)
                for (int c = 0; c < 3; ++c)
                    m.v[c][p] = 0;
        }
    }
}

void LoadSet::zero_constrained(VecField& v) const {
    for (int c = 0; c < 3; ++c)
        for (std::size_t i = 0; i < v[c].size(); ++i)
            if (constrained[c][i]) v[c][i] = 0;
}

} // namespace perisif
