// The sine-MLP forward pass and the sines (kernel_table.h: SineMlpPlan, sineMlpForward,
// sineMlpSin), written ONCE, generic over a level's vector type. Textually included by
// kernels_sse2.cpp, kernels_avx2.cpp and kernels_avx512.cpp INSIDE their anonymous namespace, after
// the level has defined `struct MlpVec` (below), so every function here is compiled per level with
// that file's flags and keeps internal linkage (docs/fourier.md, "SIMD kernels and `HF_SIMD`"). It
// includes nothing and must not be included anywhere else.
//
// MlpVec, the level's vector traits:
//   using R = the register type; static constexpr int L = its float lanes (1, 4, 8 or 16)
//   R load(p) (aligned), loadu(p), set1(v), bcast(const float* p) (broadcast *p)
//   template <int n> R loadN(p), template <int n> void storeN(p, R): the first n lanes (n < L, a
//     multiple of 4; the other lanes of loadN are 0; only L > 4 needs them)
//   void store(p, R) (aligned), storeu(p, R); R add, sub, mul; fma(a, b, c) = a·b + c
//   S reducePi(R u, R& f): f = u − round(u) (exact), returns the parity of round(u) as S
//   S reduceRad(R x, R& r): r = x − round(x/π)·π (Cody–Waite), returns the parity of round(x/π)
//   R flip(R p, S s): p negated where the parity is odd
#ifndef HF_SINE_MLP_KERNEL_LEVEL
#error "sine_mlp_kernel.inc belongs inside a kernels_<level>.cpp (kernel_table.h)"
#endif

using MR = MlpVec::R;
constexpr int kL = MlpVec::L;

// sin(π f) for f in [−1/2, 1/2]: odd degree-9 near-minimax polynomial (|error| < 3.4e-9 in exact
// arithmetic, < 1.9e-7 in float), evaluated for latency: c1 f + f³ ((c3 + c5 s) + s² (c7 + c9 s)),
// s = f², four dependent operations after s.
HF_INLINE MR sinPiPoly(MR f) {
  using V = MlpVec;
  const MR s = V::mul(f, f), s2 = V::mul(s, s), f3 = V::mul(f, s);
  const MR lo = V::fma(V::set1(2.550031424e+00f), s, V::set1(-5.167706966e+00f));
  const MR hi = V::fma(V::set1(7.722012699e-02f), s, V::set1(-5.980451703e-01f));
  return V::fma(f3, V::fma(s2, hi, lo), V::mul(V::set1(3.141592503e+00f), f));
}
// sin(π u), any |u| < 2^22: the reduction to f = u − round(u) is exact.
HF_INLINE MR sinPi(MR u) {
  MR f;
  const auto k = MlpVec::reducePi(u, f);
  return MlpVec::flip(sinPiPoly(f), k);
}
// sin r for r in [−π/2, π/2]: the odd degree-9 near-minimax fit (5e-9 in exact arithmetic),
// r + r³ ((c3 + c5 r²) + r⁴ (c7 + c9 r²)) (Estrin).
HF_INLINE MR sinRadPoly(MR r) {
  using V = MlpVec;
  const MR r2 = V::mul(r, r), r4 = V::mul(r2, r2), r3 = V::mul(r, r2);
  const MR lo = V::fma(V::set1(8.333017118e-03f), r2, V::set1(-1.666665673e-01f));
  const MR hi = V::fma(V::set1(2.600054586e-06f), r2, V::set1(-1.980661473e-04f));
  return V::fma(r3, V::fma(r4, hi, lo), r);
}
HF_INLINE MR sinRad(MR x) {
  MR r;
  const auto k = MlpVec::reduceRad(x, r);
  return MlpVec::flip(sinRadPoly(r), k);
}

// Packet v of a row of N floats (the last one partial when N is not a multiple of L).
template <int N>
HF_INLINE MR loadRow(const float* p, int v) {
  constexpr int B = (N + kL - 1) / kL, T = N % kL;
  if constexpr (T != 0) {
    if (v == B - 1) return MlpVec::template loadN<T>(p + v * kL);
  }
  return MlpVec::loadu(p + v * kL);
}
template <int N>
HF_INLINE void storeRow(float* p, int v, MR x) {
  constexpr int B = (N + kL - 1) / kL, T = N % kL;
  if constexpr (T != 0) {
    if (v == B - 1) return MlpVec::template storeN<T>(p + v * kL, x);
  }
  MlpVec::storeu(p + v * kL, x);
}

// acc = (Bias ? b : 0) + Σ_{i ∈ [Lo, Hi)} W[i·N ..] in[i], N columns in B packets, rows known at
// compile time: a balanced tree (pairs of rows, one multiply and one FMA, then additions), so the
// sum is log2(rows) + 1 operations deep instead of rows/P. The bias enters the first leaf.
template <int N, int Lo, int Hi, bool Bias>
HF_INLINE void rowTree(const float* W, const float* b, const float* in, MR* acc) {
  using V = MlpVec;
  constexpr int B = (N + kL - 1) / kL;
  if constexpr (Hi - Lo <= 2) {
    const MR x0 = V::bcast(in + Lo);
#pragma GCC unroll 16
    for (int v = 0; v < B; ++v) {
      const MR w0 = loadRow<N>(W + Lo * N, v);
      acc[v] = Bias ? V::fma(w0, x0, loadRow<N>(b, v)) : V::mul(w0, x0);
    }
    if constexpr (Hi - Lo == 2) {
      const MR x1 = V::bcast(in + Lo + 1);
#pragma GCC unroll 16
      for (int v = 0; v < B; ++v) acc[v] = V::fma(loadRow<N>(W + (Lo + 1) * N, v), x1, acc[v]);
    }
  } else {
    constexpr int Mid = Lo + (Hi - Lo) / 2;
    MR l[B], r[B];
    rowTree<N, Lo, Mid, Bias>(W, b, in, l);
    rowTree<N, Mid, Hi, false>(W, b, in, r);
#pragma GCC unroll 16
    for (int v = 0; v < B; ++v) acc[v] = V::add(l[v], r[v]);
  }
}

// The same for a row count known at run time: P independent partial sums (the bias starts the
// first; a remainder of fewer than P rows puts one row in each), added pairwise.
template <int N, int P>
HF_INLINE void rowSums(const float* W, const float* b, const float* in, int nin, MR* acc) {
  using V = MlpVec;
  constexpr int B = (N + kL - 1) / kL;
  MR part[P][B];
#pragma GCC unroll 16
  for (int v = 0; v < B; ++v) {
    part[0][v] = loadRow<N>(b, v);
#pragma GCC unroll 8
    for (int q = 1; q < P; ++q) part[q][v] = V::set1(0.0f);
  }
  int i = 0;
  for (; i + P <= nin; i += P) {
#pragma GCC unroll 8
    for (int q = 0; q < P; ++q) {
      const MR x = V::bcast(in + i + q);
#pragma GCC unroll 16
      for (int v = 0; v < B; ++v) part[q][v] = V::fma(loadRow<N>(W + (i + q) * N, v), x, part[q][v]);
    }
  }
#pragma GCC unroll 8
  for (int q = 0; q < P - 1; ++q) {
    if (i + q < nin) {
      const MR x = V::bcast(in + i + q);
#pragma GCC unroll 16
      for (int v = 0; v < B; ++v) part[q][v] = V::fma(loadRow<N>(W + (i + q) * N, v), x, part[q][v]);
    }
  }
#pragma GCC unroll 16
  for (int v = 0; v < B; ++v) {
    MR s[P];
#pragma GCC unroll 8
    for (int q = 0; q < P; ++q) s[q] = part[q][v];
#pragma GCC unroll 8
    for (int w = 1; w < P; w *= 2)
#pragma GCC unroll 8
      for (int q = 0; q + w < P; q += 2 * w) s[q] = V::add(s[q], s[q + w]);
    acc[v] = s[0];
  }
}

// ---- the general forward pass: any widths (multiples of 16), 1..8 hidden layers, run-time rows.
// The stored hidden-layer weights and biases are divided by π (SineMlpPlan), so a = sin(π u).
template <int N>  // N a multiple of 16
void sineLayerAny(const float* W, const float* b, const float* in, int nin, float* out) {
  constexpr int B = N / kL;
  MR acc[B];
  rowSums<N, (B >= 8 ? 1 : B >= 4 ? 2 : B >= 2 ? 4 : 8)>(W, b, in, nin, acc);
#pragma GCC unroll 16
  for (int v = 0; v < B; ++v) MlpVec::store(out + v * kL, sinPi(acc[v]));
}
template <int G>  // G = groupPad, a multiple of 4
void linearLayerAny(const float* W, const float* b, const float* in, int nin, float* out) {
  constexpr int B = (G + kL - 1) / kL;
  MR acc[B];
  rowSums<G, (B >= 8 ? 1 : B >= 4 ? 2 : B >= 2 ? 4 : 8)>(W, b, in, nin, acc);
#pragma GCC unroll 16
  for (int v = 0; v < B; ++v) storeRow<G>(out, v, acc[v]);
}

using MlpLayerFn = void (*)(const float*, const float*, const float*, int, float*);
template <int... Q>
constexpr MlpLayerFn kMlpSine[] = {&sineLayerAny<kSineMlpLanes * (Q + 1)>...};
template <int... Q>
constexpr MlpLayerFn kMlpLinear[] = {&linearLayerAny<4 * (Q + 1)>...};
template <int... Q>
constexpr const MlpLayerFn* sineTable(std::integer_sequence<int, Q...>) { return kMlpSine<Q...>; }
template <int... Q>
constexpr const MlpLayerFn* linearTable(std::integer_sequence<int, Q...>) { return kMlpLinear<Q...>; }

// The input clamp (the plan's [inLo, inHi]; NaN stays NaN).
HF_INLINE float clampInput(const SineMlpPlan* p, const float* x, int i) {
  float v = x[i];
  v = v < p->inLo[i] ? p->inLo[i] : v;
  return v > p->inHi[i] ? p->inHi[i] : v;
}

void sineMlpForwardAny(const SineMlpPlan* p, const float* x, int group, float* out) {
  static constexpr const MlpLayerFn* sine = sineTable(std::make_integer_sequence<int, kSineMlpMaxWidth / kSineMlpLanes>{});
  static constexpr const MlpLayerFn* linear = linearTable(std::make_integer_sequence<int, 16>{});
  alignas(64) float buf[2][kSineMlpMaxWidth];
  float xc[8];
  for (int i = 0; i < p->inputs; ++i) xc[i] = clampInput(p, x, i);
  const float* in = xc;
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

// ---- the common shapes, everything known at compile time: D inputs, two hidden layers of width
// W, groupPad G (the shipped networks: D = 3 or 1, W = 16, G = 12). One function, every row sum a
// tree, no calls and no run-time loops between the layers.
template <int D, int W, int G>
void sineMlpForward2(const SineMlpPlan* p, const float* x, int group, float* out) {
  constexpr int BW = W / kL, BG = (G + kL - 1) / kL;
  const float* d = p->data;
  alignas(64) float a0[W], a1[W];
  MR h[BW], o[BG];
  float xc[D];
#pragma GCC unroll 8
  for (int i = 0; i < D; ++i) xc[i] = clampInput(p, x, i);
  rowTree<W, 0, D, true>(d + p->wOff[0], d + p->bOff[0], xc, h);
#pragma GCC unroll 16
  for (int v = 0; v < BW; ++v) MlpVec::store(a0 + v * kL, sinPi(h[v]));
  rowTree<W, 0, W, true>(d + p->wOff[1], d + p->bOff[1], a0, h);
#pragma GCC unroll 16
  for (int v = 0; v < BW; ++v) MlpVec::store(a1 + v * kL, sinPi(h[v]));
  rowTree<G, 0, W, true>(d + p->outW + group * W * G, d + p->outB + group * G, a1, o);
#pragma GCC unroll 16
  for (int v = 0; v < BG; ++v) storeRow<G>(out, v, o[v]);
}

using MlpForwardFn = void (*)(const SineMlpPlan*, const float*, int, float*);
template <int D, int W, int... Q>
constexpr MlpForwardFn kMlpForward2[] = {&sineMlpForward2<D, W, 4 * (Q + 1)>...};
template <int D, int W, int... Q>
constexpr const MlpForwardFn* forward2Table(std::integer_sequence<int, Q...>) { return kMlpForward2<D, W, Q...>; }
constexpr int kForward2MaxGroupPad = 16;  // group sizes up to 16 (M+1 ≤ 16) take the fixed form

void sineMlpForwardK(const SineMlpPlan* p, const float* x, int group, float* out) {
  using Seq = std::make_integer_sequence<int, kForward2MaxGroupPad / 4>;
  static constexpr const MlpForwardFn* f1w16 = forward2Table<1, 16>(Seq{});
  static constexpr const MlpForwardFn* f3w16 = forward2Table<3, 16>(Seq{});
  static constexpr const MlpForwardFn* f1w32 = forward2Table<1, 32>(Seq{});
  static constexpr const MlpForwardFn* f3w32 = forward2Table<3, 32>(Seq{});
  if (p->hiddenLayers == 2 && p->width[0] == p->width[1] && p->groupPad <= kForward2MaxGroupPad &&
      (p->inputs == 1 || p->inputs == 3) && (p->width[0] == 16 || p->width[0] == 32)) {
    const MlpForwardFn* t = p->width[0] == 16 ? (p->inputs == 1 ? f1w16 : f3w16) : (p->inputs == 1 ? f1w32 : f3w32);
    return t[p->groupPad / 4 - 1](p, x, group, out);
  }
  sineMlpForwardAny(p, x, group, out);
}

template <int Lanes = kL>
void sineMlpSinT(const float* in, float* out, int n) {
  int i = 0;
  for (; i + kL <= n; i += kL) MlpVec::storeu(out + i, sinRad(MlpVec::loadu(in + i)));
  if constexpr (Lanes > 8) {
    if (i < n) MlpVec::template storeN<8>(out + i, sinRad(MlpVec::template loadN<8>(in + i)));
  }
}
void sineMlpSinK(const float* in, float* out, int n) { sineMlpSinT(in, out, n); }

template <int Lanes = kL>
void sineMlpSinPiT(const float* in, float* out, int n) {
  int i = 0;
  for (; i + kL <= n; i += kL) MlpVec::storeu(out + i, sinPi(MlpVec::loadu(in + i)));
  if constexpr (Lanes > 8) {
    if (i < n) MlpVec::template storeN<8>(out + i, sinPi(MlpVec::template loadN<8>(in + i)));
  }
}
void sineMlpSinPiK(const float* in, float* out, int n) { sineMlpSinPiT(in, out, n); }
