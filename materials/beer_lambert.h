// Beer–Lambert absorption inside the legacy Hydra material's glass (<transparency> fog_color,
// fog_multiplier), as HydraCore2 defines it: over a distance d travelled inside,
//   T(λ) = exp(−σ(λ) d),   σ(λ) = max(1 − fog_color(λ), 0) · fog_multiplier
// (fog_color is a reflectance-like colour, RGB upsampled; 1 = clear). Wavelength domain: per
// sampled wavelength; RGB domain: per channel; coefficient domain: the coefficients of T(λ),
// computed per hit from σ at 48 nodes 10 nm apart and their exact piecewise-linear projections
// (a grey fog is a constant: exact).
#pragma once
#include <vector>

#include "hydra_core/spectra/spectral_param.h"
#include "hydra_fourier/coeffs.h"

namespace hf {

class BeerLambert {
 public:
  BeerLambert() = default;
  BeerLambert(const SpectralParam& fogColor, float multiplier);
  bool active() const { return active_; }
  float sigmaAt(float lambda) const;
  // Transmittance over `distance` in a wavelength-style domain (n channels).
  void eval(float distance, const SpectralQuery& q, float* out) const;
  void prepareCoefficients(int n);
  void evalCoefficients(float distance, fourier::Coeffs& out) const;

 private:
  static constexpr int kNodes = 48;
  SpectralParam fog_;
  float mult_ = 0;
  bool active_ = false, grey_ = false;
  float greySigma_ = 0;
  Vec3 rgbSigma_;
  float nodeSigma_[kNodes] = {};
  int n_ = 0;
  std::vector<float> hats_;  // kNodes x n: coefficients of the hat function of each node
};

}  // namespace hf
