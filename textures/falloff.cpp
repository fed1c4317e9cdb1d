// "falloff.c" of the Hydra 3ds Max exporter (HydraAPI-tests data/code/falloff_example.c computes
// it): a blend of two colours by the view angle,
//   value = color1 · (1 − c) + color2 · c,   c = |n_s · ω_o|
// with n_s the shading normal and ω_o the direction towards the viewer. Arguments: color1,
// color2 (float4). Without a view direction (a uv-only lookup) c = 1.
#include <cmath>

#include "hydra_core/shading/procedural_texture.h"

namespace hf {
namespace {

class Falloff final : public ProceduralTexture {
 public:
  explicit Falloff(ProceduralInput& in) {
    auto a = in.getFloats("color1", {0, 0, 0, 1});
    auto b = in.getFloats("color2", {1, 1, 1, 1});
    c1_ = {a[0], a[1], a[2], a[3]};
    c2_ = {b[0], b[1], b[2], b[3]};
  }
  std::string typeName() const override { return "falloff"; }
  Vec4 eval(const TexturePoint& tp) const override {
    const float l = length(tp.wo);
    const float c = l > 0 ? std::min(1.0f, std::abs(dot(tp.ns, tp.wo)) / l) : 1.0f;
    return {c1_.x + (c2_.x - c1_.x) * c, c1_.y + (c2_.y - c1_.y) * c, c1_.z + (c2_.z - c1_.z) * c,
            c1_.w + (c2_.w - c1_.w) * c};
  }
  Vec4 average() const override {
    // mean of |cos| over directions: 1/2
    return {0.5f * (c1_.x + c2_.x), 0.5f * (c1_.y + c2_.y), 0.5f * (c1_.z + c2_.z), 0.5f * (c1_.w + c2_.w)};
  }

 private:
  Vec4 c1_, c2_;
};

}  // namespace

HF_REGISTER_PROCEDURAL(Falloff, "falloff", "exporter falloff.c: mix(color1, color2, |n·view|)");

}  // namespace hf
