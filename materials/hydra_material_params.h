// The parameters of `hydra_material` (hydra_material.cpp, where the format is described) as read
// from its MaterialInput, and the lobe structure they compose to: which of the four lobes exist,
// the material flags and the one-line description. HydraMaterial derives from HydraMaterialParams
// and evaluates the lobes; this part reads and checks every element and attribute the material
// accepts (hydra_material_params.cpp), in a fixed order: emission, base (diffuse, translucency),
// reflectivity, transparency, opacity, displacement.
#pragma once
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "hydra_core/shading/material.h"
#include "hydra_core/shading/opacity.h"
#include "hydra_core/shading/shading_normal.h"
#include "materials/beer_lambert.h"
#include "materials/glossy_lobe.h"
#include "materials/oren_nayar.h"
#include "materials/rough_transmission.h"
#include "materials/sampling_util.h"

namespace hf {
namespace hydra_material {

inline Vec3 clamp01(const Vec3& c) {
  auto f = [](float v) { return std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f; };
  return {f(c.x), f(c.y), f(c.z)};
}

// A colour slot: a spectral parameter and its RGB at a point (for masks and lobe selection).
struct ColourSlot {
  SpectralParam p = SpectralParam::constant(0.0f);
  bool present = false;
  Vec3 rgb(const TexturePoint& tp) const {
    if (!p.hasTexture()) return clamp01(p.baseRGB());
    float v[3];
    p.eval(tp, SpectralQuery{SpectralQuery::RGB, nullptr, 3}, v);
    return clamp01(Vec3(v[0], v[1], v[2]));
  }
  // Clamped to [0, 1] per channel (HydraCore2 clamps colour × texel).
  void eval(const TexturePoint& tp, const SpectralQuery& q, float* out) const {
    const int n = channelCount(q);
    evalParam(p, tp, q, out);
    for (int i = 0; i < n; ++i) out[i] = std::isfinite(out[i]) ? std::clamp(out[i], 0.0f, 1.0f) : 0.0f;
  }
};

// A scalar slot: value × max(r, g, b) of an optional texture.
struct ScalarSlot {
  float value = 0;
  bool textured = false;
  TextureRef tex;
  float at(const TexturePoint& tp) const {
    if (!textured) return value;
    Vec4 t = tex.sample(tp);
    return value * std::max(t.x, std::max(t.y, t.z));
  }
};

}  // namespace hydra_material

class HydraMaterialParams {
 protected:
  using ColourSlot = hydra_material::ColourSlot;
  using ScalarSlot = hydra_material::ScalarSlot;
  // Which lobes the material composes (D: base, S: reflectivity, T: transparency).
  enum class Structure { None, D, S, T, DS, DT, ST, DST };

  // Reads every parameter (fails with file:line on a bad one), then composes.
  explicit HydraMaterialParams(MaterialInput& in);

  std::string who_;  // "hydra_material 'name'", for messages
  // lobes
  OrenNayar on_;  // A = 1, B = 0: Lambert
  std::unique_ptr<GlossyLobe> sLobe_;
  std::string brdfName_, description_;
  ColourSlot diffColour_, reflColour_, transColour_, translColour_;
  ScalarSlot gloss_, aniso_, anisoRot_, tGloss_;
  bool hasDiffuse_ = false, hasTranslucency_ = false, hasS_ = false, hasT_ = false;
  bool sMirror_ = false, fresnel_ = false, lumExtrusion_ = false, flipAxis_ = false, energyFix_ = false;
  bool thin_ = false;
  float fresnelIor_ = 1.5f, ior_ = 1.5f;
  const RoughTransmissionAlbedo* tAlbedo_ = nullptr;  // rough glass: its albedo compensation
  BeerLambert fog_;
  Structure structure_ = Structure::None;
  uint32_t flags_ = 0;
  // emission, opacity, bump
  SpectralParam emission_;
  bool hasEmissionElement_ = false, hasEmission_ = false, castGI_ = true;
  OpacityMask opacity_;
  bool hasOpacity_ = false;
  NormalPerturbation bump_ = NormalPerturbation::normalMap(TextureRef{});
  bool hasBump_ = false;

 private:
  SpectralParam readColour(MaterialInput& in, const std::string& path, const SpectralParam& def, RGBUsage usage);
  ScalarSlot readScalar(MaterialInput& in, const std::string& path, float def);
  static bool isBlack(const SpectralParam& p);
  float attrFloat(MaterialInput& in, const std::string& path, const std::string& attr, float def);
  void readEmission(MaterialInput& in);
  void readBase(MaterialInput& in);
  void readReflectivity(MaterialInput& in);
  void readTransparency(MaterialInput& in);
  void readOpacity(MaterialInput& in);
  void readDisplacement(MaterialInput& in);
  void compose();
};

}  // namespace hf
