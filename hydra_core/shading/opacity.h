// Cut-out opacity ("alpha test") of a surface. A material that has one returns it from
// Material::opacity(); the ray tracer (hydra_core/geometry/accel.cpp, Embree filter functions attached only
// to the geometries that use such a material, so surfaces without one cost nothing) evaluates it
// at every candidate hit, for camera, bounce and shadow rays alike, before anything is shaded. A
// rejected candidate is as if the triangle were not there: the ray continues to the next surface.
//
//   value(uv) = factor · channel(texture(uv))      (no texture: value = factor)
//   channel:   MaxRGB = max(r, g, b) of the (gamma-decoded) texel, as HydraCore2 reads <opacity>;
//              Alpha  = the texel's alpha (glTF baseColor alpha).
//   Cutoff:     the hit counts where value >= cutoff (HydraCore2 smooth="0" with cutoff 0.5,
//               glTF alphaMode MASK with alphaCutoff).
//   Stochastic: the hit counts with probability value (HydraCore2 smooth="1", glTF BLEND). This is
//               the unbiased estimator of fractional transmission 1 − value: HydraCore2 multiplies
//               shadow rays by (1 − value) and picks camera/bounce hits at random; here shadow
//               rays are decided at random too, which has the same expectation. The uniform
//               number is a hash of the ray (origin, direction) and of the candidate (geometry,
//               triangle): the image for a seed stays deterministic and independent of the thread
//               count and of Embree's traversal order, and no sampler dimension is consumed.
//   shadows = false: the surface never blocks a shadow ray (HydraCore2 skip_shadow) but is still
//               seen by camera and bounce rays.
#pragma once
#include <cstdint>

#include "hydra_core/base/math.h"
#include "hydra_core/shading/texture.h"

namespace hf {

struct OpacityMask {
  enum class Mode { Cutoff, Stochastic };
  enum class Channel { MaxRGB, Alpha };
  Mode mode = Mode::Cutoff;
  Channel channel = Channel::MaxRGB;
  float factor = 1.0f;
  float cutoff = 0.5f;
  bool shadows = true;
  bool hasTexture = false;
  TextureRef texture;

  void setTexture(const TextureRef& t) {
    texture = t;
    hasTexture = t.texture != nullptr;
  }
  // Opacity in [0, 1] at the texture coordinates uv.
  float value(Vec2 uv) const {
    float v = factor;
    if (hasTexture) {
      Vec4 t = texture.sample(uv);
      v *= channel == Channel::Alpha ? t.w : std::max(t.x, std::max(t.y, t.z));
    }
    return std::isfinite(v) ? clampv(v, 0.0f, 1.0f) : 0.0f;
  }
  // Whether a candidate hit at uv counts; u is a uniform number in [0, 1) (Stochastic mode).
  bool blocks(Vec2 uv, float u) const {
    float v = value(uv);
    return mode == Mode::Cutoff ? v >= cutoff : u < v;
  }
  // True when the mask can never reject a hit (then no filter is needed).
  bool alwaysOpaque() const {
    return shadows && !hasTexture && (mode == Mode::Cutoff ? factor >= cutoff : factor >= 1.0f);
  }
};

// The uniform number of a candidate hit for stochastic opacity: a hash of the ray and the candidate.
float opacityHash(const Vec3& org, const Vec3& dir, uint32_t geometry, uint32_t primitive);

}  // namespace hf
