// The LPS hot loops (see kernel.hpp). The per-bond maths of each form is in lps/forms.hpp; for
// the LPS form:
//   η = u_j − u_i, y = |ξ + η|, e = y − |ξ|, e^d_i = e − θ_i |ξ| / d,
//   t_ij = ω (A_i |ξ| + B_i e^d_i), A_i = c_dil θ_i / m_i, B_i = g_i c_dev / m_i,
//   f_i += (t_ij + t_ji) (ξ + η)/y · β V.
#include "lps/kernel.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>
#include <utility>

#include <omp.h>

#include "lps/simd.hpp"

namespace perisif::lps {
namespace {

/// One contiguous range of particles for one offset: i in [i0, i1), partners at j = i + shift.
struct Span {
    std::size_t i0, i1;
    std::ptrdiff_t shift;
};

/// Where the partners of one row lie for one offset: j = i + shift for ix in [lo, hi).
struct RowSpan {
    std::ptrdiff_t shift;
    int lo, hi;
};

inline bool row_span(const Lattice& lat, const Offset& o, int iy, int iz, RowSpan& s) {
    const int jy = iy + o.dj;
    if (jy < 0 || jy >= lat.ny) return false;
    int jz = iz + o.dk;
    if (jz < 0 || jz >= lat.nz) {
        if (!lat.periodic_z) return false;
        jz = (jz + lat.nz) % lat.nz;
    }
    s.shift = (std::ptrdiff_t(jy - iy) + std::ptrdiff_t(lat.ny) * (jz - iz)) * lat.nx + o.di;
    s.lo = std::max(0, -o.di);
    s.hi = std::min(lat.nx, lat.nx - o.di);
    return s.lo < s.hi;
}

inline int rows(const Lattice& lat) {
    return lat.ny * lat.nz;
}

/// The hot passes walk blocks of whole rows. For one offset, the rows of a block with the same
/// z layer whose partner rows exist form one contiguous particle range [i0, i1) with a constant
/// partner shift: one long vectorisable loop instead of one short loop per row. The pairs that
/// wrap across a row end inside that range are dead bonds (their byte is 0 from set-up), so they
/// contribute 0 × (finite value); i + shift stays inside the arrays by clamping.
struct Blocks {
    int rows_per_block, count;
    /// Whole lattice: blocks of rows_per_block rows over all rows. Own rows only (a slab of a
    /// decomposed model): the rows y in [y0, y1) of each z layer, in blocks that stay inside
    /// one layer (per_layer of them).
    bool whole = true;
    int y0 = 0, y1 = 0, ny = 0, per_layer = 1, total_rows = 0;
    std::pair<int, int> range(int b) const {
        if (whole) return {b * rows_per_block, std::min(total_rows, (b + 1) * rows_per_block)};
        const int layer = b / per_layer, q = b % per_layer;
        const int r0 = layer * ny + y0 + q * rows_per_block;
        return {r0, std::min(layer * ny + y1, r0 + rows_per_block)};
    }
};
inline Blocks blocks(const Model& m) {
    // ~4096 particles a block, so that its u, f and per-particle coefficients stay in L2, but at
    // least 4 blocks per thread so that small models still share the work evenly. The blocking
    // does not change any particle's summation order (offsets in stencil order), so results do
    // not depend on it, on the thread count or on how the lattice is cut into slabs.
    const Lattice& lat = m.lat;
    const int own = m.whole() ? rows(lat) : (m.own_y1 - m.own_y0) * lat.nz;
    const int by_cache = std::max(1, 4096 / std::max(1, lat.nx));
    const int by_threads = std::max(1, own / (4 * omp_get_max_threads()));
    const int rpb = std::min(by_cache, by_threads);
    Blocks b{rpb, (own + rpb - 1) / rpb};
    b.total_rows = rows(lat);
    if (!m.whole()) {
        b.whole = false;
        b.y0 = m.own_y0, b.y1 = m.own_y1, b.ny = lat.ny;
        b.per_layer = (m.own_y1 - m.own_y0 + rpb - 1) / rpb;
        b.count = b.per_layer * lat.nz;
    }
    return b;
}

template <class Fn>
inline void for_each_span(const Lattice& lat, const Offset& o, int r0, int r1, Fn&& fn) {
    const std::ptrdiff_t N = std::ptrdiff_t(lat.size());
    int r = r0;
    while (r < r1) {
        const int iz = r / lat.ny;
        const int layer_end = std::min(r1, (iz + 1) * lat.ny);
        int jz = iz + o.dk;
        bool ok = true;
        if (jz < 0 || jz >= lat.nz) {
            ok = lat.periodic_z;
            jz = (jz + lat.nz) % lat.nz;
        }
        if (ok) {
            // Rows iy with 0 <= iy + dj < ny, within this block and layer.
            const int base = iz * lat.ny;
            const int a = std::max(r, base + std::max(0, -o.dj));
            const int b = std::min(layer_end, base + std::min(lat.ny, lat.ny - o.dj));
            if (a < b) {
                const std::ptrdiff_t shift =
                    (std::ptrdiff_t(o.dj) + std::ptrdiff_t(lat.ny) * (jz - iz)) * lat.nx + o.di;
                const std::ptrdiff_t i0 =
                    std::max<std::ptrdiff_t>(std::ptrdiff_t(a) * lat.nx, -shift);
                const std::ptrdiff_t i1 =
                    std::min<std::ptrdiff_t>(std::ptrdiff_t(b) * lat.nx, N - shift);
                if (i0 < i1) fn(Span{std::size_t(i0), std::size_t(i1), shift});
            }
        }
        r = layer_end;
    }
}

} // namespace

void weighted_volume(Model& m) {
    const Lattice& lat = m.lat;
    const std::size_t N = m.size();
    const double V = lat.volume;
#pragma omp parallel for schedule(static)
    for (int r = 0; r < rows(lat); ++r) {
        const int iy = r % lat.ny, iz = r / lat.ny;
        const std::size_t row = std::size_t(r) * lat.nx;
        double* mv = m.mvol.data() + row;
        for (int ix = 0; ix < lat.nx; ++ix)
            mv[ix] = 0;
        for (std::size_t k = 0; k < m.stencil.offsets.size(); ++k) {
            const Offset& o = m.stencil.offsets[k];
            RowSpan s;
            if (!row_span(lat, o, iy, iz, s)) continue;
            const uint8_t* bk = m.bond.data() + k * N + row;
            const double w = o.omega * o.length * o.length * o.beta * V;
            for (int ix = s.lo; ix < s.hi; ++ix)
                mv[ix] += w * bk[ix];
        }
    }
}

/// The LPS forms (lps/forms.hpp) as the span loops tell them apart: one instantiation of each
/// loop per form, so that the LPS path carries none of the others' work.
template <class F>
inline constexpr bool kLps = std::is_same_v<F, LpsForm>;
template <class F>
inline constexpr bool kDeviatoric = std::is_same_v<F, PositionAwareDeviatoricForm>;

/// The slots of the symmetric-tensor components a dimension uses (model.hpp: xx yy zz xy yz xz).
template <int D>
constexpr std::array<int, D == 3 ? 6 : 3> tensor_slots() {
    if constexpr (D == 3)
        return {0, 1, 2, 3, 4, 5};
    else
        return {0, 1, 3};
}

/// The position-aware sums of the dilatation pass: T_c = Σ ω β V |ξ| e q_c (the tensor θ is
/// formed from) and, with the deviatoric part, U_c = Σ ω β V |ξ| e b_c for c = 1, 2.
struct PositionAwareSums {
    double* T[6] = {};
    double *U1 = nullptr, *U2 = nullptr;
};

/// What the dilatation loops read (u, the critical stretches) and sum into (θ, and the
/// position-aware sums).
struct DilatationArrays {
    const double *ux, *uy, *uz, *s0;
    double* theta;
    PositionAwareSums pa;
};

/// The dilatation loop over one span for one offset; with Fracture, bonds past the critical
/// stretch break first. Branch-free so that g++ vectorises it (bond bytes become 0/1 factors).
/// Every sum of the position-aware forms comes from the same stretch, one sqrt per bond.
template <int D, bool Fracture, class F, bool Linear = false>
static inline long dilatation_span(const Offset& o, Span sp, double w, uint8_t* __restrict bk,
                                   const DilatationArrays& in) {
    const double* __restrict ux = in.ux;
    const double* __restrict uy = in.uy;
    const double* __restrict uz = in.uz;
    const double* __restrict s0 = in.s0;
    double* __restrict th = in.theta;
    const PositionAwareSums& pa = in.pa;
    const std::size_t i0 = sp.i0, i1 = sp.i1;
    const std::ptrdiff_t sh = sp.shift;
    static_assert(!kDeviatoric<F> || D == 2, "the position-aware deviatoric part is 2D");
    static_assert(!Linear || kLps<F>, "linear kinematics: the LPS form only");
    const double xi0 = o.xi[0], xi1 = o.xi[1], xi2 = o.xi[2], x = o.length, x2 = x * x;
    const double n0 = xi0 / x, n1 = xi1 / x, n2 = xi2 / x;
    const auto q = tensor_weights(o);
    const auto b = deviatoric_basis(o);
    const double wq0 = w * q[0], wq1 = w * q[1], wq2 = w * q[2], wq3 = w * q[3], wq4 = w * q[4],
                 wq5 = w * q[5], wb1 = w * b[1], wb2 = w * b[2];
    double* __restrict T0 = pa.T[0];
    double* __restrict T1 = pa.T[1];
    double* __restrict T2 = pa.T[2];
    double* __restrict T3 = pa.T[3];
    double* __restrict T4 = pa.T[4];
    double* __restrict T5 = pa.T[5];
    double* __restrict U1 = pa.U1;
    double* __restrict U2 = pa.U2;
    long broken = 0;
    // The arrays are distinct (restrict, above); g++ takes that from the parameters only, so
    // the loop says it itself.
#pragma GCC ivdep
    for (std::size_t i = i0; i < i1; ++i) {
        const std::size_t j = std::size_t(std::ptrdiff_t(i) + sh);
        const double ex = ux[j] - ux[i], ey = uy[j] - uy[i], ez = D == 3 ? uz[j] - uz[i] : 0.0;
        const double yx = xi0 + ex, yy = xi1 + ey, yz = xi2 + ez;
        const double y2 = yx * yx + yy * yy + (D == 3 ? yz * yz : 0.0);
        const double el = n0 * ex + n1 * ey + (D == 3 ? n2 * ez : 0.0); // linear: ξ·η/|ξ|
        uint8_t alive = bk[i];
        if constexpr (Fracture) {
            // Both ends see the same y² (and ξ·η) bit for bit (ξ and η flip sign exactly), and
            // the threshold uses min(s0_i, s0_j): the pair breaks on both sides at once.
            const double sc = std::min(s0[i], s0[j]);
            const uint8_t keep = Linear ? el <= sc * x : y2 <= (1 + sc) * (1 + sc) * x2;
            broken += alive & (keep ^ 1);
            alive &= keep;
            bk[i] = alive;
        }
        const double e = Linear ? el : std::sqrt(y2) - x, a = double(alive);
        th[i] += a * (w * e);
        if constexpr (!kLps<F>) {
            T0[i] += a * (wq0 * e);
            T1[i] += a * (wq1 * e);
            T3[i] += a * (wq3 * e);
            if constexpr (D == 3) {
                T2[i] += a * (wq2 * e);
                T4[i] += a * (wq4 * e);
                T5[i] += a * (wq5 * e);
            }
        }
        if constexpr (kDeviatoric<F>) {
            U1[i] += a * (wb1 * e);
            U2[i] += a * (wb2 * e);
        }
    }
    return broken;
}

template <int D, bool Fracture, class F>
static inline long dilatation_span_as(bool linear, const Offset& o, Span sp, double w, uint8_t* bk,
                                      const DilatationArrays& in) {
    if constexpr (kLps<F>) {
        return linear ? dilatation_span<D, Fracture, F, true>(o, sp, w, bk, in)
                      : dilatation_span<D, Fracture, F>(o, sp, w, bk, in);
    } else if constexpr (D == 2 || !kDeviatoric<F>) {
        return dilatation_span<D, Fracture, F>(o, sp, w, bk, in);
    } else {
        return 0; // the position-aware deviatoric part is refused in 3D at set-up (build_model)
    }
}

// --------------------------------------------------------------------------- the LPS fast path
//
// The LPS form (no position-aware terms) has its own pair of loops, written once over the
// vector operations of lps/simd.hpp where the compiler targets AVX-512 (F, BW, VL, DQ: 8 doubles
// a vector) or AVX2 with FMA (4 doubles); elsewhere the span loops above serve every form. Three
// differences from those:
//  * the offsets run innermost: the particles of one vector of a row visit every stencil offset
//    in stencil order with their sums (θ, or f) held in registers, so the per-offset load and
//    store of the sums goes away; partners are unaligned loads at i + shift, no gathers;
//  * 1/|ξ+η| comes from the approximate reciprocal square root (rsqrt14, or rsqrtps on the
//    single-precision square) corrected by the series of (1 − ε)^(−½) in ε = 1 − y² r₀² to a
//    truncation below 2⁻⁵⁴ (simd.hpp), so r is within about one ulp of the correctly rounded
//    value, without the divider (one sqrt and one division per bond were the throughput limit
//    of the span loops);
//  * the extension is e = y² r − |ξ| in one rounding (a fused multiply–add): the same
//    precision as √(y²) − |ξ|, and the force factor t/y = t r needs no division.
// Dead bonds (and the lanes past the row end) are masked: their loads are suppressed and
// their sums untouched, so no value of a missing partner is ever read. Each particle's
// arithmetic and summation order depend neither on the thread count nor on the partition.
#ifdef PERISIF_LPS_SIMD
// g++ 12 flags the intrinsics' own _mm512_undefined_pd() placeholders (a known false positive).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

/// The offsets whose partner row exists for one row of particles, with what the loops read.
struct RowOffset {
    uint8_t* bond; ///< the offset's bond states for this row's first particle
    std::ptrdiff_t shift;
    double xi[3]; ///< ξ (linear kinematics: ξ/|ξ|)
    double x;     ///< |ξ|
    double w;     ///< dilatation: ω |ξ| β V; force: ω β V
};
/// Offsets are taken in batches of this many (the sums go through memory between batches,
/// which rounds nothing: the order of the additions is unchanged).
constexpr int kRowBatch = 256;

/// Fills out[] with the offsets k0 ≤ k < k1 whose partner row of row (iy, iz) exists, in
/// stencil order; `dil` selects the dilatation weight. Returns how many.
template <bool Linear>
inline int row_offsets(Model& m, int k0, int k1, int iy, int iz, std::size_t row, bool dil,
                       RowOffset* out) {
    const Lattice& lat = m.lat;
    const std::size_t N = m.size();
    const double V = lat.volume;
    int n = 0;
    for (int k = k0; k < k1; ++k) {
        const Offset& o = m.stencil.offsets[k];
        RowSpan s;
        if (!row_span(lat, o, iy, iz, s)) continue;
        RowOffset& r = out[n++];
        r.bond = m.bond.data() + std::size_t(k) * N + row;
        r.shift = s.shift;
        for (int a = 0; a < 3; ++a)
            r.xi[a] = Linear ? o.xi[a] / o.length : o.xi[a];
        r.x = o.length;
        r.w = dil ? o.omega * o.length * o.beta * V : o.omega * o.beta * V;
    }
    return n;
}

/// Requests the next row's bond states for every offset of the batch: one stream per offset,
/// more than the hardware prefetchers follow (122 in the 3D slab).
inline void prefetch_next_row(const RowOffset* ro, int n, int nx, bool last_row) {
    if (last_row) return;
    for (int q = 0; q < n; ++q)
        for (int c = 0; c < nx; c += 64)
            __builtin_prefetch(ro[q].bond + nx + c);
}

using S = simd::Isa;
using SV = S::V;
using SM = S::M;

/// The chunk's displacement differences η = u_j − u_i (masked loads) and y = ξ + η.
template <int D>
struct BondVectors {
    SV eta[3], y[3];
};
template <int D>
inline BondVectors<D> bond_vectors(const RowOffset& ro, SM alive, const double* const* u,
                                   std::size_t i, const SV* ui) {
    BondVectors<D> b;
    for (int a = 0; a < D; ++a) {
        const SV uj = S::load(alive, u[a] + std::ptrdiff_t(i) + ro.shift);
        b.eta[a] = S::sub(uj, ui[a]);
        b.y[a] = S::add(S::set1(ro.xi[a]), b.eta[a]);
    }
    return b;
}

/// The bond extension e (and, nonlinear, r = 1/|ξ + η|): nonlinear e = |ξ + η| − |ξ|, linear
/// e = ξ·η/|ξ| (ro.xi holds ξ/|ξ| then).
template <int D, bool Linear>
inline SV extension(const RowOffset& ro, const BondVectors<D>& b, SV& r) {
    if constexpr (Linear) {
        SV e = S::mul(S::set1(ro.xi[0]), b.eta[0]);
        for (int a = 1; a < D; ++a)
            e = S::fmadd(S::set1(ro.xi[a]), b.eta[a], e);
        return e;
    } else {
        SV y2 = S::mul(b.y[0], b.y[0]);
        for (int a = 1; a < D; ++a)
            y2 = S::fmadd(b.y[a], b.y[a], y2);
        r = S::rsqrt(y2);
        return S::fmsub(y2, r, S::set1(ro.x));
    }
}

/// The dilatation pass over rows [r0, r1): bonds past the critical stretch break (Fracture),
/// θ_i = (d/m_i) Σ ω |ξ| e β V over the intact bonds, P_i = θ_i (c_dil/m_i − B_i/d).
template <int D, bool Fracture, bool Linear>
long dilatation_rows_simd(Model& m, int r0, int r1) {
    const Lattice& lat = m.lat;
    const int K = int(m.stencil.offsets.size());
    const double* u[3] = {m.u[0].data(), m.u[1].data(), m.u[2].data()};
    const double* s0 = m.s0.data();
    double* th = m.theta.data();
    double* P = m.coef_force.data();
    const double* mv = m.mvol.data();
    const double* cdil = m.coef_dil.data();
    const double* cdev = m.coef_dev.data();
    const SV dnorm = S::set1(m.lps.theta_norm);
    const SV zero = S::zero();
    RowOffset ro[kRowBatch];
    long broken = 0;
    for (int r = r0; r < r1; ++r) {
        const int iy = r % lat.ny, iz = r / lat.ny;
        const std::size_t row = std::size_t(r) * lat.nx;
        for (int k0 = 0; k0 < K; k0 += kRowBatch) {
            const int k1 = std::min(K, k0 + kRowBatch);
            const int n = row_offsets<Linear>(m, k0, k1, iy, iz, row, true, ro);
            prefetch_next_row(ro, n, lat.nx, r + 1 == rows(lat));
            for (int c = 0; c < lat.nx; c += S::width) {
                const std::size_t i = row + c;
                const int left = lat.nx - c;
                const SM lanes = S::lanes(left);
                SV ui[3];
                for (int a = 0; a < D; ++a)
                    ui[a] = S::load(lanes, u[a] + i);
                SV s0i = zero;
                if constexpr (Fracture) s0i = S::load(lanes, s0 + i);
                SV sum = k0 == 0 ? zero : S::load(lanes, th + i);
                for (int q = 0; q < n; ++q) {
                    const RowOffset& o = ro[q];
                    SM alive = S::alive(o.bond + c, lanes, left);
                    if (!S::any(alive)) continue;
                    const BondVectors<D> b = bond_vectors<D>(o, alive, u, i, ui);
                    SV rinv;
                    const SV e = extension<D, Linear>(o, b, rinv);
                    if constexpr (Fracture) {
                        // e ≤ s0 |ξ| with s0 = min(s0_i, s0_j): both ends of a pair compute the
                        // same y² and e bit for bit (ξ and η flip sign exactly), so the pair
                        // breaks on both sides in the same pass.
                        const SV s0j = S::load(alive, s0 + std::ptrdiff_t(i) + o.shift);
                        const SV lim = S::mul(S::min(s0i, s0j), S::set1(o.x));
                        const SM gone = S::not_le(alive, e, lim);
                        if (S::any(gone)) {
                            broken += S::count(gone);
                            S::clear_bytes(o.bond + c, gone);
                            alive = S::and_not(alive, gone);
                        }
                    }
                    sum = S::fmadd_in(S::set1(o.w), e, sum, alive);
                }
                if (k1 < K) {
                    S::store(lanes, th + i, sum);
                    continue;
                }
                // θ_i = d Σ / m_i (0 for a particle without a family), P_i = θ_i (c_dil/m_i −
                // B_i/d).
                const SV mvi = S::load(lanes, mv + i);
                const SM has = S::greater(lanes, mvi, zero);
                const SV t = S::div_in(has, S::mul(dnorm, sum), mvi);
                const SV cd = S::load(lanes, cdil + i);
                const SV cv = S::load(lanes, cdev + i);
                S::store(lanes, th + i, t);
                S::store(lanes, P + i, S::mul(t, S::sub(cd, S::div(cv, dnorm))));
            }
        }
    }
    return broken;
}

/// The force pass over rows [r0, r1): f_i = Σ ω β V [(P_i + P_j)|ξ| + (B_i + B_j) e] M over the
/// intact bonds, M = (ξ + η)/|ξ + η| (linear kinematics: ξ/|ξ|).
template <int D, bool Linear>
void force_rows_simd(Model& m, int r0, int r1) {
    const Lattice& lat = m.lat;
    const int K = int(m.stencil.offsets.size());
    const double* u[3] = {m.u[0].data(), m.u[1].data(), m.u[2].data()};
    const double* P = m.coef_force.data();
    const double* B = m.coef_dev.data();
    double* f[3] = {m.f[0].data(), m.f[1].data(), m.f[2].data()};
    const SV zero = S::zero();
    RowOffset ro[kRowBatch];
    for (int r = r0; r < r1; ++r) {
        const int iy = r % lat.ny, iz = r / lat.ny;
        const std::size_t row = std::size_t(r) * lat.nx;
        for (int k0 = 0; k0 < K; k0 += kRowBatch) {
            const int k1 = std::min(K, k0 + kRowBatch);
            const int n = row_offsets<Linear>(m, k0, k1, iy, iz, row, false, ro);
            prefetch_next_row(ro, n, lat.nx, r + 1 == rows(lat));
            for (int c = 0; c < lat.nx; c += S::width) {
                const std::size_t i = row + c;
                const int left = lat.nx - c;
                const SM lanes = S::lanes(left);
                SV ui[3], fi[3];
                for (int a = 0; a < D; ++a) {
                    ui[a] = S::load(lanes, u[a] + i);
                    fi[a] = k0 == 0 ? zero : S::load(lanes, f[a] + i);
                }
                const SV Pi = S::load(lanes, P + i);
                const SV Bi = S::load(lanes, B + i);
                for (int q = 0; q < n; ++q) {
                    const RowOffset& o = ro[q];
                    const SM alive = S::alive(o.bond + c, lanes, left);
                    if (!S::any(alive)) continue;
                    const std::ptrdiff_t j = std::ptrdiff_t(i) + o.shift;
                    const BondVectors<D> b = bond_vectors<D>(o, alive, u, i, ui);
                    SV rinv;
                    const SV e = extension<D, Linear>(o, b, rinv);
                    const SV Pj = S::load(alive, P + j);
                    const SV Bj = S::load(alive, B + j);
                    // t_ij + t_ji = ω [(P_i + P_j)|ξ| + (B_i + B_j) e]; times β V / y.
                    const SV t =
                        S::fmadd(S::add(Bi, Bj), e, S::mul(S::add(Pi, Pj), S::set1(o.x)));
                    if constexpr (Linear) {
                        const SV Fb = S::mul(t, S::set1(o.w));
                        for (int a = 0; a < D; ++a)
                            fi[a] = S::fmadd_in(Fb, S::set1(o.xi[a]), fi[a], alive);
                    } else {
                        const SV Fb = S::mul(t, S::mul(rinv, S::set1(o.w)));
                        for (int a = 0; a < D; ++a)
                            fi[a] = S::fmadd_in(Fb, b.y[a], fi[a], alive);
                    }
                }
                for (int a = 0; a < D; ++a)
                    S::store(lanes, f[a] + i, fi[a]);
                if constexpr (D == 2)
                    if (k1 == K) S::store(lanes, f[2] + i, zero);
            }
        }
    }
}

#endif // PERISIF_LPS_SIMD

template <int D>
static long bonds_and_dilatation_d(Model& m) {
    const Lattice& lat = m.lat;
    const std::size_t N = m.size();
    const double V = lat.volume;
    const double dnorm = m.lps.theta_norm;
    long broken = 0;
#ifdef PERISIF_LPS_SIMD
    if (!m.position_aware()) { // the LPS form
        const Blocks bl = blocks(m);
        const bool fr = m.fracture, lin = m.linear_kinematics;
#pragma omp parallel for schedule(static) reduction(+ : broken)
        for (int blk = 0; blk < bl.count; ++blk) {
            const auto [r0, r1] = bl.range(blk);
            broken += fr ? (lin ? dilatation_rows_simd<D, true, true>(m, r0, r1)
                                : dilatation_rows_simd<D, true, false>(m, r0, r1))
                         : (lin ? dilatation_rows_simd<D, false, true>(m, r0, r1)
                                : dilatation_rows_simd<D, false, false>(m, r0, r1));
        }
        m.bonds_broken += broken;
        return broken;
    }
#endif
    const bool fracture = m.fracture, linear = m.linear_kinematics;
    const double* ux = m.u[0].data();
    const double* uy = m.u[1].data();
    const double* uz = m.u[2].data();
    const double* s0 = m.s0.data();
    double* th = m.theta.data();
    const Blocks bl = blocks(m);
#pragma omp parallel for schedule(static) reduction(+ : broken)
    for (int blk = 0; blk < bl.count; ++blk) {
        const auto [r0, r1] = bl.range(blk);
        const std::size_t p0 = std::size_t(r0) * lat.nx, p1 = std::size_t(r1) * lat.nx;
        for (std::size_t i = p0; i < p1; ++i)
            th[i] = 0;
        PositionAwareSums pa;
        double* const* T = pa.T;
        if (m.position_aware())
            for (int c : tensor_slots<D>()) {
                pa.T[c] = m.pa->T[c].data();
                std::fill(pa.T[c] + p0, pa.T[c] + p1, 0.0);
            }
        const bool dev = m.position_aware_deviatoric();
        if (dev) {
            pa.U1 = m.pa->U[1].data();
            pa.U2 = m.pa->U[2].data();
            std::fill(pa.U1 + p0, pa.U1 + p1, 0.0);
            std::fill(pa.U2 + p0, pa.U2 + p1, 0.0);
        }
        const double* U1 = pa.U1;
        const double* U2 = pa.U2;
        const DilatationArrays in{ux, uy, uz, s0, th, pa};
        with_form(m, [&](const auto form) {
            using F = std::decay_t<decltype(form)>;
            for (std::size_t k = 0; k < m.stencil.offsets.size(); ++k) {
                const Offset& o = m.stencil.offsets[k];
                uint8_t* bk = m.bond.data() + k * N;
                const double w = o.omega * o.length * o.beta * V;
                for_each_span(lat, o, r0, r1, [&](Span sp) {
                    broken += fracture ? dilatation_span_as<D, true, F>(linear, o, sp, w, bk, in)
                                       : dilatation_span_as<D, false, F>(linear, o, sp, w, bk, in);
                });
            }
        });
        const double* mv = m.mvol.data();
        const double* cdil = m.coef_dil.data();
        const double* cdev = m.coef_dev.data();
        double* P = m.coef_force.data();
        if (!m.position_aware()) {
            for (std::size_t i = p0; i < p1; ++i) {
                th[i] = mv[i] > 0 ? dnorm * th[i] / mv[i] : 0.0;
                P[i] = th[i] * (cdil[i] - cdev[i] / dnorm);
            }
        } else {
            // θ = Σ_c A_c T_c; the force state from W_i = (bulk/2) θ² + (B/2) Σ ω β V e_d²:
            // t_ij = ω [(Q_i c_ij − B_i θ_i/d) |ξ| + B_i e] with Q_i = bulk θ_i − B_i S_i/d and
            // S_i = Σ ω β V |ξ| e_d = E1_i − θ_i m_i/d (zero for LPS's own θ).
            for (std::size_t i = p0; i < p1; ++i) {
                const double E1 = th[i];
                double t = 0;
                for (int c : tensor_slots<D>())
                    t += m.pa->A[c][i] * T[c][i];
                // S_i = Σ ω h β V |ξ| e_d; h = 1 without the deviatoric part (R_0 = m_i).
                const double S =
                    dev ? m.pa->H[0][i] * (E1 - t * mv[i] / dnorm) +
                              m.pa->H[1][i] * (U1[i] - t * m.pa->R[1][i] / dnorm) +
                              m.pa->H[2][i] * (U2[i] - t * m.pa->R[2][i] / dnorm)
                        : E1 - t * mv[i] / dnorm;
                const double Q = m.lps.bulk * t - cdev[i] * S / dnorm;
                for (int c : tensor_slots<D>())
                    m.pa->G[c][i] = Q * m.pa->A[c][i];
                th[i] = mv[i] > 0 ? t : 0.0;
                P[i] = -cdev[i] * th[i] / dnorm;
            }
        }
    }
    m.bonds_broken += broken;
    return broken;
}

const char* kernel_path(const Model& m) {
#ifdef PERISIF_LPS_SIMD
    if (!m.position_aware()) return S::path; // the LPS form
#endif
    return "span loops";
}

long bonds_and_dilatation(Model& m) {
    return m.dim() == 3 ? bonds_and_dilatation_d<3>(m) : bonds_and_dilatation_d<2>(m);
}

/// What the force loops read of every particle besides the form's own arrays.
struct ForceInputs {
    const double *ux, *uy, *uz;
    double V;
};
/// What the force loops sum into.
struct ForceOutputs {
    double *fx, *fy, *fz;
};

/// The force loop over one span for one offset: f_i += (t_ij + t_ji) M β V with the pair's
/// force state from the form (lps/forms.hpp). A separate function with restrict pointers and
/// the form taken by value, so that g++ vectorises it (inside the OpenMP region it would reload
/// the arrays' pointers).
template <int D, class FormT, bool Linear = false>
static inline void force_span(const Offset& o, Span sp, const ForceInputs& in, const FormT form,
                              const uint8_t* __restrict bk, const ForceOutputs& out) {
    double* __restrict fx = out.fx;
    double* __restrict fy = out.fy;
    double* __restrict fz = out.fz;
    const std::size_t i0 = sp.i0, i1 = sp.i1;
    const std::ptrdiff_t sh = sp.shift;
    const double* __restrict ux = in.ux;
    const double* __restrict uy = in.uy;
    const double* __restrict uz = in.uz;
    static_assert(!Linear || kLps<FormT>, "linear kinematics: the LPS form only");
    const typename FormT::At at = form.at(o);
    const double xi0 = o.xi[0], xi1 = o.xi[1], xi2 = o.xi[2], x = o.length;
    const double n0 = xi0 / x, n1 = xi1 / x, n2 = xi2 / x;
    const double wbv = o.omega * o.beta * in.V;
#pragma GCC ivdep // (as in dilatation_span)
    for (std::size_t i = i0; i < i1; ++i) {
        const std::size_t j = std::size_t(std::ptrdiff_t(i) + sh);
        const double ex = ux[j] - ux[i], ey = uy[j] - uy[i], ez = D == 3 ? uz[j] - uz[i] : 0.0;
        // Linear kinematics: e = ξ·η/|ξ| and the force along ξ/|ξ| (y stands for |ξ| then).
        const double yx = Linear ? xi0 : xi0 + ex;
        const double yy = Linear ? xi1 : xi1 + ey;
        const double yz = Linear ? xi2 : xi2 + ez;
        // max(): a dead bond between coincident particles must give 0, not 0·∞.
        const double y =
            Linear ? x : std::max(std::sqrt(yx * yx + yy * yy + (D == 3 ? yz * yz : 0.0)), 1e-300);
        const double e = Linear ? n0 * ex + n1 * ey + (D == 3 ? n2 * ez : 0.0) : y - x;
        const double t = form.template pair<D>(at, i, j, x, e);
        const double Fb = double(bk[i]) * (wbv * t / y);
        fx[i] += Fb * yx;
        fy[i] += Fb * yy;
        if constexpr (D == 3) fz[i] += Fb * yz;
    }
}

template <int D>
static void internal_force_d(Model& m) {
    const Lattice& lat = m.lat;
    const std::size_t N = m.size();
#ifdef PERISIF_LPS_SIMD
    if (!m.position_aware()) { // the LPS form
        const Blocks bl = blocks(m);
        const bool lin = m.linear_kinematics;
#pragma omp parallel for schedule(static)
        for (int blk = 0; blk < bl.count; ++blk) {
            const auto [r0, r1] = bl.range(blk);
            if (lin)
                force_rows_simd<D, true>(m, r0, r1);
            else
                force_rows_simd<D, false>(m, r0, r1);
        }
        return;
    }
#endif
    const ForceInputs in{m.u[0].data(), m.u[1].data(), m.u[2].data(), lat.volume};
    const bool linear = m.linear_kinematics;
    double* fx = m.f[0].data();
    double* fy = m.f[1].data();
    double* fz = m.f[2].data();
    const ForceOutputs out{fx, fy, fz};
    const Blocks bl = blocks(m);
    with_form(m, [&](const auto form) {
        using F = std::decay_t<decltype(form)>;
#pragma omp parallel for schedule(static)
        for (int blk = 0; blk < bl.count; ++blk) {
            const auto [r0, r1] = bl.range(blk);
            for (std::size_t i = std::size_t(r0) * lat.nx; i < std::size_t(r1) * lat.nx; ++i)
                fx[i] = fy[i] = fz[i] = 0;
            for (std::size_t k = 0; k < m.stencil.offsets.size(); ++k) {
                const Offset& o = m.stencil.offsets[k];
                const uint8_t* bk = m.bond.data() + k * N;
                for_each_span(lat, o, r0, r1, [&](Span sp) {
                    if constexpr (kLps<F>) {
                        if (linear) {
                            force_span<D, F, true>(o, sp, in, form, bk, out);
                            return;
                        }
                    }
                    if constexpr (D == 2 || !kDeviatoric<F>)
                        force_span<D, F>(o, sp, in, form, bk, out);
                    // (the position-aware deviatoric part is refused in 3D at set-up, build_model)
                });
            }
        }
    });
}

void internal_force(Model& m) {
    if (m.dim() == 3)
        internal_force_d<3>(m);
    else
        internal_force_d<2>(m);
}

/// Walks every intact bond of every particle with its deformed geometry (bond_state); used by
/// the (not hot) post-processing passes below. fn(i, offset, its BondState).
template <class Fn>
static void for_each_bond(const Model& m, Fn&& fn) {
    const Lattice& lat = m.lat;
    const std::size_t N = m.size();
#pragma omp parallel for schedule(static)
    for (int r = 0; r < rows(lat); ++r) {
        const int iy = r % lat.ny, iz = r / lat.ny;
        const std::size_t row = std::size_t(r) * lat.nx;
        for (std::size_t k = 0; k < m.stencil.offsets.size(); ++k) {
            const Offset& o = m.stencil.offsets[k];
            RowSpan s;
            if (!row_span(lat, o, iy, iz, s)) continue;
            const uint8_t* bk = m.bond.data() + k * N + row;
            for (int ix = s.lo; ix < s.hi; ++ix) {
                if (!bk[ix]) continue;
                const std::size_t i = row + ix;
                const std::size_t j = std::size_t(std::ptrdiff_t(i) + s.shift);
                fn(i, o, bond_state(m, o, i, j));
            }
        }
    }
}

void strain_energy(const Model& m, Field& W) {
    const std::size_t N = m.size();
    W.assign(N, 0.0);
    const double V = m.lat.volume;
    with_form(m, [&](const auto form) {
        // Each particle's sum is written by the thread that owns its row only.
        for_each_bond(m, [&](std::size_t i, const Offset& o, const BondState& b) {
            W[i] += end_force(m, form, form.at(o), i, o, b.e).deviatoric_energy(o, V);
        });
    });
    for (std::size_t i = 0; i < N; ++i)
        if (m.exists[i]) W[i] += 0.5 * m.lps.bulk * m.theta[i] * m.theta[i];
}

void partial_stress(const Model& m, std::array<Field, 6>& sigma) {
    const std::size_t N = m.size();
    for (auto& c : sigma)
        c.assign(N, 0.0);
    const double V = m.lat.volume;
    with_form(m, [&](const auto form) {
        for_each_bond(m, [&](std::size_t i, const Offset& o, const BondState& b) {
            const auto s = bond_stress(end_force(m, form, form.at(o), i, o, b.e), o, b, V);
            for (int c = 0; c < 6; ++c)
                sigma[c][i] += s[c];
        });
    });
    if (m.dim() == 2 && m.plane_strain) // σ_zz = λ θ (docs/theory.md §1); plane stress leaves 0
        for (std::size_t i = 0; i < N; ++i)
            sigma[2][i] = m.elastic.lambda * m.theta[i];
}

double total_strain_energy(const Model& m) {
    Field W;
    strain_energy(m, W);
    double s = 0;
    for (std::size_t i = 0; i < W.size(); ++i)
        s += W[i];
    return s * m.lat.volume;
}

double total_kinetic_energy(const Model& m) {
    double s = 0;
    for (int c = 0; c < m.dim(); ++c)
        for (double vi : m.v[c])
            s += vi * vi;
    return 0.5 * m.rho * s * m.lat.volume;
}

} // namespace perisif::lps
