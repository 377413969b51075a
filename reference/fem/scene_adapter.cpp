// Scene → finite-element problem, and validation of the [fem] table (see scene_adapter.hpp).
#include "scene_adapter.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace perisif::fem {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

/// The [fem] table with typed, range-checked getters. Scene::fem_toml is the table after the
/// --set overrides, re-serialised, so its own line numbers mean nothing; the line of a key is
/// looked up in the scene file itself (0 when the key came from --set or is absent).
class FemTable {
public:
    explicit FemTable(const Scene& scene) : file_(scene.file) {
        try {
            table_ = toml::parse(scene.fem_toml);
        } catch (const toml::parse_error& e) {
            throw SceneError(file_, 0, "fem", std::string(e.description()));
        }
        try {
            const toml::table original = toml::parse_file(scene.file);
            if (const toml::table* t = original["fem"].as_table()) {
                table_line_ = static_cast<int>(t->source().begin.line);
                // A key's line counts only while its value is still the file's: a value set by
                // --set has no line (reported as line 0).
                for (const auto& [k, node] : *t) {
                    const toml::node* now = table_.get(k.str());
                    if (now && text_of(*now) == text_of(node))
                        lines_[std::string(k.str())] = static_cast<int>(node.source().begin.line);
                }
            }
        } catch (const std::exception&) {
            // No readable file (a scene parsed from a string): report without line numbers.
        }
    }

    [[noreturn]] void fail(const std::string& k, const std::string& what) const {
        const auto it = lines_.find(k);
        const int line = it != lines_.end() ? it->second : has(k) ? 0 : table_line_;
        throw SceneError(file_, line, "fem." + k, what);
    }
    bool has(const std::string& k) const { return table_.contains(k); }

    double number(const std::string& k, double def, double lo, double hi, bool lo_open = true) {
        read_.insert(k);
        if (!has(k)) return def;
        const toml::node& n = *table_.get(k);
        double v;
        if (auto d = n.value_exact<double>())
            v = *d;
        else if (auto i = n.value_exact<int64_t>())
            v = static_cast<double>(*i);
        else
            fail(k, "expected a number");
        check_range(k, v, lo, hi, lo_open);
        return v;
    }
    long integer(const std::string& k, long def, long lo, long hi) {
        read_.insert(k);
        if (!has(k)) return def;
        auto i = table_.get(k)->value_exact<int64_t>();
        if (!i) fail(k, "expected an integer");
        if (*i < lo || *i > hi)
            fail(k, fmt::format("expected an integer in [{}, {}], got {}", lo, hi, *i));
        return static_cast<long>(*i);
    }
    bool boolean(const std::string& k, bool def) {
        read_.insert(k);
        if (!has(k)) return def;
        auto b = table_.get(k)->value_exact<bool>();
        if (!b) fail(k, "expected true or false");
        return *b;
    }
    std::string choice(const std::string& k, const std::string& def,
                       const std::vector<std::string>& options) {
        read_.insert(k);
        if (!has(k)) return def;
        auto s = table_.get(k)->value_exact<std::string>();
        if (!s || std::find(options.begin(), options.end(), *s) == options.end())
            fail(k, fmt::format("expected one of \"{}\"", fmt::join(options, "\", \"")));
        return *s;
    }
    std::vector<double> numbers(const std::string& k, std::vector<double> def, double lo, double hi,
                                bool lo_open = true) {
        read_.insert(k);
        if (!has(k)) return def;
        const toml::array* a = table_.get(k)->as_array();
        if (!a || a->empty()) fail(k, "expected a non-empty array of numbers");
        std::vector<double> v;
        for (const auto& e : *a) {
            if (auto d = e.value_exact<double>())
                v.push_back(*d);
            else if (auto i = e.value_exact<int64_t>())
                v.push_back(static_cast<double>(*i));
            else
                fail(k, "expected an array of numbers");
            check_range(k, v.back(), lo, hi, lo_open);
        }
        return v;
    }
    std::vector<long> integers(const std::string& k, std::vector<long> def, long lo, long hi) {
        read_.insert(k);
        if (!has(k)) return def;
        const toml::array* a = table_.get(k)->as_array();
        if (!a || a->empty()) fail(k, "expected a non-empty array of integers");
        std::vector<long> v;
        for (const auto& e : *a) {
            auto i = e.value_exact<int64_t>();
            if (!i) fail(k, "expected an array of integers");
            if (*i < lo || *i > hi)
                fail(k, fmt::format("expected integers in [{}, {}], got {}", lo, hi, *i));
            v.push_back(static_cast<long>(*i));
        }
        return v;
    }
    /// Every key present but never read is an error (a misspelt key must not be ignored).
    void finish() const {
        for (const auto& [k, node] : table_) {
            const std::string name(k.str());
            if (!read_.count(name))
                fail(name, fmt::format("unknown key; known keys of this program's [fem] table: {}",
                                       fmt::join(read_, ", ")));
        }
    }

private:
    static std::string text_of(const toml::node& n) {
        std::ostringstream os;
        n.visit([&os](const auto& x) { os << x; });
        return os.str();
    }
    void check_range(const std::string& k, double v, double lo, double hi, bool lo_open) const {
        if (!std::isfinite(v) || v < lo || v > hi || (lo_open && v == lo))
            fail(k, fmt::format("expected a value in {}{}, {}], got {}", lo_open ? "(" : "[", lo,
                                hi, v));
    }

    std::string file_;
    toml::table table_;
    int table_line_ = 0;
    std::map<std::string, int> lines_;
    std::set<std::string> read_;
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
    r.sides = fem.numbers("contours", def, 0, inf);
    if (r.sides.empty())
        fem.fail("contours", "missing; give fem.contours or enable [jintegral] with contours");
    r.ring_width = fem.number("ring_width", 0.5, 0, 1);
    const Point2 tip = g.tip();
    for (const double side : r.sides) {
        const double h = side / 2;
        if (tip[0] - h <= g.x0 || tip[0] + h >= g.x0 + g.Lx || tip[1] - h <= g.y0 ||
            tip[1] + h >= g.y0 + g.Ly) {
            const std::string what =
                fmt::format("the ring of side {} m around the tip ({}, {}) leaves the body", side,
                            tip[0], tip[1]);
            if (fem.has("contours")) fem.fail("contours", what);
            scene_fail(s, "jintegral.contours", what);
        }
    }
    return r;
}

} // namespace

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
    // σ of the geometry factor: the tensile normal traction on the +y edge (cases.md §1), else the
    // largest traction magnitude.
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
    o.coarse_cell = fem.number("coarse_cell", a / 4, 0, std::min(p.geometry.Lx, p.geometry.Ly));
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
    return out;
}

} // namespace perisif::fem
