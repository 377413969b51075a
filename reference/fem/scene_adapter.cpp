// Scene → finite-element problem, and validation of the [fem] table (see scene_adapter.hpp).
#include "scene_adapter.hpp"

#include "mechanics/geometry_factors.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include "scene/section.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

namespace perisif::fem {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

/// The [fem] table (or a subtable [fem.<sub>]) read with the scene's own reader
/// (scene/section.hpp): errors name the file and line, or the --set that gave the value, and
/// unknown keys are refused with the nearest known one. The getters add what the FEM options
/// need: open lower bounds by default (a size or a count that must be positive), ranges on
/// every element of an array, and defaults that are derived from the scene (a mesh size from
/// the crack length, an end time from the solver's), which are not range-checked: a range
/// concerns what the user gave.
class FemTable {
public:
    explicit FemTable(const Scene& scene, const std::string& sub = "")
        : t_(scene, sub.empty() ? "fem" : "fem." + sub) {}

    /// A subtable [fem.<k>] that another FemTable reads: known here.
    void subtable(const std::string& k) { t_->table(k); }
    [[noreturn]] void fail(const std::string& k, const std::string& what) const { t_->fail(k, what); }
    bool has(const std::string& k) const { return t_->has(k); }

    double number(const std::string& k, double def, double lo, double hi, bool lo_open = true) {
        return has(k) ? t_->number(k, std::nullopt, lo, hi, lo_open) : t_->number(k, def, -inf, inf);
    }
    long integer(const std::string& k, long def, long lo, long hi) {
        constexpr long big = std::numeric_limits<long>::max();
        return has(k) ? t_->integer(k, std::nullopt, lo, hi) : t_->integer(k, def, -big, big);
    }
    bool boolean(const std::string& k, bool def) { return t_->boolean(k, def); }
    std::string choice(const std::string& k, const std::string& def,
                       const std::vector<std::string>& options) {
        std::vector<std::pair<std::string, std::string>> o;
        for (const auto& x : options)
            o.push_back({x, x});
        return t_->choice<std::string>(k, def, o);
    }
    std::vector<double> numbers(const std::string& k, std::vector<double> def, double lo, double hi,
                                bool lo_open = true) {
        const bool given = has(k);
        const std::vector<double> v = t_->numbers(k, def, 1, std::size_t(-1));
        if (given)
            for (double x : v)
                if (x < lo || x > hi || (lo_open && x == lo))
                    fail(k, fmt::format("expected values in {}{}, {}], got {}", lo_open ? "(" : "[",
                                        lo, hi, x));
        return v;
    }
    std::vector<long> integers(const std::string& k, std::vector<long> def, long lo, long hi) {
        constexpr long big = std::numeric_limits<long>::max();
        return has(k) ? t_->integers(k, std::nullopt, lo, hi) : t_->integers(k, def, -big, big);
    }
    void finish() const { t_->finish(); }

private:
    mutable scene_reader::OwnedTable t_;
};

[[noreturn]] void scene_fail(const Scene& s, const std::string& key, const std::string& what) {
    throw SceneError(s.file, 0, key, what);
}

/// The one supported crack: a horizontal edge notch from the left edge to its tip at `end`.
SlitRectangle geometry_of(const Scene& s) {
    if (s.discretization.dimension != 2)
        scene_fail(s, "discretization.dimension", "the deal.II references are two-dimensional");
    const Geometry& g = s.geometry;
    if (g.notches.size() != 1)
        scene_fail(s, "geometry.notch", "the deal.II references expect exactly one notch");
    const Notch& n = g.notches.front();
    const double tol = 1e-9 * std::max(g.size[0], g.size[1]);
    if (std::abs(n.start[1] - n.end[1]) > tol || std::abs(n.start[0] - g.origin[0]) > tol ||
        n.end[0] <= n.start[0] || n.tip_at_start || !n.tip_at_end)
        scene_fail(s, "geometry.notch[0]",
                   "the deal.II references support a horizontal edge notch that starts on the left "
                   "edge (start = [x0, y]) and ends in its single tip (end = [x0 + a, y], tips = "
                   "\"end\")");
    SlitRectangle r;
    r.x0 = g.origin[0];
    r.y0 = g.origin[1];
    r.Lx = g.size[0];
    r.Ly = g.size[1];
    r.crack_y = n.start[1];
    r.crack_length = n.end[0] - n.start[0];
    if (!(r.crack_y > r.y0 + tol && r.crack_y < r.y0 + r.Ly - tol && r.crack_length < r.Lx - tol))
        scene_fail(s, "geometry.notch[0]", "the notch must lie inside the body, off its edges");
    return r;
}

ElasticMaterial material_of(const Scene& s) {
    return {s.material.E, s.material.nu, s.material.rho,
            s.discretization.plane == Discretization::Plane::Stress};
}

Region region_of(const Scene& s, const std::string& set_name, const std::string& key) {
    const ParticleSet* ps = s.find_set(set_name);
    if (!ps) scene_fail(s, key, fmt::format("no set named '{}'", set_name));
    Region r;
    switch (ps->kind) {
    case ParticleSet::Kind::Box:
        r.kind = Region::Kind::Box;
        r.min = {ps->min[0], ps->min[1]};
        r.max = {ps->max[0], ps->max[1]};
        break;
    case ParticleSet::Kind::HalfPlane:
        r.kind = Region::Kind::HalfPlane;
        r.point = {ps->point[0], ps->point[1]};
        r.normal = {ps->normal[0], ps->normal[1]};
        break;
    case ParticleSet::Kind::Face: {
        // The body face itself, within the set's box.
        r.kind = Region::Kind::Box;
        const auto& g = s.geometry;
        r.min = {std::max(ps->min[0], g.origin[0]), std::max(ps->min[1], g.origin[1])};
        r.max = {std::min(ps->max[0], g.origin[0] + g.size[0]),
                 std::min(ps->max[1], g.origin[1] + g.size[1])};
        const int a = ps->face_axis;
        if (a > 1) scene_fail(s, key, "the deal.II references are 2D: no z face");
        const double at = ps->face_sign < 0 ? g.origin[a] : g.origin[a] + g.size[a];
        r.min[a] = r.max[a] = at;
        break;
    }
    case ParticleSet::Kind::NotchFace:
        scene_fail(s, key,
                   "the deal.II references take loads on box, face or half-plane sets only");
    }
    return r;
}

struct Loads {
    std::vector<TractionLoad> tractions;
    std::vector<DirichletLoad> dirichlet;
};

Loads loads_of(const Scene& s, bool dynamic) {
    Loads out;
    for (std::size_t i = 0; i < s.loads.size(); ++i) {
        const Load& l = s.loads[i];
        const std::string key = fmt::format("load[{}]", i);
        const Profile profile = l.profile;
        const TimeProfile f = [profile](double t) { return profile(t); };
        switch (l.kind) {
        case Load::Kind::Traction: {
            TractionLoad t;
            t.set = l.set;
            t.region = region_of(s, l.set, key + ".set");
            t.face_axis = l.face_axis;
            t.face_sign = l.face_sign;
            t.component = l.component;
            t.value = l.value;
            t.profile = f;
            out.tractions.push_back(t);
            break;
        }
        case Load::Kind::Symmetry:
        case Load::Kind::Fixed:
        case Load::Kind::Velocity: {
            if (l.kind == Load::Kind::Velocity && !dynamic)
                scene_fail(s, key + ".kind", "a velocity load needs the dynamic reference");
            DirichletLoad d;
            d.kind = l.kind == Load::Kind::Symmetry ? DirichletLoad::Kind::Symmetry
                     : l.kind == Load::Kind::Fixed  ? DirichletLoad::Kind::Fixed
                                                    : DirichletLoad::Kind::Velocity;
            d.set = l.set;
            d.region = region_of(s, l.set, key + ".set");
            d.component = l.component;
            d.value = l.value;
            d.profile = f;
            out.dirichlet.push_back(d);
            break;
        }
        case Load::Kind::Pressure:
            scene_fail(s, key + ".kind",
                       "crack-face pressure is not supported by the deal.II references");
        }
    }
    if (out.tractions.empty() && out.dirichlet.empty())
        scene_fail(s, "load", "the scene has no load the deal.II references can apply");
    return out;
}

/// Ring sides: [fem] contours, else the scene's [jintegral] contours; each square must lie
/// inside the body (the domain integral assumes q = 0 on its outer edge).
Rings rings_of(const Scene& s, FemTable& fem, const SlitRectangle& g) {
    Rings r;
    const std::vector<double> def =
        s.jintegral.enabled ? s.jintegral.contours : std::vector<double>{};
    if (def.empty() && !fem.has("contours"))
        fem.fail("contours", "missing; give fem.contours or enable [jintegral] with contours");
    r.sides = fem.numbers("contours", def, 0, inf);
    r.ring_width = fem.number("ring_width", 0.5, 0, 1);
    const Point2 tip = g.tip();
    for (const double side : r.sides) {
        const double h = side / 2;
        // A mirrored model holds the upper half of each ring (its lower half is the mirror image).
        if (tip[0] - h <= g.x0 || tip[0] + h >= g.x0 + g.Lx ||
            (!g.mirrored && tip[1] - h <= g.y0) || tip[1] + h >= g.y0 + g.Ly) {
            const std::string what =
                fmt::format("the ring of side {} m around the tip ({}, {}) leaves the body", side,
                            tip[0], tip[1]);
            if (fem.has("contours")) fem.fail("contours", what);
            scene_fail(s, "jintegral.contours", what);
        }
    }
    return r;
}

/// The quarter model of a pressurised centre crack (see scene_adapter.hpp): geometry, the
/// symmetry loads and the pressure on the upper face, from the scene alone.
struct Quarter {
    PressurizedCrack crack;
    SlitRectangle geometry;
    std::vector<TractionLoad> tractions;
    std::vector<DirichletLoad> dirichlet;
};

Quarter quarter_of(const Scene& s) {
    if (s.discretization.dimension != 2)
        scene_fail(s, "discretization.dimension", "the deal.II references are two-dimensional");
    const Geometry& g = s.geometry;
    if (g.notches.size() != 1)
        scene_fail(s, "geometry.notch", "the deal.II references expect exactly one notch");
    const Notch& n = g.notches.front();
    const double tol = 1e-9 * std::max(g.size[0], g.size[1]);
    const double xc = 0.5 * (n.start[0] + n.end[0]), yc = n.start[1];
    const double len = std::abs(n.end[0] - n.start[0]);
    if (std::abs(n.start[1] - n.end[1]) > tol || !n.tip_at_start || !n.tip_at_end || !(len > 0))
        scene_fail(s, "geometry.notch[0]",
                   "the pressurised-crack reference supports a horizontal centre crack with two "
                   "tips (start = [x1, y], end = [x2, y], tips = \"both\")");
    if (std::abs(g.origin[0] + 0.5 * g.size[0] - xc) > tol ||
        std::abs(g.origin[1] + 0.5 * g.size[1] - yc) > tol)
        scene_fail(s, "geometry.notch[0]",
                   fmt::format("the quarter model needs the body symmetric about the crack "
                               "centre ({}, {}); the body's centre is ({}, {})",
                               xc, yc, g.origin[0] + 0.5 * g.size[0],
                               g.origin[1] + 0.5 * g.size[1]));
    Quarter q;
    q.geometry = {xc,        yc,  g.origin[0] + g.size[0] - xc, g.origin[1] + g.size[1] - yc, yc,
                  0.5 * len, true};
    q.crack.a = 0.5 * len;
    q.crack.K_f = s.material.K_f;

    if (s.loads.size() != 1 || s.loads.front().kind != Load::Kind::Pressure)
        scene_fail(s, "load",
                   "the pressurised-crack reference expects exactly one load: a pressure on the "
                   "crack faces");
    const Load& l = s.loads.front();
    const ParticleSet* ps = s.find_set(l.set);
    if (!ps || ps->kind != ParticleSet::Kind::NotchFace || ps->notch != n.name ||
        ps->side != ParticleSet::Side::Both)
        scene_fail(s, "load[0].set",
                   "the pressure must act on both faces of the crack (a notch_face set with "
                   "side = \"both\")");
    const std::array<double, 2> range = ps->range.value_or(std::array<double, 2>{0.0, len});
    const std::size_t set_index = static_cast<std::size_t>(ps - s.sets.data());
    if (std::abs(range[0] + range[1] - len) > tol)
        scene_fail(s, fmt::format("set[{}].range", set_index),
                   fmt::format("the quarter model needs the loaded range symmetric about the "
                               "crack centre (from + to = {} m), got [{}, {}]",
                               len, range[0], range[1]));
    q.crack.b = range[1] - 0.5 * len;
    q.crack.pressure = l.value;
    q.crack.profile = l.profile;

    const SlitRectangle& qg = q.geometry;
    const double x_end = qg.x0 + qg.Lx, y_end = qg.y0 + qg.Ly, tip = qg.tip()[0];
    TractionLoad t;
    t.surface = TractionLoad::Surface::CrackUpper;
    t.set = l.set;
    t.region.min = {xc, yc};
    t.region.max = {xc + q.crack.b, yc};
    t.component = 1;
    t.value = l.value; // +p e_y on the upper face: the faces are pushed apart
    const Profile profile = l.profile;
    t.profile = [profile](double time) { return profile(time); };
    q.tractions.push_back(t);

    DirichletLoad mid; // u_x = 0 on the crack's mid-perpendicular
    mid.set = "symmetry x = x_c";
    mid.component = 0;
    mid.region.min = {xc, yc};
    mid.region.max = {xc, y_end};
    DirichletLoad ligament; // u_y = 0 on the crack plane ahead of the tip
    ligament.set = "symmetry y = y_c (ligament)";
    ligament.component = 1;
    ligament.region.min = {tip, yc};
    ligament.region.max = {x_end, yc};
    q.dirichlet = {mid, ligament};
    return q;
}

CoarseGrid graded_grid_of(FemTable& fem, double h_tip, double h_max) {
    CoarseGrid c;
    c.h_tip = fem.number("h_tip", h_tip, 0, inf);
    c.growth = fem.number("growth", 1.2, 1, 4, false);
    c.h_max = fem.number("h_max", h_max, 0, inf);
    if (c.h_max < c.h_tip) fem.fail("h_max", "expected h_max >= h_tip");
    return c;
}

std::vector<unsigned> levels_of(FemTable& fem, std::vector<long> def) {
    const std::vector<long> levels = fem.integers("levels", def, 0, 8);
    for (std::size_t i = 1; i < levels.size(); ++i)
        if (levels[i] <= levels[i - 1]) fem.fail("levels", "expected strictly increasing levels");
    return {levels.begin(), levels.end()};
}

StaticOptions pressurized_static_options(const Scene& s, const Quarter& q, bool& write_fields) {
    FemTable fem(s, "static");
    StaticOptions o;
    const double a = q.crack.a;
    o.degree = static_cast<unsigned>(fem.integer("degree", 2, 1, 4));
    o.coarse = graded_grid_of(fem, a / 50, a / 3);
    o.levels = levels_of(fem, {0, 1, 2});
    o.tip_refinements = static_cast<unsigned>(fem.integer("tip_refinements", 4, 0, 20));
    o.tip_radius = fem.number("tip_radius", a / 10, 0, inf);
    o.linear_solver = fem.choice("linear_solver", "direct", {"direct", "cg"}) == "cg"
                          ? StaticOptions::LinearSolver::CG
                          : StaticOptions::LinearSolver::Direct;
    write_fields = fem.boolean("write_fields", true);
    fem.finish();
    return o;
}

struct RampOptions {
    DynamicOptions options;
    std::vector<double> ramp_times;
    double window_factor = 1.5;
    bool write_fields = true;
};

RampOptions pressurized_dynamic_options(const Scene& s, const Quarter& q) {
    FemTable fem(s, "dynamic");
    RampOptions r;
    DynamicOptions& o = r.options;
    const double a = q.crack.a;
    o.degree = static_cast<unsigned>(fem.integer("degree", 2, 1, 4));
    o.graded = graded_grid_of(fem, a / 40, a / 3);
    o.levels = levels_of(fem, {0, 1, 2});
    const double default_end =
        s.solver.mode == Solver::Mode::Dynamic && s.solver.end_time > 0 ? s.solver.end_time : 0.0;
    if (!fem.has("end_time") && default_end == 0)
        fem.fail("end_time", "missing (the scene's solver has no end_time)");
    o.end_time = fem.number("end_time", default_end, 0, 10.0);
    o.sample_interval = fem.number("sample_interval", o.end_time / 2000, 0, o.end_time);
    const auto multiple = [](double x, double unit) {
        const double n = x / unit;
        return std::abs(n - std::round(n)) <= 1e-6 * std::max(1.0, n);
    };
    if (!multiple(o.end_time, o.sample_interval))
        fem.fail("sample_interval", "expected an interval that divides fem.dynamic.end_time");
    o.dt_safety = fem.number("dt_safety", 0.9, 0, 1);
    o.dt_halving = fem.boolean("dt_halving", true);
    o.report_times = fem.numbers("report_times", {o.end_time}, 0, o.end_time, false);
    o.field_interval = fem.number("field_interval", 0, 0, o.end_time, false);
    r.write_fields = fem.boolean("write_fields", true);
    const std::vector<double> def = q.crack.profile.kind == Profile::Kind::RampHold
                                        ? std::vector<double>{q.crack.profile.t0}
                                        : std::vector<double>{};
    if (def.empty() && !fem.has("ramp_times"))
        fem.fail("ramp_times", "missing (the scene's load is not a ramp_hold)");
    r.ramp_times = fem.numbers("ramp_times", def, 0, inf);
    for (const double t0 : r.ramp_times)
        if (!multiple(t0, o.sample_interval))
            fem.fail("ramp_times",
                     fmt::format("t0 = {} s is not a multiple of fem.dynamic.sample_interval = {} "
                                 "s (the ramp-hold response is a difference of sampled responses)",
                                 t0, o.sample_interval));
    r.window_factor = fem.number("window_factor", 1.5, 1, 100, false);
    fem.finish();
    return r;
}

/// The [fem] table of the pressurised crack: rings and the two programs' subtables.
Rings pressurized_rings(const Scene& s, const Quarter& q) {
    FemTable fem(s);
    Rings r = rings_of(s, fem, q.geometry);
    fem.subtable("static");
    fem.subtable("dynamic");
    fem.finish();
    return r;
}

} // namespace

double PressurizedCrack::infinite_plate_K_over_p() const {
    return mechanics::partially_pressurised_K({a, b, 1.0});
}

PressurizedStaticSetup pressurized_static_setup(const Scene& s) {
    const Quarter q = quarter_of(s);
    PressurizedStaticSetup out;
    out.crack = q.crack;
    StaticProblem& p = out.setup.problem;
    p.name = s.info.name;
    p.geometry = q.geometry;
    p.material = material_of(s);
    p.tractions = q.tractions;
    p.dirichlet = q.dirichlet;
    p.sigma_nominal = q.crack.pressure;
    if (p.sigma_nominal == 0) scene_fail(s, "load[0].value", "the pressure is zero");
    p.rings = pressurized_rings(s, q);
    out.setup.options = pressurized_static_options(s, q, out.setup.write_fields);
    pressurized_dynamic_options(s, q); // the other program's table must be valid too
    return out;
}

PressurizedDynamicSetup pressurized_dynamic_setup(const Scene& s) {
    const Quarter q = quarter_of(s);
    PressurizedDynamicSetup out;
    out.crack = q.crack;
    DynamicProblem& p = out.setup.problem;
    p.name = s.info.name;
    p.geometry = q.geometry;
    p.material = material_of(s);
    p.tractions = q.tractions;
    p.dirichlet = q.dirichlet;
    p.rings = pressurized_rings(s, q);
    bool unused = true;
    pressurized_static_options(s, q, unused); // the other program's table must be valid too
    RampOptions r = pressurized_dynamic_options(s, q);
    out.setup.options = r.options;
    out.setup.write_fields = r.write_fields;
    out.setup.K_f = s.material.K_f;
    out.setup.G_c = s.material.G_c;
    out.ramp_times = r.ramp_times;
    out.window_factor = r.window_factor;
    return out;
}

DynamicProblem unit_rate_ramp(const DynamicProblem& problem) {
    DynamicProblem p = problem;
    for (auto& t : p.tractions) {
        t.value = 1.0;
        t.profile = [](double time) { return std::max(time, 0.0); };
    }
    for (auto& d : p.dirichlet)
        if (d.kind == DirichletLoad::Kind::Velocity)
            throw std::invalid_argument("unit_rate_ramp: velocity loads are not supported");
    return p;
}

StaticSetup static_setup(const Scene& s) {
    FemTable fem(s);
    StaticSetup out;
    StaticProblem& p = out.problem;
    p.name = s.info.name;
    p.geometry = geometry_of(s);
    p.material = material_of(s);
    Loads loads = loads_of(s, false);
    p.tractions = std::move(loads.tractions);
    p.dirichlet = std::move(loads.dirichlet);
    if (p.tractions.empty()) scene_fail(s, "load", "the static reference needs a traction load");
    // σ of the geometry factor: the tensile normal traction on the +y edge (docs/scenes.md §1),
    // else the largest traction magnitude.
    for (const auto& t : p.tractions)
        if (t.face_axis == 1 && t.face_sign > 0 && t.component == 1) p.sigma_nominal = t.value;
    if (p.sigma_nominal == 0)
        for (const auto& t : p.tractions)
            p.sigma_nominal = std::max(p.sigma_nominal, std::abs(t.value));
    if (p.sigma_nominal == 0) scene_fail(s, "load", "all tractions are zero");
    p.rings = rings_of(s, fem, p.geometry);

    StaticOptions& o = out.options;
    const double a = p.geometry.crack_length;
    o.degree = static_cast<unsigned>(fem.integer("degree", 2, 1, 4));
    o.coarse.h = fem.number("coarse_cell", a / 4, 0, std::min(p.geometry.Lx, p.geometry.Ly));
    const std::vector<long> levels = fem.integers("levels", {0, 1, 2, 3}, 0, 8);
    for (std::size_t i = 1; i < levels.size(); ++i)
        if (levels[i] <= levels[i - 1]) fem.fail("levels", "expected strictly increasing levels");
    o.levels.assign(levels.begin(), levels.end());
    o.tip_refinements = static_cast<unsigned>(fem.integer("tip_refinements", 6, 0, 20));
    o.tip_radius = fem.number("tip_radius", a / 2, 0, inf);
    o.linear_solver = fem.choice("linear_solver", "direct", {"direct", "cg"}) == "cg"
                          ? StaticOptions::LinearSolver::CG
                          : StaticOptions::LinearSolver::Direct;
    out.write_fields = fem.boolean("write_fields", true);
    fem.finish();
    return out;
}

DynamicSetup dynamic_setup(const Scene& s) {
    FemTable fem(s);
    DynamicSetup out;
    DynamicProblem& p = out.problem;
    p.name = s.info.name;
    p.geometry = geometry_of(s);
    p.material = material_of(s);
    Loads loads = loads_of(s, true);
    p.tractions = std::move(loads.tractions);
    p.dirichlet = std::move(loads.dirichlet);
    p.rings = rings_of(s, fem, p.geometry);

    DynamicOptions& o = out.options;
    o.degree = static_cast<unsigned>(fem.integer("degree", 2, 1, 4));
    const SlitRectangle& g = p.geometry;
    o.cell_sizes = fem.numbers("cell_sizes", {2e-3, 1e-3, 5e-4}, 0, std::min(g.Lx, g.Ly));
    for (std::size_t i = 1; i < o.cell_sizes.size(); ++i)
        if (o.cell_sizes[i] >= o.cell_sizes[i - 1])
            fem.fail("cell_sizes", "expected strictly decreasing cell sizes");
    // Uniform meshes with lines through the crack plane and the tip.
    for (const double h : o.cell_sizes)
        for (const double len :
             {g.crack_length, g.Lx - g.crack_length, g.crack_y - g.y0, g.y0 + g.Ly - g.crack_y}) {
            const double n = len / h;
            if (std::abs(n - std::round(n)) > 1e-6 * n)
                fem.fail("cell_sizes", fmt::format("cell size {} m does not divide the length {} m "
                                                   "(crack, ligament or a height)",
                                                   h, len));
        }
    const double default_end = s.solver.mode == Solver::Mode::Dynamic && s.solver.end_time > 0
                                   ? std::min(s.solver.end_time, 30e-6)
                                   : 30e-6;
    o.end_time = fem.number("end_time", default_end, 0, 1.0);
    o.sample_interval = fem.number("sample_interval", 0.1e-6, 0, o.end_time);
    const double n_samples = o.end_time / o.sample_interval;
    if (std::abs(n_samples - std::round(n_samples)) > 1e-6 * n_samples)
        fem.fail("sample_interval", "expected an interval that divides fem.end_time");
    o.dt_safety = fem.number("dt_safety", 0.9, 0, 1);
    o.dt_halving = fem.boolean("dt_halving", true);
    o.report_times = fem.numbers("report_times", {20e-6, 25e-6}, 0, o.end_time, false);
    o.field_interval = fem.number("field_interval", 0, 0, o.end_time, false);
    out.write_fields = fem.boolean("write_fields", true);
    fem.finish();
    out.K_f = s.material.K_f;
    out.G_c = s.material.G_c;
    return out;
}

} // namespace perisif::fem
