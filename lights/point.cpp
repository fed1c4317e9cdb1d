// Hydra point light (type="point"): radiant intensity I(ω) = emission() · multiplier · f(ω), so
// the irradiance at distance d is I cosθ / d². LightSample::weight = multiplier · f(ω) / d², pdf 1
// (docs/math.md (13.2), (13.3)).
// distribution (the light's local frame = instance_light matrix; the axis is local −Y):
//   uniform | omni:   f = 1;
//   spot:             f = smoothstep(cos(outer/2), cos(inner/2), cos θ) with the full cone angles
//                     outer = max(falloff_angle, falloff_angle2), inner = min(...) (degrees);
//   diffuse | lambert (and any other value HydraCore3 treats as Lambertian): f = max(0, cos θ);
//   ies:              f = the IES profile (normalised to max 1) of <ies loc matrix point_area/>;
//                     θ from local −Y (nadir), φ = atan2(z, x) in the frame instance · ies matrix.
#include <cmath>

#include "scene_io/hydra/ies.h"
#include "light_common.h"

namespace hf {
namespace {

class PointLight : public Light {
 public:
  enum Dist { Omni, Spot, Lambert, Ies };

  explicit PointLight(LightInput& in) {
    in.getAttr("", "shape", "point");
    // HydraAPI's point-light distributions ("diffuse": a Lambertian, cosine-weighted emitter).
    const std::string d = lights::attrChoice(in, "", "distribution", "uniform",
                                             {"uniform", "omni", "spot", "ies", "diffuse"}, "point light");
    lights::Emission e = lights::readEmission(in);
    setEmission(e.color);
    mult_ = e.multiplier;
    // The 3ds Max exporter writes <size radius half_length half_width/> for point lights too; a
    // point light has no size (HydraCore2 and HydraCore3 do not read it): read and ignored.
    if (in.has("size"))
      for (const char* a : {"radius", "half_length", "half_width"}) lights::attrFloat(in, "size", a, 0.0f);
    const Mat4& M = in.matrix();
    pos_ = M.point(Vec3(0.0f));
    Mat4 frame = M;
    if (d == "uniform" || d == "omni") {
      dist_ = Omni;
    } else if (d == "spot") {
      dist_ = Spot;
      float a1 = in.getFloat("falloff_angle", 90), a2 = in.getFloat("falloff_angle2", 90);
      for (const char* name : {"falloff_angle", "falloff_angle2"}) {
        float a = std::string(name) == "falloff_angle" ? a1 : a2;
        if (!(a > 0 && a <= 360))
          fail(in.loc(name), std::string("spot ") + name + " must be in (0, 360] degrees, got " + lights::number(a));
      }
      float outer = std::max(a1, a2), inner = std::min(a1, a2);
      cosOuter_ = std::cos(0.5f * outer * kPi / 180);
      cosInner_ = std::cos(0.5f * inner * kPi / 180);
    } else if (d == "ies") {
      dist_ = Ies;
    } else {
      dist_ = Lambert;
    }
    if (in.has("ies") || dist_ == Ies) {
      if (!in.has("ies")) fail(in.loc(), "point light '" + in.name() + "' with distribution=\"ies\" needs an <ies loc=.../> element");
      std::string loc = in.getAttr("ies", "loc", "");
      in.getAttr("ies", "data", "");  // the exporter's original path (informational)
      pointArea_ = in.getAttr("ies", "point_area", "0") != "0";
      if (loc.empty()) fail(in.loc("ies"), "<ies> needs a loc attribute (the .ies file)");
      std::string path = in.resolvePath(loc);
      ies_ = parseIes(in.readFile(loc), path);
      std::string m = in.getAttr("ies", "matrix", "");
      if (!m.empty()) {
        Mat4 im;
        std::vector<float> v;
        const char* c = m.c_str();
        char* end = nullptr;
        for (;;) {
          float f = std::strtof(c, &end);
          if (end == c) break;
          v.push_back(f);
          c = end;
        }
        while (*c && std::isspace(static_cast<unsigned char>(*c))) ++c;
        if (v.size() != 16 || *c) fail(in.loc("ies"), "<ies matrix> must be 16 numbers (row-major 4x4)");
        std::copy(v.begin(), v.end(), im.m);
        frame = M * im;
      }
      dist_ = Ies;
      iesIntegral_ = ies_.integral();
    }
    toLocal_ = lights::inverse3(frame);
    axis_ = normalize(frame.vector(Vec3(0, -1, 0)));
  }

  std::string typeName() const override { return "point"; }
  bool isDelta() const override { return true; }

  // Profile factor for the direction w leaving the light (world space, unit).
  float profile(const Vec3& w) const {
    switch (dist_) {
      case Omni: return 1;
      case Lambert: return std::max(0.0f, dot(w, axis_));
      case Spot: {
        float c = dot(w, axis_);
        if (c <= cosOuter_) return 0;
        if (c >= cosInner_) return 1;
        float t = (c - cosOuter_) / std::max(1e-7f, cosInner_ - cosOuter_);
        return t * t * (3 - 2 * t);
      }
      case Ies: {
        Vec3 l = normalize(toLocal_.vector(w));
        float theta = std::acos(clampv(-l.y, -1.0f, 1.0f)) * 180 / kPi;
        float phi = std::atan2(l.z, l.x) * 180 / kPi;
        if (phi < 0) phi += 360;
        return ies_.eval(theta, phi);
      }
    }
    return 0;
  }

  bool sample(const Vec3& p, Vec2 u, LightSample& s) const override {
    Vec3 d = pos_ - p;
    float d2 = dot(d, d);
    if (!(d2 > 0)) return false;
    float dist = std::sqrt(d2);
    s.wi = d / dist;
    s.dist = dist;
    s.pdf = 1;
    s.delta = true;
    s.uv = {};
    s.weight = mult_ * profile(-s.wi) / d2;
    return s.weight > 0 && std::isfinite(s.weight);
  }

  float power() const override {
    float avg = mult_ * emission().average();
    switch (dist_) {
      case Omni: return 4 * kPi * avg;
      case Lambert: return kPi * avg;
      case Spot: return 2 * kPi * (1 - 0.5f * (cosInner_ + cosOuter_)) * avg;
      case Ies: return iesIntegral_ * avg;
    }
    return 0;
  }

  const Vec3& position() const { return pos_; }

 private:
  Dist dist_ = Omni;
  float mult_ = 1;
  Vec3 pos_, axis_{0, -1, 0};
  Mat4 toLocal_;
  float cosOuter_ = 0, cosInner_ = 1;
  IesProfile ies_;
  float iesIntegral_ = 0;
  bool pointArea_ = false;
};

}  // namespace

HF_REGISTER_LIGHT(PointLight, "point", "point light: uniform/omni, spot, Lambertian or IES profile");

}  // namespace hf
