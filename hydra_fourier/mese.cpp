#include "mese.h"

#include <cmath>

namespace hf::fourier {

using cd = std::complex<double>;

namespace {
template <class T>
inline double absSq(const T& v) {
  return std::norm(std::complex<double>(v));
}
template <class T>
inline T conjugate(const T& v) {
  if constexpr (std::is_same_v<T, double>) return v;
  else return std::conj(v);
}

// q[0..j] <- (q[0..j] − d · conj(q[j..0])) / (1 − |d|²)   (Peters' variant; q[0] stays real > 0).
template <class T>
bool levinsonImpl(T* t, T* q, int n, double maxD) {
  bool biased = false;
  T tmp[kMaxCoeffs];
  for (int k = 0; k < n; ++k) q[k] = T(0);
  q[0] = T(1.0) / t[0];
  for (int j = 1; j < n; ++j) {
    T d = T(0);
    for (int k = 0; k < j; ++k) d += q[k] * t[j - k];
    const double ad = std::sqrt(absSq(d));
    if (!(ad <= maxD)) {  // also catches NaN
      const T dNew = std::isfinite(ad) && ad > 0 ? d * (maxD / ad) : T(0);
      // q[0] multiplies t[j] in d: shift t[j] so that the recomputed d equals dNew.
      t[j] += (dNew - d) / q[0];
      d = dNew;
      biased = true;
    }
    const double s = 1.0 / (1.0 - absSq(d));
    for (int k = 0; k <= j; ++k) tmp[k] = (q[k] - d * conjugate(q[j - k])) * s;
    for (int k = 0; k <= j; ++k) q[k] = tmp[k];
  }
  return biased;
}
}  // namespace

bool levinsonBiased(cd* t, cd* q, int n, double maxD) { return levinsonImpl(t, q, n, maxD); }
bool levinsonBiased(double* t, double* q, int n, double maxD) { return levinsonImpl(t, q, n, maxD); }

// ------------------------------------------------------------------ unbounded MESE
void Mese::prepare(const CoeffsD& c) {
  const int n = c.n;
  zero_ = true;
  biased_ = false;
  r_.resize(n);
  num_ = 0;
  if (n < 1 || !c.allFinite() || !(c.c[0] > 0)) return;
  const double c0 = c.c[0];
  double t[kMaxCoeffs], q[kMaxCoeffs];
  for (int k = 0; k < n; ++k) t[k] = c.c[k] / c0;  // normalised: t₀ = 1
  biased_ = levinsonBiased(t, q, n);
  for (int k = 0; k < n; ++k) {
    double s = 0;
    for (int j = 0; j + k < n; ++j) s += q[j] * q[j + k];
    r_.c[k] = s;
  }
  num_ = q[0] * c0;
  zero_ = !(std::isfinite(num_) && r_.allFinite());
}

double Mese::evalAtCos(double x) const {
  if (zero_) return 0.0;
  // |Q(e^{iφ})|² = r₀ + 2 Σ r_k cos kφ ≥ 0 (a squared modulus); guard rounding near its zeros.
  const double den = evalSeriesAtCos(r_.c, r_.n, x);
  const double floor = 1e-300 + 1e-15 * r_.c[0];
  const double v = num_ / std::max(den, floor);
  return std::isfinite(v) ? v : 0.0;
}

// ------------------------------------------------------------------ bounded MESE
void BoundedMese::prepare(const CoeffsD& c) {
  const int n = c.n;
  biased_ = false;
  lambda_.resize(std::max(n, 1));
  constant_ = -1;
  if (n < 1 || !c.allFinite() || !(c.c[0] > 0)) {
    constant_ = 0;
    return;
  }
  if (c.c[0] >= 1) {
    constant_ = 1;
    return;
  }
  const double c0 = std::clamp(c.c[0], 1e-4, 1.0 - 1e-4);
  const cd I(0, 1);
  // Exponential moments (Peters Prop. 2): γ'₀ = e^{iπ(c₀−½)}/(4π), γ_l = (2πi/l) Σ (l−j) γ_j c_{l−j}.
  cd g[kMaxCoeffs];
  g[0] = std::exp(I * (kPi * (c0 - 0.5))) / (4 * kPi);
  for (int l = 1; l < n; ++l) {
    cd s = 0;
    for (int j = 0; j < l; ++j) s += double(l - j) * g[j] * c.c[l - j];
    g[l] = (2 * kPi * I / double(l)) * s;
  }
  // Toeplitz first column t = γ/2π, real diagonal t₀ = 2 Re(γ'₀)/2π = sin(πc₀)/(4π²) > 0.
  cd t[kMaxCoeffs], q[kMaxCoeffs];
  for (int l = 0; l < n; ++l) t[l] = g[l] / (2 * kPi);
  t[0] = 2 * t[0].real();
  biased_ = levinsonBiased(t, q, n);
  if (biased_)
    for (int l = 1; l < n; ++l) g[l] = t[l] * (2 * kPi);  // keep γ consistent with the biased T
  // Lagrange multipliers: r_k = Σ_j conj(q_{j+k}) q_j;  λ_l = (1/(π i q₀)) Σ_k γ_k r_{k+l}.
  cd r[kMaxCoeffs];
  for (int k = 0; k < n; ++k) {
    cd s = 0;
    for (int j = 0; j + k < n; ++j) s += std::conj(q[j + k]) * q[j];
    r[k] = s;
  }
  for (int l = 0; l < n; ++l) {
    cd s = 0;
    for (int k = 0; k + l < n; ++k) s += g[k] * r[k + l];
    lambda_.c[l] = (s / (kPi * I * q[0])).real();
  }
  if (!lambda_.allFinite()) {  // cannot happen for finite input; stay safe
    lambda_.resize(n);
    lambda_.c[0] = std::tan(kPi * (c0 - 0.5));
  }
}

double BoundedMese::evalAtCos(double x) const {
  if (constant_ >= 0) return double(constant_);
  const double s = evalSeriesAtCos(lambda_.c, lambda_.n, x);
  const double v = 0.5 + std::atan(s) / kPi;
  return std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.5;
}

}  // namespace hf::fourier
