// Statistical helpers for the material tests: a deterministic RNG, a chi-square goodness-of-fit test
// of Material::sample() against Material::pdf() (pbrt-v3 / Mitsuba style: directions binned in
// (cos theta, phi) over the whole sphere, expected counts from the pdf integrated per bin with
// composite Simpson quadrature, low-expectation bins pooled, p-value from the chi-square
// distribution), and a white-furnace estimator.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

#include "hydra_core/shading/material.h"

namespace hf::test {

// PCG32 (O'Neill), fixed seeds: the tests are reproducible everywhere.
class Rng {
 public:
  explicit Rng(uint64_t seed = 0x853c49e6748fea9bULL) { state_ = 0; next(); state_ += seed; next(); }
  uint32_t next() {
    uint64_t old = state_;
    state_ = old * 6364136223846793005ULL + 1442695040888963407ULL;
    uint32_t x = uint32_t(((old >> 18u) ^ old) >> 27u);
    uint32_t r = uint32_t(old >> 59u);
    return (x >> r) | (x << ((32 - r) & 31));
  }
  float uniform() { return float(next() >> 8) * (1.0f / 16777216.0f); }  // [0, 1)
  Vec2 uniform2() { float a = uniform(); return {a, uniform()}; }

 private:
  uint64_t state_;
};

// Regularised upper incomplete gamma Q(a, x) (series for x < a + 1, Lentz continued fraction else).
inline double gammaQ(double a, double x) {
  if (x <= 0) return 1.0;
  double lg = std::lgamma(a);
  if (x < a + 1) {
    double sum = 1.0 / a, term = sum;
    for (int n = 1; n < 10000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < std::abs(sum) * 1e-15) break;
    }
    return 1.0 - sum * std::exp(-x + a * std::log(x) - lg);
  }
  const double tiny = 1e-300;
  double b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
  for (int i = 1; i < 10000; ++i) {
    double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1 / d;
    double del = d * c;
    h *= del;
    if (std::abs(del - 1) < 1e-15) break;
  }
  return std::exp(-x + a * std::log(x) - lg) * h;
}

inline ShadingContext makeContext(Vec3 n = Vec3(0.3f, -0.2f, 0.9f)) {
  ShadingContext sc;
  n = normalize(n);
  sc.ng = n;
  sc.ns = n;
  sc.frame = Frame::fromNormal(n);
  sc.p = Vec3(0.0f);
  sc.uv = Vec2(0.25f, 0.75f);
  return sc;
}
// A world direction from spherical coordinates around sc's frame.
inline Vec3 dirFrom(const ShadingContext& sc, float cosTheta, float phi) {
  float st = safeSqrt(1 - cosTheta * cosTheta);
  return normalize(sc.frame.toWorld(Vec3(st * std::cos(phi), st * std::sin(phi), cosTheta)));
}

struct Chi2Result {
  double stat = 0, pValue = 0;
  int dof = 0;
  long accepted = 0;        // non-delta samples that were binned
  long deltaSamples = 0;    // samples of delta lobes (not binned)
  long pdfMismatch = 0;     // samples whose s.pdf differs from pdf(wo, wi) by > 1e-3 relative
  long badSamples = 0;      // NaN / non-unit directions, negative or non-finite pdf
  double pdfIntegral = 0;   // ∫ pdf over the sphere
  bool outsideSupport = false;  // a sample fell into a bin whose integrated pdf is 0
  std::string message;
};

inline Chi2Result chi2Test(const Material& m, const ShadingContext& sc, const Vec3& wo, long samples,
                           uint64_t seed, int thetaRes = 20, int phiRes = 40, int simpson = 16) {
  Chi2Result r;
  const int bins = thetaRes * phiRes;
  std::vector<double> obs(bins, 0.0), expct(bins, 0.0);
  auto binOf = [&](const Vec3& w) {
    float c = clampv(dot(w, sc.frame.n), -1.0f, 1.0f);
    float phi = std::atan2(dot(w, sc.frame.t), dot(w, sc.frame.s));
    if (phi < 0) phi += 2 * kPi;
    int i = std::min(thetaRes - 1, int((c + 1) * 0.5f * thetaRes));
    int j = std::min(phiRes - 1, int(phi / (2 * kPi) * phiRes));
    return i * phiRes + j;
  };
  Rng rng(seed);
  for (long k = 0; k < samples; ++k) {
    BSDFSample s;
    float uc = rng.uniform();
    Vec2 u = rng.uniform2();
    if (!m.sample(sc, wo, uc, u, 550.0f, s)) continue;
    if (s.flags & kSpecular) { ++r.deltaSamples; continue; }
    if (!std::isfinite(s.pdf) || !(s.pdf > 0) || !std::isfinite(s.wi.x) ||
        std::abs(length(s.wi) - 1.0f) > 1e-3f) { ++r.badSamples; continue; }
    float p = m.pdf(sc, wo, s.wi);
    if (std::abs(p - s.pdf) > 1e-3f * std::max(p, s.pdf)) ++r.pdfMismatch;
    obs[binOf(s.wi)] += 1;
    ++r.accepted;
  }
  // Expected counts: composite Simpson over each (cos theta, phi) cell; dω = dcosθ dφ.
  const int K = simpson;  // even number of sub-intervals per dimension
  for (int i = 0; i < thetaRes; ++i) {
    double c0 = -1.0 + 2.0 * i / thetaRes, hc = 2.0 / thetaRes / K;
    for (int j = 0; j < phiRes; ++j) {
      double p0 = 2.0 * kPi * j / phiRes, hp = 2.0 * kPi / phiRes / K;
      double acc = 0;
      for (int a = 0; a <= K; ++a) {
        double wa = (a == 0 || a == K) ? 1 : (a % 2 ? 4 : 2);
        for (int b = 0; b <= K; ++b) {
          double wb = (b == 0 || b == K) ? 1 : (b % 2 ? 4 : 2);
          // Nodes on a cos-theta cell edge are nudged inside: the pdf may jump at the horizon
          // (cos theta = 0 is a cell edge), and the edge value must be the one-sided limit.
          double c = std::clamp(c0 + a * hc, c0 + 1e-5 * hc * K, c0 + (1 - 1e-5) * hc * K);
          Vec3 wi = dirFrom(sc, float(c), float(p0 + b * hp));
          acc += wa * wb * double(m.pdf(sc, wo, wi));
        }
      }
      double integral = acc * hc * hp / 9.0;
      r.pdfIntegral += integral;
      expct[i * phiRes + j] = integral * double(samples);
    }
  }
  // Pool bins with expected count < 5 (Mitsuba's rule); a sample in a zero-pdf bin is a failure.
  std::vector<int> order(bins);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return expct[a] < expct[b]; });
  double pooledE = 0, pooledO = 0;
  int kept = 0;
  for (int idx : order) {
    if (expct[idx] == 0) {
      if (obs[idx] > 0) r.outsideSupport = true;
      continue;
    }
    if (expct[idx] < 5) {
      pooledE += expct[idx];
      pooledO += obs[idx];
      continue;
    }
    double d = obs[idx] - expct[idx];
    r.stat += d * d / expct[idx];
    ++kept;
  }
  if (pooledE > 0) {
    double d = pooledO - pooledE;
    r.stat += d * d / pooledE;
    ++kept;
  }
  r.dof = std::max(1, kept - 1);
  r.pValue = gammaQ(0.5 * r.dof, 0.5 * r.stat);
  r.message = "chi2 = " + std::to_string(r.stat) + ", dof = " + std::to_string(r.dof) +
              ", p = " + std::to_string(r.pValue) + ", accepted = " + std::to_string(r.accepted) +
              ", pdf integral = " + std::to_string(r.pdfIntegral);
  return r;
}

struct FurnaceResult {
  std::vector<double> mean, stderr_;
  long failed = 0;
  bool nonFinite = false;
};
// E[eval(wo, wi) / pdf] with wi from sample() (failed samples contribute 0), per channel.
inline FurnaceResult furnace(const Material& m, const ShadingContext& sc, const Vec3& wo, long samples,
                             uint64_t seed, const SpectralQuery& q) {
  int n = q.domain == SpectralQuery::RGB ? 3 : q.n;
  FurnaceResult r;
  std::vector<double> s1(n, 0.0), s2(n, 0.0);
  std::vector<float> out(n);
  Rng rng(seed);
  for (long k = 0; k < samples; ++k) {
    BSDFSample s;
    float uc = rng.uniform();
    Vec2 u = rng.uniform2();
    if (!m.sample(sc, wo, uc, u, 550.0f, s)) { ++r.failed; continue; }
    m.eval(sc, wo, s.wi, &s, q, out.data());
    for (int c = 0; c < n; ++c) {
      double w = double(out[c]) / double(s.pdf);
      if (!std::isfinite(w)) { r.nonFinite = true; w = 0; }
      s1[c] += w;
      s2[c] += w * w;
    }
  }
  for (int c = 0; c < n; ++c) {
    double mean = s1[c] / samples;
    r.mean.push_back(mean);
    r.stderr_.push_back(std::sqrt(std::max(0.0, s2[c] / samples - mean * mean) / samples));
  }
  return r;
}

}  // namespace hf::test
