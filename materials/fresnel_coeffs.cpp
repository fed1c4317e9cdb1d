#include "materials/fresnel_coeffs.h"

#include <algorithm>
#include <cmath>

#include "hydra_fourier/projection.h"
#include "materials/belcour.h"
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

namespace {
// eta, k and the clamped tint (1 without one) on the 1 nm grid.
void gridParams(const SpectralParam& eta, const SpectralParam& k, const SpectralParam* tint, double* etaG,
                double* kG, double* tG) {
  for (int i = 0; i < fourier::kGridCount; ++i) {
    float l = float(fourier::kLambdaMin + i);
    etaG[i] = eta.evalBase(l);
    kG[i] = k.evalBase(l);
    tG[i] = tint ? std::clamp(double(tint->evalBase(l)), 0.0, 1.0) : 1.0;
  }
}
}  // namespace

void SchlickFresnelCoeffs::build(const SpectralParam& eta, const SpectralParam& k, const SpectralParam* tint,
                                 int n) {
  n_ = n;
  hasTint_ = tint != nullptr;
  double etaG[fourier::kGridCount], kG[fourier::kGridCount], tG[fourier::kGridCount], v[fourier::kGridCount];
  gridParams(eta, k, tint, etaG, kG, tG);
  for (int i = 0; i < fourier::kGridCount; ++i) v[i] = tG[i] * fresnelConductorNormal(float(etaG[i]), float(kG[i]));
  f0_ = fourier::projectGrid(v, n).cast<float>();
  tint_ = hasTint_ ? fourier::projectGrid(tG, n).cast<float>() : fourier::Coeffs::constant(n, 1.0f);
}

void SchlickFresnelCoeffs::eval(float cosTheta, fourier::Coeffs& out) const {
  float m = 1.0f - std::clamp(cosTheta, 0.0f, 1.0f);
  float m2 = m * m, w = m2 * m2 * m;
  if (!hasTint_) {
    out = fourier::blendConstant(f0_, w, 1.0f);
    return;
  }
  out = f0_ * (1.0f - w);
  fourier::addScaled(out, tint_, w);
}

void BelcourFresnelCoeffs::build(const SpectralParam& eta, const SpectralParam& k, const SpectralParam* tint,
                                 int n) {
  n_ = n;
  double etaG[fourier::kGridCount], kG[fourier::kGridCount], tG[fourier::kGridCount];
  gridParams(eta, k, tint, etaG, kG, tG);
  static thread_local double v[4][fourier::kGridCount];
  for (int i = 0; i < fourier::kGridCount; ++i) {
    double c[4];
    belcour::conductorCoeffs(float(etaG[i]), float(kG[i]), c);
    for (int q = 0; q < 4; ++q) v[q][i] = tG[i] * c[q];
  }
  for (int q = 0; q < 4; ++q) c_[q] = fourier::projectGrid(v[q], n).cast<float>();
}

void BelcourFresnelCoeffs::eval(float cosTheta, fourier::Coeffs& out) const {
  float b[4];
  belcour::basis(cosTheta, b);
  out = c_[0];
  for (int q = 1; q < 4; ++q) fourier::addScaled(out, c_[q], b[q]);
}

}  // namespace hf
