// AVX2 + FMA kernels. This file alone is compiled with -mavx2 -mfma (hydra_fourier/CMakeLists.txt);
// simd.h calls fillKernelsAvx2 only on a CPU that has both, so the rest of the binary stays
// baseline x86-64. Only kernel_table.h and the intrinsics header are included, and everything but
// the fill function has internal linkage (see kernel_table.h for why).
#include "kernel_table.h"

#include <immintrin.h>

#include <utility>  // std::integer_sequence (types only)

namespace hf::fourier {
namespace {

#define HF_INLINE __attribute__((always_inline)) inline

struct Idx8 {
  alignas(32) int v[9][8];
};
constexpr Idx8 makeAbs8() {  // v[d][i] = |i − d|
  Idx8 t{};
  for (int d = 0; d < 8; ++d)
    for (int i = 0; i < 8; ++i) t.v[d][i] = i >= d ? i - d : d - i;
  return t;
}
constexpr Idx8 makeMask8() {  // v[c][i] = i < c ? −1 : 0
  Idx8 t{};
  for (int c = 0; c <= 8; ++c)
    for (int i = 0; i < 8; ++i) t.v[c][i] = i < c ? -1 : 0;
  return t;
}
constexpr Idx8 kAbs8 = makeAbs8();
constexpr Idx8 kMask8 = makeMask8();
alignas(32) constexpr int kRev8[8] = {7, 6, 5, 4, 3, 2, 1, 0};

HF_INLINE __m256i idx(const int* p) { return _mm256_load_si256(reinterpret_cast<const __m256i*>(p)); }

// ------------------------------------------------------------------ truncated product
// p_k = a₀ b_k + Σ_{j=1}^{M} a_j (b_{|k−j|} + b_{k+j}) (docs/math.md (3.1)), k in packets of 8 (ymm) and,
// when N is not a multiple of 8, one packet of 4 (xmm) at the end. Operand slices come straight
// from b: lo = b_{|k−j|} is a load (o = k0 − j ≥ 0), a lane permutation of b[0..8) (−8 < o < 0)
// or a reversed load (o ≤ −8); hi = b_{k+j} is a load, masked where it would read past the
// padding. The j terms go to R independent accumulator sets (FMA latency).
template <int N>
struct ProductAvx2 {
  static constexpr int M = N - 1, VY = N / 8;
  static constexpr bool kTail = (N % 8) != 0;  // xmm packet at k0 = 8·VY
  static constexpr int V = VY + (kTail ? 1 : 0);
  static constexpr int R = V <= 2 ? 4 : (V == 3 ? 3 : (V <= 6 ? 2 : 1));
  static constexpr int VYa = VY > 0 ? VY : 1;
  using AccY = __m256[R][VYa];
  using AccX = __m128[R];

  template <int J, int Vi>
  static HF_INLINE void stepY(const float* b, __m256 BY, __m256 aj, AccY& acc) {
    constexpr int k0 = 8 * Vi, o = k0 - J;
    __m256 s;
    if constexpr (o >= 0) s = _mm256_loadu_ps(b + o);
    else if constexpr (o > -8) s = _mm256_permutevar8x32_ps(BY, idx(kAbs8.v[-o]));
    else s = _mm256_permutevar8x32_ps(_mm256_loadu_ps(b + (-o - 7)), idx(kRev8));
    if constexpr (k0 + J <= M) {
      __m256 h;
      if constexpr (k0 + J + 7 <= N + 3) h = _mm256_loadu_ps(b + k0 + J);  // padding is zero
      else h = _mm256_maskload_ps(b + k0 + J, idx(kMask8.v[N - k0 - J]));
      s = _mm256_add_ps(s, h);
    }
    acc[J % R][Vi] = _mm256_fmadd_ps(aj, s, acc[J % R][Vi]);
  }
  template <int J>
  static HF_INLINE void stepX(const float* b, __m128 BX, __m128 aj, AccX& acc) {
    constexpr int k0 = 8 * VY, o = k0 - J;
    __m128 s;
    if constexpr (o >= 0) s = _mm_loadu_ps(b + o);
    else if constexpr (o == -1) s = _mm_shuffle_ps(BX, BX, _MM_SHUFFLE(2, 1, 0, 1));
    else if constexpr (o == -2) s = _mm_shuffle_ps(BX, BX, _MM_SHUFFLE(1, 0, 1, 2));
    else if constexpr (o == -3) s = _mm_shuffle_ps(BX, BX, _MM_SHUFFLE(0, 1, 2, 3));
    else {
      const __m128 x = _mm_loadu_ps(b + (-o - 3));
      s = _mm_shuffle_ps(x, x, _MM_SHUFFLE(0, 1, 2, 3));
    }
    if constexpr (k0 + J <= M) s = _mm_add_ps(s, _mm_loadu_ps(b + k0 + J));  // reads ≤ N + 2
    acc[J % R] = _mm_fmadd_ps(aj, s, acc[J % R]);
  }
  template <int J, int... Vs>
  static HF_INLINE void column(const float* a, const float* b, __m256 BY, __m128 BX, AccY& acc, AccX& accx,
                               std::integer_sequence<int, Vs...>) {
    const __m256 aj = _mm256_broadcast_ss(a + J);
    (stepY<J, Vs>(b, BY, aj, acc), ...);
    if constexpr (kTail) stepX<J>(b, BX, _mm256_castps256_ps128(aj), accx);
  }
  template <int... Js>
  static HF_INLINE void columns(const float* a, const float* b, __m256 BY, __m128 BX, AccY& acc, AccX& accx,
                                std::integer_sequence<int, Js...>) {
    (column<Js + 1>(a, b, BY, BX, acc, accx, std::make_integer_sequence<int, VY>{}), ...);
  }
  static void run(const float* a, const float* b, float* p) {
    __m256 BY = _mm256_setzero_ps();
    if constexpr (VY > 0) BY = _mm256_loadu_ps(b);
    const __m128 BX = _mm_loadu_ps(b);
    AccY acc;
    AccX accx;
    const __m256 a0 = _mm256_broadcast_ss(a);
    for (int r = 0; r < R; ++r) {
      for (int v = 0; v < VYa; ++v) acc[r][v] = _mm256_setzero_ps();
      accx[r] = _mm_setzero_ps();
    }
    // a₀·b as an FMA with 0 (the same value as the product, up to the sign of a zero): a plain
    // multiplication here could be contracted by the compiler (-ffp-contract) with the final sum
    // when no column lands in set 0 (N ≤ R), which made the bits depend on the compiler's choice.
    for (int v = 0; v < VY; ++v) acc[0][v] = _mm256_fmadd_ps(a0, _mm256_loadu_ps(b + 8 * v), _mm256_setzero_ps());
    if constexpr (kTail) accx[0] = _mm_fmadd_ps(_mm256_castps256_ps128(a0), _mm_loadu_ps(b + 8 * VY), _mm_setzero_ps());
    columns(a, b, BY, BX, acc, accx, std::make_integer_sequence<int, M>{});
    for (int v = 0; v < VY; ++v) {
      __m256 s = acc[0][v];
      for (int r = 1; r < R; ++r) s = _mm256_add_ps(s, acc[r][v]);
      _mm256_storeu_ps(p + 8 * v, s);
    }
    if constexpr (kTail) {
      __m128 s = accx[0];
      for (int r = 1; r < R; ++r) s = _mm_add_ps(s, accx[r]);
      _mm_storeu_ps(p + 8 * VY, s);
    }
  }
};
template <int N>
void productKernel(const float* a, const float* b, float* p) {
  ProductAvx2<N>::run(a, b, p);
}

// ------------------------------------------------------------------ linear kernels
// Tails read whole packets up to ⌈n/8⌉·8 ≤ paddedSize(n) + 4 (inside the zero padding) and write
// back the old values there.
void addScaledK(float* acc, const float* a, float s, int n) {
  const __m256 vs = _mm256_set1_ps(s);
  int k = 0;
  for (; k + 8 <= n; k += 8)
    _mm256_storeu_ps(acc + k, _mm256_fmadd_ps(vs, _mm256_loadu_ps(a + k), _mm256_loadu_ps(acc + k)));
  if (k < n) {
    const __m256 old = _mm256_loadu_ps(acc + k);
    const __m256 nw = _mm256_fmadd_ps(vs, _mm256_loadu_ps(a + k), old);
    _mm256_storeu_ps(acc + k, _mm256_blendv_ps(old, nw, _mm256_castsi256_ps(idx(kMask8.v[n - k]))));
  }
}
#include "horizontal_sum_kernel.inc"
void dot3K(const float* w0, const float* w1, const float* w2, const float* c, int n, float* out) {
  __m256 ax = _mm256_setzero_ps(), ay = ax, az = ax;
  for (int k = 0; k < n; k += 8) {  // c is zero from n to ⌈n/8⌉·8 (padding); rows have 64 entries
    const __m256 v = _mm256_loadu_ps(c + k);
    ax = _mm256_fmadd_ps(_mm256_loadu_ps(w0 + k), v, ax);
    ay = _mm256_fmadd_ps(_mm256_loadu_ps(w1 + k), v, ay);
    az = _mm256_fmadd_ps(_mm256_loadu_ps(w2 + k), v, az);
  }
  sum3(ax, ay, az, out);  // horizontal_sum_kernel.inc
}
void blend4K(const float* c0, const float* c1, const float* c2, const float* c3, const float* w, int n,
             float* out) {
  const __m256 w0 = _mm256_broadcast_ss(w), w1 = _mm256_broadcast_ss(w + 1), w2 = _mm256_broadcast_ss(w + 2),
               w3 = _mm256_broadcast_ss(w + 3);
  const int end = ((n + 3) & ~3) + 4;
  int k = 0;
  for (; k + 8 <= n; k += 8) {
    __m256 s = _mm256_mul_ps(w0, _mm256_loadu_ps(c0 + k));
    s = _mm256_fmadd_ps(w1, _mm256_loadu_ps(c1 + k), s);
    s = _mm256_fmadd_ps(w2, _mm256_loadu_ps(c2 + k), s);
    s = _mm256_fmadd_ps(w3, _mm256_loadu_ps(c3 + k), s);
    _mm256_storeu_ps(out + k, s);
  }
  for (; k + 8 <= end; k += 8) {  // the taps are unpadded: masked loads (zero beyond n)
    const int c = n - k > 0 ? n - k : 0;
    const __m256i m = idx(kMask8.v[c]);
    __m256 s = _mm256_mul_ps(w0, _mm256_maskload_ps(c0 + k, m));
    s = _mm256_fmadd_ps(w1, _mm256_maskload_ps(c1 + k, m), s);
    s = _mm256_fmadd_ps(w2, _mm256_maskload_ps(c2 + k, m), s);
    s = _mm256_fmadd_ps(w3, _mm256_maskload_ps(c3 + k, m), s);
    _mm256_storeu_ps(out + k, s);
  }
  if (k < end) _mm_storeu_ps(out + k, _mm_setzero_ps());  // k >= paddedSize(n) >= n here
}
template <int NB>
void projectChunk(const double* v, int count, const double* cosT, int k0, double* out) {
  __m256d acc[NB];
  for (int b = 0; b < NB; ++b) acc[b] = _mm256_setzero_pd();
  for (int i = 0; i < count; ++i) {
    const __m256d vi = _mm256_broadcast_sd(v + i);
    const double* row = cosT + i * 64 + k0;
    for (int b = 0; b < NB; ++b) acc[b] = _mm256_fmadd_pd(vi, _mm256_loadu_pd(row + 4 * b), acc[b]);
  }
  for (int b = 0; b < NB; ++b) _mm256_storeu_pd(out + k0 + 4 * b, acc[b]);
}
void projectRowsK(const double* v, int count, const double* cosT, int n, double* out) {
  for (int k0 = 0; k0 < n; k0 += 32) {
    const int nb = (n - k0 + 3) / 4 < 8 ? (n - k0 + 3) / 4 : 8;
    switch (nb) {
      case 1: projectChunk<1>(v, count, cosT, k0, out); break;
      case 2: projectChunk<2>(v, count, cosT, k0, out); break;
      case 3: projectChunk<3>(v, count, cosT, k0, out); break;
      case 4: projectChunk<4>(v, count, cosT, k0, out); break;
      case 5: projectChunk<5>(v, count, cosT, k0, out); break;
      case 6: projectChunk<6>(v, count, cosT, k0, out); break;
      case 7: projectChunk<7>(v, count, cosT, k0, out); break;
      default: projectChunk<8>(v, count, cosT, k0, out); break;
    }
  }
}

// ------------------------------------------------------------------ sine-MLP forward pass
// (kernel_table.h: SineMlpPlan; the code is sine_mlp_kernel.inc). 8 lanes with FMA; a partial
// packet (an output group of 4 mod 8 coefficients) is one xmm.
struct MlpVec {
  using R = __m256;
  static constexpr int L = 8;
  static HF_INLINE R load(const float* p) { return _mm256_load_ps(p); }
  static HF_INLINE R loadu(const float* p) { return _mm256_loadu_ps(p); }
  static HF_INLINE R set1(float v) { return _mm256_set1_ps(v); }
  static HF_INLINE R bcast(const float* p) { return _mm256_broadcast_ss(p); }
  template <int n>
  static HF_INLINE R loadN(const float* p) {
    static_assert(n == 4);
    return _mm256_zextps128_ps256(_mm_loadu_ps(p));
  }
  template <int n>
  static HF_INLINE void storeN(float* p, R x) {
    static_assert(n == 4);
    _mm_storeu_ps(p, _mm256_castps256_ps128(x));
  }
  static HF_INLINE void store(float* p, R x) { _mm256_store_ps(p, x); }
  static HF_INLINE void storeu(float* p, R x) { _mm256_storeu_ps(p, x); }
  static HF_INLINE R add(R a, R b) { return _mm256_add_ps(a, b); }
  static HF_INLINE R sub(R a, R b) { return _mm256_sub_ps(a, b); }
  static HF_INLINE R mul(R a, R b) { return _mm256_mul_ps(a, b); }
  static HF_INLINE R fma(R a, R b, R c) { return _mm256_fmadd_ps(a, b, c); }
  // Parity of k = round(u) as the sign bit (k < 2^31).
  static HF_INLINE __m256i parity(R kf) { return _mm256_slli_epi32(_mm256_cvtps_epi32(kf), 31); }
  static HF_INLINE __m256i reducePi(R u, R& f) {
    const R kf = _mm256_round_ps(u, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
    f = _mm256_sub_ps(u, kf);
    return parity(kf);
  }
  // r = x − kπ, π = float(π) + its remainder, each step one FMA (the first exact; the dropped tail
  // of π is 3.4e-15·k).
  static HF_INLINE __m256i reduceRad(R x, R& r) {
    const R kf = _mm256_round_ps(_mm256_mul_ps(x, _mm256_set1_ps(0.318309886f)), _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
    r = _mm256_fnmadd_ps(kf, _mm256_set1_ps(3.14159274e+00f), x);
    r = _mm256_fnmadd_ps(kf, _mm256_set1_ps(-8.74227766e-08f), r);
    return parity(kf);
  }
  static HF_INLINE R flip(R p, __m256i s) { return _mm256_xor_ps(p, _mm256_castsi256_ps(s)); }
};
#define HF_SINE_MLP_KERNEL_LEVEL avx2
#include "sine_mlp_kernel.inc"

// The accumulator sets of ProductAvx2<N> (R by its number of 8- and 4-lane packets), summed in order.
constexpr int productAccumulators(int N) {
  const int V = N / 8 + (N % 8 != 0 ? 1 : 0);
  return V <= 2 ? 4 : (V == 3 ? 3 : (V <= 6 ? 2 : 1));
}
constexpr bool productTreeSum(int) { return false; }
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
  t.level = SimdLevel::Avx2;
  t.name = "avx2+fma";
  t.product[0] = nullptr;
  fillProducts(t, std::make_integer_sequence<int, 16>{});
  fillProductColumns(t, std::make_integer_sequence<int, 16>{});
  t.addScaled = &addScaledK;
  t.dot3 = &dot3K;
  t.blend4 = &blend4K;
  t.projectRows = &projectRowsK;
  t.sineMlpForward = &sineMlpForwardK;
  t.sineMlpSin = &sineMlpSinK;
  t.sineMlpSinPi = &sineMlpSinPiK;
  t.seriesMax32 = &seriesMax32K;
}

}  // namespace

void fillKernelsAvx2(KernelTable& t) { fillTable(t); }

}  // namespace hf::fourier
