#include "verification/cases/case_support.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <filesystem>

#include <fmt/format.h>

#include "mechanics/kink.hpp"
#include "perisif/build_info.hpp"

namespace perisif::verification {

namespace fs = std::filesystem;

const RunOutcome* get(const Runs& runs, const std::string& name) {
    auto it = runs.find(name);
    return it != runs.end() && it->second.ok ? &it->second : nullptr;
}

std::vector<double> col(const RunOutcome& r, const std::string& name) {
    return r.history().column(name);
}

double slope(const std::vector<double>& x, const std::vector<double>& y, bool origin) {
    const std::size_t n = x.size();
    if (n == 0) return NAN;
    double mx = 0, my = 0;
    if (!origin) {
        mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
        my = std::accumulate(y.begin(), y.end(), 0.0) / n;
    }
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < n; ++i)
        sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
    return sxx > 0 ? sxy / sxx : NAN;
}

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
    LineFit f;
    const std::size_t n = x.size();
    if (n < 2) return f;
    f.slope = slope(x, y, false);
    if (n < 3 || !std::isfinite(f.slope)) return f;
    const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
    const double my = std::accumulate(y.begin(), y.end(), 0.0) / n;
    double sxx = 0, ssr = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double r = y[i] - my - f.slope * (x[i] - mx);
        sxx += (x[i] - mx) * (x[i] - mx), ssr += r * r;
    }
    f.slope_error = std::sqrt(ssr / double(n - 2) / sxx);
    return f;
}

double load_value(const Scene& s, Load::Kind kind) {
    for (const Load& l : s.loads)
        if (l.kind == kind) return l.value;
    throw std::runtime_error("scene " + s.file + " has no load of the kind a check needs");
}

double notch_length(const Scene& s) {
    if (s.geometry.notches.empty())
        throw std::runtime_error("scene " + s.file + " has no notch");
    const Notch& n = s.geometry.notches.front();
    return std::hypot(n.end[0] - n.start[0], n.end[1] - n.start[1]);
}

Elastic elastic(const Scene& s) {
    return elastic_constants(s.material, s.discretization);
}

std::string pd_name(const std::string& base, double dx, double m) {
    return fmt::format("{}_dx{:g}mm_m{:g}", base, dx * 1e3, m);
}

RunSpec pd(const std::string& base, const std::string& scene, double dx, double m,
           std::vector<Override> extra) {
    RunSpec r{pd_name(base, dx, m), RunSpec::Method::PD, scene, {}, dx, m};
    r.overrides = {{"discretization.dx", fmt::format("{:.17g}", dx)},
                   {"discretization.m", fmt::format("{:g}", m)}};
    for (auto& o : extra)
        r.overrides.push_back(o);
    return r;
}

const char* model_name(PdModel model) {
    return model == PdModel::Slab ? "3D periodic slab" : "2D plane strain";
}

std::vector<Override> slab_overrides(const std::string& scene, double dx, double m,
                                     const std::vector<Override>& extra) {
    std::vector<Override> at = {{"discretization.dx", fmt::format("{:.17g}", dx)},
                                {"discretization.m", fmt::format("{:g}", m)}};
    at.insert(at.end(), extra.begin(), extra.end());
    const Scene s = load_scene(fs::path(build_info::source_dir) / "verification" / "scenes" / scene, at);
    const int layers = 2 * int(std::floor(m * (1 + 1e-10))) + 1;
    const auto& g = s.geometry;
    std::vector<Override> o = {
        {"discretization.dimension", "3"},
        {"discretization.periodic_z", "true"},
        {"discretization.layers_z", fmt::format("{}", layers)},
        {"geometry.size", fmt::format("[{:.17g}, {:.17g}, {:.17g}]", g.size[0], g.size[1], layers * dx)},
        {"geometry.origin", fmt::format("[{:.17g}, {:.17g}, 0]", g.origin[0], g.origin[1])}};
    const auto v3 = [](const Vec3& v, double z) {
        return fmt::format("[{:.17g}, {:.17g}, {:.17g}]", v[0], v[1], z);
    };
    constexpr double big = 1e300; // the scene's own "unbounded"
    for (std::size_t i = 0; i < s.sets.size(); ++i) {
        const ParticleSet& ps = s.sets[i];
        const std::string k = fmt::format("set[{}].", i);
        if (ps.kind == ParticleSet::Kind::Box || ps.kind == ParticleSet::Kind::Face) {
            o.push_back({k + "min", v3(ps.min, -big)});
            o.push_back({k + "max", v3(ps.max, big)});
        } else if (ps.kind == ParticleSet::Kind::HalfPlane) {
            o.push_back({k + "point", v3(ps.point, 0)});
            o.push_back({k + "normal", v3(ps.normal, 0)});
        }
    }
    return o;
}

std::string pd_name_in(PdModel model, const std::string& base, double dx, double m) {
    return pd_name(model == PdModel::Slab ? base + "_3d" : base, dx, m);
}

RunSpec pd_in(PdModel model, const std::string& base, const std::string& scene, double dx, double m,
              std::vector<Override> extra) {
    if (model == PdModel::PlaneStrain) return pd(base, scene, dx, m, std::move(extra));
    // The slab's keys come from the scene as `extra` leaves it (a box size or a set bound in
    // extra is in them, given the z extent): extra's own value of such a key is dropped.
    std::vector<Override> o = slab_overrides(scene, dx, m, extra);
    const std::size_t slab_keys = o.size();
    for (const Override& e : extra)
        if (std::none_of(o.begin(), o.begin() + slab_keys, [&](const Override& s) { return s.key == e.key; }))
            o.push_back(e);
    return pd(base + "_3d", scene, dx, m, o);
}

std::optional<std::size_t> initiation_row(const RunOutcome& r, double dx) {
    const auto& len = r.history().column("tip/length");
    for (std::size_t i = 0; i < len.size(); ++i)
        if (len[i] >= dx * (1 - 1e-9)) return i;
    return std::nullopt;
}

std::vector<double> contour_sides(const RunOutcome& r) {
    std::vector<double> s;
    if (r.result.contains("jintegral") && r.result["jintegral"].contains("last"))
        for (const auto& c : r.result["jintegral"]["last"])
            s.push_back(c["side"].get<double>());
    return s;
}

std::vector<Override> edge_row_sets(const std::string& scene, double dx) {
    const Scene s = load_scene(std::filesystem::path(build_info::source_dir) / "verification" / "scenes" / scene,
                               {{"discretization.dx", fmt::format("{:.17g}", dx)}});
    const double y0 = s.geometry.origin[1], y1 = y0 + s.geometry.size[1];
    std::vector<Override> o;
    for (std::size_t i = 0; i < s.sets.size(); ++i) {
        const ParticleSet& ps = s.sets[i];
        if (ps.kind != ParticleSet::Kind::Box) continue;
        // (a row on a box face is inside it, as the scene selects it)
        if (ps.max[1] >= y1 && y1 - dx / 2 < ps.min[1] - 1e-6 * dx) // the top edge's box misses its row
            o.push_back({fmt::format("set[{}].min", i), fmt::format("[{:.17g}, {:.17g}]", ps.min[0], y1 - 0.75 * dx)});
        if (ps.min[1] <= y0 && y0 + dx / 2 > ps.max[1] + 1e-6 * dx) // the bottom edge's
            o.push_back({fmt::format("set[{}].max", i), fmt::format("[{:.17g}, {:.17g}]", ps.max[0], y0 + 0.75 * dx)});
    }
    return o;
}

void append(std::vector<CostPoint>& out, std::vector<CostPoint> more) {
    for (CostPoint& p : more)
        out.push_back(std::move(p));
}

std::vector<CostPoint> contour_points(const RunOutcome& r, const std::string& run,
                                      const std::string& quantity, const std::string& family,
                                      const Reference& ref, double ref_error,
                                      const std::function<double(std::size_t)>& error_of) {
    std::vector<CostPoint> out;
    const auto sides = contour_sides(r);
    for (std::size_t k = 0; k < sides.size(); ++k) {
        const std::string side = fmt::format("{:g} mm", sides[k] * 1e3);
        CostPoint p{quantity, run, fmt::format("{}, 2r = {}", family, side), error_of(k), ref, ref_error};
        p.options["contour 2r"] = side;
        out.push_back(p);
    }
    return out;
}

double k_over_sigma(const RunOutcome& r, std::size_t k, double sigma_unit) {
    const auto lf = col(r, "load_factor"), broken = col(r, "bonds_broken");
    const auto K = col(r, fmt::format("J/contour{}/K_I", k));
    const auto valid = col(r, fmt::format("J/contour{}/valid", k));
    std::vector<double> s, kk;
    for (std::size_t i = 0; i < lf.size(); ++i)
        if (lf[i] > 0 && broken[i] == 0 && valid[i] == 1)
            s.push_back(lf[i] * sigma_unit), kk.push_back(K[i]);
    return slope(s, kk, true);
}

/// An angle in [0°, 180°] from the crack's direction, folded into [0°, 90°] from the notch line
/// (the PD path angle's convention).
static double from_notch_line(double a) {
    return a > 90 ? 180 - a : a;
}

LefmInitiation lefm_initiation(const RunOutcome& fem) {
    LefmInitiation out;
    const auto it = fem.result.find("initiation");
    if (it == fem.result.end() || !it->value("reached", false)) return out;
    out.t = (*it)["t_init"].get<double>();
    out.angle_deg = from_notch_line(std::abs((*it)["theta_deg"].get<double>()));
    return out;
}

double lefm_kink_angle_at(const RunOutcome& fem, double t) {
    const std::size_t rings = fem.result["fem"]["ring_sides"].size();
    // K at t on each ring by linear interpolation of its samples, then the mean (as the deal.II
    // program forms its initiation).
    auto mean_at = [&](const char* component) {
        double sum = 0;
        for (std::size_t r = 0; r < rings; ++r) {
            const KHistory h = fem_k(fem, component, r);
            if (h.t.size() < 2 || t < h.t.front() || t > h.t.back()) return double(NAN);
            const std::size_t j = std::min<std::size_t>(
                h.t.size() - 1, std::size_t(std::upper_bound(h.t.begin(), h.t.end(), t) - h.t.begin()));
            const double w = (t - h.t[j - 1]) / (h.t[j] - h.t[j - 1]);
            sum += (1 - w) * h.K[j - 1] + w * h.K[j];
        }
        return rings ? sum / double(rings) : double(NAN);
    };
    return from_notch_line(
        std::abs(mechanics::max_hoop_stress(mean_at("K_I"), mean_at("K_II")).theta) * 180 / kPi);
}

CrackPath kalthoff_path(const RunOutcome& r, double dx) {
    CrackPath p;
    const auto t = col(r, "time"), len = col(r, "tip/length"), x = col(r, "tip/x"),
               y = col(r, "tip/y");
    const std::size_t i0 = initiation_row(r, dx).value_or(t.size());
    if (i0 < t.size()) p.t_init = t[i0];
    std::vector<double> px, py, tt, ll;
    for (std::size_t i = i0; i < t.size(); ++i) {
        if (len[i] <= 0.020) px.push_back(x[i]), py.push_back(y[i]);
        const bool near_edge = x[i] > 0.1 - 6 * dx || y[i] > 0.1 - 6 * dx;
        if (!near_edge) tt.push_back(t[i]), ll.push_back(len[i]);
    }
    if (px.size() >= 2) {
        const double mx = std::accumulate(px.begin(), px.end(), 0.0) / px.size();
        const double my = std::accumulate(py.begin(), py.end(), 0.0) / py.size();
        double sxx = 0, syy = 0, sxy = 0;
        for (std::size_t i = 0; i < px.size(); ++i)
            sxx += (px[i] - mx) * (px[i] - mx), syy += (py[i] - my) * (py[i] - my),
                sxy += (px[i] - mx) * (py[i] - my);
        double a = 0.5 * std::atan2(2 * sxy, sxx - syy) * 180 / kPi;
        if (a < 0) a += 180;
        if (a > 90) a = 180 - a; // from the notch line, whichever sense
        p.angle_deg = a;
    }
    if (tt.size() >= 3) p.speed = slope(tt, ll, false);
    p.branched = r.result["jintegral"]["tip"].value("branched", false);
    return p;
}

KHistory pd_k(const RunOutcome& r, const std::string& component, std::size_t k) {
    return {col(r, "time"), col(r, fmt::format("J/contour{}/{}", k, component)),
            col(r, fmt::format("J/contour{}/valid", k))};
}

KHistory fem_kii(const RunOutcome& fem) {
    return fem_k(fem, "K_II", 0);
}

KHistory fem_k(const RunOutcome& fem, const std::string& component, std::size_t ring) {
    KHistory h;
    const std::string label = fem.result["final"]["label"];
    for (const auto& run : fem.result["runs"])
        if (run["label"] == label && ring < run[component].size()) {
            h.t = run["t"].get<std::vector<double>>();
            h.K = run[component][ring].get<std::vector<double>>();
        }
    return h;
}

KHistory fem_ramp_k(const RunOutcome& fem, double t0, std::size_t ring) {
    KHistory h;
    const std::string label = fem.result["final"]["label"];
    for (const auto& run : fem.result["runs"])
        if (run["label"] == label)
            for (const auto& ramp : run["ramps"])
                if (std::abs(ramp["t0"].get<double>() - t0) <= 1e-9 * t0 && ring < ramp["K_I"].size()) {
                    h.t = ramp["t"].get<std::vector<double>>();
                    h.K = ramp["K_I"][ring].get<std::vector<double>>();
                }
    return h;
}

std::size_t fem_ring_near(const RunOutcome& fem, double side) {
    const auto sides = fem.result["fem"]["ring_sides"].get<std::vector<double>>();
    std::size_t best = 0;
    for (std::size_t k = 1; k < sides.size(); ++k)
        if (std::abs(sides[k] - side) < std::abs(sides[best] - side)) best = k;
    return best;
}

double rms_difference(const KHistory& a, const KHistory& ref, const RmsWindow& w) {
    const auto valid = [](const KHistory& h, std::size_t i) {
        return h.valid.empty() || h.valid[i] == 1;
    };
    double peak = 0;
    for (std::size_t i = 0; i < ref.t.size(); ++i)
        if (ref.t[i] <= w.peak_until) peak = std::max(peak, std::abs(ref.K[i]));
    double se = 0;
    int n = 0;
    for (std::size_t i = 0; i < a.t.size(); ++i) {
        if (a.t[i] < w.t0 || a.t[i] > w.t1) continue;
        const auto it = std::lower_bound(ref.t.begin(), ref.t.end(), a.t[i]);
        if (it == ref.t.begin() || it == ref.t.end()) continue;
        const std::size_t j = std::size_t(it - ref.t.begin());
        if (!valid(a, i) || !valid(ref, j - 1) || !valid(ref, j)) return NAN;
        const double f = (a.t[i] - ref.t[j - 1]) / (ref.t[j] - ref.t[j - 1]);
        const double kr = ref.K[j - 1] + f * (ref.K[j] - ref.K[j - 1]);
        const double d = w.magnitudes ? std::abs(a.K[i]) - std::abs(kr) : a.K[i] - kr;
        se += d * d, ++n;
    }
    return n && peak > 0 ? std::sqrt(se / n) / peak : NAN;
}

double kalthoff_kii_error(const RunOutcome& pd, const RunOutcome& fem, std::size_t k) {
    return rms_difference(pd_k(pd, "K_II", k), fem_kii(fem), kKalthoffWindow);
}

} // namespace perisif::verification

namespace perisif::verification {

PressurizedMetrics pressurized_metrics(const RunOutcome& r, double dx) {
    PressurizedMetrics p;
    const auto t = col(r, "time"), broken = col(r, "bonds_broken"), K = col(r, "J/contour0/K_I"),
               valid = col(r, "J/contour0/valid"), len = col(r, "tip/length"),
               br = col(r, "tip/branched");
    for (std::size_t i = 0; i < t.size(); ++i)
        if (broken[i] > 0) {
            p.t_first_bond = t[i];
            break;
        }
    std::size_t end = t.size();
    for (std::size_t i = 0; i < t.size(); ++i)
        if (br[i] == 1) {
            p.branched = true, p.t_branch = t[i], end = i;
            break;
        }
    const auto i0 = initiation_row(r, dx);
    if (!i0) return p;
    p.t_init = t[*i0];
    p.dt_f = p.t_init - p.t_first_bond;
    // The peak K_I up to initiation: at the initiation row the contour is already centred on the
    // advanced tip and reads the drop that follows initiation (at t0 = 10 … 100 ms that sample
    // is 0.98–1.11 MPa√m, the one before it 1.19–1.23).
    if (valid[*i0] == 1) p.K_at_init = K[*i0];
    p.K_Icr = -INFINITY;
    for (std::size_t i = 0; i <= *i0; ++i)
        if (valid[i] == 1) p.K_Icr = std::max(p.K_Icr, K[i]);
    if (!std::isfinite(p.K_Icr)) p.K_Icr = NAN;
    std::vector<double> tt, ll;
    double sum = 0;
    for (std::size_t i = *i0; i < end; ++i)
        if (t[i] >= p.t_init + 0.2e-3 && valid[i] == 1)
            tt.push_back(t[i]), ll.push_back(len[i]), sum += K[i];
    if (!tt.empty()) p.K_Id = sum / tt.size();
    if (tt.size() >= 3) {
        const LineFit f = fit_line(tt, ll);
        p.speed = f.slope, p.speed_error = f.slope_error;
    }
    return p;
}

} // namespace perisif::verification

namespace perisif::verification {

std::string pressurized_contours(double dx) {
    return fmt::format("[{:.17g}]", std::max(0.75, 2 * 3 * dx));
}

RunSpec pressurized_dynamic_run(PdModel model, double dx, std::vector<Override> extra,
                                const std::string& base) {
    // J every 2 steps in 2D (the dip before the Rayleigh arrival needs samples), every 5 in the
    // slab (its fracture findings; in 3D a J evaluation costs about as much as a step).
    const std::string every = model == PdModel::Slab ? "5" : "2";
    std::vector<Override> o = {{"solver.end_time", "4e-3"},
                               {"jintegral.interval", every},
                               {"output.history_interval", every},
                               {"jintegral.contours", pressurized_contours(dx)}};
    o.insert(o.end(), extra.begin(), extra.end());
    return pd_in(model, base, "pressurized_crack.toml", dx, 3, o);
}

namespace {
std::string rate_base(const PressurizedRun& r) {
    return fmt::format("{}_t0_{:g}ms", r.variant.empty() ? "pc_rate" : r.variant, r.t0 * 1e3);
}
} // namespace

std::string pressurized_rate_name(const PressurizedRun& r) {
    return pd_name_in(r.model, rate_base(r), r.dx, 3);
}

const std::vector<double> kPressurizedRateT0 = {100e-3, 50e-3, 20e-3, 10e-3, 5e-3, 4e-3, 2e-3, 1e-3};

RunSpec pressurized_rate_run(const PressurizedRun& r) {
    std::vector<Override> o = {{"load[0].t0", fmt::format("{:g}", r.t0)},
                               {"solver.end_time", fmt::format("{:g}", 0.3 * r.t0 + 3e-3)},
                               {"jintegral.interval", "5"},
                               {"output.history_interval", "5"},
                               {"output.field_interval", "2000"},
                               {"jintegral.contours", pressurized_contours(r.dx)}};
    o.insert(o.end(), r.extra.begin(), r.extra.end());
    return pd_in(r.model, rate_base(r), "pressurized_crack.toml", r.dx, 3, o);
}

} // namespace perisif::verification
