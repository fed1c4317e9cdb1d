// The image-regression cases of tests/regression/test_regression.cpp (its header comment explains
// them): the stored references, the cases with their bounds, rendering and measuring. Shared with
// bench/measure_regression_bounds.cpp, which measures the seed spread the bounds come from.
#pragma once
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "hydra_core/base/error.h"
#include "hydra_core/film/image.h"
#include "scene_io/image/image_files.h"
#include "hydra_core/film/image_metrics.h"
#include "materials/coefficient_material.h"
#include "tests/integrators/render_util.h"

namespace hf::test::regression {

using namespace hf;
using namespace hf::test;


inline constexpr int kBlock = 4;          // block size of the coarse comparison
inline constexpr uint64_t kSeed = 7;      // seed of every test render (references use 101..106)

// A reference image and the scene it was rendered from (must match scripts/make_references.py).
struct RefScene {
  const char* ref;       // tests/data/references/<ref>.exr
  const char* scene;     // relative to the source tree
  const char* sceneDir;  // -scn_dir, relative to the source tree ("" = the scene's folder)
  int w, h;
};

inline const RefScene kConductor{"hc3_spectral_cornell_conductor",
                          "scenes/hydracore3/test_spectral/spectral_cornell_conductor.xml", "scenes/hydracore3", 64,
                          64};
inline const RefScene kTest035{"hc3_test_035", "scenes/hydracore3/test_035/statex_00001.xml", "", 64, 48};
inline const RefScene kTest228{"hc3_test_228", "scenes/hydracore3/test_228/statex_00001.xml", "", 64, 64};
inline const RefScene kCornell{"cornell", "scenes/cornell/cornell.xml", "", 64, 64};
inline const RefScene kScene1{"scene1_lamps", "scenes/fourier/scene1_lamps.xml", "", 64, 64};
inline const RefScene kScene2{"scene2_peaks", "scenes/fourier/scene2_peaks.xml", "", 64, 64};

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

inline const Params kFourier16 = {{"coefficients", "16"}, {"color", "zeroth"}, {"framebuffer", "coefficients"}};

// Bounds from the worst of seeds 1..8 (bench/measure_regression_bounds.cpp; docs/contributing.md):
//   full-resolution mean ΔE <= 1.1 × worst, PSNR >= worst − 1.5 dB (rounded down to 1 dB);
//   4×4-block mean ΔE <= 1.2 × worst, block PSNR >= worst − 1.5 dB (rounded down).
// (the seed-to-seed spread of the full-resolution mean ΔE is about ±2 %, so 10 % is several
// spreads; PSNR varies more, with fireflies, hence the dB margin.) spectral renders at 256 spp,
// spec32/rgb/fourier at 64: the spectral integrator's 4 wavelengths need ~4× the paths for the
// same colour noise, and the 10 %-brighter control must still break its bounds.
inline std::vector<Case> cases() {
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
inline std::vector<Case> fourierCases() {
  return {
      {"Scene1_fourier16", kScene1, "fourier", kFourier16, 64, 3.70, 31, 1.35, 43},
      {"Scene2_fourier16", kScene2, "fourier", kFourier16, 64, 3.40, 38, 1.95, 49},
  };
}

inline std::string refPath(const RefScene& s) { return std::string(HF_SOURCE_DIR) + "/tests/data/references/" + s.ref + ".exr"; }

inline const Image& reference(const RefScene& s) {
  static std::map<std::string, Image> cache;
  auto it = cache.find(s.ref);
  if (it == cache.end()) it = cache.emplace(s.ref, readImage(refPath(s))).first;
  return it->second;
}

// Renders a scene file (absolute path) with an explicit base folder (tests/integrators/render_util.h).
inline Image renderAbs(const std::string& absPath, const std::string& absSceneDir, const std::string& integrator,
                 const Params& params, int w, int h, int spp, uint64_t seed, std::string* description = nullptr) {
  RenderResult r = hf::test::renderFile(absPath, absSceneDir, integrator, params, w, h, spp, seed);
  if (description) *description = r.description;
  return r.image;
}

inline Image render(const RefScene& s, const std::string& integrator, const Params& params, int spp, uint64_t seed) {
  return renderScene(s.scene, integrator, params, s.w, s.h, spp, seed, s.sceneDir).image;
}

// Mean of kBlock×kBlock blocks of the first 3 channels (linear values).
inline Image blockAverage(const Image& img) {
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

inline Metrics measure(const Image& img, const Image& ref) {
  CompareResult full = compareImages(img, ref, CropRect{});
  CompareResult coarse = compareImages(blockAverage(img), blockAverage(ref), CropRect{});
  return {full.meanDeltaE, full.psnr, coarse.meanDeltaE, coarse.psnr};
}

inline std::string str(const Metrics& m) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "mean dE %.3f, PSNR %.2f dB | 4x4 blocks: mean dE %.3f, PSNR %.2f dB", m.meanDE,
                m.psnr, m.coarseMeanDE, m.coarsePSNR);
  return buf;
}

// True when a render breaks at least one of the case's bounds.
inline bool breaksABound(const Metrics& m, const Case& c) {
  return m.meanDE > c.maxMeanDE || m.psnr < c.minPSNR || m.coarseMeanDE > c.maxCoarseMeanDE ||
         m.coarsePSNR < c.minCoarsePSNR;
}

// Why a scene cannot be rendered by the fourier integrator (empty = it can): the first material
// without a coefficient form (materials/coefficient_material.h).
inline std::string missingCoefficientForm(const Scene& scene) {
  for (size_t m = 0; m < scene.materials.size(); ++m)
    if (!dynamic_cast<const CoefficientMaterial*>(scene.materials[m].get()))
      return "material '" + (m < scene.materialNames.size() ? scene.materialNames[m] : std::to_string(m)) +
             "' (type '" + scene.materials[m]->typeName() + "') of " + scene.path +
             " has no coefficient (Fourier) form yet";
  return {};
}
inline std::string fourierUnsupported(const RefScene& s) {
  LoadOptions lo;
  if (*s.sceneDir) lo.sceneDir = scenePath(s.sceneDir);
  return missingCoefficientForm(*loadHydraScene(scenePath(s.scene), lo));
}

// The image scaled by k (a uniform brightness error).
inline Image scaled(Image img, float k) {
  for (float& v : img.data) v *= k;
  return img;
}

// Every case that can run now: the wavelength cases, plus the fourier ones whose scene has
// coefficient forms for all its materials.
inline std::vector<Case> runnableCases() {
  std::vector<Case> all = cases();
  for (const Case& c : fourierCases())
    if (fourierUnsupported(c.scene).empty()) all.push_back(c);
  return all;
}

}  // namespace hf::test::regression
