// Diffuse transmission (the legacy material's <translucency>): a Lambertian lobe on the other side
// of the surface, spectrally flat (the caller multiplies by the colour),
//   f |cos θi| = |cos θi| / π   for wi on the opposite side of wo, 0 on wo's side,
// sampled cosine-weighted on the opposite hemisphere. Reciprocal; a white lobe transmits exactly 1.
// Local frame (z = normal); either side.
#pragma once
#include <cmath>

#include "hydra_core/base/math.h"
#include "hydra_core/sampling/sampler.h"

namespace hf {

struct DiffuseTransmission {
  static float eval(const Vec3& wo, const Vec3& wi) {
    return (wo.z * wi.z < 0) ? std::abs(wi.z) * kInvPi : 0.0f;
  }
  static float pdf(const Vec3& wo, const Vec3& wi) { return eval(wo, wi); }
  static bool sample(const Vec3& wo, Vec2 u, Vec3& wi) {
    if (!(wo.z != 0) || !std::isfinite(wo.z)) return false;
    Vec3 l = sampleCosineHemisphere(u);
    wi = Vec3(l.x, l.y, wo.z > 0 ? -l.z : l.z);
    return l.z > 0;
  }
};

}  // namespace hf
