// Light plugin interface. A light's emission is a scalar factor (geometry, falloff, IES profile,
// multiplier) times a SpectralParam evaluated at a texture coordinate, so that every spectral
// representation (RGB, sampled wavelengths, Fourier coefficients) can evaluate it in its own domain.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "hydra_core/base/math.h"
#include "hydra_core/base/registry.h"
#include "hydra_core/spectra/spectral_param.h"

namespace hf {

struct LightSample {
  Vec3 wi;          // direction from the shaded point towards the light (unit)
  float dist = 0;   // distance to the sampled point (infinity for directional/sky)
  float pdf = 0;    // solid-angle pdf (delta lights: 1)
  float weight = 0; // scalar emission factor (multiplier, falloff, IES, ...)
  Vec2 uv;          // where emission() is evaluated (textured sky)
  bool delta = false;
  // Area lights: the sampled point on the emitter, its normal (the emitting side), the absolute
  // floating-point error bound of the point (hydra_core/geometry/ray_offset.h) and the index of the
  // triangle of triangles() it lies on; -1 for lights without a surface. The shadow ray ends just
  // before the point and ignores that triangle: a light never occludes its own sample.
  Vec3 p, n, pError;
  int triangle = -1;
};

struct Triangle {
  Vec3 p0, p1, p2;
  Vec3 n0, n1, n2;
  Vec2 uv0, uv1, uv2;
};

class Light {
 public:
  virtual ~Light() = default;
  virtual std::string typeName() const = 0;
  // Scene bounds, for directional and environment lights.
  virtual void preprocess(const Vec3& sceneCenter, float sceneRadius) {}
  virtual bool sample(const Vec3& p, Vec2 u, LightSample& s) const = 0;
  // Area lights: the world-space emitting triangles (added to the scene geometry when no visible
  // mesh instance provides them). Others: empty.
  virtual const std::vector<Triangle>* triangles() const { return nullptr; }
  // A BSDF-sampled ray from p hit this (area) light at point q with geometric normal nq on
  // triangle tri; returns the scalar emission weight towards -wi (0 from the back) and the
  // solid-angle pdf that sample() would have had.
  virtual float evalHit(const Vec3& p, const Vec3& wi, const Vec3& q, const Vec3& nq, int tri, Vec2* uv,
                        float* pdf) const { *pdf = 0; return 0; }
  // Environment lights: emission for an escaped ray; pdf of sample() choosing that direction.
  virtual bool isEnvironment() const { return false; }
  virtual float evalEscape(const Vec3& dir, Vec2* uv, float* pdf) const { *pdf = 0; return 0; }
  virtual bool isDelta() const { return false; }
  // Approximate emitted power (for light selection probabilities).
  virtual float power() const = 0;
  const SpectralParam& emission() const { return emission_; }
  void setEmission(const SpectralParam& e) { emission_ = e; }
  // Hydra's visible="1|0": whether camera rays see the light (its mesh or sky) directly; an
  // invisible light still illuminates. Set by the loader from the <light> attribute.
  bool visible() const { return visible_; }
  void setVisible(bool v) { visible_ = v; }
  // Sky lights: the optional <back> texture that camera rays see instead of the sky (lat-long
  // mapping as the sky's own texture; nullptr if none).
  virtual const TextureRef* backTexture() const { return nullptr; }

 protected:
  SpectralParam emission_;
  bool visible_ = true;
};

// What a light plugin reads: one <light> element of a Hydra XML file, for one instance_light.
// Paths and strictness as in MaterialInput ("" is the <light> element itself).
class LightInput {
 public:
  virtual ~LightInput() = default;
  virtual int id() const = 0;
  virtual const std::string& name() const = 0;
  virtual SourceLoc loc(const std::string& path = "") const = 0;
  virtual bool has(const std::string& path) const = 0;
  virtual float getFloat(const std::string& path, float def) = 0;
  virtual Vec3 getVec3(const std::string& path, const Vec3& def) = 0;
  virtual std::string getAttr(const std::string& path, const std::string& attr, const std::string& def) = 0;
  virtual SpectralParam getSpectral(const std::string& path, const SpectralParam& def, RGBUsage usage) = 0;
  virtual std::shared_ptr<const Texture> getTexture(const std::string& path) = 0;  // <path><texture id/>
  virtual const Mat4& matrix() const = 0;                  // the instance_light matrix
  virtual std::vector<Triangle> meshTriangles() const = 0; // visible mesh instance tied to it (world)
  virtual std::string resolvePath(const std::string& loc) const = 0;  // relative to the scene dir
  // The bytes of a file named like a loc attribute (resolved as resolvePath, through the loader's
  // virtual file system if any); fails with the light's file:line if it cannot be read.
  virtual std::string readFile(const std::string& loc) const = 0;
  // As MaterialInput::unsupported: a located warning (an error under --strict).
  virtual void unsupported(const std::string& path, const std::string& kind, const std::string& whatIsDoneInstead) = 0;
};

using LightRegistry = Registry<Light, LightInput&>;
#define HF_REGISTER_LIGHT(CLASS, NAME, DESC) HF_REGISTER(::hf::LightRegistry, CLASS, NAME, DESC)

}  // namespace hf
