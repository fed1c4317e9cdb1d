// SeriesMaxProbe::max (the Russian-roulette value of the fourier integrator) is the vectorised
// form of maxScalar: the same bits for every size, random coefficients, spikes, NaN and infinities.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include "hydra_fourier/fourier.h"

using namespace hf::fourier;

namespace {
uint32_t bits(float x) {
  uint32_t b;
  std::memcpy(&b, &x, 4);
  return b;
}
}  // namespace

TEST(SeriesMaxProbe, VectorMaxEqualsScalarBitForBit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int n = 1; n <= kMaxCoeffs; ++n) {
    SeriesMaxProbe probe(n);
    for (int trial = 0; trial < 200; ++trial) {
      Coeffs c(n);
      const float scale = std::ldexp(1.0f, int(rng() % 40) - 20);
      for (int k = 0; k < n; ++k) c.c[k] = u(rng) * scale;
      if (trial % 4 == 1) c.c[0] = std::abs(c.c[0]) + 0.5f * scale;  // a positive spectrum's mean
      const float v = probe.max(c), s = probe.maxScalar(c);
      ASSERT_EQ(bits(v), bits(s)) << "n " << n << " trial " << trial << ": " << v << " vs " << s;
      ASSERT_GE(v, c.c[0]);
    }
  }
}

TEST(SeriesMaxProbe, NonFiniteInputsAsScalar) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (int n : {1, 2, 5, 21, 32, 64}) {
    SeriesMaxProbe probe(n);
    for (int where = 0; where < std::min(n, 3); ++where)
      for (float bad : {nan, inf, -inf}) {
        Coeffs c(n);
        for (int k = 0; k < n; ++k) c.c[k] = 0.25f / float(k + 1);
        c.c[where] = bad;
        const float v = probe.max(c), s = probe.maxScalar(c);
        if (std::isnan(s)) {
          EXPECT_TRUE(std::isnan(v)) << n << " " << where;
        } else {
          EXPECT_EQ(bits(v), bits(s)) << n << " " << where << " " << bad;
        }
      }
  }
}

TEST(SeriesMaxProbe, IsTheMaximumOfTheSeriesAtTheStrata) {
  // A spectrum peaked at 600 nm: the probe is the largest of the 32 stratum values of the series.
  const int n = 24;
  CoeffsD d(n);
  for (int k = 0; k < n; ++k) d.c[k] = std::exp(-0.02 * k * k) * std::cos(k * phaseOf(600.0));
  Coeffs c = d.cast<float>();
  SeriesMaxProbe probe(n);
  double best = c.c[0];
  for (int i = 0; i < SeriesMaxProbe::kPoints; ++i) {
    const double l = kLambdaMin + kLambdaRange * (i + 0.5) / SeriesMaxProbe::kPoints;
    double f = c.c[0];
    for (int k = 1; k < n; ++k) f += 2.0 * c.c[k] * std::cos(k * phaseOf(l));
    best = std::max(best, f);
  }
  EXPECT_NEAR(probe.max(c), best, 1e-5 * std::abs(best));
  EXPECT_GT(probe.max(c), 2.0f * c.c[0]);  // a peak, well above the mean
}
