// Shared by the scene benchmarks (bench_scenes, bench_seeds): a named integrator configuration,
// one render of the scene file with it in this process, the image's mean colour, and the
// command-line options both programs take.
#pragma once
#include <chrono>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "scene_io/hydra/hydra_loader.h"
#include "hydra_core/render/integrator.h"

namespace hf::bench {

struct Config {
  std::string label, integrator;
  std::vector<std::pair<std::string, std::string>> params;
};

// --scene S.xml --scn-dir D --out DIR --width W --height H --spp N --ref-spp R
struct SceneOptions {
  std::string program;  // names the parameters' source in error messages
  std::string scene, sceneDir, out;
  int width = 0, height = 0, spp = 0, refSpp = 0;

  // Takes argument `a` (its value from next()) if it is one of the above; false if it is not.
  bool parse(const std::string& a, const std::function<std::string()>& next) {
    if (a == "--scene") scene = next();
    else if (a == "--scn-dir") sceneDir = next();
    else if (a == "--out") out = next();
    else if (a == "--width") width = std::stoi(next());
    else if (a == "--height") height = std::stoi(next());
    else if (a == "--spp") spp = std::stoi(next());
    else if (a == "--ref-spp") refSpp = std::stoi(next());
    else return false;
    return true;
  }
};

// Loads the scene and renders it with configuration c at the options' size. *seconds (if given):
// the time of prepare + render, without loading; *desc (if given): the integrator's description;
// *prepareSeconds (if given): prepare() alone.
inline Image render(const SceneOptions& o, const Config& c, int spp, uint64_t seed, double* seconds = nullptr,
                    std::string* desc = nullptr, double* prepareSeconds = nullptr) {
  LoadOptions lo;
  lo.sceneDir = o.sceneDir;
  auto scene = loadHydraScene(o.scene, lo);
  ParamSet ps;
  for (const auto& [k, v] : c.params) ps.set(k, v, SourceLoc{o.program, 0});
  auto integ = IntegratorRegistry::instance().create("integrator", c.integrator, SourceLoc{o.program, 0}, ps);
  ps.checkUnused("integrator");
  RenderOptions opt;
  opt.width = o.width;
  opt.height = o.height;
  opt.spp = spp;
  opt.seed = seed;
  auto t0 = std::chrono::steady_clock::now();
  integ->prepare(*scene, opt);
  const auto t1 = std::chrono::steady_clock::now();
  integ->render(*scene, opt);
  if (prepareSeconds) *prepareSeconds = std::chrono::duration<double>(t1 - t0).count();
  if (seconds) *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (desc) *desc = integ->describe();
  return integ->film().image();
}

inline Vec3 meanColour(const Image& img) {
  double s[3] = {0, 0, 0};
  for (int i = 0; i < img.width * img.height; ++i)
    for (int c = 0; c < 3; ++c) s[c] += img.data[size_t(i) * img.channels + c];
  double n = double(img.width) * img.height;
  return Vec3(float(s[0] / n), float(s[1] / n), float(s[2] / n));
}

}  // namespace hf::bench
