// AVX-512 (F, VL, BW, DQ) kernels. This file alone is compiled with the AVX-512 flags
// (hydra_fourier/CMakeLists.txt); simd.h calls fillKernelsAvx512 only on a CPU (and OS) that has
// them, so the rest of the binary stays baseline x86-64. Only kernel_table.h and the intrinsics
// header are included, and everything but the fill function has internal linkage (see
// kernel_table.h for why).
#include "kernel_table.h"

#include <immintrin.h>

#include <utility>  // std::integer_sequence (types only)

namespace hf::fourier {
namespace {

#define HF_INLINE __attribute__((always_inline)) inline

struct Idx16 {
  alignas(64) int v[16][16];
};
constexpr Idx16 makeAbs16() {  // v[d][i] = |i − d|
  Idx16 t{};
  for (int d = 0; d < 16; ++d)
    for (int i = 0; i < 16; ++i) t.v[d][i] = i >= d ? i - d : d - i;
  return t;
}
constexpr Idx16 kAbs16 = makeAbs16();
alignas(64) constexpr int kRev16[16] = {15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0};
alignas(64) constexpr int kRevShift16[16] = {0, 15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1};  // lane i: 16 − i

HF_INLINE __m512i idx(const int* p) { return _mm512_load_si512(reinterpret_cast<const void*>(p)); }
// vpermps; written as the merge-masked form with an all-ones mask because GCC 12's plain
// _mm512_permutexvar_ps trips -Wuninitialized (its _mm512_undefined_ps) in every instance.
HF_INLINE __m512 permute(__m512i i, __m512 v) { return _mm512_mask_permutexvar_ps(v, __mmask16(0xFFFF), i, v); }
constexpr __mmask16 lanes(int c) { return c >= 16 ? __mmask16(0xFFFF) : c <= 0 ? __mmask16(0) : __mmask16((1u << c) - 1); }

// ------------------------------------------------------------------ truncated product
// p_k = a₀ b_k + Σ_{j=1}^{M} a_j (b_{|k−j|} + b_{k+j}) (docs/math.md (3.1)), k in packets of 16 (the last
// one masked when N is not a multiple of 16). Operand slices: lo = b_{|k−j|} is a (masked) load
// (o = k0 − j ≥ 0), a lane permutation of b[0..16) (−16 < o < 0) or a reversed load (o ≤ −16);
// hi = b_{k+j} is a load masked to the lanes with k + j < N. Lanes past N are never stored. The j
// terms go to R independent accumulator sets (FMA latency).
template <int N>
struct ProductAvx512 {
  static constexpr int M = N - 1, V = (N + 15) / 16;
  static constexpr int R = V <= 2 ? 4 : 2;
  using Acc = __m512[R][V];
  static constexpr int lanesOf(int v) { return N - 16 * v < 16 ? N - 16 * v : 16; }

  template <int J, int Vi>
  static HF_INLINE void step(const float* b, __m512 B0, __m512 aj, Acc& acc) {
    constexpr int k0 = 16 * Vi, o = k0 - J, L = lanesOf(Vi);
    __m512 s;
    if constexpr (o >= 0) {
      if constexpr (L == 16) s = _mm512_loadu_ps(b + o);
      else s = _mm512_maskz_loadu_ps(lanes(L), b + o);
    } else if constexpr (o > -16) {
      s = permute(idx(kAbs16.v[-o]), B0);
    } else {
      s = permute(idx(kRev16), _mm512_loadu_ps(b + (-o - 15)));
    }
    if constexpr (k0 + J <= M) {
      constexpr int c = (N - k0 - J) < L ? (N - k0 - J) : L;
      if constexpr (c == 16) s = _mm512_add_ps(s, _mm512_loadu_ps(b + k0 + J));
      else s = _mm512_add_ps(s, _mm512_maskz_loadu_ps(lanes(c), b + k0 + J));
    }
    acc[J % R][Vi] = _mm512_fmadd_ps(aj, s, acc[J % R][Vi]);
  }
  template <int J, int... Vs>
  static HF_INLINE void column(const float* a, const float* b, __m512 B0, Acc& acc, std::integer_sequence<int, Vs...>) {
    const __m512 aj = _mm512_set1_ps(a[J]);
    (step<J, Vs>(b, B0, aj, acc), ...);
  }
  template <int... Js>
  static HF_INLINE void columns(const float* a, const float* b, __m512 B0, Acc& acc, std::integer_sequence<int, Js...>) {
    (column<Js + 1>(a, b, B0, acc, std::make_integer_sequence<int, V>{}), ...);
  }
  template <int... Vs>
  static HF_INLINE void init(const float* a, const float* b, Acc& acc, std::integer_sequence<int, Vs...>) {
    const __m512 a0 = _mm512_set1_ps(a[0]);
    // (an FMA with 0, not a multiplication: see ProductAvx2::run in kernels_avx2.cpp)
    ((acc[0][Vs] = _mm512_fmadd_ps(a0, _mm512_maskz_loadu_ps(lanes(lanesOf(Vs)), b + 16 * Vs), _mm512_setzero_ps())), ...);
  }
  template <int... Vs>
  static HF_INLINE void finish(float* p, Acc& acc, std::integer_sequence<int, Vs...>) {
    auto one = [&](auto vc) {
      constexpr int v = decltype(vc)::value;
      __m512 s = acc[0][v];
      for (int r = 1; r < R; ++r) s = _mm512_add_ps(s, acc[r][v]);
      if constexpr (lanesOf(v) == 16) _mm512_storeu_ps(p + 16 * v, s);
      else _mm512_mask_storeu_ps(p + 16 * v, lanes(lanesOf(v)), s);
    };
    (one(std::integral_constant<int, Vs>{}), ...);
  }
  static void run(const float* a, const float* b, float* p) {
    const __m512 B0 = _mm512_maskz_loadu_ps(lanes(N), b);
    Acc acc;
    for (int r = 1; r < R; ++r)
      for (int v = 0; v < V; ++v) acc[r][v] = _mm512_setzero_ps();
    init(a, b, acc, std::make_integer_sequence<int, V>{});
    columns(a, b, B0, acc, std::make_integer_sequence<int, M>{});
    finish(p, acc, std::make_integer_sequence<int, V>{});
  }
};
// N <= 16 (one vector): both operand slices are lane shifts of registers, so a column costs no
// load but the broadcast of a_j and no index vector or mask. With E = (El, B) the 32 lanes
// E[16 + t] = b_t, E[16 − t] = b_t (El = B mirrored, lane 0 zero), lo_j = E[16 + k − j] is
// valignd(B, El, 16 − j) and hi_j = b_{k+j} (zero from N on: B's lanes past N are zero) is
// valignd(0, B, j). Four accumulators (FMA latency), summed as a tree.
template <int N>
struct ProductAvx512Small {
  static constexpr int M = N - 1;
  template <int J>
  static HF_INLINE void column(const float* a, __m512i B, __m512i El, __m512 (&acc)[4]) {
    const __m512i z = _mm512_setzero_si512();
    // (merge-masked forms with all-ones masks: GCC 12's plain valignd trips -Wuninitialized, see permute)
    const __m512 lo = _mm512_castsi512_ps(_mm512_mask_alignr_epi32(B, __mmask16(0xFFFF), B, El, 16 - J));
    const __m512 hi = _mm512_castsi512_ps(_mm512_mask_alignr_epi32(B, __mmask16(0xFFFF), z, B, J));
    acc[J % 4] = _mm512_fmadd_ps(_mm512_set1_ps(a[J]), _mm512_add_ps(lo, hi), acc[J % 4]);
  }
  template <int... Js>
  static HF_INLINE void columns(const float* a, __m512i B, __m512i El, __m512 (&acc)[4], std::integer_sequence<int, Js...>) {
    (column<Js + 1>(a, B, El, acc), ...);
  }
  static void run(const float* a, const float* b, float* p) {
    const __m512 B0 = _mm512_maskz_loadu_ps(lanes(N), b);
    const __m512 Elf = _mm512_maskz_permutexvar_ps(__mmask16(0xFFFE), idx(kRevShift16), B0);
    const __m512i B = _mm512_castps_si512(B0), El = _mm512_castps_si512(Elf);
    // (a₀·b as an FMA with 0, not a multiplication: see ProductAvx2::run in kernels_avx2.cpp)
    __m512 acc[4] = {_mm512_fmadd_ps(_mm512_set1_ps(a[0]), B0, _mm512_setzero_ps()), _mm512_setzero_ps(),
                     _mm512_setzero_ps(), _mm512_setzero_ps()};
    columns(a, B, El, acc, std::make_integer_sequence<int, M>{});
    const __m512 s = _mm512_add_ps(_mm512_add_ps(acc[0], acc[1]), _mm512_add_ps(acc[2], acc[3]));
    if constexpr (N == 16) _mm512_storeu_ps(p, s);
    else _mm512_mask_storeu_ps(p, lanes(N), s);
  }
};
template <int N>
void productKernel(const float* a, const float* b, float* p) {
  if constexpr (N <= 16) ProductAvx512Small<N>::run(a, b, p);
  else ProductAvx512<N>::run(a, b, p);
}

// ------------------------------------------------------------------ linear kernels (masked tails)
// (addScaled: the AVX2 kernel, set by simd.cpp; its whole 8-lane stores and one blend beat masked
// 512-bit loads and stores on these 4..64-float vectors.)
#include "horizontal_sum_kernel.inc"
void dot3K(const float* w0, const float* w1, const float* w2, const float* c, int n, float* out) {
  __m512 ax = _mm512_setzero_ps(), ay = ax, az = ax;
  for (int k = 0; k < n; k += 16) {  // rows have 64 entries
    const __m512 v = _mm512_maskz_loadu_ps(lanes(n - k), c + k);
    ax = _mm512_fmadd_ps(_mm512_loadu_ps(w0 + k), v, ax);
    ay = _mm512_fmadd_ps(_mm512_loadu_ps(w1 + k), v, ay);
    az = _mm512_fmadd_ps(_mm512_loadu_ps(w2 + k), v, az);
  }
  sum3(ax, ay, az, out);  // horizontal_sum_kernel.inc
}
void blend4K(const float* c0, const float* c1, const float* c2, const float* c3, const float* w, int n,
             float* out) {
  const __m512 w0 = _mm512_set1_ps(w[0]), w1 = _mm512_set1_ps(w[1]), w2 = _mm512_set1_ps(w[2]),
               w3 = _mm512_set1_ps(w[3]);
  const int end = ((n + 3) & ~3) + 4;
  for (int k = 0; k < end; k += 16) {
    const __mmask16 m = lanes(n - k);
    __m512 s = _mm512_mul_ps(w0, _mm512_maskz_loadu_ps(m, c0 + k));
    s = _mm512_fmadd_ps(w1, _mm512_maskz_loadu_ps(m, c1 + k), s);
    s = _mm512_fmadd_ps(w2, _mm512_maskz_loadu_ps(m, c2 + k), s);
    s = _mm512_fmadd_ps(w3, _mm512_maskz_loadu_ps(m, c3 + k), s);
    _mm512_mask_storeu_ps(out + k, lanes(end - k), s);
  }
}
template <int NB>
void projectChunk(const double* v, int count, const double* cosT, double* out) {
  __m512d acc[NB];
  for (int b = 0; b < NB; ++b) acc[b] = _mm512_setzero_pd();
  for (int i = 0; i < count; ++i) {
    const __m512d vi = _mm512_set1_pd(v[i]);
    const double* row = cosT + i * 64;
    for (int b = 0; b < NB; ++b) acc[b] = _mm512_fmadd_pd(vi, _mm512_loadu_pd(row + 8 * b), acc[b]);
  }
  for (int b = 0; b < NB; ++b) _mm512_storeu_pd(out + 8 * b, acc[b]);
}
void projectRowsK(const double* v, int count, const double* cosT, int n, double* out) {
  switch ((n + 7) / 8) {
    case 1: projectChunk<1>(v, count, cosT, out); break;
    case 2: projectChunk<2>(v, count, cosT, out); break;
    case 3: projectChunk<3>(v, count, cosT, out); break;
    case 4: projectChunk<4>(v, count, cosT, out); break;
    case 5: projectChunk<5>(v, count, cosT, out); break;
    case 6: projectChunk<6>(v, count, cosT, out); break;
    case 7: projectChunk<7>(v, count, cosT, out); break;
    default: projectChunk<8>(v, count, cosT, out); break;
  }
}

// ------------------------------------------------------------------ sine-MLP forward pass
// (kernel_table.h: SineMlpPlan; the code is sine_mlp_kernel.inc). 16 lanes with FMA; a partial
// packet (an output group of fewer than 16 coefficients) is masked.
struct MlpVec {
  using R = __m512;
  static constexpr int L = 16;
  static HF_INLINE R load(const float* p) { return _mm512_load_ps(p); }
  static HF_INLINE R loadu(const float* p) { return _mm512_loadu_ps(p); }
  static HF_INLINE R set1(float v) { return _mm512_set1_ps(v); }
  static HF_INLINE R bcast(const float* p) { return _mm512_set1_ps(*p); }
  template <int n>
  static HF_INLINE R loadN(const float* p) {
    return _mm512_maskz_loadu_ps(__mmask16((1u << n) - 1), p);
  }
  template <int n>
  static HF_INLINE void storeN(float* p, R x) {
    _mm512_mask_storeu_ps(p, __mmask16((1u << n) - 1), x);
  }
  static HF_INLINE void store(float* p, R x) { _mm512_store_ps(p, x); }
  static HF_INLINE void storeu(float* p, R x) { _mm512_storeu_ps(p, x); }
  static HF_INLINE R add(R a, R b) { return _mm512_add_ps(a, b); }
  static HF_INLINE R sub(R a, R b) { return _mm512_sub_ps(a, b); }
  static HF_INLINE R mul(R a, R b) { return _mm512_mul_ps(a, b); }
  static HF_INLINE R fma(R a, R b, R c) { return _mm512_fmadd_ps(a, b, c); }
  // Merge-masked forms with all-ones masks: the plain ones trip GCC 12's -Wuninitialized (see permute).
  static HF_INLINE R roundInt(R x) {
    return _mm512_mask_roundscale_ps(x, __mmask16(0xFFFF), x, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  }
  static HF_INLINE __m512i parity(R kf) {  // parity of k = round(u) as the sign bit
    const __m512i ki = _mm512_mask_cvtps_epi32(_mm512_castps_si512(kf), __mmask16(0xFFFF), kf);
    return _mm512_mask_slli_epi32(ki, __mmask16(0xFFFF), ki, 31);
  }
  static HF_INLINE __m512i reducePi(R u, R& f) {
    const R kf = roundInt(u);
    f = _mm512_sub_ps(u, kf);
    return parity(kf);
  }
  // r = x − kπ as in kernels_avx2.cpp (two FMA steps, the first exact).
  static HF_INLINE __m512i reduceRad(R x, R& r) {
    const R kf = roundInt(_mm512_mul_ps(x, _mm512_set1_ps(0.318309886f)));
    r = _mm512_fnmadd_ps(kf, _mm512_set1_ps(3.14159274e+00f), x);
    r = _mm512_fnmadd_ps(kf, _mm512_set1_ps(-8.74227766e-08f), r);
    return parity(kf);
  }
  static HF_INLINE R flip(R p, __m512i s) { return _mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(p), s)); }
};
#define HF_SINE_MLP_KERNEL_LEVEL avx512
#include "sine_mlp_kernel.inc"

// The accumulators of productKernel<N>: ProductAvx512Small (N <= 16) has four, summed as a tree;
// ProductAvx512 R sets by its number of 16-lane packets, summed in order.
constexpr int productAccumulators(int N) {
  const int V = (N + 15) / 16;
  return N <= 16 ? 4 : (V <= 2 ? 4 : 2);
}
constexpr bool productTreeSum(int N) { return N <= 16; }
#include "product_columns_kernel.inc"
#include "series_max_kernel.inc"

template <int... Q>
void fillProducts(KernelTable& t, std::integer_sequence<int, Q...>) {
  ((t.product[Q + 1] = &productKernel<4 * (Q + 1)>), ...);
}

// The table fill in the anonymous namespace and out of line: the compiler may combine these
// pointer stores into wide vector stores (it did), and only internal-linkage functions of this
// object may hold wide instructions (scripts/check_baseline_isa.sh); the exported fill below is a call.
__attribute__((noinline)) void fillTable(KernelTable& t) {
  t.level = SimdLevel::Avx512;
  t.name = "avx512";
  t.product[0] = nullptr;
  fillProducts(t, std::make_integer_sequence<int, 16>{});
  fillProductColumns(t, std::make_integer_sequence<int, 16>{});
  t.addScaled = nullptr;  // simd.cpp: the AVX2 kernel
  t.dot3 = &dot3K;
  t.blend4 = &blend4K;
  t.projectRows = &projectRowsK;
  t.sineMlpForward = &sineMlpForwardK;
  t.sineMlpSin = &sineMlpSinK;
  t.sineMlpSinPi = &sineMlpSinPiK;
  t.seriesMax32 = &seriesMax32K;
}

}  // namespace

void fillKernelsAvx512(KernelTable& t) { fillTable(t); }

}  // namespace hf::fourier
