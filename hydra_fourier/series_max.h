// The maximum of a truncated cosine series over fixed wavelengths: the Fourier counterpart of a
// wavelength renderer's "largest channel" (pbrt-v4 and Mitsuba 3 drive Russian roulette with the
// maximum of the sampled throughput). Evaluated at kPoints stratum centres of 360..830 nm
// (λ_i = 360 + 470 (i + ½)/kPoints, the spacing of spec32's stratified wavelengths); the result is
// max(c₀, max_i f_M(λ_i)), never below the mean c₀ (the true maximum over the range is ≥ c₀).
// Cost: kPoints · n multiply-adds (vectorised across the points).
#pragma once
#include <vector>

#include "coeffs.h"

namespace hf::fourier {

class SeriesMaxProbe {
 public:
  static constexpr int kPoints = 32;
  SeriesMaxProbe() = default;
  explicit SeriesMaxProbe(int n) : n_(n), table_(size_t(n) * kPoints) {
    for (int k = 0; k < n; ++k)
      for (int i = 0; i < kPoints; ++i) {
        const double l = kLambdaMin + kLambdaRange * (i + 0.5) / kPoints;
        table_[size_t(k) * kPoints + i] = float((k == 0 ? 1.0 : 2.0) * std::cos(k * phaseOf(l)));
      }
  }
  int size() const { return n_; }
  // max(c₀, max_i f_M(λ_i)); c.n must equal size() (smaller c.n reads zero padding only up to it).
  float max(const Coeffs& c) const {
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
};

}  // namespace hf::fourier
