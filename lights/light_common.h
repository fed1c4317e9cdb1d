// Helpers shared by the light plugins in this folder (not part of the public interface).
#pragma once
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "hydra_core/shading/light.h"
#include "hydra_core/geometry/ray_offset.h"

namespace hf::lights {

// <intensity><color val="..."><spectrum id type="ref"/></color><multiplier val="..."/></intensity>.
// The colour is the light's emission() (RGBUsage::Illuminant: RGB (1,1,1) is white with Y = 1;
// a spectrum is used as given); the multiplier (attribute val or node text, default 1) is kept
// separately and goes into every LightSample::weight.
struct Emission {
  SpectralParam color;
  float multiplier = 1;
};
inline Emission readEmission(LightInput& in) {
  Emission e;
  e.color = in.getSpectral("intensity/color", SpectralParam::rgb(Vec3(1.0f), RGBUsage::Illuminant), RGBUsage::Illuminant);
  e.multiplier = in.getFloat("intensity/multiplier", 1.0f);
  // HydraAPI's tex_apply_mode: "multiply" (the texture times the value) is what is done; "replace"
  // (the texture alone) is not implemented for lights.
  if (in.has("intensity/color")) {
    const std::string mode = in.getAttr("intensity/color", "tex_apply_mode", "multiply");
    if (mode == "replace")
      in.unsupported("intensity/color", "light/tex_apply_mode",
                     "tex_apply_mode=\"replace\" of a light's colour is not implemented; the texture is multiplied by the value");
    else if (mode != "multiply")
      fail(in.loc("intensity/color"), "tex_apply_mode '" + mode + "' of <intensity/color>; valid choices are: multiply, replace");
  }
  if (!(e.multiplier >= 0) || !std::isfinite(e.multiplier))
    fail(in.loc("intensity/multiplier"), "light multiplier must be a finite non-negative number");
  return e;
}

// A number for messages ("-30", "0.25").
// An attribute whose value must be one of `choices`: anything else is an error at the attribute's
// element listing the valid values (and the nearest one, for a typo).
inline std::string attrChoice(LightInput& in, const std::string& path, const std::string& attr, const std::string& def,
                              const std::vector<std::string>& choices, const std::string& what) {
  const std::string v = in.getAttr(path, attr, def);
  if (std::find(choices.begin(), choices.end(), v) != choices.end()) return v;
  const std::string near = nearestName(v, choices);
  fail(in.loc(path), what + " '" + in.name() + "': " + attr + "=\"" + v + "\" is not one of: " + joinNames(choices) +
                         (near.empty() ? "" : " (did you mean '" + near + "'?)"));
}

inline std::string number(float v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// A numeric attribute of a light's child element (e.g. <size half_length="0.5"/>), strictly parsed.
inline float attrFloat(LightInput& in, const std::string& path, const std::string& attr, float def) {
  std::string v = in.getAttr(path, attr, "");
  if (v.find_first_not_of(" \t\r\n") == std::string::npos) return def;
  const char* c = v.c_str();
  char* end = nullptr;
  float f = std::strtof(c, &end);
  while (end && *end && std::isspace(static_cast<unsigned char>(*end))) ++end;
  if (end == c || *end != '\0' || !std::isfinite(f))
    fail(in.loc(path), "bad number '" + v + "' for attribute '" + attr + "' of <" + path + ">");
  return f;
}

// Uniform area sampling over a list of world-space triangles (one-sided emitters).
class TriangleSet {
 public:
  void build(std::vector<Triangle> tris) {
    tris_ = std::move(tris);
    normals_.clear();
    cdf_.assign(1, 0.0);
    for (const Triangle& t : tris_) {
      Vec3 c = cross(t.p1 - t.p0, t.p2 - t.p0);
      double a = 0.5 * length(c);
      Vec3 n = normalize(c);
      // Orient the geometric normal like the vertex normals (the emitting side).
      if (dot(n, t.n0 + t.n1 + t.n2) < 0) n = -n;
      normals_.push_back(n);
      cdf_.push_back(cdf_.back() + a);
    }
    area_ = float(cdf_.back());
  }
  const std::vector<Triangle>& triangles() const { return tris_; }
  float area() const { return area_; }
  const Vec3& normal(int i) const { return normals_[i]; }

  // Samples a point proportional to area; returns the triangle index (-1 if there is no area).
  // qErr: the absolute floating-point error bound of q.
  int sample(Vec2 u, Vec3& q, Vec2& uv, Vec3* qErr = nullptr) const {
    if (!(area_ > 0)) return -1;
    double target = double(u.x) * cdf_.back();
    size_t i = std::upper_bound(cdf_.begin() + 1, cdf_.end(), target) - cdf_.begin() - 1;
    i = std::min(i, tris_.size() - 1);
    double a = cdf_[i + 1] - cdf_[i];
    float ux = a > 0 ? float((target - cdf_[i]) / a) : 0.5f;
    ux = std::min(std::max(ux, 0.0f), 0.99999994f);
    float su = std::sqrt(ux);
    float b0 = 1 - su, b1 = u.y * su;  // uniform barycentrics
    const Triangle& t = tris_[i];
    q = t.p0 * b0 + t.p1 * b1 + t.p2 * (1 - b0 - b1);
    if (qErr) *qErr = barycentricError(t.p0, t.p1, t.p2, b0, b1, 1 - b0 - b1);
    uv = t.uv0 * b0 + t.uv1 * b1 + t.uv2 * (1 - b0 - b1);
    return int(i);
  }
  // Texture coordinate of point q on triangle i (barycentric interpolation).
  Vec2 uvAt(int i, const Vec3& q) const {
    const Triangle& t = tris_[i];
    Vec3 e1 = t.p1 - t.p0, e2 = t.p2 - t.p0, d = q - t.p0;
    float d11 = dot(e1, e1), d12 = dot(e1, e2), d22 = dot(e2, e2), d1 = dot(d, e1), d2 = dot(d, e2);
    float den = d11 * d22 - d12 * d12;
    if (!(std::abs(den) > 0)) return t.uv0;
    float b1 = (d22 * d1 - d12 * d2) / den, b2 = (d11 * d2 - d12 * d1) / den;
    return t.uv0 * (1 - b1 - b2) + t.uv1 * b1 + t.uv2 * b2;
  }

 private:
  std::vector<Triangle> tris_;
  std::vector<Vec3> normals_;
  std::vector<double> cdf_;
  float area_ = 0;
};

inline Vec3 uniformSphere(Vec2 u) {
  float z = 1 - 2 * u.x;
  float r = std::sqrt(std::max(0.0f, 1 - z * z));
  float phi = 2 * kPi * u.y;
  return {r * std::cos(phi), z, r * std::sin(phi)};
}

// Inverse of the rotation/scale part of an affine matrix (for directions into a light's frame).
inline Mat4 inverse3(const Mat4& m) {
  float d = m.det3();
  Mat4 r;
  if (!(std::abs(d) > 0)) return r;
  const float* a = m.m;
  float inv = 1.0f / d;
  r.m[0] = (a[5] * a[10] - a[6] * a[9]) * inv;
  r.m[1] = (a[2] * a[9] - a[1] * a[10]) * inv;
  r.m[2] = (a[1] * a[6] - a[2] * a[5]) * inv;
  r.m[4] = (a[6] * a[8] - a[4] * a[10]) * inv;
  r.m[5] = (a[0] * a[10] - a[2] * a[8]) * inv;
  r.m[6] = (a[2] * a[4] - a[0] * a[6]) * inv;
  r.m[8] = (a[4] * a[9] - a[5] * a[8]) * inv;
  r.m[9] = (a[1] * a[8] - a[0] * a[9]) * inv;
  r.m[10] = (a[0] * a[5] - a[1] * a[4]) * inv;
  r.m[3] = r.m[7] = r.m[11] = 0;
  return r;
}

}  // namespace hf::lights
