// docs/examples/example_texture.cpp: a procedural texture plugin, "checker" (the exporter's
// checker.c): color1 and color2 in squares of `scale` texture units.
#include <cmath>

#include "hydra_core/shading/procedural_texture.h"

namespace hf {
namespace {

class Checker final : public ProceduralTexture {
 public:
  explicit Checker(ProceduralInput& in) {
    auto a = in.getFloats("color1", {0, 0, 0, 1}), b = in.getFloats("color2", {1, 1, 1, 1});
    c1_ = {a[0], a[1], a[2], a[3]};
    c2_ = {b[0], b[1], b[2], b[3]};
    scale_ = in.getFloats("scale", {1})[0];
  }
  std::string typeName() const override { return "checker"; }
  Vec4 eval(const TexturePoint& tp) const override {
    const int k = int(std::floor(tp.uv.x / scale_)) + int(std::floor(tp.uv.y / scale_));
    return (k & 1) ? c2_ : c1_;
  }
  Vec4 average() const override {
    return {0.5f * (c1_.x + c2_.x), 0.5f * (c1_.y + c2_.y), 0.5f * (c1_.z + c2_.z), 0.5f * (c1_.w + c2_.w)};
  }

 private:
  Vec4 c1_, c2_;
  float scale_ = 1;
};

}  // namespace
HF_REGISTER_PROCEDURAL(Checker, "checker", "exporter checker.c: two colours in squares (example)");
}  // namespace hf
