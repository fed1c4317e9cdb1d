// docs/examples/example_light.cpp: a light plugin, "constant_direction" (a delta light along the
// instance_light matrix's local -Y, no falloff).
#include <limits>

#include "lights/light_common.h"

namespace hf {
namespace {

class ConstantDirectionLight : public Light {
 public:
  explicit ConstantDirectionLight(LightInput& in) {
    in.getAttr("", "shape", "point");
    lights::Emission e = lights::readEmission(in);  // <intensity><color/><multiplier/></intensity>
    setEmission(e.color);
    mult_ = e.multiplier;
    dir_ = normalize(in.matrix().vector(Vec3(0, -1, 0)));
  }
  std::string typeName() const override { return "constant_direction"; }
  bool isDelta() const override { return true; }
  void preprocess(const Vec3& center, float radius) override { radius_ = radius; }
  bool sample(const Vec3& p, Vec2 u, LightSample& s) const override {
    s.wi = -dir_;
    s.dist = std::numeric_limits<float>::infinity();
    s.pdf = 1;
    s.weight = mult_;
    s.delta = true;
    return true;
  }
  float power() const override { return mult_ * emission().average() * kPi * radius_ * radius_; }

 private:
  float mult_ = 1, radius_ = 1;
  Vec3 dir_{0, -1, 0};
};

}  // namespace
HF_REGISTER_LIGHT(ConstantDirectionLight, "constant_direction", "delta light along local -Y (example)");
}  // namespace hf
