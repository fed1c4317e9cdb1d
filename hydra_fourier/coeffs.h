// Truncated cosine (Fourier) coefficients of a spectrum over 360..830 nm, in ONE convention: P.
//
// Convention P (Peters 2019, "trigonometric moments of the mirrored signal"; docs/math.md (1.1)-(1.4)):
//   phase      φ(λ) = π (λ − 360)/470 − π ∈ [−π, 0]
//   moments    c_k = (1/π) ∫_{−π}^{0} f(φ) cos(kφ) dφ,   k = 0..M
//   series     f_M(φ) = c₀ + 2 Σ_{k=1}^{M} c_k cos(kφ)
//   c₀ is the mean of f over 360..830 nm. A constant spectrum s is (s, 0, 0, ...).
// Other conventions (HydraCore3's H, classical C) exist only at the boundaries: see toH/fromH and
// toC/fromC below. Everything inside this library (products, XYZ, MESE, framebuffer) is P.
//
// This header is pure math: no dependency on hydra_core. Namespace hf::fourier.
#pragma once
#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <type_traits>
#include <vector>

#include <emmintrin.h>

#include "simd.h"

namespace hf::fourier {

constexpr double kPi = 3.14159265358979323846;
constexpr double kLambdaMin = 360.0;                    // nm
constexpr double kLambdaMax = 830.0;                    // nm
constexpr double kLambdaRange = kLambdaMax - kLambdaMin;  // Δλ = 470 nm
constexpr int kGridCount = 471;                         // the 1 nm grid 360, 361, ..., 830
constexpr int kMaxCoeffs = 64;                          // capacity: M + 1 ≤ 64

// φ(λ) (no clamping) and its inverse: docs/math.md (1.1).
inline double phaseOf(double lambda) { return kPi * (lambda - kLambdaMin) / kLambdaRange - kPi; }
inline double lambdaOf(double phi) { return kLambdaMin + kLambdaRange * (phi + kPi) / kPi; }

// Number of coefficients rounded up to the SIMD padding (multiple of 4).
constexpr int paddedSize(int n) { return (n + 3) & ~3; }

// A runtime-size coefficient vector with fixed capacity (no heap): usable on the hot path.
// Convention P (see top of file). T = float for transport, double for projection / tables.
// Invariant: c[n .. paddedSize(n) + 4) are zero (the fixed-size kernels read whole groups of 4
// and one group beyond); entries further out are unspecified and never read. Every function of
// this library keeps it; code that fills c[] by hand must start from BasicCoeffs(n) / resize(n)
// (which zero everything) and write only c[0..n).
template <class T>
struct BasicCoeffs {
  static constexpr char kConvention = 'P';
  alignas(32) T c[kMaxCoeffs + 4];
  int n = 0;

  BasicCoeffs() = default;  // n = 0; storage uninitialised (cheap to declare on the hot path)
  explicit BasicCoeffs(int size) { resize(size); }
  // Coefficients of the constant spectrum v.
  static BasicCoeffs constant(int size, T v) {
    BasicCoeffs r(size);
    r.c[0] = v;
    return r;
  }
  static BasicCoeffs fromArray(const T* values, int size) {
    BasicCoeffs r(size);
    std::memcpy(r.c, values, sizeof(T) * size);
    return r;
  }
  // Sets the size; all entries (and the padding) become zero.
  void resize(int size) {
    assert(size >= 1 && size <= kMaxCoeffs);
    n = size;
    zeroGroups(0, paddedSize(size) + 4);
  }
  // Re-establishes the invariant after c[n..) was written (e.g. by a padded-width kernel).
  void zeroTail() {
    const int p = paddedSize(n);
    if constexpr (std::is_same_v<T, float>) {
      // [n, n+4) and [p, p+4) cover [n, p+4) (p - n <= 3) and lie inside it.
      _mm_storeu_ps(c + n, _mm_setzero_ps());
      _mm_storeu_ps(c + p, _mm_setzero_ps());
    } else {
      for (int k = n; k < p + 4; ++k) c[k] = T(0);
    }
  }
  int size() const { return n; }
  int degree() const { return n - 1; }  // M
  T& operator[](int k) { return c[k]; }
  const T& operator[](int k) const { return c[k]; }
  T* data() { return c; }
  const T* data() const { return c; }
  T mean() const { return c[0]; }
  bool allFinite() const {
    if constexpr (std::is_same_v<T, float>) {
      // Whole groups of 4 (x·0 is 0 exactly when x is finite), then the last n mod 4 entries:
      // c[0..n) only, as before (the padding is not looked at).
      const __m128 z = _mm_setzero_ps();
      __m128 ok = _mm_castsi128_ps(_mm_set1_epi32(-1));
      const int whole = n & ~3;
      for (int k = 0; k < whole; k += 4) ok = _mm_and_ps(ok, _mm_cmpeq_ps(_mm_mul_ps(_mm_loadu_ps(c + k), z), z));
      bool fin = _mm_movemask_ps(ok) == 0xF;
      for (int k = whole; k < n; ++k) fin = fin && std::isfinite(c[k]);
      return fin;
    } else {
      for (int k = 0; k < n; ++k)
        if (!std::isfinite(c[k])) return false;
      return true;
    }
  }
  // c[from..to) = 0 for from, to multiples of 4, as 16-byte stores in line: these run
  // several times per path sample, where a call of the library's memset (which the compiler makes
  // of a plain zeroing loop) costs more than the stores themselves.
  // (The empty asm hides the address's progression, so that the loop stays a loop of stores.)
  void zeroGroups(int from, int to) {
    if constexpr (std::is_same_v<T, float>) {
      for (int k = from; k < to; k += 4) {
        float* q = c + k;
        asm("" : "+r"(q));
        _mm_storeu_ps(q, _mm_setzero_ps());
      }
    } else if constexpr (std::is_same_v<T, double>) {
      for (int k = from; k < to; k += 2) {
        double* q = c + k;
        asm("" : "+r"(q));
        _mm_storeu_pd(q, _mm_setzero_pd());
      }
    } else {
      for (int k = from; k < to; ++k) c[k] = T(0);
    }
  }
  // *this = o, copying n and the entries up to o's padding (all that is ever read), not the whole
  // storage; in line like zeroGroups.
  void assignPadded(const BasicCoeffs& o) {
    n = o.n;
    const int to = paddedSize(o.n) + 4;
    if constexpr (std::is_same_v<T, float>) {
      for (int k = 0; k < to; k += 4) {
        float* q = c + k;
        asm("" : "+r"(q));
        _mm_storeu_ps(q, _mm_loadu_ps(o.c + k));
      }
    } else {
      for (int k = 0; k < to; ++k) c[k] = o.c[k];
    }
  }
  template <class U>
  BasicCoeffs<U> cast() const {
    BasicCoeffs<U> r(n);
    for (int k = 0; k < n; ++k) r.c[k] = U(c[k]);
    return r;
  }
};
using Coeffs = BasicCoeffs<float>;    // transport (hot path)
using CoeffsD = BasicCoeffs<double>;  // projection, tables, tests

// ------------------------------------------------------------------ boundary conversions
// (docs/math.md (1.5))
// H (HydraCore3 FourierSpec): A₀ = c₀, A_k = 2c_k;   f = Σ A_k cos kφ.
// C (classical):              a_k = 2c_k (all k);    f = a₀/2 + Σ a_k cos kφ.
template <class T>
std::vector<T> toH(const BasicCoeffs<T>& p) {
  std::vector<T> r(p.n);
  for (int k = 0; k < p.n; ++k) r[k] = k == 0 ? p.c[0] : T(2) * p.c[k];
  return r;
}
template <class T>
BasicCoeffs<T> fromH(const T* a, int n) {
  BasicCoeffs<T> r(n);
  for (int k = 0; k < n; ++k) r.c[k] = k == 0 ? a[0] : a[k] / T(2);
  return r;
}
template <class T>
std::vector<T> toC(const BasicCoeffs<T>& p) {
  std::vector<T> r(p.n);
  for (int k = 0; k < p.n; ++k) r[k] = T(2) * p.c[k];
  return r;
}
template <class T>
BasicCoeffs<T> fromC(const T* a, int n) {
  BasicCoeffs<T> r(n);
  for (int k = 0; k < n; ++k) r.c[k] = a[k] / T(2);
  return r;
}

// ------------------------------------------------------------------ linear operations (exact)
// Operands of different sizes are zero-extended; the result has the larger size.
template <class T>
BasicCoeffs<T> operator+(const BasicCoeffs<T>& a, const BasicCoeffs<T>& b) {
  BasicCoeffs<T> r;
  if (a.n == b.n) {
    r.n = a.n;
    for (int k = 0; k < paddedSize(a.n); ++k) r.c[k] = a.c[k] + b.c[k];
    r.zeroTail();
    return r;
  }
  r.resize(std::max(a.n, b.n));
  for (int k = 0; k < a.n; ++k) r.c[k] += a.c[k];
  for (int k = 0; k < b.n; ++k) r.c[k] += b.c[k];
  return r;
}
template <class T>
BasicCoeffs<T> operator-(const BasicCoeffs<T>& a, const BasicCoeffs<T>& b) {
  BasicCoeffs<T> nb = b;
  for (int k = 0; k < nb.n; ++k) nb.c[k] = -nb.c[k];
  return a + nb;
}
template <class T>
BasicCoeffs<T> operator*(const BasicCoeffs<T>& a, T s) {  // scale (NOT a spectral product)
  BasicCoeffs<T> r;
  r.n = a.n;
  for (int k = 0; k < paddedSize(a.n); ++k) r.c[k] = a.c[k] * s;
  r.zeroTail();
  return r;
}
template <class T>
BasicCoeffs<T> operator*(T s, const BasicCoeffs<T>& a) { return a * s; }
// acc += s · a   (same size required)
template <class T>
void addScaled(BasicCoeffs<T>& acc, const BasicCoeffs<T>& a, T s) {
  assert(acc.n == a.n);
  if constexpr (std::is_same_v<T, float>) {
    kernels().addScaled(acc.c, a.c, s, a.n);
  } else {
    for (int k = 0; k < a.n; ++k) acc.c[k] += s * a.c[k];
  }
}
// out[k] = s·a[k] for k < padded (a multiple of 4; out may be a): in line, 4 lanes at a time. A
// multiplication rounds the same at every width, so no wider kernel is needed (a call through the
// kernel table cost more than these few vectors).
inline void scaledPadded(float* out, const float* a, float s, int padded) {
  const __m128 vs = _mm_set1_ps(s);
  for (int k = 0; k < padded; k += 4) {
    float* q = out + k;
    asm("" : "+r"(q));  // (keeps it a loop of 16-byte stores)
    _mm_storeu_ps(q, _mm_mul_ps(vs, _mm_loadu_ps(a + k)));
  }
}
// a *= s in place (the padding stays zero for finite s).
template <class T>
void scaleInPlace(BasicCoeffs<T>& a, T s) {
  if constexpr (std::is_same_v<T, float>) {
    scaledPadded(a.c, a.c, s, paddedSize(a.n));
  } else {
    for (int k = 0; k < paddedSize(a.n); ++k) a.c[k] *= s;
  }
}
// Bilinear (or any 4-tap) blend of unpadded n-vectors, e.g. coefficient-texture texels:
// out = Σ_t w[t]·taps[t], reading exactly n floats of each tap.
inline void blendTaps4(const float* t0, const float* t1, const float* t2, const float* t3, const float w[4], int n,
                       BasicCoeffs<float>& out) {
  assert(n >= 1 && n <= kMaxCoeffs);
  out.n = n;
  kernels().blend4(t0, t1, t2, t3, w, n, out.c);
}
// Affine blend (1 − w)·a + w·constant(v): Schlick-type Fresnel in coefficient space
// (docs/math.md (3.4), (8.4)).
template <class T>
BasicCoeffs<T> blendConstant(const BasicCoeffs<T>& a, T w, T v) {
  BasicCoeffs<T> r = a * (T(1) - w);
  r.c[0] += w * v;
  return r;
}

// ------------------------------------------------------------------ truncated product (docs/math.md (3.1))
// p_k = Σ_{j=−M}^{M} a_{|j|} b_{|k−j|} = a₀ b_k + Σ_{j=1}^{M} a_j (b_{|k−j|} + b_{k+j}),  k = 0..M,
// with b_i = 0 for i > M. j = 0 is counted once (the pitfall of docs/math.md §3).
// Fixed-size kernel: b is laid out once as the symmetric, zero-extended sequence
// e[i + M] = b_{|i|} (−M ≤ i ≤ M), 0 (M < i ≤ 2M); then every j adds a_j·(two contiguous slices),
// a loop over k with fixed trip count N that the compiler vectorises. This portable form serves
// double; float uses the hand-written kernels of kernels_sse2/avx2/avx512.cpp (same sum, other
// order of additions).
namespace detail {
template <class T, int N>
inline void productFixed(const T* __restrict a, const T* __restrict b, T* __restrict p) {
  constexpr int M = N - 1;
  alignas(32) T e[3 * N];
  for (int i = 0; i < M; ++i) e[i] = b[M - i];
  for (int i = 0; i < N; ++i) e[M + i] = b[i];
  for (int i = M + N; i < 3 * N; ++i) e[i] = T(0);
  alignas(32) T acc[N];
  const T a0 = a[0];
  for (int k = 0; k < N; ++k) acc[k] = a0 * b[k];
  for (int j = 1; j < N; ++j) {
    const T aj = a[j];
    const T* lo = e + M - j;
    const T* hi = e + M + j;
    for (int k = 0; k < N; ++k) acc[k] += aj * (lo[k] + hi[k]);
  }
  for (int k = 0; k < N; ++k) p[k] = acc[k];
}

// Dispatch on the padded size (multiple of 4, 4..64): every size has a fixed-size kernel. Float
// runs the kernel of the instruction-set level chosen at start-up (simd.h: SSE2, AVX2+FMA or
// AVX-512, kernels_*.cpp); double (projection, tables, tests) runs the portable template above.
template <class T>
inline void productPadded(const T* a, const T* b, T* p, int padded) {
  if constexpr (std::is_same_v<T, float>) {
    assert(padded >= 4 && padded <= kMaxCoeffs && padded % 4 == 0);
    kernels().product[padded >> 2](a, b, p);
  } else {
    switch (padded >> 2) {
#define HF_FOURIER_CASE(Q) \
  case Q: productFixed<T, 4 * Q>(a, b, p); break;
      HF_FOURIER_CASE(1) HF_FOURIER_CASE(2) HF_FOURIER_CASE(3) HF_FOURIER_CASE(4)
      HF_FOURIER_CASE(5) HF_FOURIER_CASE(6) HF_FOURIER_CASE(7) HF_FOURIER_CASE(8)
      HF_FOURIER_CASE(9) HF_FOURIER_CASE(10) HF_FOURIER_CASE(11) HF_FOURIER_CASE(12)
      HF_FOURIER_CASE(13) HF_FOURIER_CASE(14) HF_FOURIER_CASE(15) HF_FOURIER_CASE(16)
#undef HF_FOURIER_CASE
      default: assert(false);
    }
  }
}
}  // namespace detail

// Truncated product of the spectra a and b (the coefficients of P_M(f_M g_M)). The result has
// max(a.n, b.n) coefficients (the shorter operand is zero-extended). No heap, no branches in the
// kernel; sizes that are multiples of 4 (4, 8, 12, 16, 24, 32, ...) run without any padding work.
template <class T>
inline BasicCoeffs<T> product(const BasicCoeffs<T>& a, const BasicCoeffs<T>& b) {
  BasicCoeffs<T> r;
  if (a.n == b.n) {
    r.n = a.n;
    detail::productPadded(a.c, b.c, r.c, paddedSize(a.n));
  } else {
    const int n = std::max(a.n, b.n);
    BasicCoeffs<T> ea(n), eb(n);
    std::memcpy(ea.c, a.c, sizeof(T) * a.n);
    std::memcpy(eb.c, b.c, sizeof(T) * b.n);
    r.n = n;
    detail::productPadded(ea.c, eb.c, r.c, paddedSize(n));
  }
  r.zeroTail();  // keep the padding invariant
  return r;
}
// The same, written into an existing vector (may alias neither operand... aliasing IS allowed:
// the kernel reads both operands before writing).
template <class T>
inline void productInto(const BasicCoeffs<T>& a, const BasicCoeffs<T>& b, BasicCoeffs<T>& out) {
  if (a.n == b.n && &out != &a && &out != &b) {  // straight into out (no temporary copy)
    out.n = a.n;
    detail::productPadded(a.c, b.c, out.c, paddedSize(a.n));
    out.zeroTail();
    return;
  }
  out = product(a, b);
}

// Zeroth coefficient of the product only (= mean of f·g): a₀b₀ + 2 Σ_{k≥1} a_k b_k.
// ∫_{360}^{830} f g dλ = Δλ · mean(f·g) (docs/math.md (3.2), (4.1)).
template <class T>
inline T productMean(const BasicCoeffs<T>& a, const BasicCoeffs<T>& b) {
  const int n = std::min(a.n, b.n);
  T s = 0;
  for (int k = 1; k < n; ++k) s += a.c[k] * b.c[k];
  return a.c[0] * b.c[0] + T(2) * s;
}

// ------------------------------------------------------------------ point evaluation
// x = cos φ(λ) = −cos(π(λ−360)/470). λ is clamped to [360, 830] (outside the range the library's
// spectra hold their outermost value; the mirrored series is periodic and would not).
inline double cosPhase(double lambda) {
  const double l = std::clamp(lambda, kLambdaMin, kLambdaMax);
  return -std::cos(kPi * (l - kLambdaMin) / kLambdaRange);
}

// Clenshaw evaluation of c₀ + 2 Σ c_k T_k(x) with x = cos φ (docs/math.md (2.1)). O(M), one cos outside.
template <class T>
inline T evalSeriesAtCos(const T* c, int n, T x) {
  T b1 = 0, b2 = 0;
  const T twoX = x + x;
  for (int k = n - 1; k >= 1; --k) {
    const T b0 = c[k] + twoX * b1 - b2;
    b2 = b1;
    b1 = b0;
  }
  return c[0] + T(2) * (x * b1 - b2);
}
// The truncated series f_M(λ) (may be negative: docs/math.md §2; no clamping here).
template <class T>
inline T evalSeries(const BasicCoeffs<T>& c, double lambda) {
  return evalSeriesAtCos(c.c, c.n, T(cosPhase(lambda)));
}

// ------------------------------------------------------------------ windows (point look-ups only)
// σ-factors multiplying c_k. Fejér and Jackson kernels are non-negative, so windowed values lie
// within [min f, max f] (positivity and the [0,1] bound). Use ONLY for display / point look-ups;
// never feed windowed coefficients back into products or XYZ (docs/math.md (2.3)-(2.5)).
enum class Window { None, Fejer, Jackson };
inline double windowFactor(Window w, int k, int n) {
  switch (w) {
    case Window::None: return 1.0;
    case Window::Fejer: return 1.0 - double(k) / double(n);
    case Window::Jackson: {
      const double N = n, a = kPi / (N + 1);
      return ((N - k + 1) * std::cos(a * k) + std::sin(a * k) / std::tan(a)) / (N + 1);
    }
  }
  return 1.0;
}
template <class T>
BasicCoeffs<T> windowed(const BasicCoeffs<T>& c, Window w) {
  BasicCoeffs<T> r = c;
  for (int k = 1; k < c.n; ++k) r.c[k] = T(c.c[k] * windowFactor(w, k, c.n));
  return r;
}
// Windowed point evaluation (allocation-free).
template <class T>
inline T evalWindowed(const BasicCoeffs<T>& c, double lambda, Window w) {
  if (w == Window::None) return evalSeries(c, lambda);
  T tmp[kMaxCoeffs];
  for (int k = 0; k < c.n; ++k) tmp[k] = T(c.c[k] * windowFactor(w, k, c.n));
  return evalSeriesAtCos(tmp, c.n, T(cosPhase(lambda)));
}

}  // namespace hf::fourier
