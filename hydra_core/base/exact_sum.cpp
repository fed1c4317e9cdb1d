// addFixed (exact_sum.h): the exact fixed-point accumulation of a whole sample vector. The AVX2
// version converts four floats to four 128-bit fixed-point values in 64-bit lanes (variable
// shifts: a count of 64 or more, or a "negative" one, gives 0, which is exactly what the halves of
// m·2^s need) and adds them to the interleaved (lo, hi) sums with the carry; it is compiled for
// AVX2 by a function attribute and chosen at run time, so the library stays baseline x86-64. The
// result is the same integer as the scalar toFixed sums (tests/core/test_film.cpp compares them).
// The AVX-512 version (AVX512F+VL) does the same eight channels at a time.
#include "hydra_core/base/exact_sum.h"

#include <cstdlib>
#include <cstring>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define HF_EXACT_SUM_AVX2 1
#endif

namespace hf {
namespace {

void addFixedScalar(FixedSum* sums, const float* v, int n) {
  for (int c = 0; c < n; ++c) sums[c] += toFixed(v[c]);
}

#ifdef HF_EXACT_SUM_AVX2
__attribute__((target("avx2"))) void addFixedAvx2(FixedSum* sums, const float* v, int n) {
  const __m256i expMask = _mm256_set1_epi64x(0xFF), mantMask = _mm256_set1_epi64x(0x7FFFFF),
                hidden = _mm256_set1_epi64x(0x800000), one = _mm256_set1_epi64x(1),
                c86 = _mm256_set1_epi64x(86), c64 = _mm256_set1_epi64x(64),
                clampExp = _mm256_set1_epi64x(127 + kFixedMaxExponent - 1),
                clampHi = _mm256_set1_epi64x(int64_t(1) << (kFixedMaxExponent + kFixedFractionBits - 64)),
                nanExp = _mm256_set1_epi64x(0xFF), zero = _mm256_setzero_si256(),
                flip = _mm256_set1_epi64x(int64_t(0x8000000000000000ull));
  int c = 0;
  for (; c + 4 <= n; c += 4) {
    // Lanes in the order (0, 2, 1, 3): that of the sums' (lo, hi) pairs de-interleaved by unpack.
    __m128i raw;
    std::memcpy(&raw, v + c, 16);
    raw = _mm_shuffle_epi32(raw, _MM_SHUFFLE(3, 1, 2, 0));
    const __m256i bits = _mm256_cvtepu32_epi64(raw);
    const __m256i e = _mm256_and_si256(_mm256_srli_epi64(bits, 23), expMask);
    const __m256i eZero = _mm256_cmpeq_epi64(e, zero);
    const __m256i m = _mm256_or_si256(_mm256_and_si256(bits, mantMask), _mm256_andnot_si256(eZero, hidden));
    const __m256i s = _mm256_sub_epi64(_mm256_or_si256(e, _mm256_and_si256(eZero, one)), c86);  // max(e, 1) − 86
    __m256i lo = _mm256_or_si256(_mm256_sllv_epi64(m, s), _mm256_srlv_epi64(m, _mm256_sub_epi64(zero, s)));
    __m256i hi = _mm256_or_si256(_mm256_sllv_epi64(m, _mm256_sub_epi64(s, c64)), _mm256_srlv_epi64(m, _mm256_sub_epi64(c64, s)));
    const __m256i clamp = _mm256_cmpgt_epi64(e, clampExp), bad = _mm256_cmpeq_epi64(e, nanExp);
    lo = _mm256_andnot_si256(clamp, lo);  // clamped: 2^(38+64) = (lo 0, hi 2^38); NaN/Inf: 0
    hi = _mm256_blendv_epi8(hi, clampHi, clamp);
    lo = _mm256_andnot_si256(bad, lo);
    hi = _mm256_andnot_si256(bad, hi);
    // Conditional two's-complement negation: lo' = (lo ^ g) − g, hi' = (hi ^ g) + (g & (lo == 0)).
    const __m256i g = _mm256_cmpgt_epi64(zero, _mm256_slli_epi64(bits, 32));  // sign bit 31 moved to 63
    const __m256i loZero = _mm256_cmpeq_epi64(lo, zero);
    lo = _mm256_sub_epi64(_mm256_xor_si256(lo, g), g);
    hi = _mm256_sub_epi64(_mm256_xor_si256(hi, g), _mm256_and_si256(g, loZero));  // − (−1) = + 1
    // The sums: S0 = (lo0 hi0 | lo1 hi1), S1 = (lo2 hi2 | lo3 hi3) -> L = (lo0 lo2 | lo1 lo3), H alike.
    __m256i S0, S1;
    std::memcpy(&S0, sums + c, 32);
    std::memcpy(&S1, sums + c + 2, 32);
    const __m256i L = _mm256_unpacklo_epi64(S0, S1), H = _mm256_unpackhi_epi64(S0, S1);
    const __m256i L2 = _mm256_add_epi64(L, lo);
    const __m256i carry = _mm256_cmpgt_epi64(_mm256_xor_si256(lo, flip), _mm256_xor_si256(L2, flip));  // L2 <u lo
    const __m256i H2 = _mm256_sub_epi64(_mm256_add_epi64(H, hi), carry);
    S0 = _mm256_unpacklo_epi64(L2, H2);
    S1 = _mm256_unpackhi_epi64(L2, H2);
    std::memcpy(sums + c, &S0, 32);
    std::memcpy(sums + c + 2, &S1, 32);
  }
  for (; c < n; ++c) sums[c] += toFixed(v[c]);
}

// GCC 12's intrinsics headers trip -Wmaybe-uninitialized on their own _mm512_undefined_* helpers.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// Eight channels per step: the AVX2 algorithm in 512-bit registers with mask registers for the
// selects, the carry and the conditional negation, and masked loads/stores for the last n mod 8
// channels (masked-off float lanes read as +0, which converts to 0, and are not stored).
__attribute__((target("avx512f,avx512vl"))) void addFixedAvx512(FixedSum* sums, const float* v, int n) {
  const __m512i expMask = _mm512_set1_epi64(0xFF), mantMask = _mm512_set1_epi64(0x7FFFFF),
                hidden = _mm512_set1_epi64(0x800000), one = _mm512_set1_epi64(1), c86 = _mm512_set1_epi64(86),
                c64 = _mm512_set1_epi64(64), clampExp = _mm512_set1_epi64(127 + kFixedMaxExponent - 1),
                clampHi = _mm512_set1_epi64(int64_t(1) << (kFixedMaxExponent + kFixedFractionBits - 64)),
                nanExp = _mm512_set1_epi64(0xFF), sign = _mm512_set1_epi64(0x80000000), zero = _mm512_setzero_si512();
  // Float lanes in the order (0, 4, 1, 5, 2, 6, 3, 7): that of the sums' (lo, hi) pairs of channels
  // 0..3 and 4..7 de-interleaved by unpack (which works within 128-bit lanes).
  const __m256i order = _mm256_setr_epi32(0, 4, 1, 5, 2, 6, 3, 7);
  for (int c = 0; c < n; c += 8) {
    const int r = n - c < 8 ? n - c : 8, r0 = r < 4 ? r : 4, r1 = r - r0;
    const __mmask8 lanes = __mmask8((1u << r) - 1), m0 = __mmask8((1u << (2 * r0)) - 1),
                   m1 = __mmask8((1u << (2 * r1)) - 1);
    const __m256i raw = _mm256_permutevar8x32_epi32(_mm256_maskz_loadu_epi32(lanes, v + c), order);
    const __m512i bits = _mm512_cvtepu32_epi64(raw);
    const __m512i e = _mm512_and_si512(_mm512_srli_epi64(bits, 23), expMask);
    const __m512i mant = _mm512_and_si512(bits, mantMask);
    const __m512i m = _mm512_mask_or_epi64(mant, _mm512_test_epi64_mask(e, e), mant, hidden);
    const __m512i s = _mm512_sub_epi64(_mm512_max_epi64(e, one), c86);  // max(e, 1) − 86
    __m512i lo = _mm512_or_si512(_mm512_sllv_epi64(m, s), _mm512_srlv_epi64(m, _mm512_sub_epi64(zero, s)));
    __m512i hi = _mm512_or_si512(_mm512_sllv_epi64(m, _mm512_sub_epi64(s, c64)), _mm512_srlv_epi64(m, _mm512_sub_epi64(c64, s)));
    const __mmask8 clamp = _mm512_cmpgt_epi64_mask(e, clampExp), bad = _mm512_cmpeq_epi64_mask(e, nanExp);
    lo = _mm512_maskz_mov_epi64(__mmask8(~(clamp | bad)), lo);  // clamped: (lo 0, hi 2^38); NaN/Inf: 0
    hi = _mm512_maskz_mov_epi64(__mmask8(~bad), _mm512_mask_mov_epi64(hi, clamp, clampHi));
    // Conditional two's-complement negation: −(hi, lo) = (−hi − (lo ≠ 0), −lo).
    const __mmask8 neg = _mm512_test_epi64_mask(bits, sign), loNonZero = _mm512_test_epi64_mask(lo, lo);
    const __m512i minusHi = _mm512_sub_epi64(zero, hi);
    hi = _mm512_mask_mov_epi64(hi, neg, _mm512_mask_sub_epi64(minusHi, loNonZero, minusHi, one));
    lo = _mm512_mask_sub_epi64(lo, neg, zero, lo);
    // S0 = channels c..c+3 as (lo hi) pairs, S1 = c+4..c+7 -> L = (lo0 lo4 | lo1 lo5 | ...), H alike.
    __m512i S0 = _mm512_maskz_loadu_epi64(m0, sums + c);
    __m512i S1 = r1 ? _mm512_maskz_loadu_epi64(m1, sums + c + 4) : zero;
    const __m512i L = _mm512_unpacklo_epi64(S0, S1), H = _mm512_unpackhi_epi64(S0, S1);
    const __m512i L2 = _mm512_add_epi64(L, lo), Hs = _mm512_add_epi64(H, hi);
    const __m512i H2 = _mm512_mask_add_epi64(Hs, _mm512_cmplt_epu64_mask(L2, lo), Hs, one);  // the carry
    S0 = _mm512_unpacklo_epi64(L2, H2);
    S1 = _mm512_unpackhi_epi64(L2, H2);
    _mm512_mask_storeu_epi64(sums + c, m0, S0);
    if (r1) _mm512_mask_storeu_epi64(sums + c + 4, m1, S1);
  }
}
#pragma GCC diagnostic pop
#endif

struct AddFixedChoice {
  AddFixedFn fn;
  const char* name;
};
bool cpuRunsAvx512() {
#ifdef HF_EXACT_SUM_AVX2
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
#else
  return false;
#endif
}
AddFixedChoice chooseAddFixed() {
#ifdef HF_EXACT_SUM_AVX2
  // HF_SIMD caps the level as it does for hydra_fourier's kernels (hydra_fourier/simd.h): sse2 or
  // baseline -> scalar, avx2 -> at most avx2, anything else -> the best this CPU runs.
  const char* env = std::getenv("HF_SIMD");
  const bool baseline = env && (std::strcmp(env, "sse2") == 0 || std::strcmp(env, "baseline") == 0);
  const bool upToAvx2 = env && std::strcmp(env, "avx2") == 0;
  __builtin_cpu_init();
  if (!baseline && !upToAvx2 && cpuRunsAvx512()) return {&addFixedAvx512, "avx512"};
  if (!baseline && __builtin_cpu_supports("avx2")) return {&addFixedAvx2, "avx2"};
#endif
  return {&addFixedScalar, "scalar"};
}
const AddFixedChoice& addFixedChoice() {
  static const AddFixedChoice c = chooseAddFixed();
  return c;
}

}  // namespace

void addFixed(FixedSum* sums, const float* v, int n) { addFixedChoice().fn(sums, v, n); }
AddFixedFn addFixedKernel(const char* level) {
  if (std::strcmp(level, "scalar") == 0) return &addFixedScalar;
#ifdef HF_EXACT_SUM_AVX2
  __builtin_cpu_init();
  if (std::strcmp(level, "avx2") == 0 && __builtin_cpu_supports("avx2")) return &addFixedAvx2;
  if (std::strcmp(level, "avx512") == 0 && cpuRunsAvx512()) return &addFixedAvx512;
#endif
  return nullptr;
}
const char* addFixedLevel() { return addFixedChoice().name; }

}  // namespace hf
