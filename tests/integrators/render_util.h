// Helpers for scene-level tests: load a scene from scenes/, render it small with a named
// integrator and parameters, and summarise images.
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "hydra_core/spectra/color.h"
#include "scene_io/hydra/hydra_loader.h"
#include "hydra_core/render/integrator.h"
#include "hydra_core/render/scene.h"

namespace hf::test {

inline std::string scenePath(const std::string& rel) { return std::string(HF_SOURCE_DIR) + "/" + rel; }

struct RenderResult {
  Image image;
  RenderStats stats;
  std::string description;
};

inline RenderOptions renderOptions(int w, int h, int spp, uint64_t seed = 1) {
  RenderOptions opt;
  opt.width = w;
  opt.height = h;
  opt.spp = spp;
  opt.seed = seed;
  return opt;
}

// A scene of the source tree (path relative to it), loaded with default options.
inline std::unique_ptr<Scene> loadScene(const std::string& relPath) {
  LoadOptions lo;
  return loadHydraScene(scenePath(relPath), lo);
}

// A registered integrator with parameters, every one of which it must read.
inline std::unique_ptr<Integrator> makeIntegrator(const std::string& integrator,
                                                  const std::map<std::string, std::string>& params) {
  ParamSet ps;
  for (const auto& [k, v] : params) ps.set(k, v, SourceLoc{"test", 0});
  auto integ = IntegratorRegistry::instance().create("integrator", integrator, SourceLoc{"test", 0}, ps);
  ps.checkUnused("integrator '" + integrator + "'");
  return integ;
}

// Renders a loaded scene.
inline RenderResult renderLoaded(const Scene& scene, const std::string& integrator,
                                 const std::map<std::string, std::string>& params, int w, int h, int spp,
                                 uint64_t seed = 1) {
  auto integ = makeIntegrator(integrator, params);
  const RenderOptions opt = renderOptions(w, h, spp, seed);
  integ->prepare(scene, opt);
  RenderResult r;
  r.stats = integ->render(scene, opt);
  r.image = integ->film().image();
  r.description = integ->describe();
  return r;
}

// Renders a scene file (absolute path; absSceneDir = base of its relative paths, empty = its folder).
inline RenderResult renderFile(const std::string& absPath, const std::string& absSceneDir, const std::string& integrator,
                               const std::map<std::string, std::string>& params, int w, int h, int spp,
                               uint64_t seed = 1) {
  LoadOptions lo;
  lo.sceneDir = absSceneDir;
  auto scene = loadHydraScene(absPath, lo);
  return renderLoaded(*scene, integrator, params, w, h, spp, seed);
}

// The same for a path relative to the source tree (sceneDir relative too).
inline RenderResult renderScene(const std::string& relPath, const std::string& integrator,
                                const std::map<std::string, std::string>& params, int w, int h, int spp,
                                uint64_t seed = 1, const std::string& sceneDir = "") {
  return renderFile(scenePath(relPath), sceneDir.empty() ? std::string() : scenePath(sceneDir), integrator, params, w,
                    h, spp, seed);
}

// The text of a file of the source tree (path relative to it).
inline std::string sourceText(const std::string& relPath) {
  std::ifstream f(scenePath(relPath), std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Scene XML with the content of its materials_lib replaced by `materials`, and `extraSpectra`
// added at the end of its spectra_lib.
inline std::string withMaterials(std::string xml, const std::string& materials, const std::string& extraSpectra = "") {
  const size_t a = xml.find("<materials_lib>"), b = xml.find("</materials_lib>");
  if (a == std::string::npos || b == std::string::npos) {
    ADD_FAILURE() << "no materials_lib in the scene";
    return xml;
  }
  xml = xml.substr(0, a) + "<materials_lib>" + materials + xml.substr(b);
  if (!extraSpectra.empty()) {
    const size_t e = xml.find("</spectra_lib>");
    xml = xml.substr(0, e) + extraSpectra + xml.substr(e);
  }
  return xml;
}

// The dispersive flint glass of the dispersion tests: int_ior the spectrum id 1, 1.70 at 360 nm to
// 1.57 at 830 nm.
inline const char* const kFlintMaterial =
    R"(<material id="0" name="flint" type="dielectric"><int_ior val="1.6"><spectrum id="1" type="ref"/></int_ior></material>)";
inline const char* const kFlintIorSpectrum = R"(<spectrum id="1" name="flint_ior" value="360 1.70 500 1.62 830 1.57"/>)";

// The white furnace (scenes/fourier/furnace.xml) with a sphere of that flint glass.
inline std::string dispersiveFurnace() {
  return withMaterials(sourceText("scenes/fourier/furnace.xml"), kFlintMaterial, kFlintIorSpectrum);
}

// Mean linear-sRGB colour over a pixel rectangle [x0,x1) x [y0,y1).
inline Vec3 meanRGB(const Image& img, int x0, int y0, int x1, int y1) {
  double s[3] = {0, 0, 0};
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      for (int c = 0; c < 3; ++c) s[c] += img.at(x, y)[c];
  double n = double(x1 - x0) * (y1 - y0);
  return Vec3(float(s[0] / n), float(s[1] / n), float(s[2] / n));
}
inline Vec3 meanRGB(const Image& img) { return meanRGB(img, 0, 0, img.width, img.height); }
inline float luminance(const Vec3& rgb) { return linearSRGBToXYZ(rgb).y; }

inline bool allFinite(const Image& img) {
  for (float v : img.data)
    if (!std::isfinite(v)) return false;
  return true;
}

// Mean and standard error of the mean of per-seed measurements.
inline double meanOf(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / double(v.size());
}
inline double stdErr(const std::vector<double>& v) {
  const double m = meanOf(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / double(v.size() - 1) / double(v.size()));
}

}  // namespace hf::test
