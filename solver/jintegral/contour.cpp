// The J-integral over a square contour (the paper's Eqs. 6, 10–14; docs/theory.md §6):
//   J_k = ∫_Γ [(W + κ) n_k − σ_ij n_j u_i,k] dΓ + ∫_Γc± (W + κ) n_k dΓ
//         + ∫_{Ω−Ω_ε} [ρ ü_i u_i,k − ρ u̇_i u̇_i,k] dΩ
// with P_kj = (W + κ) δ_kj − σ_ij u_i,k and div P_k = ρ u̇_i u̇_i,k − ρ ü_i u_i,k (from
// σ_ij,j = ρ ü_i): the area term enters with the sign opposite to div P. The paper prints
// "+ρ u̇ u̇_,k"; the steady moving-crack test decides for the derived sign (for a steady field
// u̇ = −V u,1 and ü = V² u,11, so the derived integrand vanishes and the printed one does not).
//
// Quadrature. The lattice-aligned square is snapped to the nearest particle columns and rows
// (ties outward), so each side is a line of particles: trapezoidal weights dx (dx/2 at the
// corners, which belong to two sides with their two normals). Every particle carries its own
// fields, formed from its own intact bonds, so a side that crosses the crack never bridges it:
// the two particles next to the crack are on their own faces, each with a segment of dx that
// ends at the crack line. The area term uses the 2D trapezoidal weights (dx², dx²/2 on the
// sides, dx²/4 at the corners) and leaves out Ω_ε, the particles within δ of the tip (see
// ContourOptions::area_exclusion). The faces Γc± are sampled by the particles nearest to the
// crack line (straight from the tip along the crack angle) on each side, one per lattice line
// crossed, with the crack length per line as weight.
//
// J_2 and the faces. Those face particles sit dx/2 off the faces. Near the tip the mode-I
// field's terms at the angle π − dx/2s multiply the mode-II ones: a spurious K_I K_II part
// ∫ h/(s² + h²) ds (h = dx/2) that does not shrink with dx (+17 % of J in J_2 for
// K_II/K_I = 0.5, in the tests). Leaving the face term out instead is exact only without a
// T-stress (whose face term ∝ T K_II √r is real). Hence K is separated by the face jump
// (ModeSeparation::Opening), J_1' (face-free for a straight crack) giving the magnitude, and
// J_2 is reported as computed.
#include <cmath>
#include <limits>

#include "mechanics/elastic.hpp"
#include "mechanics/moving_crack.hpp"
#include "jintegral/jintegral.hpp"

namespace perisif::jint {
namespace {

struct SiteValues {
    double W = 0, kin = 0;
    double s[3] = {0, 0, 0}; ///< σ xx yy xy
    double g[4] = {0, 0, 0, 0};
    double gv[4] = {0, 0, 0, 0};
    double v[2] = {0, 0}, a[2] = {0, 0};
    double u[2] = {0, 0};
};

/// Every field of a site.
SiteValues values(const Model& m, const ParticleFields& f, std::size_t p, std::size_t l) {
    SiteValues s;
    s.W = f.W[l];
    s.kin = f.kinetic[l];
    s.s[0] = f.stress[0][l];
    s.s[1] = f.stress[1][l];
    s.s[2] = f.stress[3][l];
    for (int c = 0; c < 4; ++c) {
        s.g[c] = f.grad_u[c][l];
        s.gv[c] = f.grad_v[c][l];
    }
    for (int c = 0; c < 2; ++c) {
        s.v[c] = m.v[c][p];
        s.a[c] = f.accel[c][l];
        s.u[c] = m.u[c][p];
    }
    return s;
}

/// (W + κ) n_k − σ_ij n_j u_i,k for k = 1, 2.
std::array<double, 2> contour_integrand(const SiteValues& s, std::array<double, 2> n,
                                        bool inertia) {
    const double t[2] = {s.s[0] * n[0] + s.s[2] * n[1], s.s[2] * n[0] + s.s[1] * n[1]};
    const double e = s.W + (inertia ? s.kin : 0.0);
    std::array<double, 2> F;
    for (int k = 0; k < 2; ++k)
        F[k] = e * n[k] - (t[0] * s.g[0 + k] + t[1] * s.g[2 + k]);
    return F;
}

/// H_k = ρ ü_i u_i,k ∓ ρ u̇_i u̇_i,k (sg = −1 as derived, +1 the paper's print), from ü, the
/// column k of ∇u (u_1,k, u_2,k), u̇ and the column k of ∇u̇.
[[gnu::always_inline]] inline double area_integrand_k(double rho, double sg, double a0, double a1,
                                                      double g0k, double g1k, double v0,
                                                      double v1, double gv0k, double gv1k) {
    return rho * (a0 * g0k + a1 * g1k) + sg * rho * (v0 * gv0k + v1 * gv1k);
}

/// The area integrand of one site, k = 1, 2.
std::array<double, 2> area_integrand(const Model& m, const SiteValues& s, bool paper_sign) {
    const double sg = paper_sign ? 1.0 : -1.0;
    std::array<double, 2> H;
    for (int k = 0; k < 2; ++k)
        H[k] = area_integrand_k(m.rho, sg, s.a[0], s.a[1], s.g[0 + k], s.g[2 + k], s.v[0], s.v[1],
                                s.gv[0 + k], s.gv[2 + k]);
    return H;
}

/// Σ w_i wj H_k over the sites [ia, ib) of row j of the square [lo, hi] (H_k: area_integrand_k;
/// w_i ½ on its sides, 1 inside; deleted particles add nothing), as one vector loop.
std::array<double, 2> area_row(const Model& m, const ParticleFields& f, const int lo[2],
                               const int hi[2], int j, int ia, int ib, double wj, bool paper_sign) {
    if (ib <= ia) return {0, 0};
    const int k = f.window.k0;
    const std::size_t p0 = m.lat.index(ia, j, k), l0 = f.window.local(ia, j, k);
    const uint8_t* __restrict ex = m.exists.data() + p0;
    const double* __restrict v0 = m.v[0].data() + p0;
    const double* __restrict v1 = m.v[1].data() + p0;
    const double* __restrict a0 = f.accel[0].data() + l0;
    const double* __restrict a1 = f.accel[1].data() + l0;
    const double* __restrict g[4] = {f.grad_u[0].data() + l0, f.grad_u[1].data() + l0,
                                     f.grad_u[2].data() + l0, f.grad_u[3].data() + l0};
    const double* __restrict gv[4] = {f.grad_v[0].data() + l0, f.grad_v[1].data() + l0,
                                      f.grad_v[2].data() + l0, f.grad_v[3].data() + l0};
    const double rho = m.rho, sg = paper_sign ? 1.0 : -1.0;
    double s0 = 0, s1 = 0;
    const int n = ib - ia;
#pragma omp simd reduction(+ : s0, s1)
    for (int c = 0; c < n; ++c) {
        const int i = ia + c;
        const double w = ex[c] ? wj * ((i == lo[0] || i == hi[0]) ? 0.5 : 1.0) : 0.0;
        s0 += w * area_integrand_k(rho, sg, a0[c], a1[c], g[0][c], g[2][c], v0[c], v1[c],
                                   gv[0][c], gv[2][c]);
        s1 += w * area_integrand_k(rho, sg, a0[c], a1[c], g[1][c], g[3][c], v0[c], v1[c],
                                   gv[1][c], gv[3][c]);
    }
    return {s0, s1};
}

/// Lattice coordinates: site i sits at origin + (i + ½) dx.
struct Grid {
    const Lattice& lat;
    double c(double x, int axis) const { return (x - lat.origin[axis]) / lat.dx - 0.5; }
    double x(int i, int axis) const { return lat.origin[axis] + (i + 0.5) * lat.dx; }
};

/// The crack faces behind the tip inside the square (crack-axis s ∈ [−r_face, 0)): for every
/// lattice line across the crack (columns when the crack runs closer to x, rows otherwise),
/// the existing particle nearest to the crack line on each side.
struct FaceSite {
    std::size_t p = 0, l = 0;                           ///< lattice and window index
    double d = std::numeric_limits<double>::infinity(); ///< distance from the crack line, m
};
struct FacePair {
    FaceSite up, lo;      ///< the particle nearest to the crack line on each side
    double s = 0;         ///< distance behind the tip (> 0), m
    double weight = 0;    ///< crack length this line stands for, m
    bool on_side = false; ///< the lattice line is a side of the square
};

std::vector<FacePair> face_pairs(const Model& m, const ParticleFields& f, const CrackFrame& fr,
                                 const int lo[2], const int hi[2], double r, bool rotated,
                                 double search) {
    const Grid g{m.lat};
    const double e[2] = {std::cos(fr.angle), std::sin(fr.angle)};
    const double n[2] = {-e[1], e[0]};
    const int a = std::abs(e[0]) >= std::abs(e[1]) ? 0 : 1, b = 1 - a;
    const double dx = m.lat.dx;
    const int k = f.window.k0;
    std::vector<FacePair> out;
    for (int q = lo[a]; q <= hi[a]; ++q) {
        // Where the crack line (tip − s e) meets this lattice line.
        const double s = (fr.tip[a] - g.x(q, a)) / e[a];
        if (!(s > 0)) continue;
        const double Yb = fr.tip[b] - s * e[b];
        if (g.c(Yb, b) < lo[b] - 0.5 || g.c(Yb, b) > hi[b] + 0.5) continue; // left the square
        if (rotated && s > r + 1e-9 * dx) continue;
        FacePair fp{};
        const int c0 = std::max(lo[b], int(std::floor(g.c(Yb - search, b))));
        const int c1 = std::min(hi[b], int(std::ceil(g.c(Yb + search, b))));
        for (int c = c0; c <= c1; ++c) {
            const int ij[2] = {a == 0 ? q : c, a == 0 ? c : q};
            const std::size_t p = m.lat.index(ij[0], ij[1], k);
            if (!m.exists[p]) continue;
            const auto x = m.lat.position(p);
            const double dn = (x[0] - fr.tip[0]) * n[0] + (x[1] - fr.tip[1]) * n[1];
            if (std::abs(dn) < 1e-9 * dx) continue; // on the crack line: on neither face
            FaceSite& side = dn > 0 ? fp.up : fp.lo;
            if (std::abs(dn) < side.d) side = {p, f.window.local(ij[0], ij[1], k), std::abs(dn)};
        }
        if (!std::isfinite(fp.up.d) || !std::isfinite(fp.lo.d)) continue;
        fp.s = s;
        fp.weight = dx / std::abs(e[a]);
        // The line that is the contour's own side counts half (trapezoid, as on Γ and in Ω).
        fp.on_side = rotated ? s > r - 0.5 * fp.weight : (q == lo[a] || q == hi[a]);
        out.push_back(fp);
    }
    return out;
}

/// The fields of a site that the area integrand reads (as values() gives them).
SiteValues area_values(const Model& m, const ParticleFields& f, std::size_t p, std::size_t l) {
    SiteValues s;
    for (int c = 0; c < 4; ++c) {
        s.g[c] = f.grad_u[c][l];
        s.gv[c] = f.grad_v[c][l];
    }
    for (int c = 0; c < 2; ++c) {
        s.v[c] = m.v[c][p];
        s.a[c] = f.accel[c][l];
    }
    return s;
}

/// How evaluate_contour reads the fields: `line` for the sites whose σ and W enter (Γ and the
/// crack faces), `area` for the sites of Ω (gradients, velocities and accelerations only).
struct ReadFields {
    const Model& m;
    const ParticleFields& f;
    static constexpr bool recording = false;
    SiteValues line(std::size_t p, std::size_t l) const { return values(m, f, p, l); }
    SiteValues area(std::size_t p, std::size_t l) const { return area_values(m, f, p, l); }
};
/// The same walk, noting the window sites whose σ and W it reads (the area term is skipped:
/// it reads neither). Which sites the walk visits depends on the frame, the square and the
/// window only, so it reads no field: it runs before the fields are formed, on a ParticleFields
/// that holds the window alone. (contour() and face_pairs() must therefore decide where to go
/// from the geometry, never from a field value.)
struct NoteLineSites {
    std::vector<std::size_t>& sites;
    static constexpr bool recording = true;
    SiteValues line(std::size_t, std::size_t l) const {
        sites.push_back(l);
        return {};
    }
    SiteValues area(std::size_t, std::size_t) const { return {}; }
};

/// |(X, Y)| < R as std::hypot decides it, with hypot called only near the boundary (X² + Y²
/// is within a relative 2⁻⁵¹ of the true square, hypot within an ulp of the true length).
bool within(double X, double Y, double R) {
    const double d2 = X * X + Y * Y, R2 = R * R;
    if (d2 < R2 * (1 - 1e-12)) return true;
    if (d2 > R2 * (1 + 1e-12)) return false;
    return std::hypot(X, Y) < R;
}

mechanics::Material elastic_material(const Model& m) {
    const mechanics::YoungPoisson e = mechanics::young_poisson(m.elastic.K, m.elastic.mu);
    return {{e.E, e.nu, m.plane_strain}, m.rho};
}

int sgn(double x) {
    return x < 0 ? -1 : 1;
}

} // namespace

ModeSplit split_modes(const Model& m, double J1c, double J2c, std::array<double, 2> opening,
                      double speed, const ContourOptions& opt) {
    ModeSplit out;
    const mechanics::Material mat = elastic_material(m);
    const mechanics::WaveSpeeds ws = mechanics::wave_speeds(mat);
    out.moving = std::abs(speed) > opt.moving_fraction * ws.c_s;
    if (!out.moving && opt.separation == ModeSeparation::J2) {
        // (K_I + K_II)² = E'(J_1' − J_2'), (K_I − K_II)² = E'(J_1' + J_2'); the jump is
        // Δu' = ((κ+1)/μ) √(r/2π) (K_II, K_I), so K_I ± K_II has the sign of Δu_2' ± Δu_1'.
        const double Ep = m.elastic.E_prime;
        const double sum =
            sgn(opening[1] + opening[0]) * std::sqrt(std::max(Ep * (J1c - J2c), 0.0));
        const double dif =
            sgn(opening[1] - opening[0]) * std::sqrt(std::max(Ep * (J1c + J2c), 0.0));
        out.K_I = 0.5 * (sum + dif);
        out.K_II = 0.5 * (sum - dif);
        return out;
    }
    // J_1' = (A_I K_I² + A_II K_II²)/(2μ) and the jump Δu_2' = (4 A_I/μ) √(r/2π) K_I,
    // Δu_1' = (4 A_II/μ) √(r/2π) K_II (Freund 1990 §4.3; Nishioka & Atluri 1983): with
    // a = Δu_2'/A_I, b = Δu_1'/A_II, (K_I, K_II) = c (a, b) and c² = 2μ J_1'/(A_I a² + A_II b²).
    // Stationary: A_I = A_II (any common value cancels: J_1' = (K_I² + K_II²)/E').
    double AI = 1, AII = 1, two_mu = m.elastic.E_prime;
    if (out.moving) {
        // A tip speed at or above c_R is a tracking artefact: the relations are taken at 0.99 c_R.
        const double v = std::min(std::abs(speed), 0.99 * ws.c_R);
        const auto fn = mechanics::moving_crack_functions(mat, v);
        AI = fn.A_I;
        AII = fn.A_II;
        two_mu = 2 * m.elastic.mu;
    }
    const double a = opening[1] / AI, b = opening[0] / AII;
    const double den = AI * a * a + AII * b * b;
    const double c = den > 0 ? std::sqrt(two_mu * std::max(J1c, 0.0) / den) : 0.0;
    out.K_I = c * a;
    out.K_II = c * b;
    return out;
}

namespace {

template <class Read>
ContourResult contour(const Model& m, const ParticleFields& f, const CrackFrame& fr, double side,
                      const ContourOptions& opt, const Read& read) {
    ContourResult res;
    res.side = side;
    const Lattice& lat = m.lat;
    const Grid g{lat};
    const double dx = lat.dx, r = 0.5 * side, delta = horizon_reach(m);
    const int R = int(std::ceil(delta / dx - 1e-9));
    const int k = f.window.k0;
    const double ct = std::cos(fr.angle), st = std::sin(fr.angle);

    // Lines snapped to particle columns/rows, ties outward.
    int lo[2], hi[2];
    for (int a = 0; a < 2; ++a) {
        lo[a] = int(std::ceil(g.c(fr.tip[a] - r, a) - 0.5 - 1e-9));
        hi[a] = int(std::floor(g.c(fr.tip[a] + r, a) + 0.5 + 1e-9));
    }
    const int nl[2] = {lat.nx, lat.ny};
    if (opt.align_with_crack) {
        // The rotated square's bounding box, for the checks below.
        const double h = r * (std::abs(ct) + std::abs(st));
        for (int a = 0; a < 2; ++a) {
            lo[a] = int(std::floor(g.c(fr.tip[a] - h, a)));
            hi[a] = int(std::ceil(g.c(fr.tip[a] + h, a)));
        }
    }
    res.side_used = 0.5 * ((hi[0] - lo[0]) + (hi[1] - lo[1])) * dx;
    for (int a = 0; a < 2; ++a)
        if (lo[a] - R < 0 || hi[a] + R > nl[a] - 1) {
            res.invalid_reason = "the contour (with a margin δ) leaves the body";
            return res;
        }
    if (!f.window.contains(lo[0], lo[1], k) || !f.window.contains(hi[0], hi[1], k)) {
        res.invalid_reason = "the fields' window does not cover the contour";
        return res;
    }
    auto site = [&](int i, int j, std::size_t& p, std::size_t& l) {
        p = lat.index(i, j, k);
        l = f.window.local(i, j, k);
        return m.exists[p] != 0;
    };

    double J[2] = {0, 0}, A[2] = {0, 0};
    if (!opt.align_with_crack) {
        // Γ: four lines of particles, trapezoidal weights.
        struct Side {
            int fixed_axis, fixed;
            std::array<double, 2> n;
        };
        const Side sides[4] = {
            {1, lo[1], {0, -1}}, {0, hi[0], {1, 0}}, {1, hi[1], {0, 1}}, {0, lo[0], {-1, 0}}};
        for (const Side& sd : sides) {
            const int run = 1 - sd.fixed_axis;
            for (int q = lo[run]; q <= hi[run]; ++q) {
                const int i = sd.fixed_axis == 0 ? sd.fixed : q,
                          j = sd.fixed_axis == 0 ? q : sd.fixed;
                std::size_t p, l;
                if (!site(i, j, p, l)) continue;
                const double w = (q == lo[run] || q == hi[run]) ? 0.5 * dx : dx;
                const auto F = contour_integrand(read.line(p, l), sd.n, opt.inertia);
                J[0] += w * F[0];
                J[1] += w * F[1];
            }
        }
        // Ω: trapezoidal weights over the enclosed particles, row by row; a row's sites
        // within Ω_ε (an interval of the row: the disc is convex) are left out.
        if (opt.inertia && !Read::recording) {
            const double eps = opt.area_exclusion * delta;
            for (int j = lo[1]; j <= hi[1]; ++j) {
                const double Y = g.x(j, 1) - fr.tip[1];
                int ea = hi[0] + 1, eb = hi[0] + 1; // [ea, eb): the sites within Ω_ε
                if (std::abs(Y) < eps) {
                    const int i0 = std::max(lo[0], int(std::floor(g.c(fr.tip[0] - eps, 0))));
                    const int i1 = std::min(hi[0], int(std::ceil(g.c(fr.tip[0] + eps, 0))));
                    for (int i = i0; i <= i1; ++i)
                        if (within(g.x(i, 0) - fr.tip[0], Y, eps)) {
                            ea = std::min(ea, i);
                            eb = i + 1;
                        }
                }
                const double wj = dx * dx * ((j == lo[1] || j == hi[1]) ? 0.5 : 1.0);
                const auto H0 = area_row(m, f, lo, hi, j, lo[0], std::min(ea, hi[0] + 1), wj,
                                         opt.paper_area_sign);
                const auto H1 = area_row(m, f, lo, hi, j, eb, hi[0] + 1, wj, opt.paper_area_sign);
                A[0] += H0[0] + H1[0];
                A[1] += H0[1] + H1[1];
            }
        }
    } else {
        // The square in crack axes, sampled at spacing ≈ dx by the particle whose cell holds
        // the sample point (nearest-site interpolation).
        const int ns = std::max(2, int(std::ceil(side / dx - 1e-9)));
        const double h = side / ns;
        const double corners[4][2] = {{-r, -r}, {r, -r}, {r, r}, {-r, r}};
        const std::array<double, 2> normals[4] = {{0, -1}, {1, 0}, {0, 1}, {-1, 0}};
        for (int sd = 0; sd < 4; ++sd) {
            const double* c0 = corners[sd];
            const double* c1 = corners[(sd + 1) % 4];
            const std::array<double, 2> nl_ = normals[sd];
            const std::array<double, 2> n = {ct * nl_[0] - st * nl_[1], st * nl_[0] + ct * nl_[1]};
            for (int q = 0; q <= ns; ++q) {
                const double t = double(q) / ns;
                const double xl = c0[0] + t * (c1[0] - c0[0]), yl = c0[1] + t * (c1[1] - c0[1]);
                const double x = fr.tip[0] + ct * xl - st * yl, y = fr.tip[1] + st * xl + ct * yl;
                const int i = int(std::lround(g.c(x, 0))), j = int(std::lround(g.c(y, 1)));
                std::size_t p, l;
                if (!site(i, j, p, l)) continue;
                const double w = (q == 0 || q == ns) ? 0.5 * h : h;
                const auto F = contour_integrand(read.line(p, l), n, opt.inertia);
                J[0] += w * F[0];
                J[1] += w * F[1];
            }
        }
        if (opt.inertia && !Read::recording)
            for (int j = lo[1]; j <= hi[1]; ++j)
                for (int i = lo[0]; i <= hi[0]; ++i) {
                    std::size_t p, l;
                    if (!site(i, j, p, l)) continue;
                    const double X = g.x(i, 0) - fr.tip[0], Y = g.x(j, 1) - fr.tip[1];
                    const double xl = ct * X + st * Y, yl = -st * X + ct * Y;
                    if (std::abs(xl) > r || std::abs(yl) > r) continue;
                    if (within(X, Y, opt.area_exclusion * delta)) continue;
                    const auto H = area_integrand(m, read.area(p, l), opt.paper_area_sign);
                    A[0] += dx * dx * H[0];
                    A[1] += dx * dx * H[1];
                }
    }

    // Γc±: (W + κ) n_k on both faces, n the outward normal of Ω (−e2' on the upper face).
    const auto pairs = face_pairs(m, f, fr, lo, hi, r, opt.align_with_crack, 2 * dx + delta);
    double Fc[2] = {0, 0};
    // Face jump: the mean crack-axis displacement of each face's particles lying δ to r behind
    // the tip (by their own distance along the crack, so that both faces sample the same
    // stretch even when the lattice staggers them), upper minus lower.
    struct FaceMean {
        double u[2] = {0, 0};
        int n = 0;
        void add(const double v[2]) { u[0] += v[0], u[1] += v[1], ++n; }
    };
    FaceMean near[2], any[2]; // [0] upper, [1] lower
    const double e2[2] = {-st, ct};
    for (const FacePair& fp : pairs) {
        const SiteValues up = read.line(fp.up.p, fp.up.l), dn = read.line(fp.lo.p, fp.lo.l);
        const double w = fp.weight * (fp.on_side ? 0.5 : 1.0);
        const double eu = up.W + (opt.inertia ? up.kin : 0.0),
                     ed = dn.W + (opt.inertia ? dn.kin : 0.0);
        for (int c = 0; c < 2; ++c)
            Fc[c] += w * (ed - eu) * e2[c];
        for (int side = 0; side < 2; ++side) {
            const std::size_t p = side == 0 ? fp.up.p : fp.lo.p;
            const auto x = lat.position(p);
            const double s_behind = -((x[0] - fr.tip[0]) * ct + (x[1] - fr.tip[1]) * st);
            // Fused explicitly (as g++ fuses the plain expression): the rounding of the face
            // jump, and so K, does not depend on how the surrounding code is compiled.
            const double ul[2] = {std::fma(ct, m.u[0][p], st * m.u[1][p]),
                                  std::fma(-st, m.u[0][p], ct * m.u[1][p])};
            any[side].add(ul);
            if (s_behind >= delta - 1e-9 * dx && s_behind <= r + 1e-9 * dx) near[side].add(ul);
        }
    }
    const FaceMean* use = (near[0].n > 0 && near[1].n > 0) ? near : any;
    if (use[0].n > 0 && use[1].n > 0)
        for (int c = 0; c < 2; ++c)
            res.opening[c] = use[0].u[c] / use[0].n - use[1].u[c] / use[1].n;

    // The area term enters with +; see the header comment for its sign.
    res.face_J1 = Fc[0];
    res.face_J2 = Fc[1];
    res.J1 = J[0] + Fc[0] + A[0];
    res.J2 = J[1] + Fc[1] + A[1];
    res.area_term = A[0];
    res.J1_crack = ct * res.J1 + st * res.J2;
    res.J2_crack = -st * res.J1 + ct * res.J2;
    res.G = res.J1_crack;
    const ModeSplit ks = split_modes(m, res.J1_crack, res.J2_crack, res.opening, fr.speed, opt);
    res.K_I = ks.K_I;
    res.K_II = ks.K_II;
    res.moving = ks.moving;
    res.valid = true;
    return res;
}

} // namespace

ContourResult evaluate_contour(const Model& m, const ParticleFields& f, const CrackFrame& fr,
                               double side, const ContourOptions& opt) {
    return contour(m, f, fr, side, opt, ReadFields{m, f});
}

void contour_line_sites(const Model& m, const Window& w, const CrackFrame& frame, double side,
                        const ContourOptions& opt, std::vector<std::size_t>& sites) {
    ParticleFields geometry; // the walk reads the window only
    geometry.window = w;
    contour(m, geometry, frame, side, opt, NoteLineSites{sites});
}

} // namespace perisif::jint
