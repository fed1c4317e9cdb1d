#include "color.h"

#include <xmmintrin.h>

#include <cmath>
#include <memory>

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
  // Rows of W up to kMeseHarmonics (xyzMese): trapezoid below 64 (= w_), exact piecewise-linear
  // moments of the tabulated CMFs above (the trapezoid rule aliases at high k).
  for (int c = 0; c < 3; ++c) {
    wExt_[c].assign(kMeseHarmonics, 0.0);
    for (int k = 0; k < kMeseHarmonics; ++k) {
      if (k < kMaxCoeffs) {
        wExt_[c][k] = w_[c][k];
        continue;
      }
      double s = 0;
      auto F = [k](double a, double b, double p) {  // ∫ (a φ + b) cos kφ dφ
        return (a * p + b) * std::sin(k * p) / k + a * std::cos(k * p) / (double(k) * k);
      };
      for (int i = 0; i + 1 < kGridCount; ++i) {
        const double p0 = phaseOf(kLambdaMin + i), p1 = phaseOf(kLambdaMin + i + 1);
        const double a = (cmf_[c][i + 1] - cmf_[c][i]) / (p1 - p0), b = cmf_[c][i] - a * p0;
        s += F(a, b, p1) - F(a, b, p0);
      }
      wExt_[c][k] = kLambdaRange * 2.0 * (s / kPi) / yn_;
    }
  }
  xgrid_.resize(kGridCount);
  for (int i = 0; i < kGridCount; ++i) xgrid_[i] = std::cos(phaseOf(kLambdaMin + i));
  xgridF_.assign(kGridPadded, 0.0f);
  for (int c = 0; c < 3; ++c) cmfWF_[c].assign(kGridPadded, 0.0f);
  for (int i = 0; i < kGridCount; ++i) {
    xgridF_[i] = float(xgrid_[i]);
    for (int c = 0; c < 3; ++c) cmfWF_[c][i] = float(gridWeight(i) * cmf_[c][i] / yn_);
  }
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
  // Clenshaw at 8 grid points at a time (two SSE registers across wavelengths; the recurrence over
  // k is sequential): f(λ_i) = c₀ + x_i b₁ − b₂, b_k = 2c_k + 2 x_i b_{k+1} − b_{k+2}.
  const float* xs = xgridF_.data();
  const float* wx = cmfWF_[0].data();
  const float* wy = cmfWF_[1].data();
  const float* wz = cmfWF_[2].data();
  const __m128 c0 = _mm_set1_ps(c.c[0]);
  __m128 sx = _mm_setzero_ps(), sy = _mm_setzero_ps(), sz = _mm_setzero_ps();
  for (int i0 = 0; i0 < kGridPadded; i0 += 8) {
    const __m128 xa = _mm_loadu_ps(xs + i0), xb = _mm_loadu_ps(xs + i0 + 4);
    const __m128 x2a = _mm_add_ps(xa, xa), x2b = _mm_add_ps(xb, xb);
    __m128 b1a = _mm_setzero_ps(), b2a = _mm_setzero_ps(), b1b = _mm_setzero_ps(), b2b = _mm_setzero_ps();
    for (int k = c.n - 1; k >= 1; --k) {
      const __m128 a = _mm_set1_ps(2.0f * c.c[k]);
      __m128 ba = _mm_sub_ps(_mm_add_ps(a, _mm_mul_ps(x2a, b1a)), b2a);
      __m128 bb = _mm_sub_ps(_mm_add_ps(a, _mm_mul_ps(x2b, b1b)), b2b);
      b2a = b1a, b1a = ba, b2b = b1b, b1b = bb;
    }
    const __m128 fa = _mm_sub_ps(_mm_add_ps(c0, _mm_mul_ps(xa, b1a)), b2a);
    const __m128 fb = _mm_sub_ps(_mm_add_ps(c0, _mm_mul_ps(xb, b1b)), b2b);
    sx = _mm_add_ps(sx, _mm_add_ps(_mm_mul_ps(fa, _mm_loadu_ps(wx + i0)), _mm_mul_ps(fb, _mm_loadu_ps(wx + i0 + 4))));
    sy = _mm_add_ps(sy, _mm_add_ps(_mm_mul_ps(fa, _mm_loadu_ps(wy + i0)), _mm_mul_ps(fb, _mm_loadu_ps(wy + i0 + 4))));
    sz = _mm_add_ps(sz, _mm_add_ps(_mm_mul_ps(fa, _mm_loadu_ps(wz + i0)), _mm_mul_ps(fb, _mm_loadu_ps(wz + i0 + 4))));
  }
  alignas(16) float ox[4], oy[4], oz[4];
  _mm_store_ps(ox, sx);
  _mm_store_ps(oy, sy);
  _mm_store_ps(oz, sz);
  return {(ox[0] + ox[1]) + (ox[2] + ox[3]), (oy[0] + oy[1]) + (oy[2] + oy[3]), (oz[0] + oz[1]) + (oz[2] + oz[3])};
}

XYZ ColorMatcher::xyzMese(const CoeffsD& c, MeseOutcome* outcome, double* shrink) const {
  Mese m(c);
  if (outcome) *outcome = m.outcome();
  if (shrink) *shrink = m.shrink();
  if (m.outcome() == MeseOutcome::Fallback) {
    if (!c.allFinite()) return {};
    return xyzZeroth(c);
  }
  double ext[kMeseHarmonics];
  m.extendMoments(ext, kMeseHarmonics);
  double s[3] = {};
  for (int ch = 0; ch < 3; ++ch) {
    for (int k = 0; k < c.n; ++k) s[ch] += w_[ch][k] * c.c[k];  // the measured moments
    for (int k = c.n; k < kMeseHarmonics; ++k) s[ch] += wExt_[ch][k] * ext[k];
  }
  return {s[0], s[1], s[2]};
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

XYZ LinearColor::apply(const CoeffsD& c) const {
  double s[3] = {};
  const int m = c.n < n ? c.n : n;
  for (int ch = 0; ch < 3; ++ch)
    for (int k = 0; k < m; ++k) s[ch] += rows[ch][k] * c.c[k];
  return {s[0], s[1], s[2]};
}

LinearColor linearColor(const ColorMatcher& cm, ColorMethod m, int n, const CosineLut* lut) {
  if (!isLinearMethod(m)) throw FourierError("linearColor: the colour method mese is not linear");
  if (n < 1 || n > kMaxCoeffs) throw FourierError("linearColor: bad number of coefficients");
  LinearColor r;
  r.method = m;
  r.n = n;
  std::unique_ptr<CosineLut> own;
  if (m == ColorMethod::Lut && (!lut || lut->size() < n)) {
    own = std::make_unique<CosineLut>(cm, n);
    lut = own.get();
  }
  for (int k = 0; k < n; ++k) {
    CoeffsD e(n);
    e.c[k] = 1.0;
    XYZ v;
    switch (m) {
      case ColorMethod::Series: v = cm.xyzSeries(e); break;
      case ColorMethod::Lut: v = lut->xyz(e); break;
      default: v = {cm.weightRow(0)[k], cm.weightRow(1)[k], cm.weightRow(2)[k]}; break;
    }
    r.rows[0][k] = v.x, r.rows[1][k] = v.y, r.rows[2][k] = v.z;
  }
  for (int ch = 0; ch < 3; ++ch)
    for (int k = 0; k < kMaxCoeffs; ++k) r.rowsF[ch][k] = float(r.rows[ch][k]);
  return r;
}

LinearColor composeWithProduct(const LinearColor& a, const CoeffsD& e) {
  if (e.n != a.n) throw FourierError("composeWithProduct: the spectrum and the matrix differ in size");
  const int n = a.n;
  auto ev = [&](int i) { return i < n ? e.c[i] : 0.0; };
  LinearColor r;
  r.method = a.method;
  r.n = n;
  for (int ch = 0; ch < 3; ++ch)
    for (int j = 0; j < n; ++j) {
      double s = 0;
      for (int k = 0; k < n; ++k) s += a.rows[ch][k] * (j == 0 ? ev(k) : ev(std::abs(k - j)) + ev(k + j));
      r.rows[ch][j] = s;
      r.rowsF[ch][j] = float(s);
    }
  return r;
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
