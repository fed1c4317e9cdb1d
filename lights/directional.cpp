// Hydra directional light (type="directional"), as HydraCore2 defines it: light travelling along
// the instance_light matrix's local −Y from its position. Irradiance on a surface facing the light
// = emission() · multiplier · a(p) (LightSample::weight, pdf 1, dist = infinity; docs/math.md (13.4)), where
//   a(p) = 1 for points within <size inner_radius> of the light's axis, 0 beyond outer_radius,
//          smoothstep in between, 0 behind the light's plane (HydraCore2 directLightAttenuation);
//          no <size> (or both radii 0): a = 1 everywhere (an infinite beam);
//   soft shadows: with <angle_radius> (degrees; without it 0.25 · <shadow_softness>) > 0 the
//          direction is drawn uniformly in the cone of that half-angle around the axis (HydraCore2
//          MapSamplesToCone), the irradiance unchanged. Still a delta light for MIS.
#include <cmath>
#include <limits>

#include "light_common.h"

namespace hf {
namespace {

class DirectionalLight : public Light {
 public:
  explicit DirectionalLight(LightInput& in) {
    in.getAttr("", "shape", "point");
    in.getAttr("", "distribution", "directional");
    lights::Emission e = lights::readEmission(in);
    setEmission(e.color);
    mult_ = e.multiplier;
    r1_ = lights::attrFloat(in, "size", "inner_radius", 0);
    r2_ = lights::attrFloat(in, "size", "outer_radius", 0);
    if (!(r1_ >= 0 && r2_ >= 0)) fail(in.loc("size"), "directional light radii must not be negative");
    const float soft = in.getFloat("shadow_softness", 0);
    const float angle = in.has("angle_radius") ? in.getFloat("angle_radius", 0) : 0.25f * soft;
    if (!(angle >= 0 && angle < 90)) fail(in.loc("angle_radius"), "directional light angle_radius must be in [0, 90) degrees");
    cosAlpha_ = angle > 1e-5f ? std::cos(angle * kPi / 180.0f) : 1.0f;
    dir_ = normalize(in.matrix().vector(Vec3(0, -1, 0)));
    pos_ = in.matrix().point(Vec3(0.0f));
    if (!(length(dir_) > 0)) fail(in.loc(), "directional light '" + in.name() + "' has a degenerate matrix");
    frame_ = Frame::fromNormal(dir_);
  }
  // HydraCore2's beam attenuation at p.
  float attenuation(const Vec3& p) const {
    if (!(std::max(r1_, r2_) > 0)) return 1.0f;
    const Vec3 d = p - pos_;
    const float along = dot(d, dir_);
    if (!(along > 0)) return 0.0f;
    const float dist = length(d - dir_ * along);  // distance from the axis
    const float lo = std::min(r1_, r2_), hi = std::max(r1_, r2_);
    if (dist <= lo) return 1.0f;
    if (dist >= hi) return 0.0f;
    const float t = (dist - hi) / (lo - hi);
    return t * t * (3 - 2 * t);
  }
  std::string typeName() const override { return "directional"; }
  bool isDelta() const override { return true; }
  void preprocess(const Vec3& c, float r) override { radius_ = r; }
  bool sample(const Vec3& p, Vec2 u, LightSample& s) const override {
    Vec3 d = dir_;
    if (cosAlpha_ < 1.0f) {  // uniform in the cone around the axis
      const float c = 1.0f - u.x * (1.0f - cosAlpha_), sn = std::sqrt(std::max(0.0f, 1.0f - c * c));
      const float ph = 2.0f * kPi * u.y;
      d = frame_.toWorld(Vec3(sn * std::cos(ph), sn * std::sin(ph), c));
    }
    const float a = attenuation(p);
    s.wi = -d;
    s.dist = std::numeric_limits<float>::infinity();
    s.pdf = 1;
    s.weight = mult_ * a;
    s.uv = {};
    s.delta = true;
    return s.weight > 0;
  }
  float power() const override {
    const float r = std::max(r1_, r2_) > 0 ? std::min(radius_, 0.5f * (r1_ + r2_)) : radius_;
    return mult_ * emission().average() * kPi * r * r;
  }

 private:
  float mult_ = 1;
  Vec3 dir_{0, -1, 0}, pos_;
  Frame frame_;
  float r1_ = 0, r2_ = 0, cosAlpha_ = 1;
  float radius_ = 1;
};

}  // namespace

HF_REGISTER_LIGHT(DirectionalLight, "directional", "delta directional light along the instance's local -Y");

}  // namespace hf
