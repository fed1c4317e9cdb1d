// SeriesMaxProbe::max (the Russian-roulette value of the fourier integrator) is the vectorised
// form of maxScalar: the same bits for every size, random coefficients, spikes, NaN and infinities.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include "hydra_fourier/fourier.h"
#include "fourier_test_util.h"

using namespace hf::fourier;

namespace {
uint32_t bits(float x) { return hft::floatBits(x); }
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

// Every dispatch level the CPU runs (AVX2 and AVX-512 use KernelTable::seriesMax32; SSE2 the code in
// line): the same bits as maxScalar for every size, random coefficients of many magnitudes,
// subnormal and huge values and non-finite entries.
TEST(SeriesMaxProbe, EveryLevelEqualsScalarBitForBit) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int levelsRun = 0, wideRun = 0;
  for (int l = 0; l < kSimdLevelCount; ++l) {
    const KernelTable* t = kernelsFor(SimdLevel(l));
    if (!t) continue;
    ++levelsRun;
    if (t->seriesMax32) ++wideRun;
    for (int n = 1; n <= kMaxCoeffs; ++n) {
      SeriesMaxProbe probe(n);
      for (int trial = 0; trial < 60; ++trial) {
        Coeffs c(n);
        const float scale = std::ldexp(1.0f, int(rng() % 250) - 140);  // subnormal to huge
        for (int k = 0; k < n; ++k) c.c[k] = u(rng) * scale;
        if (trial % 5 == 1) c.c[0] = std::abs(c.c[0]) + 0.5f * scale;
        if (trial % 7 == 3) c.c[rng() % n] = trial % 2 ? nan : (trial % 3 ? inf : -inf);
        if (trial % 11 == 5) c.c[rng() % n] = 0.0f;
        const float v = t->seriesMax32 ? t->seriesMax32(probe.table(), c.c, n) : probe.maxSse2(c);
        const float s = probe.maxScalar(c);
        if (std::isnan(s)) {
          ASSERT_TRUE(std::isnan(v)) << t->name << " n " << n << " trial " << trial;
        } else {
          ASSERT_EQ(bits(v), bits(s)) << t->name << " n " << n << " trial " << trial << ": " << v << " vs " << s;
        }
      }
    }
  }
  EXPECT_GE(levelsRun, 1);
  // On a CPU with AVX2 the wide kernel is what the renderer runs (so it is what was tested here).
  if (cpuSupports(SimdLevel::Avx2)) EXPECT_GE(wideRun, 1);
}

// Coeffs::allFinite (checked on every sample before the coefficient framebuffer) in its vector
// form: false exactly when one of c[0..n) is NaN or ±Inf, for every size and position; huge,
// subnormal, zero and negative values are finite; the padding beyond n is not looked at.
TEST(CoeffsAllFinite, EqualsTheScalarTestAtEveryPosition) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const float finite[] = {0.0f, -0.0f, 1.0f, -3.5f, std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(),
                          std::numeric_limits<float>::denorm_min(), -std::numeric_limits<float>::min()};
  for (int n = 1; n <= kMaxCoeffs; ++n) {
    Coeffs c(n);
    for (int k = paddedSize(n) - 1; k >= n; --k) c.c[k] = nan;  // garbage padding: not part of the vector
    for (int k = 0; k < n; ++k) c.c[k] = finite[k % 8];
    ASSERT_TRUE(c.allFinite()) << n;
    for (int where = 0; where < n; ++where)
      for (float bad : {nan, inf, -inf}) {
        const float keep = c.c[where];
        c.c[where] = bad;
        ASSERT_FALSE(c.allFinite()) << "n " << n << " at " << where;
        c.c[where] = keep;
      }
  }
}
