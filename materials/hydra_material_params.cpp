// Reading and checking the parameters of `hydra_material` (hydra_material_params.h; the format is
// described at the top of hydra_material.cpp).
#include "materials/hydra_material_params.h"

#include <cstdlib>

#include "hydra_core/base/error.h"
#include "materials/legacy_glossiness.h"

namespace hf {

HydraMaterialParams::HydraMaterialParams(MaterialInput& in) : who_("hydra_material '" + in.name() + "'") {
  readEmission(in);
  readBase(in);
  readReflectivity(in);
  readTransparency(in);
  readOpacity(in);
  readDisplacement(in);
  compose();
}

// tex_apply_mode="replace": the texture alone (the value is ignored).
SpectralParam HydraMaterialParams::readColour(MaterialInput& in, const std::string& path, const SpectralParam& def, RGBUsage usage) {
  SpectralParam p = in.getSpectral(path, def, usage);
  const std::string mode = in.getAttr(path, "tex_apply_mode", "multiply");
  if (mode != "multiply" && mode != "replace")
    fail(in.loc(path), who_ + ": tex_apply_mode '" + mode + "' of <" + path + ">; valid choices are: multiply, replace");
  if (mode == "replace" && p.hasTexture()) {
    SpectralParam r = usage == RGBUsage::Illuminant ? SpectralParam::rgb(Vec3(1.0f), usage) : SpectralParam::constant(1.0f);
    r.setTexture(p.texture());
    return r;
  }
  return p;
}
hydra_material::ScalarSlot HydraMaterialParams::readScalar(MaterialInput& in, const std::string& path, float def) {
  ScalarSlot s;
  s.value = in.getFloat(path, def);
  if (!std::isfinite(s.value)) fail(in.loc(path), who_ + ": <" + path + "> is not finite");
  TextureRef t;
  if (in.getTexture(path, t)) {
    s.textured = true;
    s.tex = t;
  }
  return s;
}
// HydraCore2 decides which lobes exist from the colour values (|rgb| > 1e-5), textures aside.
bool HydraMaterialParams::isBlack(const SpectralParam& p) {
  if (p.kind() == SpectralParam::Kind::Spectrum) return p.isBlack();
  const Vec3 c = p.baseRGB();
  return std::sqrt(c.x * c.x + c.y * c.y + c.z * c.z) <= 1e-5f;
}
float HydraMaterialParams::attrFloat(MaterialInput& in, const std::string& path, const std::string& attr, float def) {
  const std::string v = in.getAttr(path, attr, "");
  if (v.empty()) return def;
  char* end = nullptr;
  const float f = std::strtof(v.c_str(), &end);
  if (end == v.c_str() || *end != '\0' || !std::isfinite(f))
    fail(in.loc(path), who_ + ": bad number '" + v + "' in attribute " + attr + " of <" + path + ">");
  return f;
}

void HydraMaterialParams::readEmission(MaterialInput& in) {
  hasEmissionElement_ = in.has("emission");
  if (!hasEmissionElement_) return;
  emission_ = readColour(in, "emission/color", SpectralParam::constant(0.0f), RGBUsage::Illuminant);
  const float mult = in.getFloat("emission/multiplier", 1.0f);
  if (!(mult >= 0)) fail(in.loc("emission/multiplier"), who_ + ": emission multiplier must be >= 0");
  emission_.setScale(emission_.scale() * mult);
  castGI_ = in.getFloat("emission/cast_gi", 1.0f) != 0.0f;
  hasEmission_ = !emission_.isBlack();
  // cast_gi = 0 (HydraCore2's PLAIN_MATERIAL_FORBID_EMISSIVE_GI): the emission is not seen after a
  // diffuse bounce (path_tracer.h). A material that an area light represents (light_id) emits
  // through that light, which does not read it.
}

void HydraMaterialParams::readBase(MaterialInput& in) {
  // Emissive surfaces are black unless they say otherwise; otherwise the HydraAPI grey default.
  SpectralParam def = SpectralParam::constant(hasEmissionElement_ ? 0.0f : 0.5f);
  const bool simple = in.has("bsdf") || in.has("reflectance");
  if (simple) {
    if (in.has("diffuse"))
      fail(in.loc("diffuse"), who_ + ": give either <diffuse> or <bsdf>/<reflectance>, not both");
    std::string bsdf = in.getAttr("bsdf", "type", "lambert");
    if (bsdf != "lambert")
      fail(in.loc("bsdf"), who_ + ": unsupported bsdf type '" + bsdf + "'; valid choices are: lambert");
    diffColour_.p = in.getSpectral("reflectance", def, RGBUsage::Albedo);
  } else if (in.has("diffuse")) {
    const std::string brdf = in.getAttr("diffuse", "brdf_type", "lambert");
    if (brdf != "lambert" && brdf != "orennayar")
      fail(in.loc("diffuse"), who_ + ": unsupported diffuse brdf_type '" + brdf + "'; valid choices are: lambert, orennayar");
    const float rough = in.getFloat("diffuse/roughness", 0.0f);
    if (!(rough >= 0.0f) || !std::isfinite(rough))
      fail(in.loc("diffuse/roughness"), who_ + ": diffuse roughness must be >= 0");
    if (brdf == "orennayar") {
      float A, B;
      legacy::orenNayarAB(rough, A, B);
      on_ = OrenNayar{A, B};
    }
    diffColour_.p = readColour(in, "diffuse/color", def, RGBUsage::Albedo);
  } else {
    diffColour_.p = def;
  }
  if (in.has("translucency")) {
    translColour_.p = readColour(in, "translucency/color", SpectralParam::constant(0.0f), RGBUsage::Albedo);
    in.getFloat("translucency/multiplier", 1.0f);  // HydraCore2 ignores it; so do we
  }
  hasDiffuse_ = !isBlack(diffColour_.p);
  hasTranslucency_ = !isBlack(translColour_.p);
  diffColour_.present = hasDiffuse_;
  translColour_.present = hasTranslucency_;
}

void HydraMaterialParams::readReflectivity(MaterialInput& in) {
  if (!in.has("reflectivity")) return;
  const std::string brdf = in.getAttr("reflectivity", "brdf_type", "phong");
  const auto& reg = GlossyLobeRegistry::instance();
  if (!reg.has(brdf))
    fail(in.loc("reflectivity"), who_ + ": unsupported reflectivity brdf_type '" + brdf + "'; valid choices are: " +
                                     joinNames(reg.names()));
  sLobe_ = reg.create("reflectivity brdf_type", brdf, in.loc("reflectivity"));
  brdfName_ = brdf;
  reflColour_.p = readColour(in, "reflectivity/color", SpectralParam::constant(0.0f), RGBUsage::Albedo);
  gloss_ = readScalar(in, "reflectivity/glossiness", 1.0f);
  if (!(gloss_.value >= 0.0f))
    fail(in.loc("reflectivity/glossiness"), who_ + ": glossiness " + std::to_string(gloss_.value) + " is negative");
  sMirror_ = !gloss_.textured && gloss_.value >= legacy::kMirrorGlossiness;
  gloss_.value = gloss_.textured ? gloss_.value : std::min(gloss_.value, 1.0f);
  fresnel_ = in.getFloat("reflectivity/fresnel", 0.0f) != 0.0f;
  const std::string iorPath = in.has("reflectivity/fresnel_IOR") && !in.has("reflectivity/fresnel_ior")
                                  ? "reflectivity/fresnel_IOR"
                                  : "reflectivity/fresnel_ior";
  fresnelIor_ = in.getFloat(iorPath, 1.5f);
  if (!(fresnelIor_ > 0.0f) || !std::isfinite(fresnelIor_)) fail(in.loc(iorPath), who_ + ": fresnel_ior must be > 0");
  const std::string ext = in.getAttr("reflectivity/extrusion", "val", "maxcolor");
  if (ext != "maxcolor" && ext != "luminance" && ext != "colored")
    fail(in.loc("reflectivity/extrusion"), who_ + ": extrusion '" + ext + "'; valid choices are: maxcolor, luminance, colored");
  lumExtrusion_ = ext == "luminance";
  // anisotropy: value (+ texture), rotation (+ texture_rot), flip_axis
  if (in.has("reflectivity/anisotropy")) {
    aniso_ = readScalar(in, "reflectivity/anisotropy", 0.0f);
    const float rot = attrFloat(in, "reflectivity/anisotropy", "rot", 0.0f);
    flipAxis_ = in.getAttr("reflectivity/anisotropy", "flip_axis", "0") == "1";
    anisoRot_.value = rot;
    TextureRef t;
    if (in.getTexture("reflectivity/anisotropy/texture_rot", t)) {
      anisoRot_.textured = true;
      anisoRot_.tex = t;
    }
    if (!(aniso_.value >= 0.0f && aniso_.value <= 1.0f))
      fail(in.loc("reflectivity/anisotropy"), who_ + ": anisotropy must be in [0, 1]");
    if ((aniso_.value > 0.0f || aniso_.textured) && !sLobe_->anisotropic())
      in.unsupported("reflectivity/anisotropy", "hydra_material/anisotropy",
                     "anisotropy is applied to the beckmann and trggx lobes only (as HydraCore2); the " + brdf +
                         " lobe stays isotropic");
  }
  std::string fixPath = "reflectivity/energy_fix";
  if (!in.has(fixPath) && in.has("reflectivity/multiscatter_fix")) fixPath = "reflectivity/multiscatter_fix";
  if (!in.has(fixPath) && in.has("reflectivity/multiscatter")) fixPath = "reflectivity/multiscatter";
  energyFix_ = in.getFloat(fixPath, 0.0f) != 0.0f;
  hasS_ = !isBlack(reflColour_.p);
  reflColour_.present = hasS_;
}

void HydraMaterialParams::readTransparency(MaterialInput& in) {
  if (!in.has("transparency")) return;
  const std::string brdf = in.getAttr("transparency", "brdf_type", "phong");
  if (brdf != "phong" && brdf != "ggx")
    fail(in.loc("transparency"), who_ + ": transparency brdf_type '" + brdf + "'; valid choices are: phong, ggx"
                                        " (both rendered as HydraCore2's GGX glass)");
  transColour_.p = readColour(in, "transparency/color", SpectralParam::constant(0.0f), RGBUsage::Albedo);
  tGloss_ = readScalar(in, "transparency/glossiness", 1.0f);
  if (!(tGloss_.value >= 0.0f)) fail(in.loc("transparency/glossiness"), who_ + ": glossiness is negative");
  ior_ = in.getFloat("transparency/ior", 1.5f);
  if (!(ior_ >= 0.0f) || !std::isfinite(ior_)) fail(in.loc("transparency/ior"), who_ + ": ior must be >= 0");
  thin_ = in.getFloat("transparency/thin_walled", 0.0f) != 0.0f || std::abs(ior_) < 1e-4f;
  SpectralParam fogColour = in.getSpectral("transparency/fog_color", SpectralParam::constant(1.0f), RGBUsage::Albedo);
  const float fogMult = in.getFloat("transparency/fog_multiplier", 0.0f);
  if (!(fogMult >= 0.0f) || !std::isfinite(fogMult))
    fail(in.loc("transparency/fog_multiplier"), who_ + ": fog_multiplier must be >= 0");
  if (fogColour.hasTexture())
    fail(in.loc("transparency/fog_color"), who_ + ": fog_color cannot be textured");
  hasT_ = !isBlack(transColour_.p);
  transColour_.present = hasT_;
  if (hasT_ && !thin_) fog_ = BeerLambert(fogColour, fogMult);
  if (hasT_ && !thin_ && (tGloss_.textured || tGloss_.value < 0.999f)) tAlbedo_ = &RoughTransmissionAlbedo::forEta(ior_);
}

void HydraMaterialParams::readOpacity(MaterialInput& in) {
  if (!in.has("opacity")) return;
  const bool smooth = in.getAttr("opacity", "smooth", "0") == "1";
  bool skip = in.getAttr("opacity", "skip_shadow", "0") == "1";
  if (in.has("opacity/skip_shadow")) skip = in.getFloat("opacity/skip_shadow", 0.0f) != 0.0f;
  TextureRef t;
  const bool tex = in.getTexture("opacity", t);
  opacity_.mode = smooth ? OpacityMask::Mode::Stochastic : OpacityMask::Mode::Cutoff;
  opacity_.cutoff = 0.5f;  // HydraCore2: opaque where max(r, g, b) > 0.5
  opacity_.shadows = !skip;
  if (tex) opacity_.setTexture(t);
  hasOpacity_ = !opacity_.alwaysOpaque();  // an empty <opacity/> is the white dummy map: opaque
}

void HydraMaterialParams::readDisplacement(MaterialInput& in) {
  if (!in.has("displacement")) return;
  const std::string type = in.getAttr("displacement", "type", "height_bump");
  std::string invertPath = "displacement/normal_map/invert";
  if (!in.has(invertPath)) invertPath = "displacement/height_map/invert";
  const bool ix = in.getAttr(invertPath, "x", "0") == "1", iy = in.getAttr(invertPath, "y", "0") == "1",
             sw = in.getAttr(invertPath, "swap_xy", "0") == "1";
  if (type == "height_bump") {
    const float amount = attrFloat(in, "displacement/height_map", "amount", 0.0f);
    float lvl = attrFloat(in, "displacement/height_map", "smooth_lvl", -1.0f);
    if (lvl < 0) lvl = attrFloat(in, "displacement/height_map", "smooth", 0.0f);
    TextureRef t;
    if (!in.getTexture("displacement/height_map", t, 1.0f)) return;  // HydraCore2 reads heights linearly
    if (lvl > 0)
      in.unsupported("displacement/height_map", "hydra_material/displacement smooth_lvl",
                     "the smoothing of height maps (smooth_lvl) is not implemented; the height map is used as it is");
    // HydraCore2 bakes a normal map: per-texel slope 0.75 · 255 · (amount/2)² / (2000 / min(w, h)).
    const int w = t.texture->width(), h = t.texture->height();
    const float a = 0.25f * amount * amount;
    const float k = 0.75f * 255.0f * a * float(std::min(w, h)) / 2000.0f;
    bump_ = NormalPerturbation::height(t, k / float(w), k / float(h));
    bump_.minTangentZ = 0.65f;
    bump_.invertX = ix;  // (height maps: HydraCore2 applies the same flags to the baked map)
    hasBump_ = amount != 0.0f;
  } else if (type == "normal_bump") {
    TextureRef t;
    if (!in.getTexture("displacement/normal_map", t, -1.0f)) return;
    bump_ = NormalPerturbation::normalMap(t);
    bump_.invertX = ix;
    bump_.invertY = iy;
    bump_.swapXY = sw;
    bump_.unsignedZ = true;  // HydraCore2 reads z as the blue channel itself
    hasBump_ = true;
  } else if (type == "parallax") {
    in.unsupported("displacement", "hydra_material/displacement parallax",
                   "parallax displacement is not implemented; the surface is rendered without it");
    TextureRef unused;
    in.getTexture("displacement/height_map", unused);
  } else {
    fail(in.loc("displacement"), who_ + ": displacement type '" + type + "'; valid choices are: height_bump, normal_bump, parallax");
  }
}

void HydraMaterialParams::compose() {
  const bool d = hasDiffuse_ || hasTranslucency_;
  if (hasT_ && hasS_ && d) structure_ = Structure::DST;
  else if (hasT_ && hasS_) structure_ = Structure::ST;
  else if ((d && hasS_) || (hasS_ && fresnel_)) structure_ = Structure::DS;
  else if (d && hasT_) structure_ = Structure::DT;
  else if (hasT_) structure_ = Structure::T;
  else if (hasS_) structure_ = Structure::S;
  else if (d) structure_ = Structure::D;
  else structure_ = Structure::None;
  flags_ = 0;
  const bool useD = structure_ == Structure::D || structure_ == Structure::DS || structure_ == Structure::DT ||
                    structure_ == Structure::DST;
  const bool useS = hasS_ && structure_ != Structure::D && structure_ != Structure::T && structure_ != Structure::DT;
  const bool useT = hasT_ && (structure_ == Structure::T || structure_ == Structure::ST || structure_ == Structure::DT ||
                              structure_ == Structure::DST);
  if (useD && hasDiffuse_) flags_ |= kReflection | kDiffuse;
  if (useD && hasTranslucency_) flags_ |= kTransmission | kDiffuse;
  if (useS) flags_ |= kReflection | (sMirror_ ? kSpecular : kGlossy);
  if (useT) {
    flags_ |= kTransmission | kReflection;
    const bool maybeSmooth = tGloss_.textured || tGloss_.value >= 0.97f;
    const bool maybeRough = tGloss_.textured || tGloss_.value < 0.999f;
    if (maybeSmooth) flags_ |= kSpecular;
    if (maybeRough) flags_ |= kGlossy;
  }
  if (!useD) hasDiffuse_ = hasTranslucency_ = false;
  if (!useS) hasS_ = false;
  if (!useT) hasT_ = false;
  description_ = std::string(useD ? (on_.B > 0 ? "oren-nayar" : "lambert") : "") +
                 (useS ? std::string(useD ? " + " : "") + (sMirror_ ? "mirror" : brdfName_) : "") +
                 (useT ? std::string(useD || useS ? " + " : "") + (thin_ ? "thin glass" : "glass") : "") +
                 (hasTranslucency_ ? " + translucency" : "");
}

}  // namespace hf
