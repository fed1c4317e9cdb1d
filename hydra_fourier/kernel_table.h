// The table of hot-path kernels of hydra_fourier, one per instruction-set level (simd.h chooses
// one at start-up). This header is deliberately plain C-like declarations with NO inline
// functions: it is included by the per-ISA translation units (kernels_sse2.cpp, kernels_avx2.cpp,
// kernels_avx512.cpp, compiled with their own -m flags), and an inline function emitted there
// could be picked by the linker for baseline code (an illegal instruction on an older CPU).
//
// Data conventions shared by every kernel (the padding invariant of coeffs.h):
//  * a coefficient vector of n entries (1 <= n <= 64) lives in storage of at least 68 floats whose
//    entries n .. paddedSize(n)+4 are zero; kernels READ at most that far, and only through masked
//    loads beyond it;
//  * "padded" is paddedSize(n) = n rounded up to a multiple of 4.
#pragma once

namespace hf::fourier {

// Instruction-set levels, lowest first. Sse2 is the x86-64 baseline (always available).
enum class SimdLevel : int { Sse2 = 0, Avx2 = 1, Avx512 = 2 };
constexpr int kSimdLevelCount = 3;

// The forward pass of a sine-activated MLP (sine_mlp.h: SineMlpEvaluator builds this). All
// weights sit in one 64-byte aligned float buffer `data`; offsets count floats:
//   hidden layer l (0 ≤ l < hiddenLayers): W^T at data + wOff[l], [rows][width[l]] row-major
//     (rows = inputs for l = 0, width[l−1] after), b at data + bOff[l], [width[l]];
//     a_l = sin(π (W_l a_{l−1} + b_l)): the stored hidden-layer weights and biases are the network's
//     divided by π (the kernels reduce u − round(u) exactly; the input normalisation is folded
//     into layer 0);
//   output layer, group g: W^T at data + outW + g·width[H−1]·groupPad, [width[H−1]][groupPad],
//     b at data + outB + g·groupPad, [groupPad]; out = W a_H + b (denormalisation folded in).
// width[l] is a multiple of kSineMlpLanes (16) and ≤ 128; padded rows/columns and biases are zero;
// groupPad is a multiple of 4, ≤ 64; every offset is a multiple of 16 (64-byte aligned rows).
constexpr int kSineMlpLanes = 16;
constexpr int kSineMlpMaxLayers = 8;
constexpr int kSineMlpMaxWidth = 128;
struct SineMlpPlan {
  const float* data;
  int inputs;        // 1..8
  int hiddenLayers;  // 1..kSineMlpMaxLayers
  int width[kSineMlpMaxLayers];
  int wOff[kSineMlpMaxLayers], bOff[kSineMlpMaxLayers];
  int outW, outB, groupPad;
  float inLo[8], inHi[8];  // the raw inputs are clamped to [inLo, inHi] first (SineMlpEvaluator::setInputClamp)
};

struct KernelTable {
  SimdLevel level;
  const char* name;  // "sse2", "avx2+fma", "avx512 (f, vl, bw, dq)"
  // Truncated product p = P_M(a·b) for padded size 4q: product[q] (q = 1..16; [0] unused). Reads
  // a[0..4q) and b[0..4q+4), writes exactly p[0..4q) (entries from n on hold the product at the
  // padded size: the caller re-zeroes them, as product() does). p may not alias a or b.
  void (*product[17])(const float* a, const float* b, float* p);
  // The same product with a prepared right operand (product_operand.h: the columns m_j of b, stride
  // floats apart, 64-byte aligned, rows from n on zero, at least roundUp(n, 4) + 4 columns, those
  // from n on zero): productColumns[q] for padded size 4q gives the bits of product[q] (up to the
  // sign of a zero). Reads a[0..n+3) (padding invariant), writes p[0..roundUp(4q, lanes)) with
  // every entry from n on zero (lanes: 4, 8 or 16 per level; p holds at least 68 floats).
  void (*productColumns[17])(const float* a, const float* m, int stride, int n, float* p);
  // acc[k] += s·a[k] for k < n (entries >= n untouched).
  void (*addScaled)(float* acc, const float* a, float s, int n);
  // Three dot products over n entries: out[r] = Σ_k w_r[k] c[k]; rows w_r have >= 64 readable
  // entries (c: padding invariant).
  void (*dot3)(const float* w0, const float* w1, const float* w2, const float* c, int n, float* out);
  // Bilinear blend of four unpadded n-vectors (texture taps): out[k] = Σ_t w[t] c_t[k] for k < n;
  // reads exactly n floats from each tap; writes out[0..n) and zeros out[n .. paddedSize(n)+4).
  void (*blend4)(const float* c0, const float* c1, const float* c2, const float* c3, const float* w, int n,
                 float* out);
  // Trapezoid projection on the 1 nm grid in double: out[k] = Σ_i v[i] cosT[i*64 + k] for k < n,
  // i = 0..count-1 (v already weighted; cosT rows of 64 doubles).
  void (*projectRows)(const double* v, int count, const double* cosT, int n, double* out);
  // Sine-MLP forward pass (SineMlpPlan above): reads x[0..inputs) (clamped to the plan's range), writes exactly
  // out[0..groupPad) of group `group` (the padded entries are 0); out 16-byte aligned.
  void (*sineMlpForward)(const SineMlpPlan* plan, const float* x, int group, float* out);
  // out[i] = sin(in[i]) for i < n, n a multiple of 8 (in may equal out): range reduction by π
  // (Cody–Waite) and an odd degree-9 polynomial; |error| < 2e-7 for |x| ≤ 100 (sine_mlp.h).
  void (*sineMlpSin)(const float* in, float* out, int n);
  // out[i] = sin(π in[i]) for i < n, n a multiple of 8 (in may equal out), |in| < 2^22: the
  // activation of sineMlpForward (exact reduction u − round(u), odd degree-9 polynomial in it).
  void (*sineMlpSinPi)(const float* in, float* out, int n);
  // The maximum of the 32 stratum values of a series (SeriesMaxProbe::max, the Russian-roulette
  // value): acc[i] = Σ_{k<n} c[k]·table[32k + i] in that order, each step a multiplication then an
  // addition (never fused, so every level gives the same bits), then max(c[0], acc[i]) by the
  // tree of series_max.h. nullptr where the inline SSE2 code of series_max.h is the kernel.
  float (*seriesMax32)(const float* table, const float* c, int n);
};

// Filled by the per-ISA translation units (compiled with their own flags). Callers must only use a
// table whose level the CPU supports (simd.h: kernelsFor).
void fillKernelsSse2(KernelTable& t);
void fillKernelsAvx2(KernelTable& t);
void fillKernelsAvx512(KernelTable& t);

}  // namespace hf::fourier
