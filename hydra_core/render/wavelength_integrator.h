// An Integrator built from the shared path tracer and a wavelength-style representation with a
// linear-RGB film (LinearRGBFilm; the rgb, spectral and spec32 plugins). Parameters read here:
//   mode = mispt | naivept | shadowpt      (HydraCore3's -integrator names; default mispt)
//   max_depth, max_diffuse_depth           (override the scene's trace_depth / diff_trace_depth)
#pragma once
#include <memory>

#include "hydra_core/geometry/accel.h"
#include "hydra_core/geometry/camera.h"
#include "hydra_core/film/film_interface.h"
#include "hydra_core/render/integrator.h"
#include "hydra_core/render/path_tracer.h"

namespace hf {

// Common setup for path-tracing integrators: camera, acceleration structure, light sampler,
// depth settings. Representation-specific integrators (also the Fourier ones) derive from it.
class PathIntegratorBase : public Integrator {
 public:
  explicit PathIntegratorBase(const ParamSet& params);
  void prepare(const Scene& scene, const RenderOptions& opt) override;
  // The BVH and the world-space geometry copies (Accel) for the scene's triangles.
  void estimateMemory(const Scene& scene, const RenderOptions& opt, MemoryEstimate& out) const override;

 protected:
  // What the film's content depends on (Film::description): describe() plus the path depths
  // (resolved in prepare()).
  std::string filmDescription() const;
  PathTracerConfig config_;
  int depthOverride_ = -1, diffuseOverride_ = -1;
  std::unique_ptr<Accel> accel_;
  std::unique_ptr<LightSampler> lights_;
  std::unique_ptr<PerspectiveCamera> camera_;
  float exposure_ = 1;
  double prepareSeconds_ = 0;
};

template <class Rep>
class WavelengthIntegrator : public PathIntegratorBase {
 public:
  using PathIntegratorBase::PathIntegratorBase;
  bool progressive() const override { return true; }
  void startFilm(const RenderOptions& opt) override {
    film_.start(opt.width, opt.height, exposure_, filmDescription());
    rep_.film = &film_.sums();
  }
  RenderStats addSamples(const Scene& scene, const RenderOptions& opt, uint32_t s0, uint32_t s1) override {
    PathTracer<Rep> pt(scene, *accel_, *lights_, rep_, config_);
    RenderStats st = pt.render(*camera_, opt, s0, s1);
    st.prepareSeconds = prepareSeconds_;
    return st;
  }
  const Film& film() const override { return film_; }
  void estimateMemory(const Scene& scene, const RenderOptions& opt, MemoryEstimate& out) const override {
    PathIntegratorBase::estimateMemory(scene, opt, out);
    out.push_back({"framebuffer " + std::to_string(opt.width) + "x" + std::to_string(opt.height) +
                       " RGB (exact 128-bit sums + counts)",
                   SampleFilm::bytesFor(opt.width, opt.height, 3)});
  }

 protected:
  Rep rep_;
  LinearRGBFilm film_;
};

}  // namespace hf
