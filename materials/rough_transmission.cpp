// Rough dielectric transmission: see rough_transmission.h.
#include "materials/rough_transmission.h"

#include "materials/legacy_glossiness.h"
#include "materials/power_cosine.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>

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

// What eval and pdf share: wo and wi mirrored to wo's side (o, i), the relative index etap, and
// which term applies: the reflection under total internal reflection (i above, and the half vector
// cannot refract), or the refraction through the generalised half vector m (m.z > 0, o·m > 0 > i·m).
struct PairGeometry {
  enum Kind { None, Reflection, Refraction } kind = None;
  Vec3 o, i, m;
  float etap = 1, om = 0, im = 0;
};
inline PairGeometry pairGeometry(const Vec3& wo, const Vec3& wi, float eta) {
  PairGeometry g;
  if (!(wo.z != 0) || !(wi.z != 0)) return g;
  const float sgn = wo.z > 0 ? 1.0f : -1.0f;
  g.o = Vec3(wo.x, wo.y, wo.z * sgn);
  g.i = Vec3(wi.x, wi.y, wi.z * sgn);
  g.etap = wo.z > 0 ? eta : 1.0f / eta;
  const Vec3 &o = g.o, &i = g.i;
  const float etap = g.etap;
  if (i.z > 0) {  // TIR reflection part: only where the half vector cannot refract
    const Vec3 m = halfVector(o, i);
    const float om = dot(o, m);
    if (!(om > 0) || (1.0f - om * om) / (etap * etap) < 1.0f) return g;
    g.kind = PairGeometry::Reflection;
    return g;
  }
  Vec3 m = o + i * etap;
  const float l = length(m);
  if (!(l > 1e-9f)) return g;
  m = m / l;
  if (m.z < 0) m = -m;
  const float om = dot(o, m), im = dot(i, m);
  if (!(om > 0) || !(im < 0)) return g;
  g.kind = PairGeometry::Refraction;
  g.m = m;
  g.om = om;
  g.im = im;
  return g;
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
  if (smooth()) return 0.0f;
  const PairGeometry g = pairGeometry(wo, wi, eta_);
  if (g.kind == PairGeometry::Reflection) return ggx_.reflectionTerm(g.o, g.i);
  if (g.kind != PairGeometry::Refraction) return 0.0f;
  const float den = g.im + g.om / g.etap;
  const float v =
      ggx_.D(g.m) * ggx_.G2(g.o, g.i) * std::abs(g.im) * g.om / (g.o.z * den * den) / (g.etap * g.etap);
  return std::isfinite(v) && v > 0 ? v : 0.0f;
}

float RoughTransmission::pdf(const Vec3& wo, const Vec3& wi) const {
  if (smooth()) return 0.0f;
  const PairGeometry g = pairGeometry(wo, wi, eta_);
  if (g.kind == PairGeometry::Reflection) return ggx_.reflectionPdf(g.o, g.i);
  if (g.kind != PairGeometry::Refraction) return 0.0f;
  const float den = g.im + g.om / g.etap;
  const float v = ggx_.visibleNormalPdf(g.o, g.m) * std::abs(g.im) / (den * den);
  return std::isfinite(v) && v > 0 ? v : 0.0f;
}

RoughTransmissionAlbedo::RoughTransmissionAlbedo(float eta) : eta_(eta) {
  constexpr int kS = 24;
  for (int side = 0; side < 2; ++side) {
    std::array<float, kN * kN>& t = side == 0 ? out_ : in_;
    for (int j = 0; j < kN; ++j) {
      const float r = float(j) / (kN - 1);
      const float a = std::max(r * r, 2.0f * kDeltaAlpha);  // the smooth end: E = 1 (see below)
      const RoughTransmission rt(eta, a);
      for (int i = 0; i < kN; ++i) {
        const float mu = std::max(2e-3f, float(i) / (kN - 1));
        const Vec3 wo(std::sqrt(1 - mu * mu), 0.0f, side == 0 ? mu : -mu);
        double sum = 0;
        for (int y = 0; y < kS; ++y)
          for (int x = 0; x < kS; ++x) {
            RoughTransmission::Sample s;
            if (!rt.sample(wo, Vec2((x + 0.5f) / kS, (y + 0.5f) / kS), s)) continue;
            sum += double(s.weight) * s.etap * s.etap;
          }
        t[size_t(j) * kN + i] = float(sum / (kS * kS));
      }
    }
    for (int i = 0; i < kN; ++i) t[i] = 1.0f;  // r = 0: the smooth lobe passes everything
  }
}

const RoughTransmissionAlbedo& RoughTransmissionAlbedo::forEta(float eta) {
  static std::mutex mu;
  static std::map<float, std::unique_ptr<RoughTransmissionAlbedo>> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto& p = cache[eta];
  if (!p) p = std::make_unique<RoughTransmissionAlbedo>(eta);
  return *p;
}

float RoughTransmissionAlbedo::albedo(float cosO, float r) const {
  const std::array<float, kN * kN>& t = cosO >= 0 ? out_ : in_;
  const float x = std::clamp(std::abs(cosO), 0.0f, 1.0f) * (kN - 1), y = std::clamp(r, 0.0f, 1.0f) * (kN - 1);
  const int i0 = std::min(int(x), kN - 2), j0 = std::min(int(y), kN - 2);
  const float fx = x - i0, fy = y - j0;
  auto at = [&](int i, int j) { return t[size_t(j) * kN + i]; };
  const float a = at(i0, j0) + fx * (at(i0 + 1, j0) - at(i0, j0));
  const float b = at(i0, j0 + 1) + fx * (at(i0 + 1, j0 + 1) - at(i0, j0 + 1));
  return a + fy * (b - a);
}

float RoughTransmissionAlbedo::compensation(float cosO, float r) const {
  const float e = albedo(cosO, r);
  return e > 0.125f ? 1.0f / e : 8.0f;
}

namespace {
struct ThinPassTable {
  static constexpr int kN = 32, kS = 48;
  std::array<float, kN * kN> t{};
  ThinPassTable() {
    for (int j = 0; j < kN; ++j) {
      const float g = float(j) / (kN - 1);
      const float n = legacy::cosPowerFromGlossiness(g);
      for (int i = 0; i < kN; ++i) {
        const float mu = std::max(2e-3f, float(i) / (kN - 1));
        const Vec3 axis(-std::sqrt(1 - mu * mu), 0.0f, -mu);  // −wo for wo = (sin, 0, mu)
        int pass = 0;
        for (int y = 0; y < kS; ++y)
          for (int x = 0; x < kS; ++x)
            if (samplePowerCosine(axis, n, Vec2((x + 0.5f) / kS, (y + 0.5f) / kS)).z < 0) ++pass;
        t[size_t(j) * kN + i] = n >= legacy::kMaxCosPower ? 1.0f : float(pass) / (kS * kS);
      }
    }
  }
};
}  // namespace

float thinTransmissionPass(float cosO, float glossiness) {
  static const ThinPassTable tab;
  constexpr int kN = ThinPassTable::kN;
  if (glossiness >= 0.99f) return 1.0f;
  const float x = std::clamp(std::abs(cosO), 0.0f, 1.0f) * (kN - 1), y = std::clamp(glossiness, 0.0f, 1.0f) * (kN - 1);
  const int i0 = std::min(int(x), kN - 2), j0 = std::min(int(y), kN - 2);
  const float fx = x - i0, fy = y - j0;
  auto at = [&](int i, int j) { return tab.t[size_t(j) * kN + i]; };
  const float a = at(i0, j0) + fx * (at(i0 + 1, j0) - at(i0, j0));
  const float b = at(i0, j0 + 1) + fx * (at(i0 + 1, j0 + 1) - at(i0, j0 + 1));
  return std::max(a + fy * (b - a), 0.125f);
}

}  // namespace hf
