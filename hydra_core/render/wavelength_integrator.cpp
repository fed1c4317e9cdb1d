#include "hydra_core/render/wavelength_integrator.h"

#include <chrono>

#include "hydra_core/base/phase_times.h"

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
  {
    PhaseScope phase("acceleration");  // the rest of preparing is the caller's "prepare" phase
    accel_ = std::make_unique<Accel>(scene);
  }
  for (const auto& l : scene.lights) l->preprocess(accel_->boundsCenter(), accel_->boundsRadius());
  lights_ = std::make_unique<LightSampler>(scene);
  camera_ = std::make_unique<PerspectiveCamera>(scene.camera, opt.width, opt.height);
  exposure_ = scene.camera.exposure;
  prepareSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string PathIntegratorBase::filmDescription() const {
  return describe() + ", max depth " + std::to_string(config_.maxDepth) + ", max diffuse depth " +
         std::to_string(config_.maxDiffuse);
}

void PathIntegratorBase::estimateMemory(const Scene& scene, const RenderOptions& opt, MemoryEstimate& out) const {
  // Per instance (Accel flattens instances into world space): positions, normals, tangents, uvs,
  // indices and material ids copied, Embree's vertex and index buffers, and its BVH (high-quality
  // build with spatial splits: about 160 bytes per triangle at the build's peak, measured order).
  uint64_t tris = 0, bytes = 0;
  for (const Instance& inst : scene.instances) {
    if (inst.mesh < 0 || inst.mesh >= int(scene.meshes.size())) continue;
    const Mesh& m = scene.meshes[inst.mesh];
    const uint64_t V = m.positions.size(), T = m.triangleCount();
    tris += T;
    bytes += V * (12 + (m.normals.empty() ? 0 : 12) + (m.tangents.empty() ? 0 : 12) + (m.texcoords.empty() ? 0 : 8));
    bytes += T * (12 + 4);    // our indices + material ids
    bytes += V * 12 + T * 12;  // Embree's vertex and index buffers
    bytes += T * 160;         // the BVH
  }
  out.push_back({"BVH and world-space geometry (" + std::to_string(tris) + " triangles)", bytes});
}

}  // namespace hf
