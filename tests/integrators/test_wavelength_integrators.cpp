// Scene-level correctness of the stock integrators (rgb, spectral, spec32): furnace, an analytic
// scene, and Spec4 vs Spec32 agreement within the noise both measure.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstring>

#include "tests/integrators/render_util.h"

using namespace hf;
using namespace hf::test;

namespace {

// Furnace: a reflectance-1 diffuse sphere inside a constant sky. The sphere (image centre) must
// have the sky's colour (image corners see the sky directly).
void furnace(const std::string& integ, const std::map<std::string, std::string>& params = {}, int spp = 64) {
  RenderResult r = renderScene("scenes/fourier/furnace.xml", integ, params, 48, 48, spp);
  ASSERT_TRUE(allFinite(r.image));
  Vec3 sky = meanRGB(r.image, 0, 0, 4, 4);
  Vec3 sphere = meanRGB(r.image, 18, 18, 30, 30);
  for (int c = 0; c < 3; ++c) {
    EXPECT_GT(sky[c], 0.5f) << integ;
    EXPECT_NEAR(sphere[c] / sky[c], 1.0f, 0.02f) << integ << " channel " << c << " (" << r.description << ")";
  }
}

}  // namespace

TEST(Furnace, RGB) { furnace("rgb"); }
TEST(Furnace, Spectral) { furnace("spectral"); }
TEST(Furnace, Spec32) { furnace("spec32"); }
TEST(Furnace, SpectralVisibleWavelengths) { furnace("spectral", {{"wavelengths", "visible"}}); }
TEST(Furnace, SpectralNaiveAndShadow) {
  // Light sampling alone of a uniform sky is noisier (per-sample std ≈ 1.3 for ρ = 1): more spp.
  furnace("spectral", {{"mode", "naivept"}}, 256);
  furnace("spectral", {{"mode", "shadowpt"}}, 256);
}

// A point light of intensity I at the centre of a diffuse sphere (radius r, reflectance ρ, flat
// spectra): radiance everywhere on the wall L = (ρ/π)(I/r²)/(1−ρ) (all bounces).
TEST(Analytic, PointLightInDiffuseSphere) {
  const double expected = (0.5 / M_PI) * (4.0 / 4.0) / (1 - 0.5);
  for (const char* integ : {"spectral", "spec32", "rgb"}) {
    RenderResult r = renderScene("scenes/fourier/point_in_sphere.xml", integ, {}, 32, 32, 64);
    ASSERT_TRUE(allFinite(r.image));
    double Y = luminance(meanRGB(r.image));
    EXPECT_NEAR(Y / expected, 1.0, 0.02) << integ << ": Y = " << Y << ", expected " << expected;
  }
}

// Spec4 and Spec32 estimate the same image: their means over 8x8 blocks of the Cornell box agree
// within the noise both measure (estimated from independent seeds).
TEST(Convergence, Spec4AndSpec32AgreeWithinNoise) {
  const int W = 32, H = 32, spp = 32, seeds = 4;
  auto blockMeans = [&](const std::string& integ, uint64_t seed) {
    Image img = renderScene("scenes/cornell/cornell.xml", integ, {}, W, H, spp, seed).image;
    std::vector<double> m;
    for (int by = 0; by < H; by += 8)
      for (int bx = 0; bx < W; bx += 8) {
        Vec3 c = meanRGB(img, bx, by, bx + 8, by + 8);
        for (int k = 0; k < 3; ++k) m.push_back(c[k]);
      }
    return m;
  };
  std::vector<std::vector<double>> a, b;
  for (int s = 0; s < seeds; ++s) {
    a.push_back(blockMeans("spectral", 100 + s));
    b.push_back(blockMeans("spec32", 200 + s));
  }
  size_t nb = a[0].size();
  int outliers = 0;
  for (size_t i = 0; i < nb; ++i) {
    double ma = 0, mb = 0, va = 0, vb = 0;
    for (int s = 0; s < seeds; ++s) ma += a[s][i] / seeds, mb += b[s][i] / seeds;
    for (int s = 0; s < seeds; ++s)
      va += (a[s][i] - ma) * (a[s][i] - ma) / (seeds - 1), vb += (b[s][i] - mb) * (b[s][i] - mb) / (seeds - 1);
    double sigma = std::sqrt(va / seeds + vb / seeds) + 1e-4 * std::max(ma, mb);
    if (std::abs(ma - mb) > 4 * sigma) ++outliers;
  }
  // 48 block-channels: at 4 sigma (with a noisy sigma from 4 seeds) allow a couple of outliers;
  // a systematic difference (wrong pdf, wrong CMF weighting) moves most of them.
  EXPECT_LE(outliers, 3) << "of " << nb;
}

TEST(Determinism, ImageDoesNotDependOnThreadCount) {
  // Counter-based sampling: the same seed gives a bit-identical image on 1 thread and on all.
  Image a, b;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    a = renderScene("scenes/cornell/cornell.xml", "spectral", {}, 24, 24, 4, 7).image;
  }
  b = renderScene("scenes/cornell/cornell.xml", "spectral", {}, 24, 24, 4, 7).image;
  ASSERT_EQ(a.data.size(), b.data.size());
  EXPECT_EQ(0, std::memcmp(a.data.data(), b.data.data(), a.data.size() * sizeof(float)));
}
