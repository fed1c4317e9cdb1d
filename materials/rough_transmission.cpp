// Rough dielectric transmission: see rough_transmission.h.
#include "materials/rough_transmission.h"

#include <cmath>

namespace hf {

RoughTransmission::RoughTransmission(float eta, float alpha) : eta_(eta), ggx_(alpha, alpha) {}

namespace {
// Refraction of w (pointing away, on the +z side of m's hemisphere... i.e. w·m > 0) about m with
// relative index etap = η_t/η_i; false at total internal reflection.
bool refractAbout(const Vec3& w, const Vec3& m, float etap, Vec3& t) {
  const float c = dot(w, m);
  const float sin2T = (1.0f - c * c) / (etap * etap);
  if (sin2T >= 1.0f) return false;
  const float cosT = std::sqrt(1.0f - sin2T);
  t = normalize(-w / etap + m * (c / etap - cosT));
  return true;
}
}  // namespace

bool RoughTransmission::smoothSample(const Vec3& wo, float eta, Sample& s) {
  if (!(wo.z != 0) || !std::isfinite(wo.z)) return false;
  const float sgn = wo.z > 0 ? 1.0f : -1.0f;
  const float etap = wo.z > 0 ? eta : 1.0f / eta;
  const Vec3 n(0, 0, sgn);
  Vec3 t;
  s.pdf = 1.0f;
  if (refractAbout(wo, n, etap, t)) {
    s.wi = t;
    s.refracted = true;
    s.etap = etap;
    s.weight = 1.0f / (etap * etap);
  } else {
    s.wi = Vec3(-wo.x, -wo.y, wo.z);
    s.refracted = false;
    s.etap = 1.0f;
    s.weight = 1.0f;
  }
  return true;
}

bool RoughTransmission::sample(const Vec3& wo, Vec2 u, Sample& s) const {
  if (smooth()) return smoothSample(wo, eta_, s);
  if (!(wo.z != 0) || !std::isfinite(wo.z)) return false;
  const float sgn = wo.z > 0 ? 1.0f : -1.0f;
  const Vec3 o(wo.x, wo.y, wo.z * sgn);  // wo on the upper side
  const float etap = wo.z > 0 ? eta_ : 1.0f / eta_;
  const Vec3 m = ggx_.sampleVisibleNormal(o, u);
  const float om = dot(o, m);
  if (!(om > 0)) return false;
  Vec3 i;
  if (refractAbout(o, m, etap, i)) {
    if (!(i.z < 0)) return false;
    s.refracted = true;
    s.etap = etap;
    s.weight = ggx_.G2(o, i) / ggx_.G1(o) / (etap * etap);
  } else {
    i = normalize(m * (2.0f * om) - o);
    if (!(i.z > 0)) return false;
    s.refracted = false;
    s.etap = 1.0f;
    s.weight = ggx_.G2(o, i) / ggx_.G1(o);
  }
  s.wi = Vec3(i.x, i.y, i.z * sgn);
  s.pdf = pdf(wo, s.wi);
  return s.pdf > 0 && std::isfinite(s.pdf) && std::isfinite(s.weight);
}

float RoughTransmission::eval(const Vec3& wo, const Vec3& wi, bool* refracted) const {
  if (refracted) *refracted = wo.z * wi.z < 0;
  if (smooth() || !(wo.z != 0) || !(wi.z != 0)) return 0.0f;
  const float sgn = wo.z > 0 ? 1.0f : -1.0f;
  const Vec3 o(wo.x, wo.y, wo.z * sgn), i(wi.x, wi.y, wi.z * sgn);
  const float etap = wo.z > 0 ? eta_ : 1.0f / eta_;
  if (i.z > 0) {  // TIR reflection part: only where the half vector cannot refract
    const Vec3 m = halfVector(o, i);
    const float om = dot(o, m);
    if (!(om > 0) || (1.0f - om * om) / (etap * etap) < 1.0f) return 0.0f;
    return ggx_.reflectionTerm(o, i);
  }
  Vec3 m = o + i * etap;
  const float l = length(m);
  if (!(l > 1e-9f)) return 0.0f;
  m = m / l;
  if (m.z < 0) m = -m;
  const float om = dot(o, m), im = dot(i, m);
  if (!(om > 0) || !(im < 0)) return 0.0f;
  const float den = im + om / etap;
  const float v = ggx_.D(m) * ggx_.G2(o, i) * std::abs(im) * om / (o.z * den * den) / (etap * etap);
  return std::isfinite(v) && v > 0 ? v : 0.0f;
}

float RoughTransmission::pdf(const Vec3& wo, const Vec3& wi) const {
  if (smooth() || !(wo.z != 0) || !(wi.z != 0)) return 0.0f;
  const float sgn = wo.z > 0 ? 1.0f : -1.0f;
  const Vec3 o(wo.x, wo.y, wo.z * sgn), i(wi.x, wi.y, wi.z * sgn);
  const float etap = wo.z > 0 ? eta_ : 1.0f / eta_;
  if (i.z > 0) {
    const Vec3 m = halfVector(o, i);
    const float om = dot(o, m);
    if (!(om > 0) || (1.0f - om * om) / (etap * etap) < 1.0f) return 0.0f;
    return ggx_.reflectionPdf(o, i);
  }
  Vec3 m = o + i * etap;
  const float l = length(m);
  if (!(l > 1e-9f)) return 0.0f;
  m = m / l;
  if (m.z < 0) m = -m;
  const float om = dot(o, m), im = dot(i, m);
  if (!(om > 0) || !(im < 0)) return 0.0f;
  const float den = im + om / etap;
  const float v = ggx_.visibleNormalPdf(o, m) * std::abs(im) / (den * den);
  return std::isfinite(v) && v > 0 ? v : 0.0f;
}

}  // namespace hf
