// Robust spawning of secondary rays (pbrt-v4's approach, Pharr, Jakob & Humphreys, "Physically
// Based Rendering" 4th ed., §6.8): every computed surface point carries a conservative bound on
// its floating-point error (per component, absolute); a ray leaving the surface starts just
// outside that error box, along the geometric normal, on the side it leaves towards. Such an
// origin is never behind the surface it left, at any distance from the world origin and at any
// angle, and no constant epsilon is involved.
//
// A ray towards a point on another surface (a shadow ray to an area light sample) is offset at
// both ends (spawnRayTo): it ends just outside the target's error box, on the origin's side, and
// is parametrised so that t = 1 is that end point. The target's own primitive is in addition
// ignored by identity (Accel::occluded), so the light never occludes its own sample.
#pragma once
#include <cmath>
#include <cstring>
#include <limits>

#include "hydra_core/base/math.h"

namespace hf {

// γ(n) = n·u / (1 − n·u), u = 2⁻²⁴ (unit roundoff of float): bound of the relative error of n
// successive float operations (Higham).
constexpr float errorGamma(int n) {
  constexpr float u = std::numeric_limits<float>::epsilon() * 0.5f;
  return (n * u) / (1 - n * u);
}

inline float nextFloatUp(float v) {
  if (std::isinf(v) && v > 0) return v;
  if (v == -0.0f) v = 0.0f;
  uint32_t b;
  std::memcpy(&b, &v, 4);
  b = v >= 0 ? b + 1 : b - 1;
  std::memcpy(&v, &b, 4);
  return v;
}
inline float nextFloatDown(float v) {
  if (std::isinf(v) && v < 0) return v;
  if (v == 0.0f) v = -0.0f;
  uint32_t b;
  std::memcpy(&b, &v, 4);
  b = v > 0 ? b - 1 : b + 1;
  std::memcpy(&v, &b, 4);
  return v;
}

// Absolute error bound of p = b0·p0 + b1·p1 + b2·p2 (barycentric interpolation in float).
inline Vec3 barycentricError(const Vec3& p0, const Vec3& p1, const Vec3& p2, float b0, float b1, float b2) {
  auto a = [](const Vec3& v, float s) { return Vec3(std::abs(v.x * s), std::abs(v.y * s), std::abs(v.z * s)); };
  return (a(p0, b0) + a(p1, b1) + a(p2, b2)) * errorGamma(7);
}

// Origin of a ray leaving the point p (error bound pErr) of a surface with geometric normal n
// (unit) in direction w: p moved along ±n by the projection of the error box onto n, then
// rounded away from p. (Always in line: GCC kept it out of line in the larger path-tracer
// instantiations, where a call per ray costs more than its few instructions.)
[[gnu::always_inline]] inline Vec3 offsetRayOrigin(const Vec3& p, const Vec3& pErr, const Vec3& n, const Vec3& w) {
  float d = std::abs(n.x) * pErr.x + std::abs(n.y) * pErr.y + std::abs(n.z) * pErr.z;
  Vec3 offset = n * d;
  if (dot(w, n) < 0) offset = -offset;
  Vec3 po = p + offset;
  for (int i = 0; i < 3; ++i) {
    if (offset[i] > 0) po[i] = nextFloatUp(po[i]);
    else if (offset[i] < 0) po[i] = nextFloatDown(po[i]);
  }
  return po;
}

// A segment from surface point p (error pErr, normal n) to surface point q (error qErr, normal
// nq), both ends offset: origin o, direction d = end − o (not unit), the end at t = 1.
struct Segment {
  Vec3 o, d;
};
inline Segment spawnRayTo(const Vec3& p, const Vec3& pErr, const Vec3& n, const Vec3& q, const Vec3& qErr,
                          const Vec3& nq) {
  Segment s;
  s.o = offsetRayOrigin(p, pErr, n, q - p);
  Vec3 end = offsetRayOrigin(q, qErr, nq, s.o - q);
  s.d = end - s.o;
  return s;
}

}  // namespace hf
