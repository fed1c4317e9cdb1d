// Image regression tests: low-spp renders against the stored high-spp references in
// tests/data/references/ (written by scripts/make_references.py with the hydra-fourier CLI;
// docs/contributing.md). Each case renders a scene at the reference's size with a fixed seed and
// compares it with compareImages (hydra_core/film/image_metrics.h, the metrics of `hydra-fourier
// compare`) twice:
//   * full resolution: mean ΔE76 and PSNR, dominated by the low-spp render's own noise;
//   * 4×4 block averages of both images (16×16 for a 64×64 image): the noise shrinks about 4×
//     while a bias (wrong brightness, wrong colour, missing light paths) stays, so these bounds
//     are the sharp ones.
// Bounds were set from measurement over 8 seeds (bench/measure_regression_bounds.cpp prints them): each bound sits
// a modest margin above the worst seed. Negative controls show every bound is tight enough that a
// real regression breaks it: direct lighting only (max_depth=1), a 10 % brighter light (both as an
// image scale and as a real edited scene), the rgb integrator on spectral scenes, and a Fourier
// render with too few coefficients.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "hydra_core/base/error.h"
#include "hydra_core/film/image.h"
#include "hydra_core/film/image_metrics.h"
#include "materials/coefficient_material.h"
#include "tests/integrators/render_util.h"
#include "tests/regression/regression_cases.h"

using namespace hf;
using namespace hf::test;
namespace fs = std::filesystem;

using namespace hf::test::regression;

namespace {

void checkCase(const Case& c) {
  SCOPED_TRACE(c.name);
  Image img = render(c.scene, c.integrator, c.params, c.spp, kSeed);
  ASSERT_TRUE(allFinite(img));
  Metrics m = measure(img, reference(c.scene));
  std::printf("[ measured ] %-22s %s\n", c.name.c_str(), str(m).c_str());
  EXPECT_LE(m.meanDE, c.maxMeanDE);
  EXPECT_GE(m.psnr, c.minPSNR);
  EXPECT_LE(m.coarseMeanDE, c.maxCoarseMeanDE);
  EXPECT_GE(m.coarsePSNR, c.minCoarsePSNR);
}

}  // namespace

// ---- References -----------------------------------------------------------------------------

TEST(RegressionReferences, ExistWithTheExpectedSizeAndAreFinite) {
  for (const RefScene* s : {&kConductor, &kTest035, &kTest228, &kCornell, &kScene1, &kScene2}) {
    SCOPED_TRACE(s->ref);
    ASSERT_TRUE(fs::exists(refPath(*s))) << refPath(*s) << " missing: run python3 scripts/make_references.py";
    EXPECT_LE(fs::file_size(refPath(*s)), 100u * 1024u);
    const Image& ref = reference(*s);
    EXPECT_EQ(ref.width, s->w);
    EXPECT_EQ(ref.height, s->h);
    EXPECT_GE(ref.channels, 3);
    EXPECT_TRUE(allFinite(ref));
    EXPECT_GT(luminance(meanRGB(ref)), 1e-3f) << "reference is black";
  }
}

// ---- Regression cases -----------------------------------------------------------------------

class Regression : public ::testing::TestWithParam<Case> {};
TEST_P(Regression, MatchesReference) { checkCase(GetParam()); }
INSTANTIATE_TEST_SUITE_P(Scenes, Regression, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return info.param.name; });

// Fourier (zeroth colour, coefficient framebuffer, M+1 = 16) against the spec32 references.
// Skipped only while a material of the scene has no coefficient form.
class FourierRegression : public ::testing::TestWithParam<Case> {};
TEST_P(FourierRegression, MatchesSpec32Reference) {
  const Case& c = GetParam();
  std::string why = fourierUnsupported(c.scene);
  if (!why.empty()) GTEST_SKIP() << "fourier regression skipped: " << why;
  try {
    checkCase(c);
  } catch (const Error& e) {
    if (std::string(e.what()).find("has no coefficient (Fourier) form") != std::string::npos)
      GTEST_SKIP() << "fourier regression skipped: " << e.what();
    throw;
  }
}
INSTANTIATE_TEST_SUITE_P(Scenes, FourierRegression, ::testing::ValuesIn(fourierCases()),
                         [](const auto& info) { return info.param.name; });

// The skip guard itself: scene 1's materials all have coefficient forms; a material that is not a
// CoefficientMaterial is reported by name and type (so the fourier tests above would skip).
TEST(FourierRegressionGuard, DetectsAMaterialWithoutCoefficientForm) {
  struct PlainMaterial : Material {
    std::string typeName() const override { return "plain_test_material"; }
    uint32_t flags() const override { return 0; }
    bool sample(const ShadingContext&, const Vec3&, float, Vec2, float, BSDFSample&) const override { return false; }
    float pdf(const ShadingContext&, const Vec3&, const Vec3&) const override { return 0; }
    void eval(const ShadingContext&, const Vec3&, const Vec3&, const BSDFSample*, const SpectralQuery&,
              float*) const override {}
  };
  auto scene = loadHydraScene(scenePath(kScene1.scene), LoadOptions{});
  EXPECT_EQ(missingCoefficientForm(*scene), "");
  scene->materials.push_back(std::make_unique<PlainMaterial>());
  scene->materialNames.push_back("plain");
  std::string why = missingCoefficientForm(*scene);
  EXPECT_NE(why.find("'plain' (type 'plain_test_material')"), std::string::npos) << why;
}

// ---- Negative controls: clearly wrong renders must break the bounds ---------------------------

namespace {
const Case& findCase(const std::string& name) {
  static std::vector<Case> all = [] {
    auto a = cases();
    auto f = fourierCases();
    a.insert(a.end(), f.begin(), f.end());
    return a;
  }();
  for (const Case& c : all)
    if (c.name == name) return c;
  throw std::runtime_error("no case " + name);
}
// Which bounds a negative control must break.
enum Breaks : unsigned { kFullDE = 1, kFullPSNR = 2, kBlockDE = 4, kBlockPSNR = 8, kAll = 15 };
void expectBroken(const Case& c, const Image& wrong, const std::string& what, unsigned mustBreak) {
  Metrics m = measure(wrong, reference(c.scene));
  std::printf("[ negative ] %-22s %-28s %s\n", c.name.c_str(), what.c_str(), str(m).c_str());
  EXPECT_TRUE(breaksABound(m, c)) << c.name << ": " << what << " passes every bound: " << str(m);
  if (mustBreak & kFullDE) {
    EXPECT_GT(m.meanDE, c.maxMeanDE) << c.name << ": " << what;
  }
  if (mustBreak & kFullPSNR) {
    EXPECT_LT(m.psnr, c.minPSNR) << c.name << ": " << what;
  }
  if (mustBreak & kBlockDE) {
    EXPECT_GT(m.coarseMeanDE, c.maxCoarseMeanDE) << c.name << ": " << what;
  }
  if (mustBreak & kBlockPSNR) {
    EXPECT_LT(m.coarsePSNR, c.minCoarsePSNR) << c.name << ": " << what;
  }
}
}  // namespace

// Direct light only (max_depth = 1) with the case's own integrator: every scene; each of the four
// bounds must break on its own.
TEST(RegressionNegative, DirectLightOnlyBreaksTheBounds) {
  for (const Case& c : runnableCases()) {
    Params p = c.params;
    p["max_depth"] = "1";
    expectBroken(c, render(c.scene, c.integrator, p, c.spp, kSeed), "max_depth=1", kAll);
  }
}

// A 10 % brighter light: light transport is linear in the emission, so for a scene whose light
// all comes from its lamps this is the correct render times 1.1 (EditedScene... checks this on a
// real edited scene: identical metrics). Both block bounds must break (the full-resolution ones
// are noise-dominated and break only in some scenes).
TEST(RegressionNegative, TenPercentBrighterBreaksTheBounds) {
  for (const Case& c : runnableCases())
    expectBroken(c, scaled(render(c.scene, c.integrator, c.params, c.spp, kSeed), 1.1f), "x1.1 (lights +10%)", kBlockDE | kBlockPSNR);
}

// The same as a real scene edit: scene 1 with every lamp multiplier 16 -> 17.6, from a temporary
// copy of the XML whose loc paths still point at scenes/fourier/.
TEST(RegressionNegative, EditedSceneWithBrighterLampsBreaksTheBounds) {
  std::ifstream in(scenePath(kScene1.scene));
  std::stringstream ss;
  ss << in.rdbuf();
  std::string xml = ss.str();
  std::string edited = std::regex_replace(xml, std::regex("<multiplier val=\"16\" />"), "<multiplier val=\"17.6\" />");
  ASSERT_NE(edited, xml) << "scene1_lamps.xml no longer has multiplier 16 lamps: update this test";
  fs::path dir = fs::temp_directory_path() / ("hf_regression_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::path file = dir / "scene1_lamps_bright.xml";
  std::ofstream(file) << edited;
  for (const char* name : {"Scene1_spec32", "Scene1_spectral"}) {
    const Case& c = findCase(name);
    Image img = renderAbs(file.string(), scenePath("scenes/fourier"), c.integrator, c.params, c.scene.w, c.scene.h,
                           c.spp, kSeed);
    expectBroken(c, img, "lamps 16 -> 17.6 (XML)", kBlockDE | kBlockPSNR);
  }
  fs::remove_all(dir);
}

// The rgb integrator (spectra reduced to RGB once) on the spectral scenes with peaky lamps and
// measured reflectances: wrong colours; the block mean ΔE bound must break.
TEST(RegressionNegative, RgbIntegratorOnSpectralScenesBreaksTheBounds) {
  for (const char* name : {"Scene1_spec32", "Scene2_spec32", "Conductor_spec32"}) {
    const Case& c = findCase(name);
    expectBroken(c, render(c.scene, "rgb", c.params, c.spp, kSeed), "rgb integrator", kBlockDE);
  }
}

// Fourier with too few coefficients (M+1 = 4) must break all four M+1 = 16 bounds.
TEST(RegressionNegative, FourierWithTooFewCoefficientsBreaksTheBounds) {
  for (const char* name : {"Scene1_fourier16", "Scene2_fourier16"}) {
    const Case& c = findCase(name);
    std::string why = fourierUnsupported(c.scene);
    if (!why.empty()) GTEST_SKIP() << "fourier negative control skipped: " << why;
    Params p = c.params;
    p["coefficients"] = "4";
    expectBroken(c, render(c.scene, c.integrator, p, c.spp, kSeed), "fourier M+1=4", kAll);
  }
}

// ---- Every HydraCore3 scene renders finite images in every wavelength integrator --------------

TEST(RegressionFinite, HydraCore3ScenesRenderFiniteImages) {
  for (const RefScene* s : {&kConductor, &kTest035, &kTest228})
    for (const char* integ : {"rgb", "spectral", "spec32"}) {
      SCOPED_TRACE(std::string(s->scene) + " " + integ);
      Image img = render(*s, integ, {}, 8, 3);
      ASSERT_EQ(img.width, s->w);
      EXPECT_TRUE(allFinite(img));
      EXPECT_GT(luminance(meanRGB(img)), 1e-3f) << "black image";
    }
}

// The same for the fourier integrator (automatic M), for every HydraCore3 scene whose materials
// all have a coefficient form (a scene without is listed, not failed: that is a missing feature).
TEST(RegressionFinite, HydraCore3ScenesRenderFiniteImagesWithFourier) {
  for (const RefScene* s : {&kConductor, &kTest035, &kTest228}) {
    SCOPED_TRACE(std::string(s->scene) + " fourier");
    std::string why = fourierUnsupported(*s);
    if (!why.empty()) {
      std::printf("[ not run  ] fourier: %s\n", why.c_str());
      continue;
    }
    Image img = render(*s, "fourier", {}, 8, 3);
    ASSERT_EQ(img.width, s->w);
    EXPECT_TRUE(allFinite(img));
    EXPECT_GT(luminance(meanRGB(img)), 1e-3f) << "black image";
  }
}
