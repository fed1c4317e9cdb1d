// The maximum of a truncated cosine series over fixed wavelengths: the Fourier counterpart of a
// wavelength renderer's "largest channel" (pbrt-v4 and Mitsuba 3 drive Russian roulette with the
// maximum of the sampled throughput). Evaluated at kPoints stratum centres of 360..830 nm
// (λ_i = 360 + 470 (i + ½)/kPoints, the spacing of spec32's stratified wavelengths); the result is
// max(c₀, max_i f_M(λ_i)), never below the mean c₀ (the true maximum over the range is ≥ c₀);
// docs/math.md (2.6), (12.5).
// Cost: kPoints · n multiply-adds (vectorised across the points).
#pragma once
#include <emmintrin.h>

#include <vector>

#include "coeffs.h"

namespace hf::fourier {

class SeriesMaxProbe {
 public:
  static constexpr int kPoints = 32;
  SeriesMaxProbe() = default;
  explicit SeriesMaxProbe(int n) : n_(n), table_(size_t(n) * kPoints), wide_(kernels().seriesMax32) {
    for (int k = 0; k < n; ++k)
      for (int i = 0; i < kPoints; ++i) {
        const double l = kLambdaMin + kLambdaRange * (i + 0.5) / kPoints;
        table_[size_t(k) * kPoints + i] = float((k == 0 ? 1.0 : 2.0) * std::cos(k * phaseOf(l)));
      }
  }
  int size() const { return n_; }
  const float* table() const { return table_.data(); }  // row k (32 floats): ω_k cos(kφ(λ_i))
  // The selected level's kernel (KernelTable::seriesMax32: AVX2 and AVX-512, four 8-point
  // vectors, the same operations in the same order) or the SSE2 code below in line; same bits.
  float max(const Coeffs& c) const {
    if (wide_) return wide_(table_.data(), c.c, std::min(c.n, n_));
    return maxSse2(c);
  }
  // max(c₀, max_i f_M(λ_i)); c.n must equal size() (smaller c.n reads zero padding only up to it).
  // SSE2 (the x86-64 baseline, so every dispatch level gives the same bits): the 32 partial sums
  // are 8 vectors of 4, accumulated in the order of maxScalar (k ascending, multiply then add), and
  // the maximum is a tree of maxps instead of a 32-step dependent chain. max is exact and
  // _mm_max_ps(x, m) = (x > m ? x : m) per lane, so the result is maxScalar's bit for bit (NaN
  // partial sums are skipped as there; tests/fourier/test_series_max.cpp).
  float maxSse2(const Coeffs& c) const {
    const int n = std::min(c.n, n_);
    static_assert(kPoints == 32, "the vector layout below holds 32 points");
    __m128 a0 = _mm_setzero_ps(), a1 = a0, a2 = a0, a3 = a0, a4 = a0, a5 = a0, a6 = a0, a7 = a0;
    const float* row = table_.data();
    for (int k = 0; k < n; ++k, row += kPoints) {
      const __m128 w = _mm_set1_ps(c.c[k]);
      a0 = _mm_add_ps(a0, _mm_mul_ps(w, _mm_loadu_ps(row + 0)));
      a1 = _mm_add_ps(a1, _mm_mul_ps(w, _mm_loadu_ps(row + 4)));
      a2 = _mm_add_ps(a2, _mm_mul_ps(w, _mm_loadu_ps(row + 8)));
      a3 = _mm_add_ps(a3, _mm_mul_ps(w, _mm_loadu_ps(row + 12)));
      a4 = _mm_add_ps(a4, _mm_mul_ps(w, _mm_loadu_ps(row + 16)));
      a5 = _mm_add_ps(a5, _mm_mul_ps(w, _mm_loadu_ps(row + 20)));
      a6 = _mm_add_ps(a6, _mm_mul_ps(w, _mm_loadu_ps(row + 24)));
      a7 = _mm_add_ps(a7, _mm_mul_ps(w, _mm_loadu_ps(row + 28)));
    }
    const __m128 m0 = _mm_set1_ps(c.c[0]);
    // Every lane of every step keeps m's value unless the partial sum is larger (never a NaN).
    __m128 m = _mm_max_ps(_mm_max_ps(_mm_max_ps(a0, m0), _mm_max_ps(a1, m0)),
                          _mm_max_ps(_mm_max_ps(a2, m0), _mm_max_ps(a3, m0)));
    m = _mm_max_ps(m, _mm_max_ps(_mm_max_ps(_mm_max_ps(a4, m0), _mm_max_ps(a5, m0)),
                                 _mm_max_ps(_mm_max_ps(a6, m0), _mm_max_ps(a7, m0))));
    alignas(16) float v[4];
    _mm_store_ps(v, m);
    float r = c.c[0];
    for (float x : v) r = x > r ? x : r;
    return r;
  }
  // The plain loop (the reference of the tests).
  float maxScalar(const Coeffs& c) const {
    alignas(32) float acc[kPoints] = {};
    const int n = std::min(c.n, n_);
    for (int k = 0; k < n; ++k) {
      const float w = c.c[k];
      const float* row = table_.data() + size_t(k) * kPoints;
      for (int i = 0; i < kPoints; ++i) acc[i] += w * row[i];
    }
    float m = c.c[0];
    for (int i = 0; i < kPoints; ++i) m = acc[i] > m ? acc[i] : m;
    return m;
  }

 private:
  int n_ = 0;
  std::vector<float> table_;  // row k: ω_k cos(kφ(λ_i)), ω₀ = 1, ω_k = 2
  float (*wide_)(const float*, const float*, int) = nullptr;  // kernels().seriesMax32 (nullptr: SSE2 in line)
};

}  // namespace hf::fourier
