#pragma once
// The vector operations of the LPS fast path (kernel.cpp), for the two x86 instruction sets it
// is compiled for. The loops are written once over `Isa`; each struct maps the same operations
// onto its registers:
//  * Avx512 (F, BW, VL, DQ: Intel since Skylake-SP, AMD since Zen 4): 8 doubles a vector, masks
//    in mask registers, masked loads and stores, rsqrt14 (relative error < 2⁻¹⁴);
//  * Avx2 (with FMA: Intel since Haswell, AMD since Zen 1): 4 doubles a vector, masks as vectors
//    of all-ones lanes, maskload/maskstore, and the single-precision rsqrtps (relative error
//    ≤ 1.5 × 2⁻¹²) on the converted squares.
// Either way a masked-off lane's load is suppressed (no value past a row end or of a dead bond is
// read) and its sums are left as they were. The reciprocal square root is corrected by the
// series of (1 − ε)^(−½) in ε = 1 − y² r₀², long enough for each start that the truncation is
// below 2⁻⁵⁴ of r: the cubic after rsqrt14 (|ε| < 2⁻¹³, truncation 35ε⁴/128 < 2⁻⁵⁴), the quintic
// after rsqrtps (|ε| < 7.4 × 10⁻⁴, truncation 231ε⁶/1024 < 4 × 10⁻²⁰). So both give r within
// about an ulp of the correctly rounded 1/√(y²), but not the same bits: a build's results depend
// on its instruction set (the results fingerprint names the CPU of a -march=native build).
#include <cstdint>
#include <cstring>

#if defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512VL__) && defined(__AVX512DQ__)
#define PERISIF_LPS_SIMD 1
#define PERISIF_LPS_SIMD_AVX512 1
#include <immintrin.h>
#elif defined(__AVX2__) && defined(__FMA__)
#define PERISIF_LPS_SIMD 1
#define PERISIF_LPS_SIMD_AVX2 1
#include <immintrin.h>
#endif

namespace perisif::lps::simd {

#ifdef PERISIF_LPS_SIMD_AVX512
struct Avx512 {
    static constexpr int width = 8;
    static constexpr const char* path = "AVX-512 rows"; ///< lps::kernel_path()
    using V = __m512d;
    using M = __mmask8;

    /// The first `left` lanes (all when left ≥ 8).
    static M lanes(int left) { return left >= 8 ? M(0xFF) : M((1u << left) - 1); }
    /// The lanes whose bond byte is not 0 (bytes read for `lanes` only).
    static M alive(const uint8_t* b, M lanes, int /*left*/) {
        const __m128i v = _mm_maskz_loadu_epi8(__mmask16(lanes), b);
        return M(_mm_test_epi8_mask(v, v));
    }
    /// Sets the bond bytes of the lanes in `gone` to 0.
    static void clear_bytes(uint8_t* b, M gone) {
        _mm_mask_storeu_epi8(b, __mmask16(gone), _mm_setzero_si128());
    }
    static bool any(M m) { return m != 0; }
    static int count(M m) { return __builtin_popcount(unsigned(m)); }
    static M and_not(M a, M b) { return M(a & ~b); }

    static V zero() { return _mm512_setzero_pd(); }
    static V set1(double x) { return _mm512_set1_pd(x); }
    static V load(M m, const double* p) { return _mm512_maskz_loadu_pd(m, p); }
    static void store(M m, double* p, V v) { _mm512_mask_storeu_pd(p, m, v); }
    static V add(V a, V b) { return _mm512_add_pd(a, b); }
    static V sub(V a, V b) { return _mm512_sub_pd(a, b); }
    static V mul(V a, V b) { return _mm512_mul_pd(a, b); }
    static V div(V a, V b) { return _mm512_div_pd(a, b); }
    static V min(V a, V b) { return _mm512_min_pd(a, b); }
    static V fmadd(V a, V b, V c) { return _mm512_fmadd_pd(a, b, c); }  ///< a b + c
    static V fmsub(V a, V b, V c) { return _mm512_fmsub_pd(a, b, c); }  ///< a b − c
    static V fnmadd(V a, V b, V c) { return _mm512_fnmadd_pd(a, b, c); } ///< c − a b
    /// a b + c in the lanes of m, c elsewhere.
    static V fmadd_in(V a, V b, V c, M m) { return _mm512_mask3_fmadd_pd(a, b, c, m); }
    /// a / b in the lanes of m, 0 elsewhere.
    static V div_in(M m, V a, V b) { return _mm512_maskz_div_pd(m, a, b); }
    /// The lanes of m where a > b (ordered).
    static M greater(M m, V a, V b) { return _mm512_mask_cmp_pd_mask(m, a, b, _CMP_GT_OQ); }
    /// The lanes of m where a ≤ b does not hold (a > b, or either is NaN).
    static M not_le(M m, V a, V b) { return _mm512_mask_cmp_pd_mask(m, a, b, _CMP_NLE_UQ); }

    /// 1/√y2 to about one ulp: rsqrt14 and the cubic.
    static V rsqrt(V y2) {
        const V r0 = _mm512_rsqrt14_pd(y2);
        const V eps = fnmadd(mul(y2, r0), r0, set1(1.0));
        V p = fmadd(eps, set1(5.0 / 16.0), set1(3.0 / 8.0));
        p = fmadd(p, eps, set1(0.5));
        return fmadd(mul(r0, eps), p, r0);
    }
};
using Isa = Avx512;
#endif

#ifdef PERISIF_LPS_SIMD_AVX2
struct Avx2 {
    static constexpr int width = 4;
    static constexpr const char* path = "AVX2 rows";
    using V = __m256d;
    using M = __m256d; ///< all-ones (true) or all-zeros lanes

    static M lanes(int left) {
        const __m256i idx = _mm256_set_epi64x(3, 2, 1, 0);
        return _mm256_castsi256_pd(_mm256_cmpgt_epi64(_mm256_set1_epi64x(left), idx));
    }
    static M alive(const uint8_t* b, M /*lanes*/, int left) {
        uint32_t bytes = 0;
        if (left >= 4)
            std::memcpy(&bytes, b, 4);
        else
            for (int l = 0; l < left; ++l)
                bytes |= uint32_t(b[l]) << (8 * l);
        const __m256i v = _mm256_cvtepu8_epi64(_mm_cvtsi32_si128(int(bytes)));
        return _mm256_castsi256_pd(_mm256_cmpgt_epi64(v, _mm256_setzero_si256()));
    }
    static void clear_bytes(uint8_t* b, M gone) {
        const int bits = _mm256_movemask_pd(gone);
        for (int l = 0; l < 4; ++l)
            if (bits & (1 << l)) b[l] = 0;
    }
    static bool any(M m) { return _mm256_movemask_pd(m) != 0; }
    static int count(M m) { return __builtin_popcount(unsigned(_mm256_movemask_pd(m))); }
    static M and_not(M a, M b) { return _mm256_andnot_pd(b, a); }

    static V zero() { return _mm256_setzero_pd(); }
    static V set1(double x) { return _mm256_set1_pd(x); }
    static V load(M m, const double* p) { return _mm256_maskload_pd(p, _mm256_castpd_si256(m)); }
    static void store(M m, double* p, V v) { _mm256_maskstore_pd(p, _mm256_castpd_si256(m), v); }
    static V add(V a, V b) { return _mm256_add_pd(a, b); }
    static V sub(V a, V b) { return _mm256_sub_pd(a, b); }
    static V mul(V a, V b) { return _mm256_mul_pd(a, b); }
    static V div(V a, V b) { return _mm256_div_pd(a, b); }
    static V min(V a, V b) { return _mm256_min_pd(a, b); }
    static V fmadd(V a, V b, V c) { return _mm256_fmadd_pd(a, b, c); }
    static V fmsub(V a, V b, V c) { return _mm256_fmsub_pd(a, b, c); }
    static V fnmadd(V a, V b, V c) { return _mm256_fnmadd_pd(a, b, c); }
    /// Both factors zeroed outside m (either may be non-finite in a dead lane), so that the
    /// accumulator's chain is the FMA alone, without a blend: c + 0·0 = c (up to the sign of a
    /// zero c). 7 % faster than the blend in the 3D force evaluation.
    static V fmadd_in(V a, V b, V c, M m) {
        return fmadd(_mm256_and_pd(a, m), _mm256_and_pd(b, m), c);
    }
    static V div_in(M m, V a, V b) { return _mm256_and_pd(div(a, b), m); }
    static M greater(M m, V a, V b) { return _mm256_and_pd(_mm256_cmp_pd(a, b, _CMP_GT_OQ), m); }
    static M not_le(M m, V a, V b) { return _mm256_and_pd(_mm256_cmp_pd(a, b, _CMP_NLE_UQ), m); }

    /// 1/√y2 to about one ulp: rsqrtps on the single-precision y2 and the quintic. (y2 must lie
    /// in float's normal range, |ξ + η| between about 10⁻¹⁹ and 10¹⁹ m: a bond of the lattice.)
    static V rsqrt(V y2) {
        const V r0 = _mm256_cvtps_pd(_mm_rsqrt_ps(_mm256_cvtpd_ps(y2)));
        const V eps = fnmadd(mul(y2, r0), r0, set1(1.0));
        V p = fmadd(eps, set1(63.0 / 256.0), set1(35.0 / 128.0));
        p = fmadd(p, eps, set1(5.0 / 16.0));
        p = fmadd(p, eps, set1(3.0 / 8.0));
        p = fmadd(p, eps, set1(0.5));
        return fmadd(mul(r0, eps), p, r0);
    }
};
using Isa = Avx2;
#endif

} // namespace perisif::lps::simd
