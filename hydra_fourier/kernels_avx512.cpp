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

HF_INLINE __m512i idx(const int* p) { return _mm512_load_si512(reinterpret_cast<const void*>(p)); }
// vpermps; written as the merge-masked form with an all-ones mask because GCC 12's plain
// _mm512_permutexvar_ps trips -Wuninitialized (its _mm512_undefined_ps) in every instance.
HF_INLINE __m512 permute(__m512i i, __m512 v) { return _mm512_mask_permutexvar_ps(v, __mmask16(0xFFFF), i, v); }
constexpr __mmask16 lanes(int c) { return c >= 16 ? __mmask16(0xFFFF) : c <= 0 ? __mmask16(0) : __mmask16((1u << c) - 1); }

// ------------------------------------------------------------------ truncated product
// p_k = a₀ b_k + Σ_{j=1}^{M} a_j (b_{|k−j|} + b_{k+j}) (MATH §3.1), k in packets of 16 (the last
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
    ((acc[0][Vs] = _mm512_mul_ps(a0, _mm512_maskz_loadu_ps(lanes(lanesOf(Vs)), b + 16 * Vs))), ...);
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
template <int N>
void productKernel(const float* a, const float* b, float* p) {
  ProductAvx512<N>::run(a, b, p);
}

// ------------------------------------------------------------------ linear kernels (masked tails)
void addScaledK(float* acc, const float* a, float s, int n) {
  const __m512 vs = _mm512_set1_ps(s);
  for (int k = 0; k < n; k += 16) {
    const __mmask16 m = lanes(n - k);
    const __m512 v = _mm512_fmadd_ps(vs, _mm512_maskz_loadu_ps(m, a + k), _mm512_maskz_loadu_ps(m, acc + k));
    _mm512_mask_storeu_ps(acc + k, m, v);
  }
}
void scaledK(float* out, const float* a, float s, int padded) {
  const __m512 vs = _mm512_set1_ps(s);
  for (int k = 0; k < padded; k += 16) {
    const __mmask16 m = lanes(padded - k);
    _mm512_mask_storeu_ps(out + k, m, _mm512_mul_ps(vs, _mm512_maskz_loadu_ps(m, a + k)));
  }
}
HF_INLINE __m128 fold(__m512 v) {
  // (merge-masked extracts with all-ones masks: GCC 12's casts and plain extracts trip
  // -Wuninitialized, see permute)
  const __m256 z = _mm256_setzero_ps();
  const __m256 h = _mm256_add_ps(_mm512_mask_extractf32x8_ps(z, __mmask8(0xFF), v, 0),
                                 _mm512_mask_extractf32x8_ps(z, __mmask8(0xFF), v, 1));
  return _mm_add_ps(_mm256_castps256_ps128(h), _mm256_extractf128_ps(h, 1));
}
void dot3K(const float* w0, const float* w1, const float* w2, const float* c, int n, float* out) {
  __m512 ax = _mm512_setzero_ps(), ay = ax, az = ax;
  for (int k = 0; k < n; k += 16) {  // rows have 64 entries
    const __m512 v = _mm512_maskz_loadu_ps(lanes(n - k), c + k);
    ax = _mm512_fmadd_ps(_mm512_loadu_ps(w0 + k), v, ax);
    ay = _mm512_fmadd_ps(_mm512_loadu_ps(w1 + k), v, ay);
    az = _mm512_fmadd_ps(_mm512_loadu_ps(w2 + k), v, az);
  }
  const __m128 x = fold(ax), y = fold(ay), z = fold(az);
  const __m128 s = _mm_add_ps(_mm_unpacklo_ps(x, y), _mm_unpackhi_ps(x, y));  // x02 y02 x13 y13
  const __m128 xy = _mm_add_ps(s, _mm_movehl_ps(s, s));
  const __m128 z2 = _mm_add_ps(z, _mm_movehl_ps(z, z));
  const __m128 z1 = _mm_add_ss(z2, _mm_shuffle_ps(z2, z2, 1));
  out[0] = _mm_cvtss_f32(xy);
  out[1] = _mm_cvtss_f32(_mm_shuffle_ps(xy, xy, 1));
  out[2] = _mm_cvtss_f32(z1);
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
// (kernel_table.h: SineMlpPlan). 16 lanes with FMA; the output layer's last packet is masked.
// The sine is that of kernels_avx2.cpp in 16 lanes (round, two-part Cody–Waite reduction by FMA,
// odd degree-9 polynomial).
HF_INLINE __m512 sinMlp16(__m512 x) {
  // Merge-masked forms with all-ones masks: the plain ones trip GCC 12's -Wuninitialized (see permute).
  const __m512 xq = _mm512_mul_ps(x, _mm512_set1_ps(0.318309886f));
  const __m512 kf = _mm512_mask_roundscale_ps(xq, __mmask16(0xFFFF), xq, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  __m512 r = _mm512_fnmadd_ps(kf, _mm512_set1_ps(3.14159274e+00f), x);
  r = _mm512_fnmadd_ps(kf, _mm512_set1_ps(-8.74227766e-08f), r);
  // Estrin's scheme (shorter dependency chain than Horner; a single evaluation is latency bound):
  // p = r + r³ ((c3 + c5 r²) + r⁴ (c7 + c9 r²)).
  const __m512 r2 = _mm512_mul_ps(r, r);
  const __m512 r4 = _mm512_mul_ps(r2, r2);
  const __m512 r3 = _mm512_mul_ps(r, r2);
  const __m512 lo = _mm512_fmadd_ps(_mm512_set1_ps(8.333017118e-03f), r2, _mm512_set1_ps(-1.666665673e-01f));
  const __m512 hi = _mm512_fmadd_ps(_mm512_set1_ps(2.600054586e-06f), r2, _mm512_set1_ps(-1.980661473e-04f));
  const __m512 p = _mm512_fmadd_ps(r3, _mm512_fmadd_ps(r4, hi, lo), r);
  const __m512i ki = _mm512_mask_cvtps_epi32(_mm512_castps_si512(kf), __mmask16(0xFFFF), kf);
  const __m512i sign = _mm512_mask_slli_epi32(ki, __mmask16(0xFFFF), ki, 31);
  return _mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(p), sign));
}

// acc = b + Σ_i W[i·N ..] in[i] for N columns in V = ⌈N/16⌉ packets (the last one masked when N is
// not a multiple of 16), over P independent partial sums (FMA latency).
template <int N, int P>
HF_INLINE void mlpAccumulate(const float* __restrict W, const float* __restrict b, const float* __restrict in, int nin,
                             __m512* acc) {
  constexpr int V = (N + 15) / 16;
  constexpr __mmask16 kLast = N % 16 == 0 ? __mmask16(0xFFFF) : __mmask16((1u << (N % 16)) - 1);
  __m512 part[P][V];
#pragma GCC unroll 8
  for (int v = 0; v < V; ++v) {
    part[0][v] = _mm512_maskz_loadu_ps(v == V - 1 ? kLast : __mmask16(0xFFFF), b + 16 * v);
#pragma GCC unroll 4
    for (int q = 1; q < P; ++q) part[q][v] = _mm512_setzero_ps();
  }
  int i = 0;
  for (; i + P <= nin; i += P) {
#pragma GCC unroll 4
    for (int q = 0; q < P; ++q) {
      const __m512 x = _mm512_set1_ps(in[i + q]);
      const float* w = W + (i + q) * N;
#pragma GCC unroll 8
      for (int v = 0; v < V; ++v)
        part[q][v] = _mm512_fmadd_ps(_mm512_maskz_loadu_ps(v == V - 1 ? kLast : __mmask16(0xFFFF), w + 16 * v), x,
                                     part[q][v]);
    }
  }
  // The rest (fewer than P rows, e.g. all of a 3-input first layer): one row per partial sum.
#pragma GCC unroll 4
  for (int q = 0; q < P - 1; ++q) {
    if (i + q < nin) {
      const __m512 x = _mm512_set1_ps(in[i + q]);
      const float* w = W + (i + q) * N;
#pragma GCC unroll 8
      for (int v = 0; v < V; ++v)
        part[q][v] = _mm512_fmadd_ps(_mm512_maskz_loadu_ps(v == V - 1 ? kLast : __mmask16(0xFFFF), w + 16 * v), x,
                                     part[q][v]);
    }
  }
  // Pairwise sum of the partial sums (a tree: log2 P additions deep).
#pragma GCC unroll 8
  for (int v = 0; v < V; ++v) {
    if constexpr (P == 4)
      acc[v] = _mm512_add_ps(_mm512_add_ps(part[0][v], part[1][v]), _mm512_add_ps(part[2][v], part[3][v]));
    else if constexpr (P == 2)
      acc[v] = _mm512_add_ps(part[0][v], part[1][v]);
    else
      acc[v] = part[0][v];
  }
}

template <int N>  // N a multiple of 16
HF_INLINE void mlpSineLayer(const float* W, const float* b, const float* in, int nin, float* out) {
  constexpr int V = N / 16;
  __m512 acc[V];
  mlpAccumulate<N, (V >= 4 ? 2 : 4)>(W, b, in, nin, acc);
#pragma GCC unroll 8
  for (int v = 0; v < V; ++v) _mm512_store_ps(out + 16 * v, sinMlp16(acc[v]));
}

template <int N>  // N a multiple of 4
void mlpLinearLayer(const float* W, const float* b, const float* in, int nin, float* out) {
  constexpr int V = (N + 15) / 16;
  constexpr __mmask16 kLast = N % 16 == 0 ? __mmask16(0xFFFF) : __mmask16((1u << (N % 16)) - 1);
  __m512 acc[V];
  mlpAccumulate<N, (V >= 4 ? 2 : 4)>(W, b, in, nin, acc);
#pragma GCC unroll 8
  for (int v = 0; v < V; ++v) _mm512_mask_storeu_ps(out + 16 * v, v == V - 1 ? kLast : __mmask16(0xFFFF), acc[v]);
}

using MlpLayerFn = void (*)(const float*, const float*, const float*, int, float*);
template <int... Q>
constexpr MlpLayerFn kMlpSine[] = {&mlpSineLayer<kSineMlpLanes * (Q + 1)>...};
template <int... Q>
constexpr MlpLayerFn kMlpLinear[] = {&mlpLinearLayer<4 * (Q + 1)>...};
template <int... Q>
constexpr const MlpLayerFn* sineTable(std::integer_sequence<int, Q...>) { return kMlpSine<Q...>; }
template <int... Q>
constexpr const MlpLayerFn* linearTable(std::integer_sequence<int, Q...>) { return kMlpLinear<Q...>; }

// Two hidden layers of common widths in one function: the layers inline, the second one's row
// count is a constant (its loop unrolls), no calls between the layers.
template <int W0, int W1>
void sineMlpForward2(const SineMlpPlan* p, const float* x, int group, float* out, MlpLayerFn linear) {
  alignas(64) float a0[W0], a1[W1];
  mlpSineLayer<W0>(p->data + p->wOff[0], p->data + p->bOff[0], x, p->inputs, a0);
  mlpSineLayer<W1>(p->data + p->wOff[1], p->data + p->bOff[1], a0, W0, a1);
  linear(p->data + p->outW + group * W1 * p->groupPad, p->data + p->outB + group * p->groupPad, a1, W1, out);
}

void sineMlpForwardK(const SineMlpPlan* p, const float* x, int group, float* out) {
  static constexpr const MlpLayerFn* sine = sineTable(std::make_integer_sequence<int, kSineMlpMaxWidth / kSineMlpLanes>{});
  static constexpr const MlpLayerFn* linear = linearTable(std::make_integer_sequence<int, 16>{});
  if (p->hiddenLayers == 2 && p->width[0] == p->width[1]) {
    if (p->width[0] == 16) return sineMlpForward2<16, 16>(p, x, group, out, linear[p->groupPad / 4 - 1]);
    if (p->width[0] == 32) return sineMlpForward2<32, 32>(p, x, group, out, linear[p->groupPad / 4 - 1]);
  }
  alignas(64) float buf[2][kSineMlpMaxWidth];
  const float* in = x;
  int nin = p->inputs;
  for (int l = 0; l < p->hiddenLayers; ++l) {
    float* dst = buf[l & 1];
    sine[p->width[l] / kSineMlpLanes - 1](p->data + p->wOff[l], p->data + p->bOff[l], in, nin, dst);
    in = dst;
    nin = p->width[l];
  }
  linear[p->groupPad / 4 - 1](p->data + p->outW + group * nin * p->groupPad, p->data + p->outB + group * p->groupPad, in,
                              nin, out);
}

void sineMlpSinK(const float* in, float* out, int n) {
  int i = 0;
  for (; i + 16 <= n; i += 16) _mm512_storeu_ps(out + i, sinMlp16(_mm512_loadu_ps(in + i)));
  if (i < n) _mm512_mask_storeu_ps(out + i, __mmask16(0xFF), sinMlp16(_mm512_maskz_loadu_ps(__mmask16(0xFF), in + i)));
}

template <int... Q>
void fillProducts(KernelTable& t, std::integer_sequence<int, Q...>) {
  ((t.product[Q + 1] = &productKernel<4 * (Q + 1)>), ...);
}

}  // namespace

void fillKernelsAvx512(KernelTable& t) {
  t.level = SimdLevel::Avx512;
  t.name = "avx512";
  t.product[0] = nullptr;
  fillProducts(t, std::make_integer_sequence<int, 16>{});
  t.addScaled = &addScaledK;
  t.scaled = &scaledK;
  t.dot3 = &dot3K;
  t.blend4 = &blend4K;
  t.projectRows = &projectRowsK;
  t.sineMlpForward = &sineMlpForwardK;
  t.sineMlpSin = &sineMlpSinK;
}

}  // namespace hf::fourier
