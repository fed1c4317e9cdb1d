// Image regression tests: low-spp renders against the stored high-spp references in
// tests/data/references/ (written by scripts/make_references.py with the hydra-fourier CLI;
// docs/REGRESSION.md). Each case renders a scene at the reference's size with a fixed seed and
// compares it with compareImages (hydra_core/image_metrics.h, the metrics of `hydra-fourier
// compare`) twice:
//   * full resolution: mean ΔE76 and PSNR, dominated by the low-spp render's own noise;
//   * 4×4 block averages of both images (16×16 for a 64×64 image): the noise shrinks about 4×
//     while a bias (wrong brightness, wrong colour, missing light paths) stays, so these bounds
//     are the sharp ones.
// Bounds were set from measurement over 8 seeds (DISABLED_SeedSpread prints them): each bound sits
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

#include "hydra_core/error.h"
#include "hydra_core/image.h"
#include "hydra_core/image_metrics.h"
#include "materials/coefficient_material.h"
#include "tests/integrators/render_util.h"

using namespace hf;
using namespace hf::test;
namespace fs = std::filesystem;

namespace {

constexpr int kBlock = 4;          // block size of the coarse comparison
constexpr uint64_t kSeed = 7;      // seed of every test render (references use 101..106)

// A reference image and the scene it was rendered from (must match scripts/make_references.py).
struct RefScene {
  const char* ref;       // tests/data/references/<ref>.exr
  const char* scene;     // relative to the source tree
  const char* sceneDir;  // -scn_dir, relative to the source tree ("" = the scene's folder)
  int w, h;
};

const RefScene kConductor{"hc3_spectral_cornell_conductor",
                          "scenes/hydracore3/test_spectral/spectral_cornell_conductor.xml", "scenes/hydracore3", 64,
                          64};
const RefScene kTest035{"hc3_test_035", "scenes/hydracore3/test_035/statex_00001.xml", "", 64, 48};
const RefScene kTest228{"hc3_test_228", "scenes/hydracore3/test_228/statex_00001.xml", "", 64, 64};
const RefScene kCornell{"cornell", "scenes/cornell/cornell.xml", "", 64, 64};
const RefScene kScene1{"scene1_lamps", "scenes/fourier/scene1_lamps.xml", "", 64, 64};
const RefScene kScene2{"scene2_peaks", "scenes/fourier/scene2_peaks.xml", "", 64, 64};

using Params = std::map<std::string, std::string>;

// One regression case: a render of `scene` with `integrator`/`params` at `spp`, and its bounds.
struct Case {
  std::string name;
  RefScene scene;
  std::string integrator;
  Params params;
  int spp;
  double maxMeanDE, minPSNR;              // full resolution
  double maxCoarseMeanDE, minCoarsePSNR;  // 4×4 block averages
};

// Readable names in ctest/gtest output instead of a byte dump of the parameter.
inline void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

const Params kFourier16 = {{"coefficients", "16"}, {"color", "zeroth"}, {"framebuffer", "coefficients"}};

// Bounds from the worst of seeds 1..8 (DISABLED_SeedSpread; values in docs/REGRESSION.md):
//   full-resolution mean ΔE <= 1.1 × worst, PSNR >= worst − 1.5 dB (rounded down to 1 dB);
//   4×4-block mean ΔE <= 1.2 × worst, block PSNR >= worst − 1.5 dB (rounded down).
// (the seed-to-seed spread of the full-resolution mean ΔE is about ±2 %, so 10 % is several
// spreads; PSNR varies more, with fireflies, hence the dB margin.) spectral renders at 256 spp,
// spec32/rgb/fourier at 64: the spectral integrator's 4 wavelengths need ~4× the paths for the
// same colour noise, and the 10 %-brighter control must still break its bounds.
std::vector<Case> cases() {
  return {
      // name, scene, integrator, params, spp, max mean ΔE, min PSNR, max block mean ΔE, min block PSNR
      {"Conductor_spec32", kConductor, "spec32", {}, 64, 3.55, 29, 1.15, 44},
      {"Conductor_spectral", kConductor, "spectral", {}, 256, 4.00, 34, 1.20, 46},
      {"Test035_spec32", kTest035, "spec32", {}, 64, 2.70, 33, 1.05, 39},
      {"Test035_spectral", kTest035, "spectral", {}, 256, 2.45, 35, 0.95, 45},
      {"Test228_spec32", kTest228, "spec32", {}, 64, 1.15, 50, 0.40, 61},
      {"Test228_spectral", kTest228, "spectral", {}, 256, 1.80, 50, 0.55, 61},
      {"Test035_rgb", kTest035, "rgb", {}, 64, 2.85, 33, 1.30, 39},
      {"Test228_rgb", kTest228, "rgb", {}, 64, 1.15, 50, 0.40, 61},
      {"Cornell_spec32", kCornell, "spec32", {}, 64, 2.65, 35, 0.85, 47},
      {"Cornell_spectral", kCornell, "spectral", {}, 256, 3.45, 37, 1.10, 49},
      {"Scene1_spec32", kScene1, "spec32", {}, 64, 4.50, 30, 1.45, 41},
      {"Scene1_spectral", kScene1, "spectral", {}, 256, 6.40, 29, 2.15, 41},
      {"Scene2_spec32", kScene2, "spec32", {}, 64, 5.70, 33, 1.80, 46},
      {"Scene2_spectral", kScene2, "spectral", {}, 256, 8.55, 30, 2.85, 41},
  };
}
std::vector<Case> fourierCases() {
  return {
      {"Scene1_fourier16", kScene1, "fourier", kFourier16, 64, 3.70, 31, 1.35, 43},
      {"Scene2_fourier16", kScene2, "fourier", kFourier16, 64, 3.40, 38, 1.95, 49},
  };
}

std::string refPath(const RefScene& s) { return std::string(HF_SOURCE_DIR) + "/tests/data/references/" + s.ref + ".exr"; }

const Image& reference(const RefScene& s) {
  static std::map<std::string, Image> cache;
  auto it = cache.find(s.ref);
  if (it == cache.end()) it = cache.emplace(s.ref, readImage(refPath(s))).first;
  return it->second;
}

// Renders a scene file (absolute path) with an explicit base folder (tests/integrators/render_util.h).
Image renderAbs(const std::string& absPath, const std::string& absSceneDir, const std::string& integrator,
                 const Params& params, int w, int h, int spp, uint64_t seed, std::string* description = nullptr) {
  RenderResult r = hf::test::renderFile(absPath, absSceneDir, integrator, params, w, h, spp, seed);
  if (description) *description = r.description;
  return r.image;
}

Image render(const RefScene& s, const std::string& integrator, const Params& params, int spp, uint64_t seed) {
  return renderScene(s.scene, integrator, params, s.w, s.h, spp, seed, s.sceneDir).image;
}

// Mean of kBlock×kBlock blocks of the first 3 channels (linear values).
Image blockAverage(const Image& img) {
  Image out(img.width / kBlock, img.height / kBlock, 3);
  for (int by = 0; by < out.height; ++by)
    for (int bx = 0; bx < out.width; ++bx)
      for (int c = 0; c < 3; ++c) {
        double s = 0;
        for (int y = 0; y < kBlock; ++y)
          for (int x = 0; x < kBlock; ++x) s += img.at(bx * kBlock + x, by * kBlock + y)[c];
        out.at(bx, by)[c] = float(s / (kBlock * kBlock));
      }
  return out;
}

struct Metrics {
  double meanDE, psnr, coarseMeanDE, coarsePSNR;
};

Metrics measure(const Image& img, const Image& ref) {
  CompareResult full = compareImages(img, ref, CropRect{});
  CompareResult coarse = compareImages(blockAverage(img), blockAverage(ref), CropRect{});
  return {full.meanDeltaE, full.psnr, coarse.meanDeltaE, coarse.psnr};
}

std::string str(const Metrics& m) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "mean dE %.3f, PSNR %.2f dB | 4x4 blocks: mean dE %.3f, PSNR %.2f dB", m.meanDE,
                m.psnr, m.coarseMeanDE, m.coarsePSNR);
  return buf;
}

// True when a render breaks at least one of the case's bounds.
bool breaksABound(const Metrics& m, const Case& c) {
  return m.meanDE > c.maxMeanDE || m.psnr < c.minPSNR || m.coarseMeanDE > c.maxCoarseMeanDE ||
         m.coarsePSNR < c.minCoarsePSNR;
}

// Why a scene cannot be rendered by the fourier integrator (empty = it can): the first material
// without a coefficient form (materials/coefficient_material.h).
std::string missingCoefficientForm(const Scene& scene) {
  for (size_t m = 0; m < scene.materials.size(); ++m)
    if (!dynamic_cast<const CoefficientMaterial*>(scene.materials[m].get()))
      return "material '" + (m < scene.materialNames.size() ? scene.materialNames[m] : std::to_string(m)) +
             "' (type '" + scene.materials[m]->typeName() + "') of " + scene.path +
             " has no coefficient (Fourier) form yet";
  return {};
}
std::string fourierUnsupported(const RefScene& s) {
  LoadOptions lo;
  if (*s.sceneDir) lo.sceneDir = scenePath(s.sceneDir);
  return missingCoefficientForm(*loadHydraScene(scenePath(s.scene), lo));
}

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
Image scaled(Image img, float k) {
  for (float& v : img.data) v *= k;
  return img;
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

// Every case that can run now: the wavelength cases, plus the fourier ones whose scene has
// coefficient forms for all its materials.
std::vector<Case> runnableCases() {
  std::vector<Case> all = cases();
  for (const Case& c : fourierCases())
    if (fourierUnsupported(c.scene).empty()) all.push_back(c);
  return all;
}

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

// ---- Measurement helper (not run by default) --------------------------------------------------
// ./tests_regression --gtest_also_run_disabled_tests --gtest_filter='*SeedSpread*'
// prints every case's metrics for seeds 1..8 and their worst values, the basis of the bounds.
TEST(RegressionMeasure, DISABLED_SeedSpread) {
  for (const Case& c : runnableCases()) {
    Metrics worst{0, 1e9, 0, 1e9}, best{1e9, 0, 1e9, 0};
    for (uint64_t seed = 1; seed <= 8; ++seed) {
      Metrics m = measure(render(c.scene, c.integrator, c.params, c.spp, seed), reference(c.scene));
      worst.meanDE = std::max(worst.meanDE, m.meanDE);
      worst.psnr = std::min(worst.psnr, m.psnr);
      worst.coarseMeanDE = std::max(worst.coarseMeanDE, m.coarseMeanDE);
      worst.coarsePSNR = std::min(worst.coarsePSNR, m.coarsePSNR);
      best.meanDE = std::min(best.meanDE, m.meanDE);
      best.psnr = std::max(best.psnr, m.psnr);
      best.coarseMeanDE = std::min(best.coarseMeanDE, m.coarseMeanDE);
      best.coarsePSNR = std::max(best.coarsePSNR, m.coarsePSNR);
      std::printf("  %-22s seed %d: %s\n", c.name.c_str(), int(seed), str(m).c_str());
    }
    std::printf("[ best     ] %-22s %s\n", c.name.c_str(), str(best).c_str());
    std::printf("[ worst    ] %-22s %s\n", c.name.c_str(), str(worst).c_str());
  }
}

// ./tests_regression --gtest_also_run_disabled_tests --gtest_filter='*Sensitivity*'
// the smallest uniform brightness error (image × k) each case's bounds detect.
TEST(RegressionMeasure, DISABLED_BrightnessSensitivity) {
  for (const Case& c : runnableCases()) {
    Image img = render(c.scene, c.integrator, c.params, c.spp, kSeed);
    std::string line;
    for (float k : {1.01f, 1.02f, 1.03f, 1.04f, 1.05f, 1.07f}) {
      Metrics m = measure(scaled(img, k), reference(c.scene));
      std::string b;
      if (m.meanDE > c.maxMeanDE) b += "E";
      if (m.psnr < c.minPSNR) b += "P";
      if (m.coarseMeanDE > c.maxCoarseMeanDE) b += "e";
      if (m.coarsePSNR < c.minCoarsePSNR) b += "p";
      char buf[64];
      std::snprintf(buf, sizeof buf, "  x%.2f:%-4s", k, b.empty() ? "-" : b.c_str());
      line += buf;
    }
    std::printf("[ sensitiv ] %-22s%s\n", c.name.c_str(), line.c_str());
  }
}
