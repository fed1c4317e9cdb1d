#include "materials/microfacet.h"

#include <algorithm>
#include <cmath>

namespace hf {

GGX::GGX(float alphaX, float alphaY) {
  ax_ = std::clamp(alphaX, 0.0f, 1.0f);
  ay_ = std::clamp(alphaY, 0.0f, 1.0f);
  if (!effectivelySmooth()) {
    ax_ = std::max(ax_, kMinAlpha);
    ay_ = std::max(ay_, kMinAlpha);
  }
}

float GGX::D(const Vec3& m) const {
  if (!(m.z > 0)) return 0.0f;
  float x = m.x / ax_, y = m.y / ay_;
  float d = x * x + y * y + m.z * m.z;
  float v = 1.0f / (kPi * ax_ * ay_ * d * d);
  return std::isfinite(v) ? v : 0.0f;
}

float GGX::s(const Vec3& w) const {
  float x = ax_ * w.x, y = ay_ * w.y;
  return std::sqrt(w.z * w.z + x * x + y * y);
}

float GGX::Lambda(const Vec3& w) const {
  float z = std::abs(w.z);
  if (!(z > 0)) return INFINITY;
  return 0.5f * (s(w) - z) / z;
}

float GGX::G1(const Vec3& w) const {
  float z = std::abs(w.z);
  float d = z + s(w);
  return d > 0 ? 2.0f * z / d : 0.0f;
}

float GGX::G2(const Vec3& wo, const Vec3& wi) const {
  float zo = std::abs(wo.z), zi = std::abs(wi.z);
  float d = s(wo) * zi + s(wi) * zo;
  return d > 0 ? 2.0f * zo * zi / d : 0.0f;
}

Vec3 GGX::sampleVisibleNormal(const Vec3& wo, Vec2 u) const {
  // Stretch the view vector to the unit-roughness configuration.
  Vec3 vh = normalize(Vec3(ax_ * wo.x, ay_ * wo.y, std::max(wo.z, 0.0f)));
  float lensq = vh.x * vh.x + vh.y * vh.y;
  Vec3 t1 = lensq > 1e-14f ? Vec3(-vh.y, vh.x, 0.0f) / std::sqrt(lensq) : Vec3(1.0f, 0.0f, 0.0f);
  Vec3 t2 = cross(vh, t1);
  // Uniform point on the disk, warped onto the visible half of the projected hemisphere.
  float r = std::sqrt(std::max(0.0f, u.x));
  float phi = 2.0f * kPi * u.y;
  float p1 = r * std::cos(phi), p2 = r * std::sin(phi);
  float sBlend = 0.5f * (1.0f + vh.z);
  p2 = (1.0f - sBlend) * safeSqrt(1.0f - p1 * p1) + sBlend * p2;
  Vec3 nh = t1 * p1 + t2 * p2 + vh * safeSqrt(1.0f - p1 * p1 - p2 * p2);
  // Unstretch.
  return normalize(Vec3(ax_ * nh.x, ay_ * nh.y, std::max(1e-7f, nh.z)));
}

float GGX::visibleNormalPdf(const Vec3& wo, const Vec3& m) const {
  if (!(wo.z > 0)) return 0.0f;
  float c = dot(wo, m);
  if (!(c > 0)) return 0.0f;
  // G1(wo) / wo.z = 2 / (wo.z + s(wo))
  return 2.0f * c * D(m) / (wo.z + s(wo));
}

float GGX::reflectionPdf(const Vec3& wo, const Vec3& wi) const {
  if (!(wo.z > 0) || !(wi.z > 0)) return 0.0f;
  Vec3 m = halfVector(wo, wi);
  float v = D(m) / (2.0f * (wo.z + s(wo)));
  return std::isfinite(v) ? v : 0.0f;
}

float GGX::reflectionTerm(const Vec3& wo, const Vec3& wi) const {
  if (!(wo.z > 0) || !(wi.z > 0)) return 0.0f;
  Vec3 m = halfVector(wo, wi);
  // D G2 / (4 zo) with G2 = 2 zo zi / (s(o) zi + s(i) zo)  ->  D zi / (2 (s(o) zi + s(i) zo))
  float den = 2.0f * (s(wo) * wi.z + s(wi) * wo.z);
  if (!(den > 0)) return 0.0f;
  float v = D(m) * wi.z / den;
  return std::isfinite(v) ? v : 0.0f;
}

Vec3 halfVector(const Vec3& wo, const Vec3& wi) {
  Vec3 h = wo + wi;
  float l = length(h);
  if (!(l > 1e-12f) || !std::isfinite(l)) return {0.0f, 0.0f, 1.0f};
  return h / l;
}

}  // namespace hf
