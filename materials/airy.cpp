#include "materials/airy.h"

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "hydra_fourier/projection.h"

namespace hf {

AiryResult airyStack(double lambdaNm, double cos0, const Complex* media, const double* thickness, int count) {
  AiryResult res;
  if (count < 2 || !(lambdaNm > 0)) return res;
  cos0 = std::clamp(cos0, 1e-6, 1.0);
  const double n0 = media[0].real();
  const double sin0sq = 1.0 - cos0 * cos0;
  // cos θ_j for every medium (Snell with the complex principal root).
  Complex cs[16];
  std::vector<Complex> heap;
  Complex* c = cs;
  if (count > 16) {
    heap.resize(size_t(count));
    c = heap.data();
  }
  for (int j = 0; j < count; ++j) {
    if (j == 0) {
      c[j] = cos0;
      continue;
    }
    Complex s2 = n0 * n0 * sin0sq / (media[j] * media[j]);
    c[j] = std::sqrt(1.0 - s2);
  }
  const int last = count - 1;
  double Rp[2], Tp[2];
  for (int pol = 0; pol < 2; ++pol) {  // 0 = s, 1 = p
    auto interface = [&](int i, int j, Complex& r, Complex& t) {
      const Complex ni = media[i], nj = media[j];
      if (pol == 0) {
        Complex den = ni * c[i] + nj * c[j];
        r = (ni * c[i] - nj * c[j]) / den;
        t = 2.0 * ni * c[i] / den;
      } else {
        Complex den = nj * c[i] + ni * c[j];
        r = (nj * c[i] - ni * c[j]) / den;
        t = 2.0 * ni * c[i] / den;
      }
    };
    Complex r, t;
    interface(last - 1, last, r, t);
    for (int j = last - 1; j >= 1; --j) {  // layer j lies between interfaces (j-1, j) and (j, j+1)
      Complex rij, tij;
      interface(j - 1, j, rij, tij);
      Complex delta = (4.0 * fourier::kPi / lambdaNm) * media[j] * thickness[j] * c[j];
      Complex eh = std::exp(Complex(0, 0.5) * delta);
      Complex e = eh * eh;
      Complex den = 1.0 + rij * r * e;
      Complex rn = (rij + r * e) / den;
      Complex tn = tij * t * eh / den;
      r = rn;
      t = tn;
    }
    Rp[pol] = std::norm(r);
    const Complex ns = media[last];
    double num, den;
    if (pol == 0) {
      num = (ns * c[last]).real();
      den = (Complex(n0) * c[0]).real();
    } else {
      num = (ns * std::conj(c[last])).real();
      den = (Complex(n0) * std::conj(c[0])).real();
    }
    Tp[pol] = den > 0 ? std::max(0.0, num / den) * std::norm(t) : 0.0;
  }
  res.R = 0.5 * (Rp[0] + Rp[1]);
  res.T = 0.5 * (Tp[0] + Tp[1]);
  if (!std::isfinite(res.R)) res.R = 1.0;
  if (!std::isfinite(res.T)) res.T = 0.0;
  res.R = std::clamp(res.R, 0.0, 1.0);
  res.T = std::clamp(res.T, 0.0, 1.0);
  return res;
}

double AngleThicknessTable::nodeCos(int j) {
  double theta = 0.5 * fourier::kPi * j / (kAngles - 1);
  return std::max(1e-3, std::cos(theta));
}

void AngleThicknessTable::build(const Fn& f, int n, double dMin, double dMax, int thicknessSamples) {
  n_ = n;
  K_ = std::max(1, thicknessSamples);
  dMin_ = dMin;
  dMax_ = K_ == 1 ? dMin : dMax;
  table_.assign(size_t(K_) * kAngles * n, 0.0f);
  double v[fourier::kGridCount];
  for (int q = 0; q < K_; ++q) {
    double d = nodeThickness(q);
    for (int j = 0; j < kAngles; ++j) {
      double c = nodeCos(j);
      for (int i = 0; i < fourier::kGridCount; ++i) v[i] = f(c, fourier::kLambdaMin + i, d);
      fourier::CoeffsD cd = fourier::projectGrid(v, n);
      float* dst = &table_[(size_t(q) * kAngles + j) * n];
      for (int k = 0; k < n; ++k) dst[k] = float(cd[k]);
    }
  }
}

void AngleThicknessTable::buildMany(AngleThicknessTable* const* tables, int count, const MultiFn& f, int n,
                                    double dMin, double dMax, int thicknessSamples) {
  const int K = std::max(1, thicknessSamples);
  for (int t = 0; t < count; ++t) {
    AngleThicknessTable& T = *tables[t];
    T.n_ = n;
    T.K_ = K;
    T.dMin_ = dMin;
    T.dMax_ = K == 1 ? dMin : dMax;
    T.table_.assign(size_t(K) * kAngles * n, 0.0f);
  }
  const AngleThicknessTable& first = *tables[0];
  tbb::parallel_for(tbb::blocked_range<int>(0, K * kAngles), [&](const tbb::blocked_range<int>& r) {
    std::vector<double> v(size_t(count) * fourier::kGridCount);
    std::vector<double> tmp(static_cast<size_t>(count));
    for (int node = r.begin(); node < r.end(); ++node) {
      const int q = node / kAngles, j = node % kAngles;
      const double d = first.nodeThickness(q), c = nodeCos(j);
      for (int i = 0; i < fourier::kGridCount; ++i) {
        f(c, fourier::kLambdaMin + i, d, tmp.data());
        for (int t = 0; t < count; ++t) v[size_t(t) * fourier::kGridCount + i] = tmp[t];
      }
      for (int t = 0; t < count; ++t) {
        fourier::CoeffsD cd = fourier::projectGrid(&v[size_t(t) * fourier::kGridCount], n);
        float* dst = &tables[t]->table_[(size_t(q) * kAngles + j) * n];
        for (int k = 0; k < n; ++k) dst[k] = float(cd[k]);
      }
    }
  });
}

void AngleThicknessTable::eval(float cosTheta, float d, fourier::Coeffs& out) const {
  out.resize(n_);
  float theta = std::acos(std::clamp(cosTheta, 0.0f, 1.0f));
  float t = theta * (2.0f / float(fourier::kPi)) * (kAngles - 1);
  int i = std::clamp(int(t), 0, kAngles - 2);
  float w = std::clamp(t - float(i), 0.0f, 1.0f);
  int q = 0;
  float wq = 0;
  if (K_ > 1) {
    float s = float((d - dMin_) / (dMax_ - dMin_) * (K_ - 1));
    s = std::clamp(s, 0.0f, float(K_ - 1));
    q = std::min(int(s), K_ - 2);
    wq = std::clamp(s - float(q), 0.0f, 1.0f);
  }
  const float* a = node(i, q);
  const float* b = a + n_;
  for (int k = 0; k < n_; ++k) out[k] = (1 - w) * a[k] + w * b[k];
  if (K_ > 1 && wq > 0) {
    const float* a2 = node(i, q + 1);
    const float* b2 = a2 + n_;
    for (int k = 0; k < n_; ++k) out[k] = (1 - wq) * out[k] + wq * ((1 - w) * a2[k] + w * b2[k]);
  }
}

}  // namespace hf
