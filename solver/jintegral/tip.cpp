// Crack-tip tracking (the paper, §2.2: "the peridynamic particle with damage greater than 0.35
// that is furthest from the loading region") and the evaluator that keeps the tip history.
//
// Only damaged particles connected to the tracked notch count: a flood fill over damaged
// particles (neighbours within 2dx, which bridges a single undamaged site in a jagged path)
// from those within δ of the notch tip. The tip is the furthest member from the reference
// point, averaged with the members within dx/2 of that distance and 2dx of it (the two face
// particles of a crack between lattice rows, so the tip lies on the crack line), or the notch
// tip itself while no member lies beyond it.
//
// Fronts and branching. Geodesic distances g from the notch tip through the cluster (Dijkstra
// over the same neighbours). A front is a member that has the largest g within 2δ of itself,
// lies at least 3δ from the notch tip (geodesically) and ahead of it; fronts are therefore
// more than 2δ apart, and a branched crack is one with two or more fronts. A straight or
// curved crack has one; damage lumps on the faces shorter than 2δ/sin(angle) do not count.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>

#include "fracture/fracture.hpp"
#include "jintegral/jintegral.hpp"
#include "loads/loads.hpp"

namespace perisif::jint {

double horizon_reach(const Model& m) {
    double r = 0;
    for (const auto& o : m.stencil.offsets)
        r = std::max(r, o.length);
    return r;
}

namespace {

double dist(Vec2 a, Vec2 b) {
    return std::hypot(a[0] - b[0], a[1] - b[1]);
}

Vec2 pos2(const Lattice& lat, std::size_t p) {
    const auto x = lat.position(p);
    return {x[0], x[1]};
}

/// In-plane lattice offsets with 0 < |d| ≤ radius (in units of dx).
std::vector<std::array<int, 2>> disc_offsets(double radius) {
    std::vector<std::array<int, 2>> out;
    const int R = int(std::floor(radius + 1e-9));
    for (int dj = -R; dj <= R; ++dj)
        for (int di = -R; di <= R; ++di)
            if ((di || dj) && di * di + dj * dj <= radius * radius + 1e-9) out.push_back({di, dj});
    return out;
}

} // namespace

namespace {

/// find_crack's walk, with `is_damaged(p)` deciding (and noting in c.damaged) whether a particle
/// of the layer is damaged: the whole layer up front, or only the particles the walk reaches.
template <class Damaged>
void find_crack_with(const Model& m, const TrackerSettings& s, Damaged&& is_damaged,
                     CrackCluster& c) {
    const Lattice& lat = m.lat;
    const std::size_t N = m.size();
    const double dx = lat.dx, delta = horizon_reach(m);
    c.member.assign(N, 0);
    const int k = s.layer;
    const auto nbr = disc_offsets(2.0);
    auto ij = [&](std::size_t p) {
        return std::array<int, 2>{int(p % lat.nx), int((p / lat.nx) % lat.ny)};
    };

    // Dijkstra from the seeds (damaged within δ of the notch tip): membership and g at once.
    std::vector<double> g(N, std::numeric_limits<double>::infinity());
    using Item = std::pair<double, std::size_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
    const int ci = int(std::floor((s.notch_tip[0] - lat.origin[0]) / dx));
    const int cj = int(std::floor((s.notch_tip[1] - lat.origin[1]) / dx));
    const int R = int(std::ceil(delta / dx)) + 1;
    for (int j = std::max(0, cj - R); j <= std::min(lat.ny - 1, cj + R); ++j)
        for (int i = std::max(0, ci - R); i <= std::min(lat.nx - 1, ci + R); ++i) {
            const std::size_t p = lat.index(i, j, k);
            const double d = dist(pos2(lat, p), s.notch_tip);
            if (d <= delta && is_damaged(p)) {
                g[p] = d;
                pq.push({d, p});
            }
        }
    while (!pq.empty()) {
        const auto [d, p] = pq.top();
        pq.pop();
        if (d > g[p] || c.member[p]) continue;
        c.member[p] = 1;
        c.particles.push_back(p);
        const auto a = ij(p);
        for (const auto& o : nbr) {
            const int i = a[0] + o[0], j = a[1] + o[1];
            if (i < 0 || i >= lat.nx || j < 0 || j >= lat.ny) continue;
            const std::size_t q = lat.index(i, j, k);
            if (c.member[q] || !is_damaged(q)) continue;
            const double dq = d + dx * std::hypot(double(o[0]), double(o[1]));
            if (dq < g[q]) {
                g[q] = dq;
                pq.push({dq, q});
            }
        }
    }
    std::sort(c.particles.begin(), c.particles.end());

    // Fronts: the largest g within 2δ, at least 3δ along the crack, ahead of the notch tip.
    const auto ball = disc_offsets(2 * delta / dx);
    for (std::size_t p : c.particles) {
        const Vec2 x = pos2(lat, p);
        if (g[p] < 3 * delta) continue;
        if ((x[0] - s.notch_tip[0]) * s.notch_direction[0] +
                (x[1] - s.notch_tip[1]) * s.notch_direction[1] <
            0)
            continue;
        const auto a = ij(p);
        bool top = true;
        for (const auto& o : ball) {
            const int i = a[0] + o[0], j = a[1] + o[1];
            if (i < 0 || i >= lat.nx || j < 0 || j >= lat.ny) continue;
            const std::size_t q = lat.index(i, j, k);
            if (c.member[q] && (g[q] > g[p] || (g[q] == g[p] && q < p))) {
                top = false;
                break;
            }
        }
        if (top) c.fronts.push_back(x);
    }
}

} // namespace

CrackCluster find_crack(const Model& m, const Field& damage, const TrackerSettings& s) {
    const Lattice& lat = m.lat;
    CrackCluster c;
    c.damaged.assign(m.size(), 0);
    for (int j = 0; j < lat.ny; ++j)
        for (int i = 0; i < lat.nx; ++i) {
            const std::size_t p = lat.index(i, j, s.layer);
            c.damaged[p] = m.exists[p] && damage[p] > s.threshold;
        }
    find_crack_with(
        m, s, [&](std::size_t p) { return c.damaged[p] != 0; }, c);
    return c;
}

CrackCluster find_crack(const Model& m, const TrackerSettings& s) {
    // The damage of a particle (fracture::damage's φ = 1 − intact/reference bonds, the same
    // arithmetic) when the walk first asks for it, noted in c.damaged (`known` marks it done).
    const std::size_t N = m.size(), K = m.stencil.offsets.size();
    std::vector<uint8_t> known(N, 0);
    CrackCluster c;
    c.damaged.assign(N, 0);
    auto is_damaged = [&](std::size_t p) {
        if (!known[p]) {
            int intact = 0;
            for (std::size_t k = 0; k < K; ++k)
                intact += m.bond[k * N + p];
            const double phi = m.bonds0[p] > 0 ? 1.0 - double(intact) / m.bonds0[p] : 0.0;
            c.damaged[p] = m.exists[p] && phi > s.threshold;
            known[p] = 1;
        }
        return c.damaged[p] != 0;
    };
    find_crack_with(m, s, is_damaged, c);
    return c;
}

Vec2 locate_tip(const Model& m, const CrackCluster& c, const TrackerSettings& s) {
    const Lattice& lat = m.lat;
    const double dx = lat.dx, d_notch = dist(s.notch_tip, s.reference);
    double far = d_notch;
    std::size_t p_far = 0;
    // Members are in ascending order: the lowest index wins a tie (one branch of a symmetric fork).
    for (std::size_t p : c.particles) {
        const double d = dist(pos2(lat, p), s.reference);
        if (d > far) {
            far = d;
            p_far = p;
        }
    }
    if (far <= d_notch) return s.notch_tip;
    const Vec2 x_far = pos2(lat, p_far);
    double sx = 0, sy = 0;
    int n = 0;
    for (std::size_t p : c.particles) {
        const Vec2 x = pos2(lat, p);
        if (dist(x, s.reference) >= far - 0.5 * dx && dist(x, x_far) <= 2 * dx) {
            sx += x[0];
            sy += x[1];
            ++n;
        }
    }
    return {sx / n, sy / n};
}

// ----------------------------------------------------------------------------------- evaluator

TrackerSettings Evaluator::tracker_settings(int layer) const {
    TrackerSettings ts;
    ts.threshold = scene_.jintegral.damage_threshold;
    ts.reference = scene_.jintegral.reference_point;
    ts.notch_tip = notch_tip_;
    ts.notch_direction = notch_direction_;
    ts.layer = layer;
    return ts;
}

Window Evaluator::contour_window(const Lattice& lat, Vec2 tip, int layer) const {
    double rmax = 0;
    for (double s : scene_.jintegral.contours)
        rmax = std::max(rmax, 0.5 * s);
    const double half = (contour_opt_.align_with_crack ? std::sqrt(2.0) : 1.0) * rmax + 2 * lat.dx;
    return window_around(lat, tip, half, layer);
}

std::array<int, 2> Evaluator::rows_read(const Model& m) const {
    const int layer = evaluation_layer(m.lat);
    const TrackerSettings ts = tracker_settings(layer);
    const Window w = contour_window(m.lat, locate_tip(m, find_crack(m, ts), ts), layer);
    // The window's sites read their partners' state, up to the stencil's reach in rows.
    const int reach = m.stencil.row_reach();
    return {std::max(0, w.j0 - reach), std::min(m.lat.ny, w.j1 + reach)};
}

Evaluator::Evaluator(const Model& m, const Scene& scene) : scene_(scene) {
    const Notch* n = scene.find_notch(scene.jintegral.notch);
    if (!n)
        throw SceneError(scene.file, 0, "jintegral.notch",
                         "the J-integral needs the notch whose tip it follows");
    const bool at_end = n->tip_at_end;
    notch_tip_ = at_end ? n->end : n->start;
    const Vec2 from = at_end ? n->start : n->end;
    const double len = dist(notch_tip_, from);
    notch_direction_ = {(notch_tip_[0] - from[0]) / len, (notch_tip_[1] - from[1]) / len};
    field_opt_.skin_correction = scene.jintegral.skin_correction;
    contour_opt_.align_with_crack = scene.jintegral.align_with_crack;
    // A quasi-static state has no inertia: its J is the static ∮(W n1 − t·u,1) ds. FIRE's
    // velocities and its residual forces are those of the minimiser, not of the body, so
    // neither the kinetic energy nor the area term reads them.
    contour_opt_.inertia = scene.solver.mode == Solver::Mode::Dynamic;
    path_.push_back(notch_tip_);
    // The largest contour first: with as many threads as contours or fewer, the big one does
    // not start last (the cost of a contour grows with its side).
    const std::vector<double>& sides = scene.jintegral.contours;
    contour_order_.resize(sides.size());
    std::iota(contour_order_.begin(), contour_order_.end(), std::size_t(0));
    std::stable_sort(contour_order_.begin(), contour_order_.end(),
                     [&](std::size_t a, std::size_t b) { return sides[a] > sides[b]; });
    for (const Load& l : scene.loads) {
        const ParticleSet* s = scene.find_set(l.set);
        if ((l.kind == Load::Kind::Pressure || l.kind == Load::Kind::Traction) && s &&
            s->kind == ParticleSet::Kind::NotchFace)
            for (std::size_t p : select_set(m, scene, *s)) {
                const auto x = m.lat.position(p);
                loaded_faces_.push_back({x[0], x[1]});
            }
    }
    // The middle layer stands for the body only when nothing varies along z.
    if (m.dim() == 3 && !m.lat.periodic_z)
        throw SceneError(scene.file, 0, "jintegral.enabled",
                         "the J-integral evaluates the middle layer of a slab periodic in z; "
                         "set discretization.periodic_z = true or use a 2D scene");
}

namespace {

/// Direction of the principal axis of the points (total least squares line fit), oriented
/// from the first point towards the last.
double fit_angle(const std::vector<Vec2>& pts) {
    double cx = 0, cy = 0;
    for (const auto& p : pts) {
        cx += p[0];
        cy += p[1];
    }
    cx /= pts.size();
    cy /= pts.size();
    double sxx = 0, sxy = 0, syy = 0;
    for (const auto& p : pts) {
        sxx += (p[0] - cx) * (p[0] - cx);
        sxy += (p[0] - cx) * (p[1] - cy);
        syy += (p[1] - cy) * (p[1] - cy);
    }
    double a = 0.5 * std::atan2(2 * sxy, sxx - syy);
    const double dxp = pts.back()[0] - pts.front()[0], dyp = pts.back()[1] - pts.front()[1];
    if (std::cos(a) * dxp + std::sin(a) * dyp < 0) a += M_PI;
    return std::atan2(std::sin(a), std::cos(a));
}

/// Least-squares slope of y against t; 0 when the times do not spread.
double slope(const std::vector<std::array<double, 2>>& ty) {
    if (ty.size() < 2) return 0;
    double mt = 0, my = 0;
    for (const auto& p : ty) {
        mt += p[0];
        my += p[1];
    }
    mt /= ty.size();
    my /= ty.size();
    double stt = 0, sty = 0;
    for (const auto& p : ty) {
        stt += (p[0] - mt) * (p[0] - mt);
        sty += (p[0] - mt) * (p[1] - my);
    }
    return stt > 0 ? sty / stt : 0.0;
}

bool segment_hits_box(Vec2 a, Vec2 b, Vec2 lo, Vec2 hi) {
    // Liang–Barsky clipping of the segment a→b against the box.
    double t0 = 0, t1 = 1;
    const double d[2] = {b[0] - a[0], b[1] - a[1]};
    for (int c = 0; c < 2; ++c) {
        if (d[c] == 0) {
            if (a[c] < lo[c] || a[c] > hi[c]) return false;
            continue;
        }
        double ta = (lo[c] - a[c]) / d[c], tb = (hi[c] - a[c]) / d[c];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        if (t0 > t1) return false;
    }
    return true;
}

} // namespace

Evaluation Evaluator::evaluate(const Model& m, double time) {
    const Lattice& lat = m.lat;
    const double delta = horizon_reach(m);
    const int layer = evaluation_layer(lat);
    Evaluation ev;
    ev.time = time;

    const TrackerSettings ts = tracker_settings(layer);
    // The damage only where the walk from the notch tip goes (the crack and its rim): the cost
    // follows the crack, not the body.
    const CrackCluster cc = find_crack(m, ts);

    TipState& tip = ev.tip;
    tip.found = true;
    tip.position = locate_tip(m, cc, ts);
    tip.branched = cc.fronts.size() >= 2;

    // Path length: vertices at least δ apart from the notch tip, then the open end.
    if (dist(tip.position, path_.back()) >= delta) path_.push_back(tip.position);
    for (std::size_t i = 1; i < path_.size(); ++i)
        tip.length += dist(path_[i], path_[i - 1]);
    tip.length += dist(tip.position, path_.back());

    // Angle: line fit of the tip positions within 4δ of the current tip (the notch tip among
    // them while it is that close); the notch direction until those points spread over δ.
    {
        std::vector<Vec2> pts;
        if (dist(notch_tip_, tip.position) <= 4 * delta) pts.push_back(notch_tip_);
        for (const Vec2& x : grown_tips_)
            if (dist(x, tip.position) <= 4 * delta) pts.push_back(x);
        pts.push_back(tip.position);
        double spread = 0;
        for (const auto& p : pts)
            spread = std::max(spread, dist(p, tip.position));
        tip.angle =
            spread >= delta ? fit_angle(pts) : std::atan2(notch_direction_[1], notch_direction_[0]);
    }

    // Speed: slope of the length over the evaluations of the last τ = 10δ/c_R (the time the
    // crack needs to cross 10δ at c_R), at least the last three.
    {
        const double tau = 10 * delta / m.elastic.c_R;
        // The evaluations are in time order: those within τ are a suffix of the history (found
        // by bisection, so that a long run's evaluation does not grow with its history), and
        // the last two join it.
        const std::size_t H = history_.size();
        const auto recent = std::partition_point(history_.begin(), history_.end(),
                                                 [&](const Evaluation& e) { return e.time < time - tau; });
        const std::size_t first = std::min(std::size_t(recent - history_.begin()), H >= 2 ? H - 2 : 0);
        std::vector<std::array<double, 2>> ty;
        for (std::size_t i = first; i < H; ++i)
            ty.push_back({history_[i].time, history_[i].tip.length});
        ty.push_back({time, tip.length});
        tip.speed = slope(ty);
    }

    // Contours: fields on a window that covers the largest square (rotated: its bounding box).
    const Window w = contour_window(lat, tip.position, layer);
    // σ and W (a square root per bond) only at the sites the contours read them: their lines
    // and the crack faces, which the geometry alone decides; the window's other fields
    // everywhere (the area term needs them).
    CrackFrame frame{tip.position, tip.angle, tip.speed};
    std::vector<std::size_t>& sites = stress_sites_;
    sites.clear();
    for (double side : scene_.jintegral.contours)
        contour_line_sites(m, w, frame, side, contour_opt_, sites);
    std::sort(sites.begin(), sites.end());
    sites.erase(std::unique(sites.begin(), sites.end()), sites.end());
    ParticleFields& f = fields_;
    FieldOptions fo = field_opt_;
    fo.gradients_everywhere = contour_opt_.inertia; // only the area term reads them off the lines
    compute_fields(m, fo, w, f, sites);
    // The contours are independent of one another: one thread each. (Nothing in the body may
    // throw out of the parallel loop: the running-crack functions' domain error cannot arise,
    // split_modes keeping the speed below c_R.)
    const std::vector<double>& sides = scene_.jintegral.contours;
    ev.contours.resize(sides.size());
    // Damage not connected to the tracked crack, the window's once for every contour: damaged
    // as find_crack decides it (the window's φ is fracture::damage's), not a member of cc.
    std::vector<Vec2>& stray = stray_damage_;
    stray.clear();
    for (int j = w.j0; j < w.j1; ++j)
        for (int i = w.i0; i < w.i1; ++i) {
            const std::size_t p = lat.index(i, j, layer);
            if (m.exists[p] && f.damage[w.local(i, j, layer)] > ts.threshold && !cc.member[p])
                stray.push_back(pos2(lat, p));
        }
#pragma omp parallel for schedule(dynamic, 1) if (sides.size() > 1)
    for (std::size_t n = 0; n < contour_order_.size(); ++n) {
        const std::size_t c = contour_order_[n];
        const double side = sides[c];
        ContourResult r = evaluate_contour(m, f, frame, side, contour_opt_);
        if (r.valid) {
            // Other cracks inside the square: damaged particles not in the tracked crack,
            // another notch, or a second front of the tracked one.
            const double h = (contour_opt_.align_with_crack ? std::sqrt(2.0) : 1.0) * 0.5 * side;
            const Vec2 lo{tip.position[0] - h, tip.position[1] - h},
                hi{tip.position[0] + h, tip.position[1] + h};
            for (const Vec2& x : stray)
                if (x[0] >= lo[0] && x[0] <= hi[0] && x[1] >= lo[1] && x[1] <= hi[1]) {
                    r.valid = false;
                    r.invalid_reason = "damage not connected to the tracked crack inside the contour";
                    break;
                }
            // Loaded crack faces inside: J = ∮(W n1 − t·u,1) ds misses their work ∫ b·u,1 dA.
            for (const auto& x : loaded_faces_)
                if (r.valid && x[0] >= lo[0] && x[0] <= hi[0] && x[1] >= lo[1] && x[1] <= hi[1]) {
                    r.valid = false;
                    r.invalid_reason = "loaded crack faces inside the contour (the contour "
                                       "integral has no term for their work)";
                }
            for (const auto& n : scene_.geometry.notches)
                if (r.valid && n.name != scene_.jintegral.notch &&
                    segment_hits_box(n.start, n.end, lo, hi)) {
                    r.valid = false;
                    r.invalid_reason = "another notch crosses the contour";
                }
            if (r.valid && tip.branched) {
                int inside = 0;
                for (const auto& x : cc.fronts)
                    inside += x[0] >= lo[0] && x[0] <= hi[0] && x[1] >= lo[1] && x[1] <= hi[1];
                if (inside >= 2) {
                    r.valid = false;
                    r.invalid_reason = "two crack fronts inside the contour (branched)";
                }
            }
        }
        ev.contours[c] = std::move(r);
    }
    history_.push_back(ev);
    if (ev.tip.length > 0) grown_tips_.push_back(ev.tip.position);
    return ev;
}

std::vector<double> Evaluator::save_state() const {
    // Flat layout: n_path, (x, y)…, n_hist, (time, found, x, y, angle, speed, length, branched)…
    std::vector<double> s{double(path_.size())};
    for (const auto& p : path_)
        s.insert(s.end(), {p[0], p[1]});
    s.push_back(double(history_.size()));
    for (const auto& e : history_)
        s.insert(s.end(), {e.time, double(e.tip.found), e.tip.position[0], e.tip.position[1],
                           e.tip.angle, e.tip.speed, e.tip.length, double(e.tip.branched)});
    return s;
}

void Evaluator::restore_state(const std::vector<double>& s) {
    std::size_t k = 0;
    auto next = [&]() {
        if (k >= s.size()) throw std::runtime_error("J-integral checkpoint state is truncated");
        return s[k++];
    };
    path_.clear();
    const std::size_t np = std::size_t(next());
    for (std::size_t i = 0; i < np; ++i) {
        const double x = next(), y = next();
        path_.push_back({x, y});
    }
    history_.clear();
    grown_tips_.clear();
    const std::size_t nh = std::size_t(next());
    for (std::size_t i = 0; i < nh; ++i) {
        Evaluation e;
        e.time = next();
        e.tip.found = next() != 0;
        e.tip.position[0] = next();
        e.tip.position[1] = next();
        e.tip.angle = next();
        e.tip.speed = next();
        e.tip.length = next();
        e.tip.branched = next() != 0;
        history_.push_back(e);
        if (e.tip.length > 0) grown_tips_.push_back(e.tip.position);
    }
}

} // namespace perisif::jint
