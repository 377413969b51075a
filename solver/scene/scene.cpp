// Scene parsing and validation: one reader per table, each through a Section (scene/section.hpp),
// which records what it read, fills in the defaults, writes the resolved scene and reports
// errors as "file:line: key: expected ...".
#include "scene/scene.hpp"
#include "scene/section.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "mechanics/elastic.hpp"

namespace perisif {

SceneError::SceneError(std::string file, int line, std::string key, std::string message)
    : std::runtime_error(line > 0 ? fmt::format("{}:{}: {}: {}", file, line, key, message)
                                  : fmt::format("{}: {}: {}", file, key, message)),
      file_(std::move(file)), key_(std::move(key)), reason_(std::move(message)), line_(line) {}

double Profile::operator()(double t) const {
    switch (kind) {
    case Kind::Step:
        return t >= 0 ? 1.0 : 0.0;
    case Kind::Ramp:
        return t > 0 ? t / t0 : 0.0;
    case Kind::RampHold:
        return t > 0 ? std::min(t / t0, 1.0) : 0.0;
    case Kind::Table: {
        if (t <= table.front()[0]) return table.front()[1];
        if (t >= table.back()[0]) return table.back()[1];
        auto it =
            std::upper_bound(table.begin(), table.end(), t,
                             [](double v, const std::array<double, 2>& p) { return v < p[0]; });
        const auto& b = *it;
        const auto& a = *(it - 1);
        return a[1] + (b[1] - a[1]) * (t - a[0]) / (b[0] - a[0]);
    }
    }
    return 0.0;
}

const ParticleSet* Scene::find_set(const std::string& name) const {
    for (const auto& s : sets)
        if (s.name == name) return &s;
    return nullptr;
}
const Notch* Scene::find_notch(const std::string& name) const {
    for (const auto& n : geometry.notches)
        if (n.name == name) return &n;
    return nullptr;
}

Elastic elastic_constants(const Material& mat, const Discretization& disc) {
    Elastic c{};
    const double E = mat.E, nu = mat.nu;
    const bool stress = disc.dimension == 2 && disc.plane == Discretization::Plane::Stress;
    // The 3D constants (also those of plane strain), then the in-plane ones of the scene's plane.
    const mechanics::Lame lame = mechanics::in_plane_lame({E, nu, true});
    const mechanics::Material in_plane{{E, nu, !stress}, mat.rho};
    c.K = mechanics::bulk_modulus(E, nu);
    c.mu = lame.mu;
    c.lambda = lame.lambda;
    // docs/theory.md §1: plane strain κ' = K + μ/3 = λ + μ; plane stress κ' = E / (2(1 − ν)).
    c.kappa2d = stress ? E / (2 * (1 - nu)) : c.K + c.mu / 3;
    c.E_prime = mechanics::effective_modulus(in_plane.elastic);
    // Dilatational speed from the in-plane P-wave modulus λ + 2μ (plane strain, 3D) or
    // E/(1 − ν²) (plane stress: the plate speed); Rayleigh speed from its root (mechanics).
    const mechanics::WaveSpeeds w = mechanics::wave_speeds(in_plane);
    c.c_d = w.c_d;
    c.c_s = w.c_s;
    c.c_R = w.c_R;
    return c;
}

namespace {

using namespace scene_reader;

constexpr double inf = std::numeric_limits<double>::infinity();

int axis_of(Section& s, const std::string& k, std::optional<std::string> def, int dim) {
    const int a = s.choice<int>(k, def, {{"x", 0}, {"y", 1}, {"z", 2}});
    if (a >= dim) s.fail(k, fmt::format("'{}' is not a direction of a {}D scene", "xyz"[a], dim));
    return a;
}

Vec3 vec(const std::vector<double>& v, double fill = 0) {
    return {v.size() > 0 ? v[0] : fill, v.size() > 1 ? v[1] : fill, v.size() > 2 ? v[2] : fill};
}

/// Split "a.b[2].c" into path elements; array indices are their own elements.
struct PathElem {
    std::string key;
    std::optional<std::size_t> index;
};
std::vector<PathElem> split_path(const std::string& path) {
    std::vector<PathElem> out;
    std::stringstream ss(path);
    std::string part;
    while (std::getline(ss, part, '.')) {
        PathElem e;
        const auto br = part.find('[');
        if (br != std::string::npos && part.back() == ']') {
            e.key = part.substr(0, br);
            e.index = std::stoul(part.substr(br + 1, part.size() - br - 2));
        } else {
            e.key = part;
        }
        if (e.key.empty()) throw std::invalid_argument("empty key");
        out.push_back(e);
    }
    return out;
}

void apply_override(toml::table& root, const Override& o, const std::string& file) {
    const std::string label = "--set " + o.key + "=" + o.value;
    std::vector<PathElem> path;
    try {
        path = split_path(o.key);
    } catch (const std::exception&) {
        throw SceneError(file, 0, o.key, fmt::format("{}: malformed key path", label));
    }
    toml::table parsed;
    try {
        parsed = toml::parse("v = " + o.value, std::string_view(label));
    } catch (const toml::parse_error&) {
        // A bare word is taken as a string: --set material.influence=constant.
        parsed = toml::table{{"v", o.value}};
    }
    toml::table* t = &root;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
        toml::node* n = t->get(path[i].key);
        if (!n) n = &t->insert_or_assign(path[i].key, toml::table{}).first->second;
        if (path[i].index) {
            toml::array* a = n->as_array();
            if (!a || *path[i].index >= a->size())
                throw SceneError(file, 0, o.key,
                                 fmt::format("{}: names no key (no element {} of '{}')", label,
                                             *path[i].index, path[i].key));
            n = &(*a)[*path[i].index];
        }
        t = n->as_table();
        if (!t)
            throw SceneError(file, 0, o.key,
                             fmt::format("{}: '{}' is not a table", label, path[i].key));
    }
    t->insert_or_assign(path.back().key, *parsed.get("v"));
}

void check_box_inside(Section& s, const std::string& k, const Vec2& p, const Geometry& g) {
    const double tol = 1e-12 * std::max(g.size[0], g.size[1]);
    for (int a = 0; a < 2; ++a)
        if (p[a] < g.origin[a] - tol || p[a] > g.origin[a] + g.size[a] + tol)
            s.fail(k, fmt::format("point ({}, {}) lies outside the body [{}, {}] × [{}, {}]", p[0],
                                  p[1], g.origin[0], g.origin[0] + g.size[0], g.origin[1],
                                  g.origin[1] + g.size[1]));
}

bool segments_cross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
    auto orient = [](const Vec2& p, const Vec2& q, const Vec2& r) {
        return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
    };
    const double d1 = orient(c, d, a), d2 = orient(c, d, b), d3 = orient(a, b, c),
                 d4 = orient(a, b, d);
    return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 * d2 < 0 && d3 * d4 < 0;
}

// One reader per section, called by read() in the order the sections depend on each other:
// the dimension fixes the length of every coordinate array, the geometry bounds the spacing and
// the horizon, the sets name what the loads and the fracture table refer to.

void read_info(Section& top, Scene& sc) {
    Section s = top.table("scene");
    sc.info.name = s.string("name", std::nullopt);
    sc.info.description = s.string("description", std::string{});
    s.finish();
}

/// [geometry]: the body's box and its notches.
void read_geometry(Section& top, Scene& sc) {
    const std::size_t dim = static_cast<std::size_t>(sc.discretization.dimension);
    Geometry& g = sc.geometry;
    Section s = top.table("geometry");
    g.size = vec(s.numbers("size", std::nullopt, dim, dim));
    for (std::size_t a = 0; a < dim; ++a)
        if (!(g.size[a] > 0)) s.fail("size", "expected positive lengths (m)");
    g.origin = vec(s.numbers("origin", std::vector<double>(dim, 0.0), dim, dim));
    s.each("notch", [&](Section& n, std::size_t i) {
        Notch notch;
        notch.name = n.string("name", fmt::format("notch{}", i));
        const auto a = n.numbers("start", std::nullopt, 2, 2);
        const auto b = n.numbers("end", std::nullopt, 2, 2);
        notch.start = {a[0], a[1]};
        notch.end = {b[0], b[1]};
        check_box_inside(n, "start", notch.start, g);
        check_box_inside(n, "end", notch.end, g);
        if (std::hypot(b[0] - a[0], b[1] - a[1]) <= 0)
            n.fail("end", "the notch has zero length");
        const std::string tips = n.choice<std::string>(
            "tips", "end", {{"start", "start"}, {"end", "end"}, {"both", "both"}});
        notch.tip_at_start = tips != "end";
        notch.tip_at_end = tips != "start";
        notch.mode = n.choice<Notch::Mode>("mode", "delete_and_cut",
                                           {{"delete_and_cut", Notch::Mode::DeleteAndCut},
                                            {"cut_only", Notch::Mode::CutOnly}});
        for (const auto& other : g.notches) {
            if (other.name == notch.name) n.fail("name", "a notch of this name exists already");
            if (segments_cross(other.start, other.end, notch.start, notch.end))
                n.fail("end",
                       fmt::format("notch '{}' crosses notch '{}'", notch.name, other.name));
        }
        g.notches.push_back(notch);
    });
    s.finish();
}

/// [discretization] after its dimension and the geometry: spacing, horizon, plane, slab layers.
void read_lattice(Section& sd, Scene& sc) {
    Discretization& d = sc.discretization;
    const Geometry& g = sc.geometry;
    const double min_size = d.dimension == 2 ? std::min(g.size[0], g.size[1])
                                             : std::min({g.size[0], g.size[1], g.size[2]});
    d.dx = sd.number("dx", std::nullopt, 0, inf, true, "m");
    if (d.dx * 2 > min_size)
        sd.fail("dx", fmt::format("dx = {} m leaves fewer than 3 particles across the body "
                                  "(smallest side {} m)",
                                  d.dx, min_size));
    if (sd.has("m") && sd.has("delta"))
        sd.fail("delta", "give either m (= delta/dx) or delta, not both");
    if (sd.has("delta")) {
        d.delta = sd.number("delta", std::nullopt, 0, inf, true, "m");
        d.m = d.delta / d.dx;
        if (d.m < 1)
            sd.fail("delta", fmt::format("delta/dx = {} < 1: the horizon holds no neighbour", d.m));
    } else {
        d.m = sd.number("m", d.m, 1.0, 50.0);
        d.delta = d.m * d.dx;
    }
    if (d.delta >= 0.5 * min_size)
        sd.fail(sd.has("delta") ? "delta" : "m",
                fmt::format("horizon {} m is at least half the smallest side ({} m)", d.delta,
                            min_size));
    d.plane = sd.choice<Discretization::Plane>(
        "plane", "strain",
        {{"strain", Discretization::Plane::Strain}, {"stress", Discretization::Plane::Stress}});
    if (d.dimension == 3) {
        d.periodic_z = sd.boolean("periodic_z", d.periodic_z);
        const long derived = std::lround(g.size[2] / d.dx);
        d.layers_z = static_cast<int>(sd.integer("layers_z", std::max(derived, 1L), 1, 100000));
        // Offsets reach floor(δ/dx) layers each way; with fewer than 2·floor(δ/dx)+1 layers a
        // periodic slab would bond a particle to itself or one pair twice.
        const int reach = static_cast<int>(std::floor(d.m * (1 + 1e-10)));
        if (d.periodic_z && d.layers_z < 2 * reach + 1)
            sd.fail("layers_z",
                    fmt::format("a periodic slab needs at least 2·floor(δ/dx)+1 = {} layers so "
                                "that no particle bonds to itself, got {}",
                                2 * reach + 1, d.layers_z));
    }
}

/// [material]; `sd` is the [discretization] section, whose layers_z the partial-volume rule
/// constrains.
void read_material(Section& top, const Section& sd, Scene& sc) {
    const Discretization& d = sc.discretization;
    Material& mat = sc.material;
    Section s = top.table("material");
    mat.E = s.number("E", std::nullopt, 0, inf, true, "Pa");
    mat.nu = s.number("nu", std::nullopt, 0, 0.5, false);
    if (mat.nu >= 0.5) s.fail("nu", "expected ν < 0.5 (ν = 0.5 is incompressible)");
    mat.rho = s.number("rho", std::nullopt, 0, inf, true, "kg/m^3");
    if (s.has("K_f") && s.has("G_c")) s.fail("G_c", "give either K_f or G_c, not both");
    // plane-strain relation (docs/theory.md §2)
    const double Ep = mechanics::effective_modulus({mat.E, mat.nu, true});
    if (s.has("G_c")) {
        mat.G_c = s.number("G_c", std::nullopt, 0, inf, true, "J/m^2");
        mat.K_f = std::sqrt(mat.G_c * Ep);
    } else if (s.has("K_f")) {
        mat.K_f = s.number("K_f", std::nullopt, 0, inf, true, "Pa m^0.5");
        mat.G_c = mat.K_f * mat.K_f / Ep;
    }
    mat.influence = s.choice<Influence>(
        "influence", "inverse_length",
        {{"inverse_length", Influence::InverseLength}, {"constant", Influence::Constant}});
    // Default by measurement (docs/solver.md, "Partial volumes"): the deviatoric response to
    // a uniaxial strain along a lattice axis, against the classical one at m = 3, is
    // −0.5 % (linear rule), +2.4 % (exact) and 0 (isotropic) on the square lattice, and
    // −8.8 %, +1.0 % (250 bonds) and 0 (122 bonds) on the simple cubic one. 3D takes the
    // isotropic rule; 2D keeps LAMMPS' rule, the paper's, whose 0.5 % is below the scenes'
    // other errors (the quick campaign with the isotropic rule: docs/solver.md).
    mat.partial_volume =
        s.choice<PartialVolume>("partial_volume", d.dimension == 3 ? "isotropic" : "lammps",
                                {{"lammps", PartialVolume::Lammps},
                                 {"exact", PartialVolume::Exact},
                                 {"isotropic", PartialVolume::Isotropic},
                                 {"none", PartialVolume::None}});
    // Exact partial volumes bond to every layer whose cell the ball cuts: |k| < m + ½.
    if (mat.partial_volume == PartialVolume::Exact && d.dimension == 3 && d.periodic_z) {
        const int reach = static_cast<int>(std::ceil(d.m + 0.5 - 1e-10)) - 1;
        if (d.layers_z < 2 * reach + 1)
            sd.fail("layers_z",
                    fmt::format("a periodic slab with exact partial volumes needs at least "
                                "2·(ceil(δ/dx + ½) − 1) + 1 = {} layers, got {}",
                                2 * reach + 1, d.layers_z));
    }
    mat.position_aware =
        s.choice<bool>("dilatation", "lps", {{"lps", false}, {"position_aware", true}});
    mat.position_aware_deviatoric =
        s.choice<bool>("deviatoric", "lps", {{"lps", false}, {"position_aware", true}});
    if (mat.position_aware_deviatoric && !mat.position_aware)
        s.fail("deviatoric", "deviatoric = \"position_aware\" needs dilatation = "
                             "\"position_aware\" (its e_d = e − θ|ξ|/d needs θ = tr ε)");
    if (mat.position_aware_deviatoric && d.dimension == 3)
        s.fail("deviatoric", "deviatoric = \"position_aware\" is 2D only: in 3D the six "
                             "components of H_i cannot match the fifteen of the deviatoric "
                             "fourth moment");
    mat.linear_kinematics =
        s.choice<bool>("kinematics", "nonlinear", {{"nonlinear", false}, {"linear", true}});
    if (mat.linear_kinematics && mat.position_aware)
        s.fail("kinematics", "kinematics = \"linear\" is implemented for the LPS dilatation "
                             "only (dilatation = \"lps\")");
    mat.surface_correction =
        s.choice<SurfaceCorrection>("surface_correction", "none",
                                    {{"none", SurfaceCorrection::None},
                                     {"bond_count", SurfaceCorrection::BondCount},
                                     {"volume", SurfaceCorrection::Volume}});
    s.finish();
}

std::vector<std::string> set_names(const Scene& sc) {
    std::vector<std::string> names;
    for (const auto& s : sc.sets)
        names.push_back(s.name);
    return names;
}

/// Key `k` of section `s` names a set of the scene.
void require_set(const Section& s, const std::string& k, const std::string& name, const Scene& sc) {
    if (!sc.find_set(name))
        s.fail(k, fmt::format("no set named '{}'{}", name, suggestion(name, set_names(sc))));
}

/// [[set]]: the named particle sets the loads, constraints and fracture exclusions act on.
void read_sets(Section& top, Scene& sc) {
    const Discretization& d = sc.discretization;
    const std::size_t dim = static_cast<std::size_t>(d.dimension);
    const Geometry& g = sc.geometry;
    top.each("set", [&](Section& s, std::size_t) {
        ParticleSet ps;
        ps.name = s.string("name", std::nullopt);
        for (const auto& n : set_names(sc))
            if (n == ps.name) s.fail("name", fmt::format("a set named '{}' exists already", n));
        ps.kind = s.choice<ParticleSet::Kind>("kind", std::nullopt,
                                              {{"box", ParticleSet::Kind::Box},
                                               {"half_plane", ParticleSet::Kind::HalfPlane},
                                               {"face", ParticleSet::Kind::Face},
                                               {"notch_face", ParticleSet::Kind::NotchFace}});
        switch (ps.kind) {
        case ParticleSet::Kind::Box: {
            const double big = 1e300;
            ps.min = vec(s.numbers("min", std::vector<double>(dim, -big), dim, dim), -big);
            ps.max = vec(s.numbers("max", std::vector<double>(dim, big), dim, dim), big);
            for (std::size_t a = 0; a < dim; ++a) {
                if (ps.min[a] > ps.max[a]) s.fail("max", "expected max >= min in every direction");
                if (ps.max[a] < g.origin[a] || ps.min[a] > g.origin[a] + g.size[a])
                    s.fail("min", "the box does not intersect the body");
            }
            break;
        }
        case ParticleSet::Kind::Face: {
            std::vector<std::string> faces = {"-x", "+x", "-y", "+y"};
            if (dim == 3) faces.insert(faces.end(), {"-z", "+z"});
            const std::string f = s.string("face", std::nullopt);
            if (std::find(faces.begin(), faces.end(), f) == faces.end())
                s.fail("face", fmt::format("unknown face '{}'{}; known: {}", f,
                                           suggestion(f, faces), join(faces)));
            ps.face_axis = f[1] - 'x';
            ps.face_sign = f[0] == '-' ? -1 : 1;
            ps.layers = static_cast<int>(s.integer("layers", 1, 1, 1000000));
            const double big = 1e300;
            ps.min = vec(s.numbers("min", std::vector<double>(dim, -big), dim, dim), -big);
            ps.max = vec(s.numbers("max", std::vector<double>(dim, big), dim, dim), big);
            for (std::size_t a = 0; a < dim; ++a)
                if (ps.min[a] > ps.max[a]) s.fail("max", "expected max >= min in every direction");
            break;
        }
        case ParticleSet::Kind::HalfPlane: {
            ps.point = vec(s.numbers("point", std::nullopt, dim, dim));
            ps.normal = vec(s.numbers("normal", std::nullopt, dim, dim));
            if (std::hypot(ps.normal[0], ps.normal[1], ps.normal[2]) == 0)
                s.fail("normal", "expected a non-zero normal");
            break;
        }
        case ParticleSet::Kind::NotchFace: {
            ps.notch = s.string("notch", std::nullopt);
            if (!sc.find_notch(ps.notch)) {
                std::vector<std::string> names;
                for (const auto& n : g.notches)
                    names.push_back(n.name);
                s.fail("notch",
                       fmt::format("no notch named '{}'{}", ps.notch, suggestion(ps.notch, names)));
            }
            ps.side = s.choice<ParticleSet::Side>("side", "both",
                                                  {{"upper", ParticleSet::Side::Upper},
                                                   {"lower", ParticleSet::Side::Lower},
                                                   {"both", ParticleSet::Side::Both}});
            if (s.has("range")) {
                const auto r = s.numbers("range", std::nullopt, 2, 2);
                const Notch* n = sc.find_notch(ps.notch);
                const double len = std::hypot(n->end[0] - n->start[0], n->end[1] - n->start[1]);
                if (r[0] < 0 || r[1] > len * (1 + 1e-12) || r[0] >= r[1])
                    s.fail("range",
                           fmt::format("expected 0 <= from < to <= notch length {} m", len));
                ps.range = std::array<double, 2>{r[0], r[1]};
            }
            break;
        }
        }
        sc.sets.push_back(ps);
    });
}

/// [[load]]: velocities, tractions, crack-face pressures and constraints on named sets.
void read_loads(Section& top, Scene& sc) {
    const Discretization& d = sc.discretization;
    top.each("load", [&](Section& s, std::size_t) {
        Load l;
        l.set = s.string("set", std::nullopt);
        require_set(s, "set", l.set, sc);
        l.kind = s.choice<Load::Kind>("kind", std::nullopt,
                                      {{"velocity", Load::Kind::Velocity},
                                       {"traction", Load::Kind::Traction},
                                       {"pressure", Load::Kind::Pressure},
                                       {"symmetry", Load::Kind::Symmetry},
                                       {"fixed", Load::Kind::Fixed}});
        const bool needs_value = l.kind == Load::Kind::Velocity || l.kind == Load::Kind::Traction ||
                                 l.kind == Load::Kind::Pressure;
        if (l.kind == Load::Kind::Velocity || l.kind == Load::Kind::Traction ||
            l.kind == Load::Kind::Symmetry)
            l.component = axis_of(s, "component", std::nullopt, d.dimension);
        if (needs_value) l.value = s.number("value", std::nullopt, -inf, inf);
        if (l.kind == Load::Kind::Traction) {
            const std::string face = s.choice<std::string>("face", std::nullopt,
                                                           {{"+x", "+x"},
                                                            {"-x", "-x"},
                                                            {"+y", "+y"},
                                                            {"-y", "-y"},
                                                            {"+z", "+z"},
                                                            {"-z", "-z"}});
            l.face_sign = face[0] == '+' ? 1 : -1;
            l.face_axis = face[1] - 'x';
            if (l.face_axis >= d.dimension) s.fail("face", "not a face of this body");
        }
        if (l.kind == Load::Kind::Pressure &&
            sc.find_set(l.set)->kind != ParticleSet::Kind::NotchFace)
            s.fail("set", "a pressure load acts on a notch_face set");
        if (needs_value) {
            l.profile.kind = s.choice<Profile::Kind>("profile", "step",
                                                     {{"step", Profile::Kind::Step},
                                                      {"ramp", Profile::Kind::Ramp},
                                                      {"ramp_hold", Profile::Kind::RampHold},
                                                      {"table", Profile::Kind::Table}});
            if (l.profile.kind == Profile::Kind::Ramp || l.profile.kind == Profile::Kind::RampHold)
                l.profile.t0 = s.number("t0", std::nullopt, 0, inf, true, "s");
            if (l.profile.kind == Profile::Kind::Table) {
                l.profile.table = s.pairs("table");
                if (l.profile.table.size() < 2)
                    s.fail("table", "expected at least two [t, f] rows");
                for (std::size_t i = 1; i < l.profile.table.size(); ++i)
                    if (!(l.profile.table[i][0] > l.profile.table[i - 1][0]))
                        s.fail(
                            "table",
                            fmt::format("times must increase strictly: row {} has t = {} after {}",
                                        i, l.profile.table[i][0], l.profile.table[i - 1][0]));
            }
        }
        sc.loads.push_back(l);
    });
}

void read_fracture(Section& top, Scene& sc) {
    const Material& mat = sc.material;
    Section s = top.table("fracture");
    Fracture& f = sc.fracture;
    f.enabled = s.boolean("enabled", f.enabled);
    f.rule = s.choice<StretchRule>("critical_stretch", "paper",
                                   {{"paper", StretchRule::Paper},
                                    {"bond_based_2d", StretchRule::BondBased2D},
                                    {"osb_2d", StretchRule::OSB2D},
                                    {"osb_3d", StretchRule::OSB3D},
                                    {"given", StretchRule::Given}});
    if (f.rule == StretchRule::Given)
        f.s0 = s.number("s0", std::nullopt, 0, 1, true);
    else if (f.enabled && !(mat.G_c > 0))
        s.fail("critical_stretch", "a toughness rule needs material.K_f or material.G_c");
    f.tip_weakening = s.number("tip_weakening", f.tip_weakening, 0, 1, true);
    f.stretch_scale = s.number("stretch_scale", f.stretch_scale, 0, 100, true);
    f.no_fail_sets = s.strings("no_fail", {});
    for (const auto& n : f.no_fail_sets)
        require_set(s, "no_fail", n, sc);
    s.finish();
}

void read_solver(Section& top, Scene& sc) {
    Solver& so = sc.solver;
    Section s = top.table("solver");
    so.mode = s.choice<Solver::Mode>(
        "mode", "dynamic",
        {{"dynamic", Solver::Mode::Dynamic}, {"quasi_static", Solver::Mode::QuasiStatic}});
    so.safety = s.number("safety", so.safety, 0, 2, true);
    so.dt = s.optional_number("dt", 0, inf, true, "s");
    // One scene can serve both modes (--set solver.mode=...): the other mode's keys are
    // accepted and ignored.
    const bool dynamic = so.mode == Solver::Mode::Dynamic;
    if (dynamic && s.has("end_time") == s.has("steps"))
        s.fail(s.has("steps") ? "steps" : "end_time",
               "a dynamic run needs exactly one of end_time (s) or steps");
    if (s.has("end_time") || dynamic) {
        if (s.has("end_time"))
            so.end_time = s.number("end_time", std::nullopt, 0, inf, true, "s");
        else
            so.steps = s.integer("steps", std::nullopt, 1, 1000000000L);
    } else if (s.has("steps")) {
        so.steps = s.integer("steps", std::nullopt, 1, 1000000000L);
    }
    if (!dynamic) {
        so.load_increment = s.number("load_increment", std::nullopt, 0, inf, true);
        so.load_steps = s.integer("load_steps", std::nullopt, 1, 1000000L);
    } else {
        if (s.has("load_increment"))
            so.load_increment = s.number("load_increment", std::nullopt, 0, inf, true);
        if (s.has("load_steps"))
            so.load_steps = s.integer("load_steps", std::nullopt, 1, 1000000L);
    }
    so.stop_at_initiation = s.boolean("stop_at_initiation", so.stop_at_initiation);
    so.fire_tolerance = s.number("fire_tolerance", so.fire_tolerance, 0, 1, true);
    so.fire_max_iterations =
        s.integer("fire_max_iterations", so.fire_max_iterations, 1, 100000000L);
    s.finish();
}

void read_jintegral(Section& top, Scene& sc) {
    const Discretization& d = sc.discretization;
    const Geometry& g = sc.geometry;
    Section s = top.table("jintegral");
    JIntegral& j = sc.jintegral;
    j.enabled = s.boolean("enabled", j.enabled);
    if (j.enabled) {
        // Below 2δ the contour's own particles have horizons that reach the tip, so J loses
        // path independence; the contour-size study (verification/studies/contour_size.cpp) lowers the bound.
        j.min_side_over_delta = s.number("min_side_over_delta", j.min_side_over_delta, 1.0, 1e3);
        j.contours = s.numbers("contours", std::vector<double>{5 * d.delta}, 1, 32);
        for (double c : j.contours) {
            if (c < j.min_side_over_delta * d.delta * (1 - 1e-12))
                s.fail("contours",
                       fmt::format("contour side {} m is smaller than {}δ = {} m", c,
                                   j.min_side_over_delta, j.min_side_over_delta * d.delta));
            if (c >= std::min(g.size[0], g.size[1])) // in plane: a 3D slab may be thin in z
                s.fail(
                    "contours",
                    fmt::format("contour side {} m does not fit in the body (smallest in-plane "
                                "side {} m)",
                                c, std::min(g.size[0], g.size[1])));
        }
        j.interval = s.integer("interval", j.interval, 1, 1000000000L);
        j.damage_threshold = s.number("damage_threshold", j.damage_threshold, 0, 1, true);
        const auto rp =
            s.numbers("reference_point", std::vector<double>{g.origin[0], g.origin[1]}, 2, 2);
        j.reference_point = {rp[0], rp[1]};
        j.skin_correction = s.boolean("skin_correction", j.skin_correction);
        j.align_with_crack = s.boolean("align_with_crack", j.align_with_crack);
        std::string def = g.notches.empty() ? std::string{} : g.notches.front().name;
        j.notch = s.string("notch", def);
        if (!sc.find_notch(j.notch))
            s.fail("notch", fmt::format("no notch named '{}'", j.notch));
    }
    s.finish();
}

void read_absorbing(Section& top, Scene& sc) {
    const Discretization& d = sc.discretization;
    const Geometry& g = sc.geometry;
    const Solver& so = sc.solver;
    Section s = top.table("absorbing");
    Absorbing& a = sc.absorbing;
    a.enabled = s.boolean("enabled", a.enabled);
    if (a.enabled) {
        if (so.mode != Solver::Mode::Dynamic)
            s.fail("enabled", "absorbing layers damp velocities: dynamic runs only");
        a.faces = s.strings("faces", a.faces);
        const std::vector<std::string> known = {"-x", "+x", "-y", "+y"};
        if (a.faces.empty()) s.fail("faces", "expected at least one face");
        double smallest = inf; // the band may fill at most half the body across its face
        for (const auto& f : a.faces) {
            if (std::find(known.begin(), known.end(), f) == known.end())
                s.fail("faces", fmt::format("unknown face '{}'{}; known: {}", f,
                                            suggestion(f, known), join(known)));
            smallest = std::min(smallest, g.size[f[1] == 'x' ? 0 : 1]);
        }
        a.thickness = s.number("thickness", std::nullopt, 0, 0.5 * smallest, true, "m");
        if (a.thickness < 2 * d.delta * (1 - 1e-12)) // 2δ itself, whatever its last bit
            s.fail("thickness", fmt::format("expected at least 2δ = {} m (a thinner band "
                                            "reflects like a step), got {} m",
                                            2 * d.delta, a.thickness));
        using P = Absorbing::Profile;
        a.profile = s.choice<P>("profile", "graded", {{"graded", P::Graded}, {"impedance", P::Impedance}});
        if (a.profile == Absorbing::Profile::Graded) {
            a.reflection = s.number("reflection", a.reflection, 0, 1, true);
            if (a.reflection >= 1) s.fail("reflection", "expected a value below 1");
        } else if (s.has("reflection")) {
            s.fail("reflection", "an impedance band is sized by the wave speeds, not by a "
                                 "reflection target: remove the key or use profile = \"graded\"");
        }
    }
    s.finish();
}

void read_output(Section& top, Scene& sc) {
    Section s = top.table("output");
    Output& o = sc.output;
    o.field_interval = s.integer("field_interval", o.field_interval, 0, 1000000000L);
    o.history_interval = s.integer("history_interval", o.history_interval, 1, 1000000000L);
    o.checkpoint_interval =
        s.integer("checkpoint_interval", o.checkpoint_interval, 0, 1000000000L);
    const std::vector<std::string> known = {"displacement", "velocity",  "damage",
                                            "stress",       "von_mises", "pressure",
                                            "hoop_stress",  "bond_ratio"};
    o.fields = s.strings("fields", known);
    for (const auto& f : o.fields)
        if (std::find(known.begin(), known.end(), f) == known.end())
            s.fail("fields", fmt::format("unknown field '{}'{}; known: {}", f,
                                         suggestion(f, known), join(known)));
    s.finish();
}

/// Tables owned by other programs (the deal.II references, the campaign): kept verbatim in the
/// resolved scene; their owners read them from Scene::source with their own Section
/// (scene_reader::OwnedTable).
void read_pass_through(Section& top, const toml::table& root, toml::table& resolved) {
    for (const char* owned : {"fem", "verification"}) {
        if (const toml::node* n = root.get(owned)) {
            top.table(owned); // marks the key as known (a table, or the error says so)
            resolved.insert_or_assign(owned, *n);
        }
    }
}

/// Every --set override must name a key the readers know (read or defaulted) or a pass-through.
void check_overrides(const Context& ctx, const std::vector<Override>& overrides) {
    const std::string& file = ctx.file;
    for (const auto& o : overrides) {
        const std::string first = o.key.substr(0, o.key.find_first_of(".["));
        if (first == "fem" || first == "verification") continue;
        std::string normalized = o.key;
        if (!ctx.read_keys.count(normalized)) {
            std::vector<std::string> known(ctx.read_keys.begin(), ctx.read_keys.end());
            throw SceneError(file, 0, o.key,
                             fmt::format("--set {}={}: names no key of the scene{}", o.key, o.value,
                                         suggestion(o.key, known)));
        }
    }
}

/// key path → "--set key=value", the label an error about an overridden value carries.
std::map<std::string, std::string> override_labels(const std::vector<Override>& overrides) {
    std::map<std::string, std::string> labels;
    for (const auto& o : overrides)
        labels[o.key] = "--set " + o.key + "=" + o.value;
    return labels;
}

Scene read(const toml::table& root, const std::string& file,
           const std::vector<Override>& overrides) {
    Context ctx{file, {}, override_labels(overrides)};
    toml::table resolved;
    Section top(ctx, &root, resolved, "");
    Scene sc;
    sc.file = file;

    read_info(top, sc);
    Section sd = top.table("discretization");
    sc.discretization.dimension = static_cast<int>(sd.integer("dimension", 2, 2, 3));
    read_geometry(top, sc);
    read_lattice(sd, sc);
    sd.finish();
    read_material(top, sd, sc);
    read_sets(top, sc);
    read_loads(top, sc);
    read_fracture(top, sc);
    read_solver(top, sc);
    read_jintegral(top, sc);
    read_absorbing(top, sc);
    read_output(top, sc);
    read_pass_through(top, root, resolved);
    top.finish();
    check_overrides(ctx, overrides);

    std::ostringstream os;
    os << resolved;
    sc.resolved_toml = os.str();
    return sc;
}

} // namespace

Scene parse_scene(const std::string& text, const std::string& file_label,
                  const std::vector<Override>& overrides) {
    toml::table root;
    try {
        root = toml::parse(text, std::string_view(file_label));
    } catch (const toml::parse_error& e) {
        throw SceneError(file_label, static_cast<int>(e.source().begin.line), "(syntax)",
                         std::string(e.description()));
    }
    for (const auto& o : overrides)
        apply_override(root, o, file_label);
    Scene sc = read(root, file_label, overrides);
    // The parsed tree, with its source positions (a moved table keeps them; a copy would not),
    // for the programs that read the tables the solver passes through.
    auto src = std::make_shared<SceneSource>();
    src->file = file_label;
    src->overrides = override_labels(overrides);
    src->root = std::move(root);
    sc.source = std::move(src);
    return sc;
}

namespace scene_reader {

OwnedTable::OwnedTable(const Scene& scene, const std::string& path) : source_(scene.source) {
    const SceneSource* src = source_.get();
    ctx_.file = src ? src->file : scene.file;
    if (src) ctx_.overrides = src->overrides;
    const toml::table* t = src ? &src->root : nullptr;
    std::string at;
    std::size_t b = 0;
    while (t && b <= path.size()) {
        const std::size_t e = std::min(path.find('.', b), path.size());
        const std::string k = path.substr(b, e - b);
        const toml::node* n = t->get(k);
        at = at.empty() ? k : at + "." + k;
        if (n && !n->is_table())
            throw SceneError(ctx_.file, static_cast<int>(n->source().begin.line), at,
                             "expected a table [" + at + "]");
        t = n ? n->as_table() : nullptr;
        b = e + 1;
    }
    section_.emplace(ctx_, t, out_, path);
}

} // namespace scene_reader

Scene load_scene(const std::filesystem::path& file, const std::vector<Override>& overrides) {
    std::ifstream in(file);
    if (!in) throw SceneError(file.string(), 0, "(file)", "cannot open the scene file for reading");
    std::stringstream ss;
    ss << in.rdbuf();
    return parse_scene(ss.str(), file.string(), overrides);
}

} // namespace perisif
