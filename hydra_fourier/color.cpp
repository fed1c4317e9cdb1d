#include "color.h"

#include <cmath>

#include "mese.h"

namespace hf::fourier {

const char* methodName(ColorMethod m) {
  switch (m) {
    case ColorMethod::Series: return "series";
    case ColorMethod::Lut: return "lut";
    case ColorMethod::Zeroth: return "zeroth";
    case ColorMethod::Mese: return "mese";
  }
  return "?";
}

ColorMatcher::ColorMatcher(const double* x, const double* y, const double* z, double yn) {
  for (int c = 0; c < 3; ++c) cmf_[c].resize(kGridCount);
  for (int i = 0; i < kGridCount; ++i) cmf_[0][i] = x[i], cmf_[1][i] = y[i], cmf_[2][i] = z[i];
  init(yn);
}
ColorMatcher::ColorMatcher(const float* x, const float* y, const float* z, double yn) {
  for (int c = 0; c < 3; ++c) cmf_[c].resize(kGridCount);
  for (int i = 0; i < kGridCount; ++i) cmf_[0][i] = x[i], cmf_[1][i] = y[i], cmf_[2][i] = z[i];
  init(yn);
}

void ColorMatcher::init(double yn) {
  for (int c = 0; c < 3; ++c) cmfCoeffs_[c] = projectGrid(cmf_[c].data(), kMaxCoeffs);  // validates
  if (!(yn > 0)) {
    yn = 0;
    for (int i = 0; i < kGridCount; ++i) yn += gridWeight(i) * cmf_[1][i];  // × 1 nm
  }
  if (!std::isfinite(yn) || !(yn > 0)) throw FourierError("Y normalisation must be finite and > 0");
  yn_ = yn;
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < kMaxCoeffs; ++k) {
      w_[c][k] = kLambdaRange * (k == 0 ? 1.0 : 2.0) * cmfCoeffs_[c].c[k] / yn_;
      wf_[c][k] = float(w_[c][k]);
    }
  xgrid_.resize(kGridCount);
  for (int i = 0; i < kGridCount; ++i) xgrid_[i] = std::cos(phaseOf(kLambdaMin + i));
}

XYZ ColorMatcher::xyzZeroth(const CoeffsD& c) const {
  double s[3] = {};
  for (int ch = 0; ch < 3; ++ch)
    for (int k = 0; k < c.n; ++k) s[ch] += w_[ch][k] * c.c[k];
  return {s[0], s[1], s[2]};
}

XYZ ColorMatcher::xyzOfGrid(const double* v) const {
  double s[3] = {};
  for (int i = 0; i < kGridCount; ++i) {
    const double wv = gridWeight(i) * v[i];
    for (int ch = 0; ch < 3; ++ch) s[ch] += wv * cmf_[ch][i];
  }
  return {s[0] / yn_, s[1] / yn_, s[2] / yn_};
}

XYZ ColorMatcher::xyzSeries(const CoeffsD& c) const {
  double v[kGridCount];
  for (int i = 0; i < kGridCount; ++i) v[i] = evalSeriesAtCos(c.c, c.n, xgrid_[i]);
  return xyzOfGrid(v);
}

XYZf ColorMatcher::xyzSeries(const Coeffs& c) const {
  float s[3] = {};
  for (int i = 0; i < kGridCount; ++i) {
    const float f = float(gridWeight(i)) * evalSeriesAtCos(c.c, c.n, float(xgrid_[i]));
    for (int ch = 0; ch < 3; ++ch) s[ch] += f * float(cmf_[ch][i]);
  }
  const float inv = float(1.0 / yn_);
  return {s[0] * inv, s[1] * inv, s[2] * inv};
}

XYZ ColorMatcher::xyzMese(const CoeffsD& c) const {
  Mese m(c);
  double v[kGridCount];
  for (int i = 0; i < kGridCount; ++i) v[i] = m.evalAtCos(xgrid_[i]);
  return xyzOfGrid(v);
}

CosineLut::CosineLut(const ColorMatcher& cm, int n) : cm_(&cm), n_(n), stride_(paddedSize(n)) {
  if (n < 1 || n > kMaxCoeffs) throw FourierError("CosineLut: bad number of coefficients");
  lut_.assign(size_t(kGridCount) * stride_, 0.0);
  lutf_.assign(size_t(kGridCount) * stride_, 0.0f);
  const double* cosT = gridCosTable();
  for (int i = 0; i < kGridCount; ++i)
    for (int k = 0; k < n; ++k) {
      const double v = (k == 0 ? 1.0 : 2.0) * cosT[i * kMaxCoeffs + k];
      lut_[size_t(i) * stride_ + k] = v;
      lutf_[size_t(i) * stride_ + k] = float(v);
    }
  for (int ch = 0; ch < 3; ++ch) {
    cmfWf_[ch].resize(kGridCount);
    for (int i = 0; i < kGridCount; ++i)
      cmfWf_[ch][i] = float(gridWeight(i) * cm.cmf(ch)[i] / cm.yNormalisation());
  }
}

void CosineLut::reconstruct(const CoeffsD& c, double* out) const {
  const int n = std::min(c.n, n_);
  for (int i = 0; i < kGridCount; ++i) {
    const double* row = lut_.data() + size_t(i) * stride_;
    double s = 0;
    for (int k = 0; k < n; ++k) s += row[k] * c.c[k];
    out[i] = s;
  }
}

void CosineLut::reconstruct(const Coeffs& c, float* out) const {
  // Requires c.n == size(): the padded rows are multiplied in groups of 4 (zero padding on both).
  const int np = paddedSize(std::min(c.n, n_));
  for (int i = 0; i < kGridCount; ++i) {
    const float* row = lutf_.data() + size_t(i) * stride_;
    float a[4] = {};
    for (int k = 0; k < np; k += 4)
      for (int l = 0; l < 4; ++l) a[l] += row[k + l] * c.c[k + l];
    out[i] = (a[0] + a[1]) + (a[2] + a[3]);
  }
}

XYZ CosineLut::xyz(const CoeffsD& c) const {
  double v[kGridCount];
  reconstruct(c, v);
  return cm_->xyzOfGrid(v);
}

XYZf CosineLut::xyz(const Coeffs& c) const {
  float v[kGridCount];
  reconstruct(c, v);
  float s[3] = {};
  for (int i = 0; i < kGridCount; ++i)
    for (int ch = 0; ch < 3; ++ch) s[ch] += v[i] * cmfWf_[ch][i];
  return {s[0], s[1], s[2]};
}

std::array<double, 3> xyzToLab(const XYZ& v, const XYZ& w) {
  auto f = [](double t) {
    constexpr double d = 6.0 / 29.0;
    return t > d * d * d ? std::cbrt(t) : t / (3 * d * d) + 4.0 / 29.0;
  };
  const double fx = f(v.x / w.x), fy = f(v.y / w.y), fz = f(v.z / w.z);
  return {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
}

double deltaE76(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  const double d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
  return std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
}

}  // namespace hf::fourier
