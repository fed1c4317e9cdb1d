// Wavelength sampling of the stock spectral integrators (hydra_core/sampling/sampled_spectrum.h):
// pdfs integrate to 1, the inverse CDF of pbrt-v4's visible distribution is consistent with its pdf,
// the hero rotation makes every wavelength marginally uniform, and the XYZ estimator is unbiased.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hydra_core/spectra/color.h"
#include "hydra_core/sampling/sampled_spectrum.h"

using namespace hf;

TEST(WavelengthSampling, VisiblePdfIntegratesToOneAndMatchesItsInverseCdf) {
  double integral = 0;
  const int N = 47000;
  for (int i = 0; i < N; ++i) integral += visibleWavelengthPdf(kLambdaMin + (i + 0.5) * kLambdaRange / N) * kLambdaRange / N;
  EXPECT_NEAR(integral, 1.0, 1e-6);
  // CDF(sample(u)) == u
  for (int i = 1; i < 100; ++i) {
    float u = i / 100.0f;
    float l = sampleVisibleWavelength(u);
    double cdf = 0;
    const int M = 20000;
    for (int k = 0; k < M; ++k) {
      double x = kLambdaMin + (k + 0.5) * (l - kLambdaMin) / M;
      cdf += visibleWavelengthPdf(float(x)) * (l - kLambdaMin) / M;
    }
    EXPECT_NEAR(cdf, u, 2e-5) << "u = " << u;
  }
  EXPECT_NEAR(sampleVisibleWavelength(0.0f), kLambdaMin, 0.05f);
  EXPECT_NEAR(sampleVisibleWavelength(1.0f), kLambdaMax, 0.05f);
}

template <int C>
void checkMarginals(WavelengthSampling mode) {
  SampledRep<C> rep;
  rep.sampling = mode;
  const int bins = 47, n = 200000;
  std::vector<std::vector<double>> hist(C, std::vector<double>(bins, 0));
  for (int s = 0; s < n; ++s) {
    Sampler smp(11, 0, uint64_t(s));
    typename SampledRep<C>::Path p;
    rep.startPath(smp, p);
    for (int j = 0; j < C; ++j) {
      ASSERT_GE(p.lambda[j], kLambdaMin);
      ASSERT_LE(p.lambda[j], kLambdaMax);
      // importance weight 1/p(λ) makes every histogram flat: Σ (1/p) / n per bin = bin width
      int b = std::min(bins - 1, int((p.lambda[j] - kLambdaMin) / kLambdaRange * bins));
      hist[j][b] += p.invPdf[j] / n;
    }
  }
  for (int j = 0; j < C; ++j)
    for (int b = 0; b < bins; ++b) {
      // visible sampling puts few (heavily weighted) samples at the ends: test the bins whose
      // expected sample count keeps the weighted histogram's relative noise below ~1.5 %
      float centre = kLambdaMin + (b + 0.5f) * kLambdaRange / bins;
      double expectedCount = double(n) * (mode == WavelengthSampling::Uniform ? 1.0 / bins
                                                                           : visibleWavelengthPdf(centre) * kLambdaRange / bins);
      if (expectedCount < 2000) continue;
      EXPECT_NEAR(hist[j][b] / (kLambdaRange / bins), 1.0, 5.0 / std::sqrt(expectedCount))
          << "wavelength " << j << " bin " << b;
    }
}

TEST(WavelengthSampling, HeroRotationMarginalsAreUniform) {
  checkMarginals<4>(WavelengthSampling::Uniform);
  checkMarginals<32>(WavelengthSampling::Uniform);
}
TEST(WavelengthSampling, VisibleSamplingWeightsAreConsistent) { checkMarginals<4>(WavelengthSampling::Visible); }

// The per-sample XYZ estimate of a constant spectrum 1 averages to the CMF integrals / ∫ȳ.
TEST(WavelengthSampling, XYZEstimatorIsUnbiased) {
  Vec3 expect = spectrumToXYZ([](float) { return 1.0f; });
  for (auto mode : {WavelengthSampling::Uniform, WavelengthSampling::Visible}) {
    SampledRep<4> rep;
    rep.sampling = mode;
    double X = 0, Y = 0, Z = 0;
    const int n = 400000;
    for (int s = 0; s < n; ++s) {
      Sampler smp(5, 1, uint64_t(s));
      SampledRep<4>::Path p;
      rep.startPath(smp, p);
      SampledRep<4>::Spec L;
      rep.setOne(L, p);
      Vec3 xyz = rep.toXYZ(L, p);
      X += xyz.x / n, Y += xyz.y / n, Z += xyz.z / n;
    }
    EXPECT_NEAR(X / expect.x, 1.0, 0.01);
    EXPECT_NEAR(Y / expect.y, 1.0, 0.01);
    EXPECT_NEAR(Z / expect.z, 1.0, 0.01);
  }
}
