// Beckmann distribution (beckmann.h) and the legacy brdf_type="beckmann" lobe: alpha from the
// glossiness as HydraCore2 maps it (legacy_glossiness.h), anisotropic along the shading tangent.
#include "materials/beckmann.h"

#include <algorithm>
#include <cmath>

#include "materials/glossy_lobe.h"
#include "materials/legacy_glossiness.h"
#include "materials/microfacet.h"

namespace hf {

Beckmann::Beckmann(float alphaX, float alphaY)
    : ax_(std::clamp(alphaX, kMinAlpha, 4.0f)), ay_(std::clamp(alphaY, kMinAlpha, 4.0f)) {}

float Beckmann::D(const Vec3& m) const {
  if (!(m.z > 0)) return 0.0f;
  const float z2 = m.z * m.z;
  const float e = (m.x * m.x / (ax_ * ax_) + m.y * m.y / (ay_ * ay_)) / z2;
  const float v = std::exp(-e) / (kPi * ax_ * ay_ * z2 * z2);
  return std::isfinite(v) ? v : 0.0f;
}

float Beckmann::Lambda(const Vec3& w) const {
  const float z = std::abs(w.z);
  const float s2 = w.x * w.x + w.y * w.y;
  if (!(s2 > 0)) return 0.0f;
  if (!(z > 0)) return INFINITY;
  // α(w) tan θ = √(ax² wx² + ay² wy²) / |wz|
  const float at = std::sqrt(ax_ * ax_ * w.x * w.x + ay_ * ay_ * w.y * w.y) / z;
  const float a = 1.0f / at;
  if (a > 8.0f) return 0.0f;  // Λ < 1e-29
  const float v = 0.5f * (std::erf(a) - 1.0f) + std::exp(-a * a) / (2.0f * a * 1.7724538509f);
  return std::max(0.0f, v);
}

Vec3 Beckmann::sampleNormal(Vec2 u) const {
  const float l = -std::log1p(-std::min(u.x, 0.99999994f));
  float phi;
  if (ax_ == ay_) {
    phi = 2.0f * kPi * u.y;
  } else {
    phi = std::atan(ay_ / ax_ * std::tan(2.0f * kPi * u.y + 0.5f * kPi));
    if (u.y > 0.5f) phi += kPi;
  }
  const float c = std::cos(phi), s = std::sin(phi);
  const float tan2 = l / (c * c / (ax_ * ax_) + s * s / (ay_ * ay_));
  const float cosT = 1.0f / std::sqrt(1.0f + tan2);
  const float sinT = safeSqrt(1.0f - cosT * cosT);
  return Vec3(sinT * c, sinT * s, cosT);
}

float Beckmann::reflectionTerm(const Vec3& wo, const Vec3& wi) const {
  if (!(wo.z > 0) || !(wi.z > 0)) return 0.0f;
  const Vec3 m = halfVector(wo, wi);
  const float v = D(m) * G2(wo, wi) / (4.0f * wo.z);
  return std::isfinite(v) ? v : 0.0f;
}

float Beckmann::reflectionPdf(const Vec3& wo, const Vec3& wi) const {
  if (!(wo.z > 0) || !(wi.z > 0)) return 0.0f;
  const Vec3 m = halfVector(wo, wi);
  const float om = dot(wo, m);
  if (!(om > 0)) return 0.0f;
  const float v = D(m) * m.z / (4.0f * om);
  return std::isfinite(v) ? v : 0.0f;
}

bool Beckmann::sampleReflection(const Vec3& wo, Vec2 u, Vec3& wi) const {
  if (!(wo.z > 0)) return false;
  const Vec3 m = sampleNormal(u);
  const float om = dot(wo, m);
  if (!(om > 0)) return false;
  wi = normalize(m * (2.0f * om) - wo);
  return wi.z > 0;
}

namespace {

class BeckmannLobe final : public MicrofacetGlossyLobe<BeckmannLobe> {
 public:
  bool anisotropic() const override { return true; }
  static Beckmann dist(const GlossyParams& p) {
    float ax, ay;
    legacy::beckmannAlphas(p.glossiness, p.anisotropy, ax, ay);
    return Beckmann(ax, ay);
  }
};

}  // namespace

HF_REGISTER_GLOSSY_LOBE(BeckmannLobe, "beckmann", "anisotropic Beckmann microfacet reflection (pbrt-v3 roughness mapping)");

}  // namespace hf
