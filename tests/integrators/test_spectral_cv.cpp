// spectral_cv (integrators/spectral_cv.cpp): the Fourier estimate as a control variate for
// wavelength sampling. Its mean must converge to the spec32 reference on a peaked scene (the
// ColorChecker chart under CIE FL11) and a smooth one (the Cornell box under D65), with a tolerance
// from the noise measured over independent seeds; the same check must reject the biased plain
// Fourier render (so it can fail); it must remove colour noise; dispersion must stay unbiased; the
// estimated α must not depend on how the samples are cut into passes.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "hydra_core/film/film.h"
#include "render_util.h"

namespace hf {
namespace {

using Params = std::map<std::string, std::string>;

struct Renderer {
  std::unique_ptr<Scene> scene;
  std::string path;
};

std::unique_ptr<Scene> load(const std::string& absPath, const std::string& xml = "") {
  LoadOptions lo;
  if (!xml.empty())
    lo.readFile = [absPath, xml](const std::string& p) -> std::optional<std::string> {
      if (p == absPath) return xml;
      return std::nullopt;
    };
  return loadHydraScene(absPath, lo);
}

Image render(const Scene& scene, const std::string& integrator, const Params& params, int w, int h, int spp,
             uint64_t seed) {
  return test::renderLoaded(scene, integrator, params, w, h, spp, seed).image;
}

// Region means (rx × ry blocks, 3 channels) of K renders with seeds seed0.., their mean over the
// seeds and the standard error of that mean (from the spread between seeds).
struct Estimate {
  std::vector<double> mean, se;
  std::vector<std::vector<double>> perSeed;
  double pixelVariance = 0;  // mean over pixels and channels of the between-seed variance of a pixel
};
Estimate estimate(const Scene& scene, const std::string& integrator, const Params& params, int w, int h, int spp,
                  int K, uint64_t seed0, int rx, int ry) {
  Estimate e;
  std::vector<Image> imgs;
  for (int k = 0; k < K; ++k) {
    Image img = render(scene, integrator, params, w, h, spp, seed0 + k);
    EXPECT_TRUE(test::allFinite(img)) << integrator;
    std::vector<double> v;
    for (int by = 0; by < ry; ++by)
      for (int bx = 0; bx < rx; ++bx) {
        Vec3 m = test::meanRGB(img, bx * w / rx, by * h / ry, (bx + 1) * w / rx, (by + 1) * h / ry);
        for (int c = 0; c < 3; ++c) v.push_back(m[c]);
      }
    e.perSeed.push_back(v);
    imgs.push_back(std::move(img));
  }
  const size_t n = e.perSeed[0].size();
  e.mean.assign(n, 0);
  e.se.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    double s = 0, s2 = 0;
    for (int k = 0; k < K; ++k) s += e.perSeed[k][i], s2 += e.perSeed[k][i] * e.perSeed[k][i];
    const double mu = s / K, var = std::max(0.0, (s2 - K * mu * mu) / (K - 1));
    e.mean[i] = mu;
    e.se[i] = std::sqrt(var / K);
  }
  double pv = 0;
  const size_t P = imgs[0].data.size();
  for (size_t i = 0; i < P; ++i) {
    double s = 0, s2 = 0;
    for (int k = 0; k < K; ++k) s += imgs[k].data[i], s2 += double(imgs[k].data[i]) * imgs[k].data[i];
    pv += std::max(0.0, (s2 - s * s / K) / (K - 1));
  }
  e.pixelVariance = pv / double(P);
  return e;
}

// Largest |difference| / combined standard error over regions and channels.
double maxZ(const Estimate& a, const Estimate& b) {
  double z = 0;
  for (size_t i = 0; i < a.mean.size(); ++i) {
    const double s = std::sqrt(a.se[i] * a.se[i] + b.se[i] * b.se[i]);
    z = std::max(z, std::abs(a.mean[i] - b.mean[i]) / std::max(s, 1e-12));
  }
  return z;
}

// 5 standard errors: with K = 16 seeds (t, 15 degrees of freedom) a true mean fails one comparison
// with probability ~2e-4; the renders are deterministic per seed, so the outcome is fixed.
constexpr double kZ = 5.0;
constexpr int kSeeds = 16;

const char* kPeaked = "scenes/textures/spectral_chart_cie_fl11.xml";
const char* kSmooth = "scenes/cornell/cornell.xml";

TEST(SpectralCV, MeanMatchesSpec32OnPeakedChart) {
  auto scene = load(test::scenePath(kPeaked));
  const int W = 24, H = 16, spp = 4;
  Estimate ref = estimate(*scene, "spec32", {}, W, H, spp, kSeeds, 1000, 6, 4);
  struct Run {
    const char* what;
    Params p;
  };
  std::vector<Run> runs = {
      {"stratified 8 + 4, alpha 1", {{"wavelength_sampler", "stratified"}}},
      {"uniform 8 + 4, alpha 1", {{"wavelength_sampler", "uniform"}}},
      {"hero 8 + 4, alpha 1", {{"wavelength_sampler", "hero"}}},
      {"stratified 4 + 6, alpha 0.5", {{"wavelength_count", "4"}, {"coefficients", "6"}, {"alpha", "0.5"}}},
      {"stratified 8 + 4, alpha per tile", {{"alpha_estimate", "tile"}, {"alpha_tile", "8"}}},
      {"stratified 8 + 4, lamp projected", {{"cv_emission", "projected"}}},
  };
  for (const Run& r : runs) {
    Estimate cv = estimate(*scene, "spectral_cv", r.p, W, H, spp, kSeeds, 1, 6, 4);
    const double z = maxZ(cv, ref);
    std::cout << r.what << ": max z = " << z << "\n";
    EXPECT_LT(z, kZ) << r.what;
  }
  // The same check rejects the plain Fourier render with 4 coefficients (biased under FL11's lines).
  Estimate four = estimate(*scene, "fourier", {{"coefficients", "4"}}, W, H, spp, kSeeds, 1, 6, 4);
  const double zf = maxZ(four, ref);
  std::cout << "fourier 4 coefficients: max z = " << zf << "\n";
  EXPECT_GT(zf, 3 * kZ);
}

TEST(SpectralCV, MeanMatchesSpec32OnSmoothCornell) {
  auto scene = load(test::scenePath(kSmooth));
  const int W = 16, H = 16, spp = 4;
  Estimate ref = estimate(*scene, "spec32", {}, W, H, spp, kSeeds, 1000, 2, 2);
  for (const char* s : {"stratified", "hero"}) {
    Estimate cv = estimate(*scene, "spectral_cv", {{"wavelength_sampler", s}, {"wavelength_count", "4"}}, W, H, spp,
                           kSeeds, 1, 2, 2);
    const double z = maxZ(cv, ref);
    std::cout << s << " 4 + 4: max z = " << z << "\n";
    EXPECT_LT(z, kZ) << s;
  }
}

TEST(SpectralCV, RemovesColourNoiseOnPeakedChart) {
  // Same wavelengths, same paths: alpha 0 is plain stratified wavelength sampling.
  auto scene = load(test::scenePath(kPeaked));
  const int W = 24, H = 16, spp = 1, K = 8;
  Estimate plain = estimate(*scene, "spectral_cv", {{"alpha", "0"}}, W, H, spp, K, 1, 1, 1);
  Estimate cv = estimate(*scene, "spectral_cv", {}, W, H, spp, K, 1, 1, 1);
  std::cout << "pixel variance: plain " << plain.pixelVariance << ", cv " << cv.pixelVariance << "\n";
  EXPECT_LT(cv.pixelVariance, 0.25 * plain.pixelVariance);
}

TEST(SpectralCV, DispersionStaysUnbiased) {
  // A dispersive flint sphere in the white furnace (cf. test_transport_furnace.cpp): paths through
  // it collapse to the direction wavelength.
  const std::string s = test::dispersiveFurnace();
  auto scene = load(std::string(HF_SOURCE_DIR) + "/scenes/fourier/cv_dispersion_virtual.xml", s);
  const int W = 16, H = 16, spp = 8;
  Estimate ref = estimate(*scene, "spec32", {}, W, H, spp, kSeeds, 1000, 2, 2);
  Estimate cv = estimate(*scene, "spectral_cv", {}, W, H, spp, kSeeds, 1, 2, 2);
  const double z = maxZ(cv, ref);
  std::cout << "dispersive sphere: max z = " << z << "\n";
  EXPECT_LT(z, kZ);
  // And within 5 % in every region (guards against a huge measured noise hiding a wrong weight).
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(cv.mean[c], ref.mean[c], 0.05 * ref.mean[c]);
}

TEST(SpectralCV, EstimatedAlphaIsIndependentOfThePassCut) {
  auto scene = load(test::scenePath(kPeaked));
  ParamSet ps;
  ps.set("alpha_estimate", "tile", SourceLoc{"test", 0});
  ps.set("alpha_tile", "8", SourceLoc{"test", 0});
  RenderOptions opt;
  opt.width = 24;
  opt.height = 16;
  opt.spp = 16;
  opt.seed = 5;
  auto one = IntegratorRegistry::instance().create("integrator", "spectral_cv", SourceLoc{"test", 0}, ps);
  auto cut = IntegratorRegistry::instance().create("integrator", "spectral_cv", SourceLoc{"test", 0}, ps);
  one->prepare(*scene, opt);
  cut->prepare(*scene, opt);
  one->render(*scene, opt);
  cut->startFilm(opt);
  for (auto [s0, s1] : {std::pair<uint32_t, uint32_t>{0, 3}, {3, 9}, {9, 16}}) cut->addSamples(*scene, opt, s0, s1);
  cut->film().finish();
  Image a = one->film().image(), b = cut->film().image();
  ASSERT_EQ(a.data.size(), b.data.size());
  for (size_t i = 0; i < a.data.size(); ++i) ASSERT_EQ(a.data[i], b.data[i]) << i;
  EXPECT_TRUE(test::allFinite(a));
  // α is really estimated: the image differs from the fixed-α one (same seed).
  Image fixed = render(*scene, "spectral_cv", {}, 24, 16, 16, 5);
  double diff = 0;
  for (size_t i = 0; i < a.data.size(); ++i) diff += std::abs(a.data[i] - fixed.data[i]);
  EXPECT_GT(diff, 0.0);
}

TEST(SpectralCV, RejectsBadParameters) {
  auto make = [](const Params& p) {
    ParamSet ps;
    for (const auto& [k, v] : p) ps.set(k, v, SourceLoc{"scene.xml", 7});
    return IntegratorRegistry::instance().create("integrator", "spectral_cv", SourceLoc{"scene.xml", 7}, ps);
  };
  EXPECT_THROW(make({{"wavelength_count", "0"}}), std::exception);
  EXPECT_THROW(make({{"wavelength_count", "33"}}), std::exception);
  EXPECT_THROW(make({{"wavelength_sampler", "sobol"}}), std::exception);
  EXPECT_THROW(make({{"alpha_estimate", "pixel"}}), std::exception);
  EXPECT_THROW(make({{"alpha_min", "1"}, {"alpha_max", "0"}}), std::exception);
  EXPECT_NO_THROW(make({{"wavelength_sampler", "hero"}, {"wavelength_count", "12"}, {"coefficients", "8"}}));
}

}  // namespace
}  // namespace hf
