// The path tracer shared by every spectral representation. It is a template over a
// representation policy ("Rep") that owns the spectral arithmetic and the framebuffer:
//
//   using Spec;                    value type of throughput/radiance (no heap allocation)
//   struct Path;                   per camera sample state (e.g. the sampled wavelengths)
//   void startPath(Sampler&, Path&) const;
//   void setOne(Spec&, const Path&) const;  void setZero(Spec&, const Path&) const;
//   void emission(int lightIndex, const Light&, Vec2 uv, float w, const Path&, Spec& out) const;
//   void surfaceEmission(int matIndex, const SpectralParam&, Vec2 uv, const Path&, Spec& out) const;
//        (an emissive material on a surface that no light represents: seen by rays, never sampled)
//   bool bsdf(int matIndex, const Material&, const ShadingContext&, Vec3 wo, Vec3 wi,
//             const BSDFSample*, const Path&, Spec& out) const;   // false = black
//   void mulScale(Spec& a, const Spec& b, float s, Path&) const;    // a = a*b*s (spectral product)
//   void scale(Spec& a, float s, Path&) const;                      // a *= s
//   void addProduct(Spec& L, const Spec& a, const Spec& b, float s, Path&) const;  // L += a*b*s
//   void addProduct3(Spec& L, const Spec& a, const Spec& b, const Spec& c, float s, Path&) const;
//   (the Path is passed so that a representation can change state along the path, e.g. the
//   Fourier one collapsing to a single wavelength after a dispersive event)
//   float rrValue(const Spec& beta, const Path&) const;            // for Russian roulette
//   float heroLambda(const Path&) const;                           // nm (0 in RGB)
//   void terminateSecondary(Path&, Spec& beta) const;              // dispersion
//   void splat(size_t pixel, const Spec& L, const Path&, RenderCounters&) const; // thread owns pixel
//
// Modes (HydraCore3 names): mispt = light sampling + BSDF sampling with the power heuristic
// (docs/math.md §12);
// naivept = BSDF sampling only (delta lights are then invisible); shadowpt = light sampling only
// (emitters seen directly by the camera or through specular chains still count).
#pragma once
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <chrono>
#include <cmath>

#include "hydra_core/geometry/accel.h"
#include "hydra_core/render/integrator.h"
#include "hydra_core/geometry/ray_offset.h"
#include "hydra_core/sampling/sampler.h"
#include "hydra_core/render/scene.h"
#include "hydra_core/shading/shading_normal.h"

namespace hf {

enum class PathMode { MIS, Naive, Shadow };
PathMode parsePathMode(const ParamSet& params);  // "mode" = mispt | naivept | shadowpt
const char* pathModeName(PathMode m);

struct RenderCounters {
  uint64_t rays = 0;
  uint64_t rejected = 0;  // non-finite samples dropped before the framebuffer
};

// Picks a light proportionally to its power estimate (docs/math.md (12.1)).
class LightSampler {
 public:
  explicit LightSampler(const Scene& scene);
  int sample(float u, float* pmf) const;
  float pmf(int light) const { return light >= 0 && light < int(pmf_.size()) ? pmf_[light] : 0.0f; }
  bool empty() const { return cdf_.empty(); }
  int environment() const { return env_; }

 private:
  std::vector<float> cdf_, pmf_;
  int env_ = -1;
};

struct PathTracerConfig {
  PathMode mode = PathMode::MIS;
  int maxDepth = 6;
  int maxDiffuse = 6;
  int rrStart = 3;
};

// A 32-bit hash of (seed, pixel, sample, bounce): the per-hit seed of procedural textures, so that
// every lookup at one hit agrees and no sampler dimension is consumed.
inline uint32_t hashSeed(uint64_t seed, size_t pixel, uint32_t s, uint32_t bounce) {
  uint64_t h = seed * 0x9E3779B97F4A7C15ull ^ (uint64_t(pixel) * 0xC2B2AE3D27D4EB4Full) ^ (uint64_t(s) << 20) ^ bounce;
  h ^= h >> 33;
  h *= 0xFF51AFD7ED558CCDull;
  h ^= h >> 33;
  h *= 0xC4CEB9FE1A85EC53ull;
  h ^= h >> 33;
  return uint32_t(h);
}

// Shadow ray from a surface hit towards a light sample (robust at both ends, hydra_core/geometry/ray_offset.h).
// An area light sample is a surface point: the segment ends just before it, at t = 1, and the
// sampled triangle is ignored by Accel::occluded. Other finite lights (point, spot, IES) are no
// geometry: the ray ends at their position. Directional and sky lights: unbounded.
[[gnu::always_inline]] inline Ray shadowRay(const SurfaceHit& hit, const LightSample& ls) {  // (in line: see offsetRayOrigin)
  Ray r;
  r.tmin = 0;
  if (ls.triangle >= 0) {
    Segment s = spawnRayTo(hit.p, hit.pError, hit.ng, ls.p, ls.pError, ls.n);
    r.o = s.o, r.d = s.d, r.tmax = 1;
  } else {
    r.o = offsetRayOrigin(hit.p, hit.pError, hit.ng, ls.wi);
    r.d = ls.wi;
    r.tmax = std::isfinite(ls.dist) ? ls.dist : 1e30f;
  }
  return r;
}

template <class Rep>
class PathTracer {
 public:
  using Spec = typename Rep::Spec;
  using Path = typename Rep::Path;

  PathTracer(const Scene& scene, const Accel& accel, const LightSampler& lights, const Rep& rep,
             const PathTracerConfig& cfg)
      : scene_(scene), accel_(accel), lights_(lights), rep_(rep), cfg_(cfg) {}

  // Traces one camera sample for pixel (x, y) and splats it.
  void tracePixelSample(const PerspectiveCamera& cam, int x, int y, int width, uint64_t seed, uint32_t s,
                        RenderCounters& ctr) const;

  // Renders samples s0..s1-1 of every pixel with TBB over 16x16 tiles (the whole image once per
  // call: a progressive pass). Every sample is a pure function of (seed, pixel, sample index) and
  // films sum exactly, so the result does not depend on the tiles, the threads or the passes.
  RenderStats render(const PerspectiveCamera& cam, const RenderOptions& opt, uint32_t s0, uint32_t s1) const {
    auto t0 = std::chrono::steady_clock::now();
    std::atomic<uint64_t> rays{0}, rejected{0};
    int W = opt.width, H = opt.height;
    tbb::parallel_for(tbb::blocked_range2d<int>(0, H, 16, 0, W, 16), [&](const tbb::blocked_range2d<int>& r) {
      RenderCounters ctr;
      for (int y = r.rows().begin(); y < r.rows().end(); ++y)
        for (int x = r.cols().begin(); x < r.cols().end(); ++x)
          for (uint32_t s = s0; s < s1; ++s) tracePixelSample(cam, x, y, W, opt.seed, s, ctr);
      rays += ctr.rays;
      rejected += ctr.rejected;
      if (opt.progress) opt.progress(uint64_t(r.rows().size()) * r.cols().size() * (s1 - s0));
    });
    RenderStats st;
    st.samples = uint64_t(W) * H * (s1 - s0);
    st.rays = rays.load();
    st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rejectedSamples_ += rejected.load();
    return st;
  }
  RenderStats render(const PerspectiveCamera& cam, const RenderOptions& opt) const {
    return render(cam, opt, 0, uint32_t(opt.spp));
  }
  uint64_t rejectedSamples() const { return rejectedSamples_; }

 private:
  // wo: towards the viewer; seed: a per-hit random number for procedural textures (texture.h).
  void makeContext(const SurfaceHit& h, const Vec3& wo, uint32_t seed, ShadingContext& sc) const {
    sc.p = h.p;
    sc.ng = h.ng;
    sc.ns = h.ns;
    sc.uv = h.uv;
    sc.wo = wo;
    sc.geometry = h.geometry;
    sc.rays = &accel_;
    sc.seed = seed;
    sc.triangle = h.primitive;
    sc.dpdu = h.dpdu;
    sc.dpdv = h.dpdv;
    sc.rayDistance = h.t;
    sc.frame = (h.tangent.x != 0 || h.tangent.y != 0 || h.tangent.z != 0) ? Frame::fromNormalTangent(h.ns, h.tangent)
                                                                         : Frame::fromNormal(h.ns);
  }

  const Scene& scene_;
  const Accel& accel_;
  const LightSampler& lights_;
  const Rep& rep_;
  PathTracerConfig cfg_;
  mutable uint64_t rejectedSamples_ = 0;
};

template <class Rep>
void PathTracer<Rep>::tracePixelSample(const PerspectiveCamera& cam, int x, int y, int width, uint64_t seed,
                                       uint32_t s, RenderCounters& ctr) const {
  const size_t pixel = size_t(y) * width + x;
  Sampler sampler(seed, pixel, s);
  Path path;
  rep_.startPath(sampler, path);
  Vec2 jitter = sampler.next2D();
  Vec2 lens = sampler.next2D();
  Ray ray = cam.generate(float(x) + jitter.x, float(y) + jitter.y, lens);

  Spec L, beta, tmp, f;
  rep_.setZero(L, path);
  rep_.setOne(beta, path);
  bool specularBounce = false;
  float prevPdf = 0;  // solid-angle pdf of the BSDF sample that produced `ray`
  Vec3 prevP = ray.o;
  int diffuseBounces = 0;
  const bool useNEE = cfg_.mode != PathMode::Naive && !lights_.empty();
  const bool useHits = cfg_.mode != PathMode::Shadow;
  // A camera ray, or one continuing a purely specular chain from the camera (HydraCore2's "eye
  // ray"): lights with visible="0" are not seen by it (their surfaces are passed through, an
  // invisible sky is black). Every other ray sees them as usual.
  bool eye = true;

  for (int bounce = 0;; ++bounce) {
    SurfaceHit hit;
    ++ctr.rays;
    if (!accel_.intersect(ray, hit, eye)) {
      int env = lights_.environment();
      if (env >= 0 && !(eye && !scene_.lights[env]->visible())) {
        const Light& light = *scene_.lights[env];
        Vec2 uv;
        float pdfL = 0;
        float w = light.evalEscape(ray.d, &uv, &pdfL);
        if (w > 0 && (bounce == 0 || specularBounce || useHits)) {
          float mis = 1;
          if (bounce > 0 && !specularBounce && useNEE)
            mis = cfg_.mode == PathMode::MIS ? powerHeuristic(prevPdf, lights_.pmf(env) * pdfL) : 0.0f;
          if (mis > 0) {
            rep_.emission(env, light, uv, w, path, tmp);
            rep_.addProduct(L, beta, tmp, mis, path);
          }
        }
      }
      break;
    }

    Vec3 wo = -ray.d;
    // Emission from an area light's surface.
    if (hit.light >= 0 && (bounce == 0 || specularBounce || useHits)) {
      const Light& light = *scene_.lights[hit.light];
      Vec2 uv;
      float pdfL = 0;
      float w = light.evalHit(prevP, ray.d, hit.p, hit.ng, hit.lightTriangle, &uv, &pdfL);
      if (w > 0) {
        float mis = 1;
        if (bounce > 0 && !specularBounce && useNEE)
          mis = cfg_.mode == PathMode::MIS ? powerHeuristic(prevPdf, lights_.pmf(hit.light) * pdfL) : 0.0f;
        if (mis > 0) {
          rep_.emission(hit.light, light, uv, w, path, tmp);
          rep_.addProduct(L, beta, tmp, mis, path);
        }
      }
    }
    // Emission of a material that no light represents (a Hydra <emission> without light_id): two-sided,
    // only found by rays (weight 1: it is never light-sampled); with cast_gi = 0 only by paths that
    // have not bounced diffusely yet.
    if (hit.light < 0 && hit.material >= 0 && (bounce == 0 || specularBounce || useHits))
      if (const SpectralParam* e = scene_.materials[hit.material]->emission();
          e && (diffuseBounces == 0 || scene_.materials[hit.material]->emissionCastsGI())) {
        rep_.surfaceEmission(hit.material, *e, hit.uv, path, tmp);
        rep_.addProduct(L, beta, tmp, 1.0f, path);
      }
    if (bounce >= cfg_.maxDepth || hit.material < 0) break;
    const Material& mat = *scene_.materials[hit.material];
    ShadingContext sc;
    makeContext(hit, wo, hashSeed(seed, pixel, s, uint32_t(bounce)), sc);
    applyNormalPerturbation(mat, sc);  // bump / normal map (shading_normal.h)
    const uint32_t mflags = mat.flags();

    // Next-event estimation.
    if (useNEE && (mflags & (kDiffuse | kGlossy))) {
      float pmf = 0;
      int li = lights_.sample(sampler.next1D(), &pmf);
      Vec2 ul = sampler.next2D();
      LightSample ls;
      if (li >= 0 && pmf > 0 && scene_.lights[li]->sample(hit.p, ul, ls) && ls.pdf > 0 && ls.weight > 0) {
        if (rep_.bsdf(hit.material, mat, sc, wo, ls.wi, nullptr, path, f)) {
          ++ctr.rays;
          if (!accel_.occluded(shadowRay(hit, ls), li, ls.triangle)) {
            float lightPdf = pmf * ls.pdf;
            float mis = 1;
            if (!ls.delta && cfg_.mode == PathMode::MIS) mis = powerHeuristic(lightPdf, mat.pdf(sc, wo, ls.wi));
            const Light& light = *scene_.lights[li];
            rep_.emission(li, light, ls.uv, ls.weight, path, tmp);
            rep_.addProduct3(L, beta, f, tmp, mis / lightPdf, path);
          }
        }
      }
    } else if (useNEE) {
      // keep the sampler dimensions aligned across materials
      sampler.next1D();
      sampler.next2D();
    }

    // BSDF sampling.
    BSDFSample bs;
    float uc = sampler.next1D();
    Vec2 u = sampler.next2D();
    if (!mat.sample(sc, wo, uc, u, rep_.heroLambda(path), bs) || !(bs.pdf > 0)) break;
    // Dispersion: the secondary wavelengths (or, in the Fourier representation, the coefficient
    // vector) are terminated BEFORE this sample's BSDF value is taken, so that the value is only
    // ever evaluated for the wavelength whose direction was sampled (the hero).
    if (bs.wavelengthDependentDirection) rep_.terminateSecondary(path, beta);
    if (!rep_.bsdf(hit.material, mat, sc, wo, bs.wi, &bs, path, f)) break;
    rep_.mulScale(beta, f, 1.0f / bs.pdf, path);
    specularBounce = (bs.flags & kSpecular) != 0;
    eye = eye && specularBounce;
    prevPdf = bs.pdf;
    prevP = hit.p;
    if (bs.flags & kDiffuse)
      if (++diffuseBounces > cfg_.maxDiffuse) break;

    if (bounce + 1 >= cfg_.rrStart) {
      float q = std::min(0.95f, rep_.rrValue(beta, path));
      if (!(q > 0) || sampler.next1D() >= q) break;
      rep_.scale(beta, 1.0f / q, path);
    }
    ray.o = offsetRayOrigin(hit.p, hit.pError, hit.ng, bs.wi);
    ray.d = bs.wi;
    ray.tmin = 0;
    ray.tmax = 1e30f;
  }
  rep_.splat(pixel, L, path, ctr);
}

}  // namespace hf
