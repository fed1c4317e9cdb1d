#include "wavelength_integrator.h"

#include <chrono>

namespace hf {

PathIntegratorBase::PathIntegratorBase(const ParamSet& params) {
  config_.mode = parsePathMode(params);
  depthOverride_ = params.getInt("max_depth", -1);
  diffuseOverride_ = params.getInt("max_diffuse_depth", -1);
  if (params.has("max_depth") && depthOverride_ < 0)
    fail(params.where("max_depth"), "max_depth must be >= 0, got " + std::to_string(depthOverride_));
  if (params.has("max_diffuse_depth") && diffuseOverride_ < 0)
    fail(params.where("max_diffuse_depth"), "max_diffuse_depth must be >= 0, got " + std::to_string(diffuseOverride_));
}

void PathIntegratorBase::prepare(const Scene& scene, const RenderOptions& opt) {
  auto t0 = std::chrono::steady_clock::now();
  config_.maxDepth = depthOverride_ >= 0 ? depthOverride_ : scene.settings.traceDepth;
  config_.maxDiffuse = diffuseOverride_ >= 0 ? diffuseOverride_ : scene.settings.diffTraceDepth;
  accel_ = std::make_unique<Accel>(scene);
  for (const auto& l : scene.lights) l->preprocess(accel_->boundsCenter(), accel_->boundsRadius());
  lights_ = std::make_unique<LightSampler>(scene);
  camera_ = std::make_unique<PerspectiveCamera>(scene.camera, opt.width, opt.height);
  exposure_ = scene.camera.exposure;
  prepareSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace hf
