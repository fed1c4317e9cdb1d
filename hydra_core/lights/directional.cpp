// Hydra directional light (type="directional"): a delta direction along the instance_light
// matrix's local −Y. Irradiance on a surface facing the light = emission() · multiplier
// (LightSample::weight = multiplier, pdf 1, dist = infinity). Hydra's soft-shadow settings
// (<size inner_radius outer_radius/>, <angle_radius>, <shadow_softness>) are read and ignored.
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
    lights::attrFloat(in, "size", "inner_radius", 0);
    lights::attrFloat(in, "size", "outer_radius", 0);
    in.getFloat("angle_radius", 0);
    in.getFloat("shadow_softness", 0);
    dir_ = normalize(in.matrix().vector(Vec3(0, -1, 0)));
    if (!(length(dir_) > 0)) fail(in.loc(), "directional light '" + in.name() + "' has a degenerate matrix");
  }
  std::string typeName() const override { return "directional"; }
  bool isDelta() const override { return true; }
  void preprocess(const Vec3& c, float r) override { radius_ = r; }
  bool sample(const Vec3& p, Vec2 u, LightSample& s) const override {
    s.wi = -dir_;
    s.dist = std::numeric_limits<float>::infinity();
    s.pdf = 1;
    s.weight = mult_;
    s.uv = {};
    s.delta = true;
    return mult_ > 0;
  }
  float power() const override { return mult_ * emission().average() * kPi * radius_ * radius_; }

 private:
  float mult_ = 1;
  Vec3 dir_{0, -1, 0};
  float radius_ = 1;
};

}  // namespace

HF_REGISTER_LIGHT(DirectionalLight, "directional", "delta directional light along the instance's local -Y");

}  // namespace hf
