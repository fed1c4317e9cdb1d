// `blend` material (HydraCore3): <weight val/> (value or texture), <bsdf_1 id/>, <bsdf_2 id/>:
//   result = w · mat2 + (1 − w) · mat1,
// where w is a scalar per surface point: the weight parameter evaluated in RGB at uv (value ×
// texel), averaged over the three channels and clamped to [0, 1]. Blends nest (a child may be a
// blend). The ids are resolved by the loader (MaterialInput::getMaterial): forward references are
// built on demand; a missing id, a missing <bsdf_k> and a cycle are "file:line" errors there.
// The mixing itself (sampling, pdf, values, coefficient form) is materials/material_mix.h; the
// children see the blend's shading context unchanged (ChildNormals::Shared).
#include <algorithm>
#include <cmath>

#include "hydra_core/base/error.h"
#include "materials/material_mix.h"

namespace hf {

namespace {

// The weight, read and checked before the children (the order of the loader's messages).
SpectralParam readWeight(MaterialInput& in, const std::string& who) {
  SpectralParam weight = in.getSpectral("weight", SpectralParam::constant(0.5f), RGBUsage::Albedo);
  if (!weight.hasTexture()) {
    Vec3 w = weight.baseRGB();
    float v = weight.kind() == SpectralParam::Kind::Constant ? weight.constantValue() : (w.x + w.y + w.z) / 3;
    if (!(v >= 0.0f && v <= 1.0f)) fail(in.loc("weight"), who + ": weight " + std::to_string(v) + " is outside [0, 1]");
  }
  return weight;
}

const Material* readChild(MaterialInput& in, const std::string& who, const char* path) {
  if (!in.has(path)) fail(in.loc(), who + " needs <" + path + " id=\"...\"/>");
  const Material* m = in.getMaterial(path);
  if (!m) fail(in.loc(path), who + ": <" + path + "> does not name a material");
  return m;
}

struct BlendInput {
  SpectralParam weight;
  const Material* first;
  const Material* second;
};

BlendInput readBlend(MaterialInput& in, const std::string& who) {
  BlendInput r;
  r.weight = readWeight(in, who);
  r.first = readChild(in, who, "bsdf_1");
  r.second = readChild(in, who, "bsdf_2");
  return r;
}

class Blend final : public MaterialMix {
 public:
  explicit Blend(MaterialInput& in) : Blend(in, "blend '" + in.name() + "'") {}
  std::string typeName() const override { return "blend"; }

  float weightAt(const ShadingContext& sc, const Vec3&) const override {
    if (weight_.kind() == SpectralParam::Kind::Constant && !weight_.hasTexture())
      return std::clamp(weight_.constantValue(), 0.0f, 1.0f);
    float rgb[3];
    weight_.eval(sc, SpectralQuery{SpectralQuery::RGB, nullptr, 3}, rgb);
    return (rgb[0] + rgb[1] + rgb[2]) / 3.0f;  // MaterialMix clamps it to [0, 1] (0 if not finite)
  }
  size_t coefficientMemoryBytes() const override { return 0; }  // the children report their own

 private:
  Blend(MaterialInput& in, const std::string& who) : Blend(in, who, readBlend(in, who)) {}
  Blend(MaterialInput& in, const std::string& who, BlendInput b)
      : MaterialMix(b.first, b.second, in.loc(), who, ChildNormals::Shared), weight_(std::move(b.weight)) {
    // The loader reports a cycle through ids; a material input that hands back the blend itself is
    // caught here.
    for (int k = 0; k < 2; ++k) {
      const char* path = k == 0 ? "bsdf_1" : "bsdf_2";
      if (child(k) == this) fail(in.loc(path), who + ": <" + path + "> refers to the blend itself (cycle)");
    }
  }

  SpectralParam weight_;
};

}  // namespace

HF_REGISTER_MATERIAL(Blend, "blend", "w * bsdf_2 + (1 - w) * bsdf_1 (weight value or texture; blends nest)");

}  // namespace hf
