#include "materials/fresnel_coeffs.h"

#include <algorithm>
#include <cmath>

#include "hydra_fourier/projection.h"
#include "materials/fresnel.h"

namespace hf {

void ConductorFresnelTable::build(const SpectralParam& eta, const SpectralParam& k, const SpectralParam* tint,
                                  int n) {
  n_ = n;
  table_.assign(size_t(kAngles) * n, 0.0f);
  double etaG[fourier::kGridCount], kG[fourier::kGridCount], tG[fourier::kGridCount];
  for (int i = 0; i < fourier::kGridCount; ++i) {
    float l = float(fourier::kLambdaMin + i);
    etaG[i] = eta.evalBase(l);
    kG[i] = k.evalBase(l);
    tG[i] = tint ? std::clamp(double(tint->evalBase(l)), 0.0, 1.0) : 1.0;
  }
  double v[fourier::kGridCount];
  for (int j = 0; j < kAngles; ++j) {
    double theta = 0.5 * kPi * j / (kAngles - 1);
    float c = float(std::max(1e-6, std::cos(theta)));
    for (int i = 0; i < fourier::kGridCount; ++i)
      v[i] = tG[i] * fresnelConductor(c, float(etaG[i]), float(kG[i]));
    fourier::CoeffsD cd = fourier::projectGrid(v, n);
    for (int q = 0; q < n; ++q) table_[size_t(j) * n + q] = float(cd[q]);
  }
}

void ConductorFresnelTable::eval(float cosTheta, fourier::Coeffs& out) const {
  out.resize(n_);
  float theta = std::acos(std::clamp(cosTheta, 0.0f, 1.0f));
  float t = theta * (2.0f / kPi) * (kAngles - 1);
  int i = std::clamp(int(t), 0, kAngles - 2);
  float w = std::clamp(t - float(i), 0.0f, 1.0f);
  const float* a = &table_[size_t(i) * n_];
  const float* b = a + n_;
  for (int q = 0; q < n_; ++q) out[q] = a[q] + w * (b[q] - a[q]);
}

}  // namespace hf
