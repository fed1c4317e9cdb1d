// The normalised power-cosine lobe (n + 1)/(2π) cos^n α around a unit axis r: Phong reflection
// (phong_lobe.cpp) and the glossy straight-through transmission of thin glass.
#pragma once
#include <algorithm>
#include <cmath>

#include "hydra_core/base/math.h"

namespace hf {

// Unit direction with cos α = u.x^(1/(n+1)) around r (sin² α = 1 − u^(2/(n+1)) via expm1, exact
// for the huge exponents of nearly mirror-like glossiness).
inline Vec3 samplePowerCosine(const Vec3& r, float n, Vec2 u) {
  const float lu = std::log(std::max(u.x, 1e-30f));
  const float c = std::exp(lu / (n + 1.0f));
  const float s = std::sqrt(std::min(1.0f, std::max(0.0f, -std::expm1(2.0f * lu / (n + 1.0f)))));
  const float phi = 2.0f * kPi * u.y;
  const Frame f = Frame::fromNormal(r);
  return normalize(f.s * (s * std::cos(phi)) + f.t * (s * std::sin(phi)) + r * c);
}

// Solid-angle density of samplePowerCosine at cos α (0 behind the axis).
inline float powerCosinePdf(float cosAlpha, float n) {
  if (!(cosAlpha > 0)) return 0.0f;
  const float v = (n + 1.0f) / (2.0f * kPi) * std::pow(std::min(cosAlpha, 1.0f), n);
  return std::isfinite(v) ? v : 0.0f;
}

}  // namespace hf
