// Beer–Lambert absorption: see beer_lambert.h.
#include "materials/beer_lambert.h"

#include <algorithm>
#include <cmath>

#include "hydra_fourier/projection.h"
#include "materials/sampling_util.h"

namespace hf {

BeerLambert::BeerLambert(const SpectralParam& fogColor, float multiplier) : fog_(fogColor), mult_(multiplier) {
  if (!(multiplier > 0) || !std::isfinite(multiplier)) return;
  float lo = 1e30f, hi = -1e30f;
  for (int j = 0; j < kNodes; ++j) {
    nodeSigma_[j] = sigmaAt(float(fourier::kLambdaMin) + 10.0f * j);
    lo = std::min(lo, nodeSigma_[j]);
    hi = std::max(hi, nodeSigma_[j]);
  }
  for (int i = 0; i < fourier::kGridCount; ++i) {
    float s = sigmaAt(float(fourier::kLambdaMin + i));
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  const Vec3 c = fogColor.baseRGB();
  rgbSigma_ = Vec3(std::max(0.0f, 1 - c.x), std::max(0.0f, 1 - c.y), std::max(0.0f, 1 - c.z)) * mult_;
  active_ = hi > 0 || rgbSigma_.x > 0 || rgbSigma_.y > 0 || rgbSigma_.z > 0;
  grey_ = hi - lo <= 1e-6f * std::max(1.0f, hi);
  greySigma_ = 0.5f * (lo + hi);
}

float BeerLambert::sigmaAt(float lambda) const { return std::max(0.0f, 1.0f - fog_.evalBase(lambda)) * mult_; }

void BeerLambert::eval(float d, const SpectralQuery& q, float* out) const {
  const int n = channelCount(q);
  d = std::max(0.0f, d);
  if (q.domain == SpectralQuery::RGB) {
    for (int i = 0; i < 3; ++i) out[i] = std::exp(-rgbSigma_[i] * d);
    return;
  }
  for (int i = 0; i < n; ++i) out[i] = grey_ ? std::exp(-greySigma_ * d) : std::exp(-sigmaAt(q.lambda[i]) * d);
}

void BeerLambert::prepareCoefficients(int n) {
  n_ = n;
  if (!active_ || grey_) return;
  hats_.assign(size_t(kNodes) * n, 0.0f);
  double l[kNodes], v[kNodes];
  for (int j = 0; j < kNodes; ++j) l[j] = fourier::kLambdaMin + 10.0 * j;
  for (int j = 0; j < kNodes; ++j) {
    for (int k = 0; k < kNodes; ++k) v[k] = k == j ? 1.0 : 0.0;
    fourier::CoeffsD c = fourier::projectTabulated(l, v, kNodes, n);
    for (int k = 0; k < n; ++k) hats_[size_t(j) * n + k] = float(c[k]);
  }
}

void BeerLambert::evalCoefficients(float d, fourier::Coeffs& out) const {
  d = std::max(0.0f, d);
  if (grey_ || hats_.empty()) {
    out = fourier::Coeffs::constant(n_, std::exp(-greySigma_ * d));
    return;
  }
  out.resize(n_);
  for (int j = 0; j < kNodes; ++j) {
    const float t = std::exp(-nodeSigma_[j] * d);
    const float* h = &hats_[size_t(j) * n_];
    for (int k = 0; k < n_; ++k) out.c[k] += t * h[k];
  }
}

}  // namespace hf
