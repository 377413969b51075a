// Particle fields for the J-integral (docs/theory.md §5), evaluated on a window of sites only.
// The intact bonds of each site form, with the per-bond maths of the model's LPS form
// (lps/forms.hpp: t_ij = ω (D_ij x + B_ij e^d), one end of each bond):
//   σ_i  = Σ t_ij M ⊗ ξ β V                     (partial stress, = lps::partial_stress)
//   W_i  = (bulk/2) θ² + ½ Σ B_ij ω (e^d)² β V   (= lps::strain_energy)
//   K_i  = Σ ω ξ⊗ξ β V,  ∇u_i = (Σ ω η⊗ξ β V) K_i⁻¹,  ∇u̇_i likewise with u̇_j − u̇_i
// The in-plane 2×2 blocks are solved: exact for a field that does not vary along z.
// One pass over the window's rows: K, ∇u, ∇u̇ for every site (row chunks, no square roots), and
// σ, W where they are read (every site; none with FieldOptions::stress_and_energy = false; or the
// listed sites: the J-integral's contour lines and crack faces). The gradient pass runs one loop
// per offset over a row's sites (AVX-512: eight sites a vector, the sums in registers). Under the
// LPS form with AVX-512, σ and W are formed eight sites a vector: a row's sites with its bonds'
// consecutive loads, the listed sites (a contour's vertical lines give one site a row) with
// gathered loads after the row pass; each lane's arithmetic is the per-site form's, so a site's
// bits do not depend on the grouping. Otherwise one site's bonds are gathered first, then its
// arithmetic runs as one loop.
#include <algorithm>
#include <cmath>

#if defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512VL__) && defined(__AVX512DQ__)
#define PERISIF_FIELDS_SIMD 1
#include <immintrin.h>
// g++ 12 flags the intrinsics' own _mm512_undefined_pd() placeholders (a known false positive).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif

#include "jintegral/jintegral.hpp"
#include "lps/kernel.hpp"

namespace perisif::jint {

Window whole_lattice(const Lattice& lat) {
    return {0, lat.nx, 0, lat.ny, 0, lat.nz};
}

int evaluation_layer(const Lattice& lat) {
    return lat.dim == 3 ? lat.nz / 2 : 0;
}

Window window_around(const Lattice& lat, Vec2 c, double half_side, int layer) {
    // Site i sits at origin + (i + ½) dx.
    auto lo = [&](double x, double o, int n) {
        return std::clamp(int(std::ceil((x - o) / lat.dx - 0.5 - 1e-9)), 0, n);
    };
    auto hi = [&](double x, double o, int n) {
        return std::clamp(int(std::floor((x - o) / lat.dx - 0.5 + 1e-9)) + 1, 0, n);
    };
    Window w;
    w.i0 = lo(c[0] - half_side, lat.origin[0], lat.nx);
    w.i1 = hi(c[0] + half_side, lat.origin[0], lat.nx);
    w.j0 = lo(c[1] - half_side, lat.origin[1], lat.ny);
    w.j1 = hi(c[1] + half_side, lat.origin[1], lat.ny);
    w.k0 = layer;
    w.k1 = layer + 1;
    if (w.i1 < w.i0) w.i1 = w.i0;
    if (w.j1 < w.j0) w.j1 = w.j0;
    return w;
}

namespace {

/// The partner of site (i, j, k) across o (as lattice.hpp's partner(), from the site's lattice
/// coordinates: no divisions).
inline bool partner_of(const Lattice& lat, int i, int j, int k, const Offset& o, std::size_t& q) {
    const int a = i + o.di, b = j + o.dj;
    int c = k + o.dk;
    if (a < 0 || a >= lat.nx || b < 0 || b >= lat.ny) return false;
    if (c < 0 || c >= lat.nz) {
        if (!lat.periodic_z) return false;
        c = (c + lat.nz) % lat.nz;
    }
    q = lat.index(a, b, c);
    return true;
}

/// σ and the deviatoric energy of one site, from its intact bonds.
struct ElasticSums {
    double sigma[6] = {0, 0, 0, 0, 0, 0};
    double W_dev = 0;
};

/// One site's intact bonds as structure of arrays: what the per-bond arithmetic reads, gathered
/// first so that the arithmetic (a square root and a division per bond) runs as one
/// vectorisable loop, and what the sums take from it.
struct SiteBonds {
    std::vector<double> eta[3], xi[3], len, omega, beta, D, B; ///< gathered, per intact bond
    std::vector<double> sy[3], wq;                             ///< results, per intact bond
    void resize(std::size_t K) {
        for (auto* v : {&eta[0], &eta[1], &eta[2], &xi[0], &xi[1], &xi[2], &len, &omega, &beta,
                        &D, &B, &sy[0], &sy[1], &sy[2], &wq})
            v->resize(K);
    }
};

/// lps::bond_state, lps::end_force and lps::bond_stress over n gathered bonds of site i, in the
/// same operations per bond (so the same bits): y = |ξ + η| (linear kinematics: |ξ|), e, e^d,
/// t = ω (D |ξ| + B e^d), s = t β V / y. It stores s·yv (the stress sums take it times ξ) and
/// ½ B ω (e^d)² β (the energy sum takes it times V).
template <bool Linear>
void bond_arithmetic(SiteBonds& sb, int n, double theta_i, double inv_d, double V) {
    const double* __restrict e0 = sb.eta[0].data();
    const double* __restrict e1 = sb.eta[1].data();
    const double* __restrict e2 = sb.eta[2].data();
    const double* __restrict x0 = sb.xi[0].data();
    const double* __restrict x1 = sb.xi[1].data();
    const double* __restrict x2 = sb.xi[2].data();
    const double* __restrict len = sb.len.data();
    const double* __restrict om = sb.omega.data();
    const double* __restrict be = sb.beta.data();
    const double* __restrict D = sb.D.data();
    const double* __restrict B = sb.B.data();
    double* __restrict s0 = sb.sy[0].data();
    double* __restrict s1 = sb.sy[1].data();
    double* __restrict s2 = sb.sy[2].data();
    double* __restrict wq = sb.wq.data();
#pragma GCC ivdep
    for (int b = 0; b < n; ++b) {
        double y0, y1, y2, y, e;
        if constexpr (Linear) {
            y0 = x0[b], y1 = x1[b], y2 = x2[b], y = len[b];
            e = x0[b] / len[b] * e0[b] + x1[b] / len[b] * e1[b] + x2[b] / len[b] * e2[b];
        } else {
            y0 = x0[b] + e0[b], y1 = x1[b] + e1[b], y2 = x2[b] + e2[b];
            y = std::sqrt(y0 * y0 + y1 * y1 + y2 * y2);
            e = y - len[b];
        }
        const double ed = e - theta_i * len[b] * inv_d;
        const double t = om[b] * (D[b] * len[b] + B[b] * ed);
        const double st = t * be[b] * V / y;
        s0[b] = st * y0;
        s1[b] = st * y1;
        s2[b] = st * y2;
        wq[b] = 0.5 * B[b] * om[b] * ed * ed * be[b];
    }
}

/// Gathers the intact bonds of site i (at ix, iy, iz) into sb, in stencil order; returns how
/// many. In 2D η_z is 0 without reading u_z (which a 2D model holds at 0).
template <int D, class Form>
int gather_bonds(const Model& m, const Form& form, std::size_t i, int ix, int iy, int iz,
                 SiteBonds& sb) {
    const std::size_t N = m.size(), K = m.stencil.offsets.size();
    const uint8_t* bond = m.bond.data();
    const double* u[3] = {m.u[0].data(), m.u[1].data(), m.u[2].data()};
    double* __restrict eta[3] = {sb.eta[0].data(), sb.eta[1].data(), sb.eta[2].data()};
    double* __restrict xi[3] = {sb.xi[0].data(), sb.xi[1].data(), sb.xi[2].data()};
    double* __restrict len = sb.len.data();
    double* __restrict om = sb.omega.data();
    double* __restrict be = sb.beta.data();
    double* __restrict Dc = sb.D.data();
    double* __restrict Bc = sb.B.data();
    int n = 0;
    for (std::size_t k = 0; k < K; ++k) {
        if (!bond[k * N + i]) continue;
        const Offset& o = m.stencil.offsets[k];
        std::size_t j = 0;
        partner_of(m.lat, ix, iy, iz, o, j); // an intact bond always has its partner
        // η = u_j − u_i: the kernel's bond state takes ξ + η (e = y − |ξ| amplifies any other
        // rounding by |ξ|/e).
        for (int a = 0; a < 3; ++a) {
            eta[a][n] = a < D ? u[a][j] - u[a][i] : 0.0;
            xi[a][n] = o.xi[a];
        }
        len[n] = o.length;
        om[n] = o.omega;
        be[n] = o.beta;
        const lps::EndCoefficients c = form.end(form.at(o), i);
        Dc[n] = c.D;
        Bc[n] = c.B;
        ++n;
    }
    return n;
}

ElasticSums elastic_pass(const Model& m, std::size_t i, int ix, int iy, int iz, SiteBonds& sb) {
    ElasticSums s;
    const std::size_t K = m.stencil.offsets.size();
    const double V = m.lat.volume;
    if (sb.len.size() < K) sb.resize(K);
    const int n = lps::with_form(m, [&](const auto form) {
        return m.dim() == 3 ? gather_bonds<3>(m, form, i, ix, iy, iz, sb)
                            : gather_bonds<2>(m, form, i, ix, iy, iz, sb);
    });
    const double inv_d = 1.0 / m.lps.theta_norm;
    if (m.linear_kinematics)
        bond_arithmetic<true>(sb, n, m.theta[i], inv_d, V);
    else
        bond_arithmetic<false>(sb, n, m.theta[i], inv_d, V);
    // The sums in stencil order, as the per-bond form adds them (t M ⊗ ξ β V and its energy).
    for (int b = 0; b < n; ++b) {
        const double y0 = sb.sy[0][b], y1 = sb.sy[1][b], y2 = sb.sy[2][b];
        const double x0 = sb.xi[0][b], x1 = sb.xi[1][b], x2 = sb.xi[2][b];
        s.sigma[0] = std::fma(y0, x0, s.sigma[0]);
        s.sigma[1] = std::fma(y1, x1, s.sigma[1]);
        s.sigma[2] = std::fma(y2, x2, s.sigma[2]);
        s.sigma[3] = std::fma(y0, x1, s.sigma[3]);
        s.sigma[4] = std::fma(y1, x2, s.sigma[4]);
        s.sigma[5] = std::fma(y0, x2, s.sigma[5]);
        s.W_dev = std::fma(sb.wq[b], V, s.W_dev);
    }
    return s;
}

/// What the row passes read of one offset whose partner row exists: the offset, the partner's
/// shift in memory, the sites [lo, hi) of the row whose partner is in the lattice, the offset's
/// bond states along the row, ω β V and ξ.
struct RowOffset {
    const Offset* o;
    std::ptrdiff_t shift;
    int lo, hi;
    const uint8_t* bond;
    double wv, x0, x1, wx0, wx1;
};

/// The offsets whose partner row exists for row (j, k), in stencil order.
void row_offsets(const Model& m, int j, int k, std::vector<RowOffset>& out) {
    const Lattice& lat = m.lat;
    const std::size_t N = m.size(), row = lat.index(0, j, k);
    const double V = lat.volume;
    out.clear();
    for (std::size_t q = 0; q < m.stencil.offsets.size(); ++q) {
        const Offset& o = m.stencil.offsets[q];
        const int jj = j + o.dj;
        int kk = k + o.dk;
        if (jj < 0 || jj >= lat.ny) continue;
        if (kk < 0 || kk >= lat.nz) {
            if (!lat.periodic_z) continue;
            kk = (kk + lat.nz) % lat.nz;
        }
        const double wv = o.omega * o.beta * V;
        out.push_back({&o, std::ptrdiff_t(lat.index(0, jj, kk)) - std::ptrdiff_t(row) + o.di,
                       -o.di, lat.nx - o.di, m.bond.data() + q * N + row, wv, o.xi[0], o.xi[1],
                       wv * o.xi[0], wv * o.xi[1]});
    }
}

/// The shape tensor and the displacement and velocity moments of the sites of one window row,
/// each site's sums in stencil order: K = Σ ω ξ⊗ξ β V (xx, xy, yy), N_u = Σ ω η⊗ξ β V and N_v
/// likewise with u̇ (xx, xy, yx, yy), and the intact bonds.
struct RowGradients {
    std::vector<double> K[3], Nu[4], Nv[4];
    std::vector<int> intact;
    std::vector<RowOffset> offsets; ///< the row's (row_offsets)
    std::vector<double> on; ///< one offset's bond states along the row as 0/1 (portable form)
    /// n sites, zeroed (the portable form accumulates into them) or left as they are (the vector
    /// form stores every site's sums whole).
    void resize(int n, bool zeroed) {
        for (auto* g :
             {&K[0], &K[1], &K[2], &Nu[0], &Nu[1], &Nu[2], &Nu[3], &Nv[0], &Nv[1], &Nv[2], &Nv[3]})
            zeroed ? g->assign(n, 0.0) : g->resize(n);
        zeroed ? intact.assign(n, 0) : intact.resize(n);
    }
};

#ifdef PERISIF_FIELDS_SIMD
/// gradient_row with AVX-512 intrinsics: the chunk's sums in registers, the same operations in
/// the same order per site as the portable form below (so the same bits). g.offsets holds row
/// (j, k)'s (row_offsets). prefetch: request the next row's bond states (a pass over whole rows
/// reads them next).
void gradient_row(const Model& m, int i0, int i1, int j, int k, RowGradients& g, bool prefetch) {
    const Lattice& lat = m.lat;
    const std::size_t N = m.size();
    g.resize(i1 - i0, false);
    const std::size_t row = lat.index(0, j, k);
    const double* u0 = m.u[0].data() + row;
    const double* u1 = m.u[1].data() + row;
    const double* v0 = m.v[0].data() + row;
    const double* v1 = m.v[1].data() + row;
    auto range = [](int a, int b) { // lanes a ≤ l < b of a chunk
        return __mmask8(((1u << b) - 1) & ~((1u << a) - 1));
    };
    const __m512d one = _mm512_set1_pd(1.0);
    // The bond states of the next row, one stream per offset (more streams than the hardware
    // prefetcher follows): requested now, read by the next call.
    if (prefetch && j + 1 < lat.ny)
        for (std::size_t q = 0; q < m.stencil.offsets.size(); ++q)
            for (int c = i0; c < i1 + 64; c += 64)
                __builtin_prefetch(m.bond.data() + q * N + row + lat.nx + std::min(c, i1 - 1));
    for (int c = i0; c < i1; c += 8) {
        const int ce = std::min(i1, c + 8);
        const __mmask8 lanes = range(0, ce - c);
        __m512d K[3], Nu[4], Nv[4], n = _mm512_setzero_pd();
        for (auto* a :
             {&K[0], &K[1], &K[2], &Nu[0], &Nu[1], &Nu[2], &Nu[3], &Nv[0], &Nv[1], &Nv[2], &Nv[3]})
            *a = _mm512_setzero_pd();
        const __m512d ui0 = _mm512_maskz_loadu_pd(lanes, u0 + c);
        const __m512d ui1 = _mm512_maskz_loadu_pd(lanes, u1 + c);
        const __m512d vi0 = _mm512_maskz_loadu_pd(lanes, v0 + c);
        const __m512d vi1 = _mm512_maskz_loadu_pd(lanes, v1 + c);
        for (const RowOffset& t : g.offsets) {
            const int a0 = std::max(c, t.lo), a1 = std::min(ce, t.hi);
            if (a0 >= a1) continue;
            const __mmask8 in = range(a0 - c, a1 - c);
            const __m128i bytes = _mm_maskz_loadu_epi8(__mmask16(in), t.bond + c);
            const __mmask8 alive = __mmask8(_mm_test_epi8_mask(bytes, bytes));
            if (!alive) continue; // adds nothing
            const __m512d vwv = _mm512_set1_pd(t.wv), vx0 = _mm512_set1_pd(t.x0),
                          vx1 = _mm512_set1_pd(t.x1);
            const std::ptrdiff_t cj = std::ptrdiff_t(c) + t.shift;
            const __m512d e0 = _mm512_sub_pd(_mm512_maskz_loadu_pd(alive, u0 + cj), ui0);
            const __m512d e1 = _mm512_sub_pd(_mm512_maskz_loadu_pd(alive, u1 + cj), ui1);
            const __m512d d0 = _mm512_sub_pd(_mm512_maskz_loadu_pd(alive, v0 + cj), vi0);
            const __m512d d1 = _mm512_sub_pd(_mm512_maskz_loadu_pd(alive, v1 + cj), vi1);
            const __m512d wk0 = _mm512_set1_pd(t.wx0), wk1 = _mm512_set1_pd(t.wx1);
            const __m512d we0 = _mm512_mul_pd(vwv, e0), we1 = _mm512_mul_pd(vwv, e1);
            const __m512d wd0 = _mm512_mul_pd(vwv, d0), wd1 = _mm512_mul_pd(vwv, d1);
            // The intact bonds' lanes only (a broken bond adds nothing, as its 0 factor does in
            // the portable form).
            K[0] = _mm512_mask3_fmadd_pd(wk0, vx0, K[0], alive);
            K[1] = _mm512_mask3_fmadd_pd(wk0, vx1, K[1], alive);
            K[2] = _mm512_mask3_fmadd_pd(wk1, vx1, K[2], alive);
            Nu[0] = _mm512_mask3_fmadd_pd(we0, vx0, Nu[0], alive);
            Nu[1] = _mm512_mask3_fmadd_pd(we0, vx1, Nu[1], alive);
            Nu[2] = _mm512_mask3_fmadd_pd(we1, vx0, Nu[2], alive);
            Nu[3] = _mm512_mask3_fmadd_pd(we1, vx1, Nu[3], alive);
            Nv[0] = _mm512_mask3_fmadd_pd(wd0, vx0, Nv[0], alive);
            Nv[1] = _mm512_mask3_fmadd_pd(wd0, vx1, Nv[1], alive);
            Nv[2] = _mm512_mask3_fmadd_pd(wd1, vx0, Nv[2], alive);
            Nv[3] = _mm512_mask3_fmadd_pd(wd1, vx1, Nv[3], alive);
            n = _mm512_mask_add_pd(n, alive, n, one);
        }
        const int r = c - i0;
        for (int a = 0; a < 3; ++a)
            _mm512_mask_storeu_pd(g.K[a].data() + r, lanes, K[a]);
        for (int a = 0; a < 4; ++a) {
            _mm512_mask_storeu_pd(g.Nu[a].data() + r, lanes, Nu[a]);
            _mm512_mask_storeu_pd(g.Nv[a].data() + r, lanes, Nv[a]);
        }
        _mm256_mask_storeu_epi32(g.intact.data() + r, lanes, _mm512_cvtpd_epi32(n));
    }
}
#else
/// One offset's terms of the sites [r0, r1) of a row into the sums (portable form): on[r] the
/// bond state, the partner's values at a fixed shift.
static void gradient_offset(int r0, int r1, const double* __restrict on, const double* __restrict u0,
                            const double* __restrict u1, const double* __restrict v0,
                            const double* __restrict v1, const RowOffset& t, RowGradients& g) {
    double* __restrict K0 = g.K[0].data();
    double* __restrict K1 = g.K[1].data();
    double* __restrict K2 = g.K[2].data();
    double* __restrict N0 = g.Nu[0].data();
    double* __restrict N1 = g.Nu[1].data();
    double* __restrict N2 = g.Nu[2].data();
    double* __restrict N3 = g.Nu[3].data();
    double* __restrict M0 = g.Nv[0].data();
    double* __restrict M1 = g.Nv[1].data();
    double* __restrict M2 = g.Nv[2].data();
    double* __restrict M3 = g.Nv[3].data();
    const std::ptrdiff_t shift = t.shift;
    const double wv = t.wv, x0 = t.x0, x1 = t.x1, wx0 = t.wx0, wx1 = t.wx1;
    // ivdep: g++ does not take the restrict locals as disjoint and would not vectorise the loop;
    // each site's sums are its own.
#pragma GCC ivdep
    for (int r = r0; r < r1; ++r) {
        const double b = on[r];
        const double we0 = wv * (u0[r + shift] - u0[r]) * b, we1 = wv * (u1[r + shift] - u1[r]) * b;
        const double wd0 = wv * (v0[r + shift] - v0[r]) * b, wd1 = wv * (v1[r + shift] - v1[r]) * b;
        K0[r] = std::fma(wx0 * b, x0, K0[r]);
        K1[r] = std::fma(wx0 * b, x1, K1[r]);
        K2[r] = std::fma(wx1 * b, x1, K2[r]);
        N0[r] = std::fma(we0, x0, N0[r]);
        N1[r] = std::fma(we0, x1, N1[r]);
        N2[r] = std::fma(we1, x0, N2[r]);
        N3[r] = std::fma(we1, x1, N3[r]);
        M0[r] = std::fma(wd0, x0, M0[r]);
        M1[r] = std::fma(wd0, x1, M1[r]);
        M2[r] = std::fma(wd1, x0, M2[r]);
        M3[r] = std::fma(wd1, x1, M3[r]);
    }
}

/// gradient_row as loops the compiler vectorises for any instruction set: one loop over the
/// row's sites per offset, the sums in arrays, each site's in stencil order; a broken bond's
/// terms are multiplied by 0 (adding ±0 leaves a sum as skipping the bond does). g.offsets holds
/// row (j, k)'s (row_offsets).
void gradient_row(const Model& m, int i0, int i1, int j, int k, RowGradients& g, bool) {
    const std::size_t first = m.lat.index(i0, j, k); // the row's site i0: index r is site i0 + r
    g.resize(i1 - i0, true);
    g.on.resize(std::size_t(i1 - i0));
    for (const RowOffset& t : g.offsets) {
        const int r0 = std::max(i0, t.lo) - i0, r1 = std::min(i1, t.hi) - i0;
        // The bond states counted and widened to 0/1 factors first, so that the sum loop reads
        // doubles only (on AVX2, 15 % faster than with the byte loads in it).
        int* __restrict n = g.intact.data();
        double* __restrict on = g.on.data();
        for (int r = r0; r < r1; ++r) {
            const int b = t.bond[i0 + r];
            n[r] += b;
            on[r] = b;
        }
        gradient_offset(r0, r1, on, m.u[0].data() + first, m.u[1].data() + first,
                        m.v[0].data() + first, m.v[1].data() + first, t, g);
    }
}
#endif

#ifdef PERISIF_FIELDS_SIMD
/// σ and the deviatoric energy of up to eight sites (lanes), each site's sums in stencil order
/// over its intact bonds: the LPS form's D = c_dil θ_i, B = B_i (per site, not per bond).
struct ElasticLanes {
    __m512d S[6], W;
    __m512d theta, D, B; ///< the sites' own θ, D, B
    ElasticLanes(__m512d th, __m512d cdil, __m512d cdev)
        : W(_mm512_setzero_pd()), theta(th), D(_mm512_mul_pd(cdil, th)), B(cdev) {
        for (auto& s : S)
            s = _mm512_setzero_pd();
    }
};

/// One offset's bonds of the lanes (alive: intact; η = u_j − u_i) into the sums, with the
/// per-bond operations of bond_arithmetic in its order (each lane's result depends on its own
/// site only, so a site gives the same bits in any grouping).
template <bool Linear>
[[gnu::always_inline]] inline void elastic_offset(const Offset& o, __mmask8 alive, __m512d e0, __m512d e1, __m512d e2,
                           double V, double inv_d, ElasticLanes& a) {
    const __m512d x0 = _mm512_set1_pd(o.xi[0]), x1 = _mm512_set1_pd(o.xi[1]),
                  x2 = _mm512_set1_pd(o.xi[2]), len = _mm512_set1_pd(o.length),
                  vV = _mm512_set1_pd(V);
    __m512d y0, y1, y2, y, e;
    if constexpr (Linear) {
        y0 = x0, y1 = x1, y2 = x2, y = len;
        e = _mm512_fmadd_pd(_mm512_set1_pd(o.xi[2] / o.length), e2,
                            _mm512_fmadd_pd(_mm512_set1_pd(o.xi[1] / o.length), e1,
                                            _mm512_mul_pd(_mm512_set1_pd(o.xi[0] / o.length), e0)));
    } else {
        y0 = _mm512_add_pd(x0, e0), y1 = _mm512_add_pd(x1, e1), y2 = _mm512_add_pd(x2, e2);
        // (y0² + y1²) + y2², as g++ contracts it in bond_arithmetic and in the kernel.
        y = _mm512_sqrt_pd(
            _mm512_fmadd_pd(y2, y2, _mm512_fmadd_pd(y0, y0, _mm512_mul_pd(y1, y1))));
        e = _mm512_sub_pd(y, len);
    }
    // e^d = e − θ_i |ξ| / d, t = ω (D |ξ| + B e^d), s = t β V / y.
    const __m512d ed = _mm512_fnmadd_pd(_mm512_mul_pd(a.theta, len), _mm512_set1_pd(inv_d), e);
    const __m512d t =
        _mm512_mul_pd(_mm512_set1_pd(o.omega), _mm512_fmadd_pd(a.D, len, _mm512_mul_pd(a.B, ed)));
    // Dead lanes (a broken bond, no partner, no site) divide by 1 and add nothing.
    const __m512d ys = _mm512_mask_blend_pd(alive, _mm512_set1_pd(1.0), y);
    const __m512d st = _mm512_div_pd(_mm512_mul_pd(_mm512_mul_pd(t, _mm512_set1_pd(o.beta)), vV), ys);
    const __m512d s0 = _mm512_mul_pd(st, y0), s1 = _mm512_mul_pd(st, y1), s2 = _mm512_mul_pd(st, y2);
    a.S[0] = _mm512_mask3_fmadd_pd(s0, x0, a.S[0], alive);
    a.S[1] = _mm512_mask3_fmadd_pd(s1, x1, a.S[1], alive);
    a.S[2] = _mm512_mask3_fmadd_pd(s2, x2, a.S[2], alive);
    a.S[3] = _mm512_mask3_fmadd_pd(s0, x1, a.S[3], alive);
    a.S[4] = _mm512_mask3_fmadd_pd(s1, x2, a.S[4], alive);
    a.S[5] = _mm512_mask3_fmadd_pd(s0, x2, a.S[5], alive);
    // ½ B ω (e^d)² β, times V into the energy sum.
    const __m512d wq = _mm512_mul_pd(
        _mm512_mul_pd(
            _mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(0.5), a.B),
                                        _mm512_set1_pd(o.omega)),
                          ed),
            ed),
        _mm512_set1_pd(o.beta));
    a.W = _mm512_mask3_fmadd_pd(wq, vV, a.W, alive);
}

/// The sums of up to eight sites, one array per component (σ xx yy zz xy yz xz, W_dev).
struct ElasticOut {
    double sigma[6][8], W_dev[8];
    void store(const ElasticLanes& a) {
        for (int c = 0; c < 6; ++c)
            _mm512_storeu_pd(sigma[c], a.S[c]);
        _mm512_storeu_pd(W_dev, a.W);
    }
};

/// elastic_pass for the sites [c, c + n) (n ≤ 8) of row (j, k) under the LPS form, from the
/// row's offsets (row_offsets): their bonds along each offset are consecutive in memory.
template <bool Linear, bool ThreeD>
void elastic_row(const Model& m, const std::vector<RowOffset>& offsets, int c, int n, int j, int k,
                 ElasticOut& out) {
    const Lattice& lat = m.lat;
    const std::size_t row = lat.index(0, j, k);
    const double* u0 = m.u[0].data() + row;
    const double* u1 = m.u[1].data() + row;
    const double* u2 = m.u[2].data() + row;
    auto range = [](int a, int b) { // lanes a ≤ l < b of a chunk
        return __mmask8(((1u << b) - 1) & ~((1u << a) - 1));
    };
    const __mmask8 lanes = range(0, n);
    ElasticLanes a(_mm512_maskz_loadu_pd(lanes, m.theta.data() + row + c),
                   _mm512_maskz_loadu_pd(lanes, m.coef_dil.data() + row + c),
                   _mm512_maskz_loadu_pd(lanes, m.coef_dev.data() + row + c));
    const __m512d ui0 = _mm512_maskz_loadu_pd(lanes, u0 + c);
    const __m512d ui1 = _mm512_maskz_loadu_pd(lanes, u1 + c);
    const __m512d ui2 = ThreeD ? _mm512_maskz_loadu_pd(lanes, u2 + c) : _mm512_setzero_pd();
    const double V = lat.volume, inv_d = 1.0 / m.lps.theta_norm;
    for (const RowOffset& t : offsets) {
        const int a0 = std::max(c, t.lo), a1 = std::min(c + n, t.hi);
        if (a0 >= a1) continue;
        const __mmask8 in = range(a0 - c, a1 - c);
        const __m128i bytes = _mm_maskz_loadu_epi8(__mmask16(in), t.bond + c);
        const __mmask8 alive = __mmask8(_mm_test_epi8_mask(bytes, bytes));
        if (!alive) continue; // adds nothing
        const std::ptrdiff_t cj = std::ptrdiff_t(c) + t.shift;
        const __m512d e0 = _mm512_sub_pd(_mm512_maskz_loadu_pd(alive, u0 + cj), ui0);
        const __m512d e1 = _mm512_sub_pd(_mm512_maskz_loadu_pd(alive, u1 + cj), ui1);
        const __m512d e2 =
            ThreeD ? _mm512_sub_pd(_mm512_maskz_loadu_pd(alive, u2 + cj), ui2) : _mm512_setzero_pd();
        elastic_offset<Linear>(*t.o, alive, e0, e1, e2, V, inv_d, a);
    }
    out.store(a);
}

/// The same for any n ≤ 8 sites p[0 … n) of the z-layer k (a contour's lines: its vertical
/// lines give one site a row), their values gathered. An intact bond always has its partner,
/// and its partner's offset in memory is the same for every site of the layer.
template <bool Linear, bool ThreeD>
void elastic_sites(const Model& m, const std::size_t* p, int n, int k, ElasticOut& out) {
    const Lattice& lat = m.lat;
    const std::size_t N = m.size();
    const __mmask8 lanes = __mmask8((1u << n) - 1);
    alignas(64) long long idx[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (int l = 0; l < n; ++l)
        idx[l] = (long long)p[l];
    const __m512i vi = _mm512_load_si512(idx);
    auto at = [&](const Field& f, __mmask8 mask, __m512i index) {
        return _mm512_mask_i64gather_pd(_mm512_setzero_pd(), mask, index, f.data(), 8);
    };
    ElasticLanes a(at(m.theta, lanes, vi), at(m.coef_dil, lanes, vi), at(m.coef_dev, lanes, vi));
    const __m512d ui0 = at(m.u[0], lanes, vi), ui1 = at(m.u[1], lanes, vi);
    const __m512d ui2 = ThreeD ? at(m.u[2], lanes, vi) : _mm512_setzero_pd();
    const double V = lat.volume, inv_d = 1.0 / m.lps.theta_norm;
    const std::ptrdiff_t layer = std::ptrdiff_t(lat.nx) * lat.ny;
    for (std::size_t q = 0; q < m.stencil.offsets.size(); ++q) {
        const uint8_t* bond = m.bond.data() + q * N;
        unsigned alive = 0;
        for (int l = 0; l < n; ++l)
            alive |= unsigned(bond[p[l]] != 0) << l;
        if (!alive) continue; // adds nothing
        const Offset& o = m.stencil.offsets[q];
        int kk = k + o.dk;
        if (kk < 0 || kk >= lat.nz) kk = (kk + lat.nz) % lat.nz; // intact: periodic in z
        const std::ptrdiff_t shift = o.di + std::ptrdiff_t(lat.nx) * o.dj + layer * (kk - k);
        const __m512i vj = _mm512_add_epi64(vi, _mm512_set1_epi64(shift));
        const __mmask8 live = __mmask8(alive);
        const __m512d e0 = _mm512_sub_pd(at(m.u[0], live, vj), ui0);
        const __m512d e1 = _mm512_sub_pd(at(m.u[1], live, vj), ui1);
        const __m512d e2 = ThreeD ? _mm512_sub_pd(at(m.u[2], live, vj), ui2) : _mm512_setzero_pd();
        elastic_offset<Linear>(o, live, e0, e1, e2, V, inv_d, a);
    }
    out.store(a);
}
#endif

/// G = N K⁻¹ for the 2×2 blocks (K symmetric); zero when K is singular (a lone particle).
/// (K⁻¹ is taken as 0 when singular, so G = N·0 = ±0: no branch, and the loops vectorise.)
[[gnu::always_inline]] inline void solve_gradient(const double N[4], const double K[3], double G[4]) {
    const double det = K[0] * K[2] - K[1] * K[1];
    const double scale = K[0] * K[2];
    const bool ok = std::abs(det) > 1e-12 * scale;
    // Divided by a selected denominator, so that no division is conditional: g++ (which does
    // not speculate a division that may trap) can then if-convert the selects and vectorise the
    // row loop. The values are K/det where ok, 0 elsewhere.
    const double d = ok ? det : 1.0;
    const double i0 = K[2] / d, i1 = -K[1] / d, i2 = K[0] / d;
    const double inv[3] = {ok ? i0 : 0.0, ok ? i1 : 0.0, ok ? i2 : 0.0};
    for (int a = 0; a < 2; ++a) {
        G[2 * a + 0] = N[2 * a + 0] * inv[0] + N[2 * a + 1] * inv[1];
        G[2 * a + 1] = N[2 * a + 0] * inv[1] + N[2 * a + 1] * inv[2];
    }
}

} // namespace

ParticleFields compute_fields(const Model& m, const FieldOptions& opt) {
    return compute_fields(m, opt, whole_lattice(m.lat));
}

/// σ and W of particle p into window index l from its bond sums (the skin correction scales
/// them by the site's bond ratio, already in f).
static void store_sums(const Model& m, const FieldOptions& opt, std::size_t p, std::size_t l,
                       const double (&sigma)[6], double W_dev, ParticleFields& f) {
    // The paper's compensation: the particle's elastic response scaled by its bond ratio.
    const double skin = opt.skin_correction ? f.bond_ratio[l] : 1.0;
    for (int c = 0; c < 6; ++c)
        f.stress[c][l] = skin * sigma[c];
    if (m.dim() == 2) // σ_zz = λ θ in plane strain, 0 in plane stress (as lps::partial_stress)
        f.stress[2][l] = m.plane_strain ? skin * m.elastic.lambda * m.theta[p] : 0.0;
    f.W[l] = skin * (W_dev + 0.5 * m.lps.bulk * m.theta[p] * m.theta[p]);
}

/// φ = 1 − intact/bonds0 and the bond ratio intact/bulk of n consecutive sites; deleted
/// particles get zeros. (Divided by a selected denominator, so that no division is conditional
/// and the loop vectorises, as in solve_gradient.)
static void damage_row(int n, const int* __restrict intact, const int* __restrict bonds0,
                       const uint8_t* __restrict exists, double bulk_bonds,
                       double* __restrict damage, double* __restrict ratio) {
    for (int c = 0; c < n; ++c) {
        const bool has = bonds0[c] > 0;
        const double phi = 1.0 - double(intact[c]) / double(has ? bonds0[c] : 1);
        damage[c] = has && exists[c] ? phi : 0.0;
        ratio[c] = exists[c] ? intact[c] / bulk_bonds : 0.0;
    }
}

/// σ and W of a deleted particle (window index l).
static void zero_elastic(ParticleFields& f, std::size_t l) {
    for (auto& c : f.stress)
        c[l] = 0.0;
    f.W[l] = 0.0;
}

#ifdef PERISIF_FIELDS_SIMD
/// store_sums for the n sites (particles ps, window indices ls) of one ElasticOut.
static void store_lanes(const Model& m, const FieldOptions& opt, const std::size_t* ps,
                        const std::size_t* ls, int n, const ElasticOut& out, ParticleFields& f) {
    for (int r = 0; r < n; ++r) {
        if (!m.exists[ps[r]]) {
            zero_elastic(f, ls[r]);
            continue;
        }
        const double sigma[6] = {out.sigma[0][r], out.sigma[1][r], out.sigma[2][r],
                                 out.sigma[3][r], out.sigma[4][r], out.sigma[5][r]};
        store_sums(m, opt, ps[r], ls[r], sigma, out.W_dev[r], f);
    }
}
#endif

/// σ and W of site (i, j, k) into window index l, one site's gathered bonds.
static void store_elastic(const Model& m, const FieldOptions& opt, int i, int j, int k,
                          std::size_t l, ParticleFields& f, SiteBonds& sb) {
    const std::size_t p = m.lat.index(i, j, k);
    const ElasticSums s = elastic_pass(m, p, i, j, k, sb);
    store_sums(m, opt, p, l, s.sigma, s.W_dev, f);
}

ParticleFields compute_fields(const Model& m, const FieldOptions& opt, const Window& w) {
    ParticleFields f;
    compute_fields(m, opt, w, f);
    return f;
}

static void compute_window(const Model& m, const FieldOptions& opt, const Window& w,
                           ParticleFields& f, const std::vector<std::size_t>* stress_sites);

void compute_fields(const Model& m, const FieldOptions& opt, const Window& w, ParticleFields& f) {
    compute_window(m, opt, w, f, nullptr);
}

void compute_fields(const Model& m, const FieldOptions& opt, const Window& w, ParticleFields& f,
                    const std::vector<std::size_t>& stress_sites) {
    compute_window(m, opt, w, f, &stress_sites);
}

/// Calls fn(ia, ib) for each run of consecutive sites among the listed window indices
/// [first, last) of one row (l0: the window index of the row's site i0): a contour's
/// horizontal line is one run, its vertical lines give one site a row.
template <class It, class Fn>
static void for_runs(It first, It last, std::size_t l0, int i0, Fn&& fn) {
    for (auto it = first; it != last;) {
        auto e = it + 1;
        while (e != last && *e == *(e - 1) + 1)
            ++e;
        fn(i0 + int(*it - l0), i0 + int(*(e - 1) - l0) + 1);
        it = e;
    }
}

/// The row pass of both: σ and W at every site (opt.stress_and_energy, no list), at the listed
/// sites only, or nowhere.
static void compute_window(const Model& m, const FieldOptions& opt, const Window& w,
                           ParticleFields& f, const std::vector<std::size_t>* stress_sites) {
    f.window = w;
    const std::size_t n = w.size();
    // σ and W: with a list of sites, written there only (zero at a deleted one; the other
    // sites are left as they were); otherwise zero where they are not formed. The row pass
    // writes the other fields at every site, so those only take the window's size.
    for (auto& c : f.stress)
        stress_sites ? c.resize(n) : c.assign(n, 0.0);
    stress_sites ? f.W.resize(n) : f.W.assign(n, 0.0);
    for (auto* group : {&f.grad_u, &f.grad_v})
        for (auto& c : *group)
            c.resize(n);
    for (auto* c : {&f.kinetic, &f.damage, &f.bond_ratio, &f.accel[0], &f.accel[1]})
        c->resize(n);
    const double bulk_bonds = double(m.stencil.offsets.size());
    const int dim = m.dim();
    const int rows = (w.j1 - w.j0) * (w.k1 - w.k0);
    if (w.i1 <= w.i0) return;
    // Gradients, velocities and accelerations at the listed sites only (the static J: no area
    // term); the damage and the bond ratio everywhere (the crack checks read them).
    const bool sites_only = stress_sites && !opt.gradients_everywhere;
    // σ and W eight sites at a time: the LPS form with AVX-512 (otherwise one site's gathered
    // bonds at a time).
#ifdef PERISIF_FIELDS_SIMD
    const bool lanes_form = !m.position_aware() && !m.position_aware_deviatoric();
    // The four instances of each by kinematics and dimension.
    const bool lin = m.linear_kinematics, three = dim == 3;
    auto row_lanes = [&](const std::vector<RowOffset>& t, int c, int nc, int j, int k,
                         ElasticOut& out) {
        if (three)
            lin ? elastic_row<true, true>(m, t, c, nc, j, k, out)
                : elastic_row<false, true>(m, t, c, nc, j, k, out);
        else
            lin ? elastic_row<true, false>(m, t, c, nc, j, k, out)
                : elastic_row<false, false>(m, t, c, nc, j, k, out);
    };
    auto site_lanes = [&](const std::size_t* ps, int nc, int k, ElasticOut& out) {
        if (three)
            lin ? elastic_sites<true, true>(m, ps, nc, k, out)
                : elastic_sites<false, true>(m, ps, nc, k, out);
        else
            lin ? elastic_sites<true, false>(m, ps, nc, k, out)
                : elastic_sites<false, false>(m, ps, nc, k, out);
    };
#else
    constexpr bool lanes_form = false;
#endif
    const std::size_t N = m.size();
#pragma omp parallel
    {
        RowGradients g;
        SiteBonds sb;
        std::vector<int> intact(sites_only ? std::size_t(w.i1 - w.i0) : 0); // sites only
#pragma omp for schedule(dynamic, 4)
        for (int r = 0; r < rows; ++r) {
            const int j = w.j0 + r % (w.j1 - w.j0), k = w.k0 + r / (w.j1 - w.j0);
            const std::size_t p0 = m.lat.index(w.i0, j, k), l0 = w.local(w.i0, j, k);
            const int n_row = w.i1 - w.i0;
            row_offsets(m, j, k, g.offsets); // the row passes' offsets, once for the row
            // The listed sites of this row, [first, last) of stress_sites.
            auto first = stress_sites ? std::lower_bound(stress_sites->begin(), stress_sites->end(), l0)
                                      : std::vector<std::size_t>::const_iterator{};
            auto last = stress_sites ? std::lower_bound(first, stress_sites->end(), l0 + std::size_t(n_row))
                                     : first;
            const uint8_t* __restrict ex = m.exists.data() + p0;
            const int* __restrict b0 = m.bonds0.data() + p0;
            // Not restrict: store_elastic reads the bond ratio through f (the skin correction).
            double* dmg = f.damage.data() + l0;
            double* ratio = f.bond_ratio.data() + l0;
            // The intact bonds of the row's sites: the gradient pass counts them, or (sites
            // only) a pass over the bond states alone (an intact bond always has its partner).
            const int* counts = g.intact.data();
            if (sites_only) {
                std::fill(intact.begin(), intact.end(), 0);
                int* __restrict n = intact.data();
                for (std::size_t q = 0; q < m.stencil.offsets.size(); ++q) {
                    const uint8_t* __restrict b = m.bond.data() + q * N + p0;
                    for (int c = 0; c < n_row; ++c)
                        n[c] += b[c];
                }
                counts = intact.data();
            } else {
                gradient_row(m, w.i0, w.i1, j, k, g, true);
                counts = g.intact.data();
            }
            // φ = 1 − intact/bonds0 and the bond ratio (the skin correction reads it); deleted
            // particles keep zeros.
            damage_row(n_row, counts, b0, ex, bulk_bonds, dmg, ratio);
            // σ and W of the row's sites that are asked for, while its bonds are in cache.
            auto elastic_at = [&](int i) {
                const std::size_t p = m.lat.index(i, j, k), l = w.local(i, j, k);
                if (m.exists[p])
                    store_elastic(m, opt, i, j, k, l, f, sb);
                else
                    zero_elastic(f, l);
            };
            if (stress_sites) {
                // Under the LPS form with vectors, after the row pass (below).
                if (!lanes_form)
                    for (auto it = first; it != last; ++it)
                        elastic_at(w.i0 + int(*it - l0));
            } else if (opt.stress_and_energy) {
#ifdef PERISIF_FIELDS_SIMD
                if (lanes_form) {
                    std::size_t ps[8], ls[8];
                    for (int c = w.i0; c < w.i1; c += 8) {
                        const int nc = std::min(8, w.i1 - c);
                        for (int l = 0; l < nc; ++l)
                            ps[l] = m.lat.index(c + l, j, k), ls[l] = w.local(c + l, j, k);
                        ElasticOut out;
                        row_lanes(g.offsets, c, nc, j, k, out);
                        store_lanes(m, opt, ps, ls, nc, out, f);
                    }
                }
#endif
                if (!lanes_form)
                    for (int i = w.i0; i < w.i1; ++i)
                        elastic_at(i);
            }
            // ∇u, ∇u̇, ½ρv·v and a of the sites [ia, ib) of the row, whose sums g holds from
            // g's site 0 on: one vectorisable loop (the sites are consecutive in the window
            // and in the lattice; deleted particles get zeros).
            auto row_fields = [&](int ia, int ib, auto three_d) {
                const std::size_t o = std::size_t(ia - w.i0);
                const uint8_t* __restrict exo = ex + o;
                const double* __restrict v0 = m.v[0].data() + p0 + o;
                const double* __restrict v1 = m.v[1].data() + p0 + o;
                const double* __restrict v2 = m.v[2].data() + p0 + o;
                const double* __restrict f0 = m.f[0].data() + p0 + o;
                const double* __restrict f1 = m.f[1].data() + p0 + o;
                const double* __restrict bf0 = m.b[0].data() + p0 + o;
                const double* __restrict bf1 = m.b[1].data() + p0 + o;
                double* __restrict gu[4] = {f.grad_u[0].data() + l0 + o, f.grad_u[1].data() + l0 + o,
                                            f.grad_u[2].data() + l0 + o, f.grad_u[3].data() + l0 + o};
                double* __restrict gv[4] = {f.grad_v[0].data() + l0 + o, f.grad_v[1].data() + l0 + o,
                                            f.grad_v[2].data() + l0 + o, f.grad_v[3].data() + l0 + o};
                double* __restrict kin = f.kinetic.data() + l0 + o;
                double* __restrict a0 = f.accel[0].data() + l0 + o;
                double* __restrict a1 = f.accel[1].data() + l0 + o;
                const double rho = m.rho;
                const int n = ib - ia;
                const double* __restrict gK[3] = {g.K[0].data(), g.K[1].data(), g.K[2].data()};
                const double* __restrict gNu[4] = {g.Nu[0].data(), g.Nu[1].data(), g.Nu[2].data(),
                                                   g.Nu[3].data()};
                const double* __restrict gNv[4] = {g.Nv[0].data(), g.Nv[1].data(), g.Nv[2].data(),
                                                   g.Nv[3].data()};
#pragma GCC ivdep
                for (int c = 0; c < n; ++c) {
                    const double K[3] = {gK[0][c], gK[1][c], gK[2][c]};
                    const double Nu[4] = {gNu[0][c], gNu[1][c], gNu[2][c], gNu[3][c]};
                    const double Nv[4] = {gNv[0][c], gNv[1][c], gNv[2][c], gNv[3][c]};
                    double Gu[4], Gv[4];
                    solve_gradient(Nu, K, Gu);
                    solve_gradient(Nv, K, Gv);
                    for (int q = 0; q < 4; ++q) {
                        gu[q][c] = Gu[q];
                        gv[q][c] = Gv[q];
                    }
                    double vv = 0;
                    vv += v0[c] * v0[c];
                    vv += v1[c] * v1[c];
                    if constexpr (decltype(three_d)::value) vv += v2[c] * v2[c];
                    kin[c] = 0.5 * rho * vv;
                    a0[c] = (f0[c] + bf0[c]) / rho;
                    a1[c] = (f1[c] + bf1[c]) / rho;
                }
                for (int c = 0; c < n; ++c)
                    if (!exo[c]) {
                        for (int q = 0; q < 4; ++q)
                            gu[q][c] = gv[q][c] = 0.0;
                        kin[c] = a0[c] = a1[c] = 0.0;
                    }
            };
            auto fields_of = [&](int ia, int ib) {
                if (dim == 3)
                    row_fields(ia, ib, std::true_type{});
                else
                    row_fields(ia, ib, std::false_type{});
            };
            if (!sites_only) {
                fields_of(w.i0, w.i1);
                continue;
            }
            // Sites only: each run of consecutive listed sites in one gradient pass (a
            // contour's horizontal line is one run; its vertical lines give one site a row).
            for_runs(first, last, l0, w.i0, [&](int ia, int ib) {
                gradient_row(m, ia, ib, j, k, g, false);
                fields_of(ia, ib);
            });
        }
#ifdef PERISIF_FIELDS_SIMD
        // The listed sites' σ and W, eight list entries at a time (after the row pass: the
        // skin correction reads their bond ratios).
        if (stress_sites && lanes_form) {
            const std::size_t wx = std::size_t(w.i1 - w.i0), wy = std::size_t(w.j1 - w.j0);
            const std::size_t chunks = (stress_sites->size() + 7) / 8;
#pragma omp for schedule(static)
            for (std::size_t ch = 0; ch < chunks; ++ch) {
                const std::size_t b = 8 * ch;
                const int nc = int(std::min<std::size_t>(8, stress_sites->size() - b));
                std::size_t ps[8], ls[8];
                for (int l = 0; l < nc; ++l) {
                    const std::size_t s = (*stress_sites)[b + l];
                    ls[l] = s;
                    ps[l] = m.lat.index(w.i0 + int(s % wx), w.j0 + int(s / wx % wy),
                                        w.k0 + int(s / (wx * wy)));
                }
                ElasticOut out;
                site_lanes(ps, nc, w.k0, out);
                store_lanes(m, opt, ps, ls, nc, out, f);
            }
        }
#endif
    }
}

} // namespace perisif::jint
