// `hydra_blend` (HydraAPI / HydraCore2): two materials mixed by a mask or by a Fresnel term,
//   <material id=".." type="hydra_blend" node_top="A" node_bottom="B">
//     <blend type="mask_blend"><mask val="1"><texture .../></mask></blend>            or
//     <blend type="fresnel_blend"><fresnel_ior val="5"/></blend>
//     <extrusion val="maxcolor|luminance"/>                                             (optional)
//   </material>
//   value = α · top + (1 − α) · bottom,
//   mask_blend:    α = ext(mask · texel)           (ext: max of r, g, b, or the luminance)
//   fresnel_blend: α = ext(mask · texel) · F(|cos θo|, fresnel_ior)   (mask default 1)
// clamped to [0, 1]. The mask value multiplies its texture (HydraCore2 ignores the value and uses
// the texture alone; every exported scene writes val="1"). faloff_blend (a falloff curve of the
// view angle) is recognised and rendered as a mask blend, with a warning. Children are any
// materials (blends nest); the mixing itself is materials/material_mix.h.
#include <algorithm>

#include "hydra_core/base/error.h"
#include "materials/fresnel.h"
#include "materials/material_mix.h"

namespace hf {

namespace {

const Material* childOf(MaterialInput& in, const char* attr, const std::string& who) {
  const Material* m = in.getMaterialAttr("", attr);
  if (!m) fail(in.loc(), who + " needs the attribute " + attr + "=\"<material id>\"");
  return m;
}

class HydraBlend final : public MaterialMix {
 public:
  explicit HydraBlend(MaterialInput& in)
      : MaterialMix(childOf(in, "node_bottom", "hydra_blend '" + in.name() + "'"),
                    childOf(in, "node_top", "hydra_blend '" + in.name() + "'"), in.loc(),
                    "hydra_blend '" + in.name() + "'") {
    const std::string who = "hydra_blend '" + in.name() + "'";
    if (child(0) == this || child(1) == this) fail(in.loc(), who + " refers to itself (cycle)");
    const std::string type = in.getAttr("blend", "type", "mask_blend");
    if (type != "mask_blend" && type != "fresnel_blend" && type != "faloff_blend")
      fail(in.loc("blend"), who + ": blend type '" + type + "'; valid choices are: mask_blend, fresnel_blend, faloff_blend");
    if (type == "faloff_blend")
      in.unsupported("blend", "hydra_blend/faloff_blend",
                     "the falloff curve of faloff_blend is not implemented; the blend uses its mask");
    fresnel_ = type == "fresnel_blend";
    mask_ = in.getSpectral("blend/mask", SpectralParam::constant(1.0f), RGBUsage::Albedo);
    if (fresnel_) {
      ior_ = in.getFloat("blend/fresnel_ior", 1.5f);
      if (!(ior_ > 0) || !std::isfinite(ior_)) fail(in.loc("blend/fresnel_ior"), who + ": fresnel_ior must be > 0");
    }
    const std::string ext = in.getAttr("extrusion", "val", "maxcolor");
    if (ext != "maxcolor" && ext != "luminance" && ext != "colored")
      fail(in.loc("extrusion"), who + ": extrusion '" + ext + "'; valid choices are: maxcolor, luminance, colored");
    luminance_ = ext == "luminance";
  }
  std::string typeName() const override { return "hydra_blend"; }

  float weightAt(const ShadingContext& sc, const Vec3& wo) const override {
    float rgb[3];
    mask_.eval(sc, SpectralQuery{SpectralQuery::RGB, nullptr, 3}, rgb);
    for (float& v : rgb) v = std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f;
    float a = luminance_ ? 0.2126f * rgb[0] + 0.7152f * rgb[1] + 0.0722f * rgb[2]
                         : std::max(rgb[0], std::max(rgb[1], rgb[2]));
    if (fresnel_) {
      Vec3 n = sc.ns;
      a *= fresnelDielectric(std::min(1.0f, std::abs(dot(wo, n))), ior_);
    }
    return a;
  }

 private:
  SpectralParam mask_;
  bool fresnel_ = false, luminance_ = false;
  float ior_ = 1.5f;
};

}  // namespace

HF_REGISTER_MATERIAL(HydraBlend, "hydra_blend",
                     "HydraAPI blend: node_top over node_bottom by a mask (texture) or a Fresnel term");

}  // namespace hf
