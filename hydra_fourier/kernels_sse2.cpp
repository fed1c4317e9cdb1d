// Baseline kernels (SSE2: part of x86-64, no -m flag needed; plain C++ elsewhere). The reference
// level of the dispatch in simd.h: every wider level must agree with these to rounding
// (tests/fourier/test_fourier_simd.cpp).
//
// Only kernel_table.h and the intrinsics header are included, and everything but the fill
// function has internal linkage (see kernel_table.h for why).
#include "kernel_table.h"

#include <utility>  // std::integer_sequence (types only)

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace hf::fourier {
namespace {

#define HF_INLINE __attribute__((always_inline)) inline

#if defined(__SSE2__)
// ------------------------------------------------------------------ truncated product
// p_k = a₀ b_k + Σ_{j=1}^{M} a_j (b_{|k−j|} + b_{k+j}) (docs/math.md (3.1)). Output packet v holds
// k = 4v..4v+3; every operand slice is read straight from b (no temporary array, so no
// store-to-load forwarding stalls):
//   lo = b_{|k−j|}: offset o = 4v − j ≥ 0: load b[o..o+3]; o = −1..−3: one shuffle of b[0..3];
//        o < −3: load b[−o−3..−o] and reverse;
//   hi = b_{k+j}: load b[4v+j..]; skipped when 4v + j > M (all zero), so it reads at most up to
//        index N + 2 (zero by the padding invariant).
// Every (j, v) step is a template instance, so all branches are resolved at compile time. The j
// terms are spread over R independent accumulator sets (summed at the end) so that short
// vectors are not bound by the latency of one add chain.
template <int N>
struct ProductSse {
  static constexpr int M = N - 1, V = N / 4;
  static constexpr int R = V == 1 ? 4 : (V <= 3 ? 3 : (V <= 4 ? 2 : 1));

  template <int J, int Vi>
  static HF_INLINE void step(const float* b, __m128 B0, __m128 aj, __m128 (&acc)[R][V]) {
    constexpr int o = 4 * Vi - J;
    __m128 s;
    if constexpr (o >= 0) s = _mm_loadu_ps(b + o);
    else if constexpr (o == -1) s = _mm_shuffle_ps(B0, B0, _MM_SHUFFLE(2, 1, 0, 1));  // b1 b0 b1 b2
    else if constexpr (o == -2) s = _mm_shuffle_ps(B0, B0, _MM_SHUFFLE(1, 0, 1, 2));  // b2 b1 b0 b1
    else if constexpr (o == -3) s = _mm_shuffle_ps(B0, B0, _MM_SHUFFLE(0, 1, 2, 3));  // b3 b2 b1 b0
    else {
      const __m128 x = _mm_loadu_ps(b + (-o - 3));
      s = _mm_shuffle_ps(x, x, _MM_SHUFFLE(0, 1, 2, 3));
    }
    if constexpr (4 * Vi + J <= M) s = _mm_add_ps(s, _mm_loadu_ps(b + 4 * Vi + J));
    acc[J % R][Vi] = _mm_add_ps(acc[J % R][Vi], _mm_mul_ps(aj, s));
  }
  template <int J, int... Vs>
  static HF_INLINE void column(const float* a, const float* b, __m128 B0, __m128 (&acc)[R][V],
                               std::integer_sequence<int, Vs...>) {
    const __m128 aj = _mm_set1_ps(a[J]);
    (step<J, Vs>(b, B0, aj, acc), ...);
  }
  template <int... Js>
  static HF_INLINE void columns(const float* a, const float* b, __m128 B0, __m128 (&acc)[R][V],
                                std::integer_sequence<int, Js...>) {
    (column<Js + 1>(a, b, B0, acc, std::make_integer_sequence<int, V>{}), ...);
  }
  static void run(const float* a, const float* b, float* p) {
    const __m128 B0 = _mm_loadu_ps(b);
    __m128 acc[R][V];
    const __m128 a0 = _mm_set1_ps(a[0]);
    for (int v = 0; v < V; ++v) {
      acc[0][v] = _mm_mul_ps(a0, _mm_loadu_ps(b + 4 * v));
      for (int r = 1; r < R; ++r) acc[r][v] = _mm_setzero_ps();
    }
    columns(a, b, B0, acc, std::make_integer_sequence<int, M>{});
    for (int v = 0; v < V; ++v) {
      __m128 s = acc[0][v];
      for (int r = 1; r < R; ++r) s = _mm_add_ps(s, acc[r][v]);
      _mm_storeu_ps(p + 4 * v, s);
    }
  }
};
template <int N>
void productKernel(const float* a, const float* b, float* p) {
  ProductSse<N>::run(a, b, p);
}

void addScaledK(float* acc, const float* a, float s, int n) {
  const __m128 vs = _mm_set1_ps(s);
  int k = 0;
  for (; k + 4 <= n; k += 4)
    _mm_storeu_ps(acc + k, _mm_add_ps(_mm_loadu_ps(acc + k), _mm_mul_ps(vs, _mm_loadu_ps(a + k))));
  for (; k < n; ++k) acc[k] += s * a[k];
}
#include "horizontal_sum_kernel.inc"
void dot3K(const float* w0, const float* w1, const float* w2, const float* c, int n, float* out) {
  const int np = (n + 3) & ~3;
  __m128 ax = _mm_setzero_ps(), ay = ax, az = ax;
  for (int k = 0; k < np; k += 4) {
    const __m128 v = _mm_loadu_ps(c + k);
    ax = _mm_add_ps(ax, _mm_mul_ps(_mm_loadu_ps(w0 + k), v));
    ay = _mm_add_ps(ay, _mm_mul_ps(_mm_loadu_ps(w1 + k), v));
    az = _mm_add_ps(az, _mm_mul_ps(_mm_loadu_ps(w2 + k), v));
  }
  sum3(ax, ay, az, out);  // horizontal_sum_kernel.inc
}
void blend4K(const float* c0, const float* c1, const float* c2, const float* c3, const float* w, int n,
             float* out) {
  const __m128 w0 = _mm_set1_ps(w[0]), w1 = _mm_set1_ps(w[1]), w2 = _mm_set1_ps(w[2]), w3 = _mm_set1_ps(w[3]);
  int k = 0;
  for (; k + 4 <= n; k += 4) {
    __m128 s = _mm_mul_ps(w0, _mm_loadu_ps(c0 + k));
    s = _mm_add_ps(s, _mm_mul_ps(w1, _mm_loadu_ps(c1 + k)));
    s = _mm_add_ps(s, _mm_mul_ps(w2, _mm_loadu_ps(c2 + k)));
    s = _mm_add_ps(s, _mm_mul_ps(w3, _mm_loadu_ps(c3 + k)));
    _mm_storeu_ps(out + k, s);
  }
  for (; k < n; ++k) out[k] = ((w[0] * c0[k] + w[1] * c1[k]) + w[2] * c2[k]) + w[3] * c3[k];
  const int end = ((n + 3) & ~3) + 4;
  for (; k < end; ++k) out[k] = 0.0f;
}
// Projection rows in double, two lanes per register, up to 8 registers per pass over the rows.
template <int NB>
void projectChunk(const double* v, int count, const double* cosT, int k0, double* out) {
  __m128d acc[NB];
  for (int b = 0; b < NB; ++b) acc[b] = _mm_setzero_pd();
  for (int i = 0; i < count; ++i) {
    const __m128d vi = _mm_set1_pd(v[i]);
    const double* row = cosT + i * 64 + k0;
    for (int b = 0; b < NB; ++b) acc[b] = _mm_add_pd(acc[b], _mm_mul_pd(vi, _mm_loadu_pd(row + 2 * b)));
  }
  for (int b = 0; b < NB; ++b) _mm_storeu_pd(out + k0 + 2 * b, acc[b]);
}
void projectRowsK(const double* v, int count, const double* cosT, int n, double* out) {
  for (int k0 = 0; k0 < n; k0 += 16) {
    const int nb = (n - k0 + 1) / 2 < 8 ? (n - k0 + 1) / 2 : 8;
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

#else  // no SSE2: plain C++ (the same arithmetic, compiler-vectorised where it can)

template <int N>
void productKernel(const float* a, const float* b, float* p) {
  constexpr int M = N - 1;
  float e[3 * N];
  for (int i = 0; i < M; ++i) e[i] = b[M - i];
  for (int i = 0; i < N; ++i) e[M + i] = b[i];
  for (int i = M + N; i < 3 * N; ++i) e[i] = 0.0f;
  float acc[N];
  for (int k = 0; k < N; ++k) acc[k] = a[0] * b[k];
  for (int j = 1; j < N; ++j)
    for (int k = 0; k < N; ++k) acc[k] += a[j] * (e[M - j + k] + e[M + j + k]);
  for (int k = 0; k < N; ++k) p[k] = acc[k];
}
void addScaledK(float* acc, const float* a, float s, int n) {
  for (int k = 0; k < n; ++k) acc[k] += s * a[k];
}
void dot3K(const float* w0, const float* w1, const float* w2, const float* c, int n, float* out) {
  float x = 0, y = 0, z = 0;
  for (int k = 0; k < n; ++k) x += w0[k] * c[k], y += w1[k] * c[k], z += w2[k] * c[k];
  out[0] = x, out[1] = y, out[2] = z;
}
void blend4K(const float* c0, const float* c1, const float* c2, const float* c3, const float* w, int n,
             float* out) {
  int k = 0;
  for (; k < n; ++k) out[k] = ((w[0] * c0[k] + w[1] * c1[k]) + w[2] * c2[k]) + w[3] * c3[k];
  const int end = ((n + 3) & ~3) + 4;
  for (; k < end; ++k) out[k] = 0.0f;
}
void projectRowsK(const double* v, int count, const double* cosT, int n, double* out) {
  for (int k = 0; k < n; ++k) out[k] = 0;
  for (int i = 0; i < count; ++i)
    for (int k = 0; k < n; ++k) out[k] += v[i] * cosT[i * 64 + k];
}
#endif

// ------------------------------------------------------------------ sine-MLP forward pass
// (kernel_table.h: SineMlpPlan; the code is sine_mlp_kernel.inc). Baseline form: 4 lanes, no
// FMA (fma is a multiply and an add), round(u) by the 1.5·2^23 trick (exact for |u| < 2^22; the
// parity is then the low bit of u + 1.5·2^23).
#if defined(__SSE2__)
struct MlpVec {
  using R = __m128;
  static constexpr int L = 4;
  static HF_INLINE R load(const float* p) { return _mm_load_ps(p); }
  static HF_INLINE R loadu(const float* p) { return _mm_loadu_ps(p); }
  static HF_INLINE R set1(float v) { return _mm_set1_ps(v); }
  static HF_INLINE R bcast(const float* p) { return _mm_load1_ps(p); }
  template <int n>
  static HF_INLINE R loadN(const float*) {
    static_assert(n < 0, "4 lanes: no partial packets");
    return _mm_setzero_ps();
  }
  template <int n>
  static HF_INLINE void storeN(float*, R) {
    static_assert(n < 0, "4 lanes: no partial packets");
  }
  static HF_INLINE void store(float* p, R x) { _mm_store_ps(p, x); }
  static HF_INLINE void storeu(float* p, R x) { _mm_storeu_ps(p, x); }
  static HF_INLINE R add(R a, R b) { return _mm_add_ps(a, b); }
  static HF_INLINE R sub(R a, R b) { return _mm_sub_ps(a, b); }
  static HF_INLINE R mul(R a, R b) { return _mm_mul_ps(a, b); }
  static HF_INLINE R fma(R a, R b, R c) { return _mm_add_ps(_mm_mul_ps(a, b), c); }
  static HF_INLINE __m128i reducePi(R u, R& f) {
    const R magic = _mm_set1_ps(12582912.0f);
    const R t = _mm_add_ps(u, magic);
    f = _mm_sub_ps(u, _mm_sub_ps(t, magic));
    return _mm_slli_epi32(_mm_castps_si128(t), 31);
  }
  // r = x − kπ with π = 3.140625 + 9.67653589793e-4 (k·3.140625 exact for |k| < 2^16, so r − k·PB
  // carries the only rounding).
  static HF_INLINE __m128i reduceRad(R x, R& r) {
    const R magic = _mm_set1_ps(12582912.0f);
    const R t = _mm_add_ps(_mm_mul_ps(x, _mm_set1_ps(0.318309873f)), magic);
    const R kf = _mm_sub_ps(t, magic);
    r = _mm_sub_ps(x, _mm_mul_ps(kf, _mm_set1_ps(3.140625f)));
    r = _mm_sub_ps(r, _mm_mul_ps(kf, _mm_set1_ps(9.67653589793e-4f)));
    return _mm_slli_epi32(_mm_castps_si128(t), 31);
  }
  static HF_INLINE R flip(R p, __m128i s) { return _mm_xor_ps(p, _mm_castsi128_ps(s)); }
};
#else  // no SSE2: plain C++, the same arithmetic, one lane
struct MlpVec {
  using R = float;
  static constexpr int L = 1;
  static HF_INLINE R load(const float* p) { return *p; }
  static HF_INLINE R loadu(const float* p) { return *p; }
  static HF_INLINE R set1(float v) { return v; }
  static HF_INLINE R bcast(const float* p) { return *p; }
  template <int n>
  static HF_INLINE R loadN(const float*) {
    static_assert(n < 0, "1 lane: no partial packets");
    return 0;
  }
  template <int n>
  static HF_INLINE void storeN(float*, R) {
    static_assert(n < 0, "1 lane: no partial packets");
  }
  static HF_INLINE void store(float* p, R x) { *p = x; }
  static HF_INLINE void storeu(float* p, R x) { *p = x; }
  static HF_INLINE R add(R a, R b) { return a + b; }
  static HF_INLINE R sub(R a, R b) { return a - b; }
  static HF_INLINE R mul(R a, R b) { return a * b; }
  static HF_INLINE R fma(R a, R b, R c) { return a * b + c; }
  static HF_INLINE bool reducePi(R u, R& f) {
    const float kf = (u + 12582912.0f) - 12582912.0f;
    f = u - kf;
    return (static_cast<long>(kf) & 1) != 0;
  }
  static HF_INLINE bool reduceRad(R x, R& r) {
    const float kf = (x * 0.318309873f + 12582912.0f) - 12582912.0f;
    r = x - kf * 3.140625f;
    r = r - kf * 9.67653589793e-4f;
    return (static_cast<long>(kf) & 1) != 0;
  }
  static HF_INLINE R flip(R p, bool odd) { return odd ? -p : p; }
};
#endif
#define HF_SINE_MLP_KERNEL_LEVEL sse2
#include "sine_mlp_kernel.inc"

// The accumulator sets of productKernel<N> (ProductSse: R by its number of 4-lane packets; the
// plain C++ form has one), summed in order.
#if defined(__SSE2__)
constexpr int productAccumulators(int N) {
  const int V = N / 4;
  return V == 1 ? 4 : (V <= 3 ? 3 : (V <= 4 ? 2 : 1));
}
#else
constexpr int productAccumulators(int) { return 1; }
#endif
constexpr bool productTreeSum(int) { return false; }
#include "product_columns_kernel.inc"

template <int... Q>
void fillProducts(KernelTable& t, std::integer_sequence<int, Q...>) {
  ((t.product[Q + 1] = &productKernel<4 * (Q + 1)>), ...);
}

}  // namespace

void fillKernelsSse2(KernelTable& t) {
  t.level = SimdLevel::Sse2;
  t.name = "sse2";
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
  t.seriesMax32 = nullptr;  // inline in series_max.h (no call)
}

}  // namespace hf::fourier
