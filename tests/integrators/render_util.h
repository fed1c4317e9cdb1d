// Helpers for scene-level tests: load a scene from scenes/, render it small with a named
// integrator and parameters, and summarise images.
#pragma once
#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "hydra_core/color.h"
#include "hydra_core/hydra_loader.h"
#include "hydra_core/integrator.h"
#include "hydra_core/scene.h"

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
  r.image = integ->image();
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

}  // namespace hf::test
