#include "projection.h"

#include <cmath>
#include <memory>
#include <vector>

namespace hf::fourier {

namespace {
void checkN(int n) {
  if (n < 1 || n > kMaxCoeffs)
    throw FourierError("number of coefficients " + std::to_string(n) + " outside 1.." +
                       std::to_string(kMaxCoeffs));
}

// ∫_{a}^{b} f(φ) cos(kφ) dφ for f linear from fa (at a) to fb (at b).
//  k = 0: (b − a)(fa + fb)/2
//  k ≥ 1: [f sin kφ / k]_a^b + (α/k²)[cos kφ]_a^b,  α = (fb − fa)/(b − a)
// (integration by parts; no β term, so no cancellation for segments far from 0; docs/math.md (1.6)).
inline void accumulateSegment(double a, double b, double fa, double fb, int n, double* acc) {
  const double h = b - a;
  if (h <= 0) return;
  acc[0] += 0.5 * h * (fa + fb);
  const double alpha = (fb - fa) / h;
  // cos/sin of kφ at both ends by the angle-addition recurrence (exact enough in double: error
  // grows ~k·eps, < 1e-14 for k < 64).
  const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b);
  double cka = ca, ska = sa, ckb = cb, skb = sb;
  for (int k = 1; k < n; ++k) {
    const double invk = 1.0 / k;
    acc[k] += (fb * skb - fa * ska) * invk + alpha * invk * invk * (ckb - cka);
    const double nca = cka * ca - ska * sa, nsa = ska * ca + cka * sa;
    const double ncb = ckb * cb - skb * sb, nsb = skb * cb + ckb * sb;
    cka = nca, ska = nsa, ckb = ncb, skb = nsb;
  }
}
}  // namespace

void validateTabulated(const double* lambda, const double* value, int count) {
  if (count < 1 || !lambda || !value) throw FourierError("empty spectrum (no samples)");
  for (int i = 0; i < count; ++i) {
    if (!std::isfinite(lambda[i])) throw FourierError("wavelength is not a finite number", i);
    if (!std::isfinite(value[i])) throw FourierError("value is not a finite number", i);
    if (i > 0 && !(lambda[i] > lambda[i - 1]))
      throw FourierError(lambda[i] == lambda[i - 1]
                             ? "duplicate wavelength " + std::to_string(lambda[i]) + " nm"
                             : "wavelengths not ascending (" + std::to_string(lambda[i]) +
                                   " nm after " + std::to_string(lambda[i - 1]) + " nm)",
                         i);
  }
}

double evalTabulated(const double* lambda, const double* value, int count, double at) {
  if (at <= lambda[0]) return value[0];
  if (at >= lambda[count - 1]) return value[count - 1];
  const double* it = std::upper_bound(lambda, lambda + count, at);
  const int j = int(it - lambda);  // lambda[j-1] <= at < lambda[j]
  const double t = (at - lambda[j - 1]) / (lambda[j] - lambda[j - 1]);
  return value[j - 1] + t * (value[j] - value[j - 1]);
}

CoeffsD projectTabulated(const double* lambda, const double* value, int count, int n) {
  checkN(n);
  validateTabulated(lambda, value, count);
  double acc[kMaxCoeffs] = {};
  // Nodes: 360, every tabulated λ strictly inside (360, 830), 830. f is linear between nodes.
  double prevL = kLambdaMin, prevF = evalTabulated(lambda, value, count, kLambdaMin);
  int i = int(std::upper_bound(lambda, lambda + count, kLambdaMin) - lambda);
  for (;; ++i) {
    double l, f;
    if (i < count && lambda[i] < kLambdaMax) {
      l = lambda[i];
      f = value[i];
    } else {
      l = kLambdaMax;
      f = evalTabulated(lambda, value, count, kLambdaMax);
    }
    accumulateSegment(phaseOf(prevL), phaseOf(l), prevF, f, n, acc);
    prevL = l, prevF = f;
    if (l >= kLambdaMax) break;
  }
  CoeffsD r(n);
  for (int k = 0; k < n; ++k) r.c[k] = acc[k] / kPi;
  return r;
}

CoeffsD projectTabulated(const float* lambda, const float* value, int count, int n) {
  if (count < 1 || !lambda || !value) throw FourierError("empty spectrum (no samples)");
  std::vector<double> l(lambda, lambda + count), v(value, value + count);
  return projectTabulated(l.data(), v.data(), count, n);
}

const double* gridCosTable() {
  static const std::unique_ptr<double[]> table = [] {
    std::unique_ptr<double[]> t(new double[kGridCount * kMaxCoeffs]);
    for (int i = 0; i < kGridCount; ++i) {
      const double phi = phaseOf(kLambdaMin + i);
      for (int k = 0; k < kMaxCoeffs; ++k) t[i * kMaxCoeffs + k] = std::cos(k * phi);
    }
    return t;
  }();
  return table.get();
}

// c_k = 1/470 Σ w_i v_i cos kφ_i: docs/math.md (1.7).
CoeffsD projectGrid(const double* v, int n) {
  checkN(n);
  const double* cosT = gridCosTable();
  double wv[kGridCount];
  for (int i = 0; i < kGridCount; ++i) {
    if (!std::isfinite(v[i]))
      throw FourierError("value at " + std::to_string(360 + i) + " nm is not a finite number", i);
    wv[i] = gridWeight(i) * v[i];
  }
  // acc[k] = Σ_i wv_i cos(kφ_i): the dispatched kernel (simd.h) runs over whole registers of k.
  alignas(64) double acc[kMaxCoeffs + 8];
  kernels().projectRows(wv, kGridCount, cosT, n, acc);
  CoeffsD r(n);
  for (int k = 0; k < n; ++k) r.c[k] = acc[k] / (kGridCount - 1);
  return r;
}

CoeffsD projectGrid(const float* v, int n) {
  double d[kGridCount];
  for (int i = 0; i < kGridCount; ++i) d[i] = v[i];
  return projectGrid(d, n);
}

}  // namespace hf::fourier
