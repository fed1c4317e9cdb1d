#include "mese.h"

#include <cmath>

namespace hf::fourier {

using cd = std::complex<double>;

const char* meseOutcomeName(MeseOutcome o) {
  switch (o) {
    case MeseOutcome::Exact: return "exact";
    case MeseOutcome::Shrunk: return "shrunk";
    case MeseOutcome::Fallback: return "linear fallback";
  }
  return "?";
}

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
// docs/math.md (5.9).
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

// The shrink ladder: β_0 = 0, β_i = 1e-9 · 10^{(i−1)/2} for i = 1..19 (1e-9 … 1), the last being
// the uniform spectrum itself (always accepted). docs/math.md (5.5).
constexpr int kShrinkSteps = 20;
inline double shrinkStep(int i) { return i == 0 ? 0.0 : std::min(1.0, 1e-9 * std::pow(10.0, 0.5 * (i - 1))); }

// Levinson–Durbin on real normalised moments t (t₀ = 1): prediction-error filter a (a₀ = 1) and its
// final error E. False unless every |d_j| < 1 and E ≥ kMinPredictionError (and all finite).
// docs/math.md (5.1).
bool levinsonDurbin(const double* t, int n, double* a, double* E) {
  double tmp[kMaxCoeffs];
  a[0] = 1;
  for (int k = 1; k < n; ++k) a[k] = 0;
  double e = 1;
  for (int j = 1; j < n; ++j) {
    double acc = t[j];
    for (int i = 1; i < j; ++i) acc += a[i] * t[j - i];
    const double d = -acc / e;
    if (!(std::abs(d) < 1.0)) return false;  // also NaN
    for (int i = 1; i < j; ++i) tmp[i] = a[i] + d * a[j - i];
    for (int i = 1; i < j; ++i) a[i] = tmp[i];
    a[j] = d;
    e *= (1.0 - d * d);
    if (!(e >= kMinPredictionError)) return false;
  }
  *E = e;
  return true;
}

// The first step of the shrink ladder that accept(step) takes: 0, or else the step found by
// bisection (acceptance grows with the step), which the caller tries again (accept's state is that
// of the last step tried).
template <class Accept>
int firstAcceptedStep(const Accept& accept) {
  if (accept(0)) return 0;
  int lo = 0, hi = kShrinkSteps - 1;
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    (accept(mid) ? hi : lo) = mid;
  }
  return hi;
}
}  // namespace

bool levinsonBiased(cd* t, cd* q, int n, double maxD) { return levinsonImpl(t, q, n, maxD); }
bool levinsonBiased(double* t, double* q, int n, double maxD) { return levinsonImpl(t, q, n, maxD); }

// ------------------------------------------------------------------ unbounded MESE
void Mese::prepare(const CoeffsD& c) {
  n_ = c.n;
  lin_ = c;
  beta_ = 0;
  c0_ = 0;
  e_ = 1;
  r_.resize(std::max(n_, 1));
  outcome_ = MeseOutcome::Fallback;
  if (n_ < 1 || !c.allFinite() || !(c.c[0] > 0)) return;
  c0_ = c.c[0];
  double t[kMaxCoeffs], e = 1;
  auto accept = [&](int i) {
    const double b = shrinkStep(i);
    t[0] = 1;
    for (int k = 1; k < n_; ++k) t[k] = (1.0 - b) * (c.c[k] / c0_);
    return levinsonDurbin(t, n_, a_, &e);
  };
  // The first accepted step of the ladder (acceptance grows with β: the Toeplitz matrix moves
  // toward the identity); the last step (β = 1) is always accepted.
  const int i = firstAcceptedStep(accept);
  if (i != 0 && !accept(i)) return;  // cannot happen (β = 1 gives t = e₀); stay safe
  beta_ = shrinkStep(i);
  if (beta_ >= kMaxMeseShrink) return;  // the uniform spectrum: no information left, linear fallback
  e_ = e;
  for (int k = 0; k < n_; ++k) t_[k] = t[k];
  for (int k = 0; k < n_; ++k) {
    double s = 0;
    for (int j = 0; j + k < n_; ++j) s += a_[j] * a_[j + k];
    r_.c[k] = s;
  }
  outcome_ = beta_ == 0 ? MeseOutcome::Exact : MeseOutcome::Shrunk;
}

double Mese::evalAtCos(double x) const {
  if (outcome_ == MeseOutcome::Fallback) {
    if (n_ < 1 || !lin_.allFinite()) return 0.0;
    const double v = evalSeriesAtCos(lin_.c, lin_.n, x);
    return std::isfinite(v) ? std::max(0.0, v) : 0.0;
  }
  // g = c₀E / |A(e^{iφ})|² (docs/math.md (5.2)), |A(e^{iφ})|² = r₀ + 2 Σ r_k cos kφ ≥ 0 ((5.3), a squared
  // modulus); guard rounding near its zeros.
  const double den = evalSeriesAtCos(r_.c, r_.n, x);
  const double floor = 1e-300 + 1e-15 * r_.c[0];
  const double v = c0_ * e_ / std::max(den, floor);
  return std::isfinite(v) ? v : 0.0;
}

void Mese::extendMoments(double* out, int K) const {
  for (int k = 0; k < K; ++k) out[k] = 0;
  if (outcome_ == MeseOutcome::Fallback) return;
  // Normalised extension (|ĉ_k| ≤ 1 for a valid model), scaled by c₀ at the end: docs/math.md (5.4).
  for (int k = 0; k < K; ++k) {
    if (k < n_) {
      out[k] = t_[k];
      continue;
    }
    double s = 0;
    for (int j = 1; j < n_; ++j) s -= a_[j] * out[k - j];
    out[k] = s;
  }
  for (int k = 0; k < K; ++k) out[k] *= c0_;
}

// ------------------------------------------------------------------ bounded MESE
bool BoundedMese::tryPrepare(const CoeffsD& c) {
  const int n = c.n;
  const double c0 = std::clamp(c.c[0], 1e-4, 1.0 - 1e-4);
  const cd I(0, 1);
  // Exponential moments (Peters Prop. 2; docs/math.md (5.7)): γ'₀ = e^{iπ(c₀−½)}/(4π), γ_l = (2πi/l) Σ (l−j) γ_j c_{l−j}.
  cd g[kMaxCoeffs];
  g[0] = std::exp(I * (kPi * (c0 - 0.5))) / (4 * kPi);
  for (int l = 1; l < n; ++l) {
    cd s = 0;
    for (int j = 0; j < l; ++j) s += double(l - j) * g[j] * c.c[l - j];
    g[l] = (2 * kPi * I / double(l)) * s;
  }
  // Toeplitz first column (docs/math.md (5.8)) t = γ/2π, real diagonal t₀ = 2 Re(γ'₀)/2π = sin(πc₀)/(4π²) > 0.
  cd t[kMaxCoeffs], q[kMaxCoeffs], tmp[kMaxCoeffs];
  for (int l = 0; l < n; ++l) t[l] = g[l] / (2 * kPi);
  t[0] = 2 * t[0].real();
  // Levinson (Peters' variant, docs/math.md (5.9)): q₀ = 1/E_j; accepted if every |d| < 1 and E/t₀ ≥ kMinPredictionError.
  for (int k = 0; k < n; ++k) q[k] = 0;
  q[0] = 1.0 / t[0];
  for (int j = 1; j < n; ++j) {
    cd d = 0;
    for (int k = 0; k < j; ++k) d += q[k] * t[j - k];
    const double dd = std::norm(d);
    if (!(dd < 1.0)) return false;
    const double s = 1.0 / (1.0 - dd);
    for (int k = 0; k <= j; ++k) tmp[k] = (q[k] - d * std::conj(q[j - k])) * s;
    for (int k = 0; k <= j; ++k) q[k] = tmp[k];
    if (!(1.0 / (q[0].real() * t[0].real()) >= kMinPredictionError)) return false;
  }
  // Lagrange multipliers (docs/math.md (5.10)): r_k = Σ_j conj(q_{j+k}) q_j;  λ_l = (1/(π i q₀)) Σ_k γ_k r_{k+l}.
  cd r[kMaxCoeffs];
  for (int k = 0; k < n; ++k) {
    cd s = 0;
    for (int j = 0; j + k < n; ++j) s += std::conj(q[j + k]) * q[j];
    r[k] = s;
  }
  lambda_.resize(n);
  for (int l = 0; l < n; ++l) {
    cd s = 0;
    for (int k = 0; k + l < n; ++k) s += g[k] * r[k + l];
    lambda_.c[l] = (s / (kPi * I * q[0])).real();
  }
  return lambda_.allFinite();
}

void BoundedMese::prepare(const CoeffsD& c) {
  const int n = c.n;
  beta_ = 0;
  outcome_ = MeseOutcome::Exact;
  lambda_.resize(std::max(n, 1));
  lin_ = c;
  constant_ = -1;
  if (n < 1 || !c.allFinite() || !(c.c[0] > 0)) {
    constant_ = 0;
    if (n >= 1 && c.allFinite()) return;  // c₀ ≤ 0: the only reflectance is 0
    outcome_ = MeseOutcome::Fallback;
    return;
  }
  if (c.c[0] >= 1) {
    constant_ = 1;
    return;
  }
  CoeffsD s(n);
  auto accept = [&](int i) {
    const double b = shrinkStep(i);
    s.c[0] = c.c[0];  // toward the constant of the same mean (an interior point for 0 < c₀ < 1)
    for (int k = 1; k < n; ++k) s.c[k] = (1.0 - b) * c.c[k];
    return tryPrepare(s);
  };
  // As Mese::prepare: the first accepted step of the ladder; β = 1 (the constant c₀) means the
  // linear fallback.
  const int i = firstAcceptedStep(accept);
  if (i != 0 && (shrinkStep(i) >= kMaxMeseShrink || !accept(i))) {
    beta_ = 1;
    outcome_ = MeseOutcome::Fallback;
    return;
  }
  beta_ = shrinkStep(i);
  outcome_ = beta_ == 0 ? MeseOutcome::Exact : MeseOutcome::Shrunk;
}

// ½ + atan(λ₀ + 2 Σ λ_l cos lφ)/π: docs/math.md (5.11).
double BoundedMese::evalAtCos(double x) const {
  if (constant_ >= 0) return double(constant_);
  if (outcome_ == MeseOutcome::Fallback) {
    const double v = evalSeriesAtCos(lin_.c, lin_.n, x);
    return std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.0;
  }
  const double s = evalSeriesAtCos(lambda_.c, lambda_.n, x);
  const double v = 0.5 + std::atan(s) / kPi;
  return std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.5;
}

}  // namespace hf::fourier
