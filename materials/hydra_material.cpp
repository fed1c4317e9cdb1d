// `hydra_material` (legacy HydraAPI / 3ds Max exports):
//   <diffuse brdf_type="lambert"><color val=... (texture)/></diffuse>
//   <reflectivity brdf_type="ggx"><color/><glossiness/><fresnel/><fresnel_ior/><extrusion/></reflectivity>
//   <transparency><color/>...</transparency>   non-black -> error (not supported yet)
//   <emission><color/><multiplier/></emission> exposed through emission(); the area light emits
// and HydraCore3's simple form <bsdf type="lambert"/><reflectance val=.../>.
//
// Model: a GGX coat with scalar dielectric Fresnel Fc (fresnel_ior; Fc = 1 when fresnel is off),
// tinted by the reflectivity colour rho_s, over a Lambertian base rho_d:
//   f cos_i = rho_s Fc(wo.m) D G2 / (4 cos_o)
//           + rho_d/pi cos_i (1 - rho_s Fc(cos_o)) (1 - rho_s Fc(cos_i))
// The diffuse weight is symmetric in (wo, wi) (reciprocal) and never adds energy. alpha =
// (1 - glossiness)^2; glossiness close to 1 (alpha < 1e-3) makes the coat a perfect mirror.
#include <algorithm>
#include <cmath>

#include "hydra_core/error.h"
#include "hydra_core/material.h"
#include "materials/coefficient_material.h"
#include "materials/fresnel.h"
#include "materials/lambert.h"
#include "materials/coated_diffuse.h"
#include "materials/microfacet.h"
#include "materials/sampling_util.h"
#include "materials/spectral_coeffs.h"

namespace hf {

namespace {

constexpr int kLobeDiffuse = 0;
constexpr int kLobeCoat = 1;

class HydraMaterial final : public Material, public CoefficientMaterial {
 public:
  explicit HydraMaterial(MaterialInput& in) {
    const std::string who = "hydra_material '" + in.name() + "'";
    bool simple = in.has("bsdf") || in.has("reflectance");
    bool hasEmission = in.has("emission");
    if (hasEmission) {
      emission_ = in.getSpectral("emission/color", SpectralParam::constant(0.0f), RGBUsage::Illuminant);
      float mult = in.getFloat("emission/multiplier", 1.0f);
      emission_.setScale(emission_.scale() * mult);
      in.getFloat("emission/cast_gi", 1.0f);  // legacy flag, no effect here
      hasEmission_ = !emission_.isBlack();
    }
    // Emissive surfaces are black unless they say otherwise; otherwise the HydraAPI grey default.
    SpectralParam diffDefault = SpectralParam::constant(hasEmission ? 0.0f : 0.5f);
    if (simple) {
      if (in.has("diffuse"))
        fail(in.loc("diffuse"), who + ": give either <diffuse> or <bsdf>/<reflectance>, not both");
      std::string bsdf = in.getAttr("bsdf", "type", "lambert");
      if (bsdf != "lambert")
        fail(in.loc("bsdf"), who + ": unsupported bsdf type '" + bsdf + "'; valid choices are: lambert");
      base_.reflectance = in.getSpectral("reflectance", diffDefault, RGBUsage::Albedo);
    } else if (in.has("diffuse")) {
      std::string brdf = in.getAttr("diffuse", "brdf_type", "lambert");
      if (brdf != "lambert")
        fail(in.loc("diffuse"), who + ": unsupported diffuse brdf_type '" + brdf +
                                    "'; valid choices are: lambert");
      in.getFloat("diffuse/roughness", 0.0f);  // Oren-Nayar roughness: meaningless for lambert
      base_.reflectance = in.getSpectral("diffuse/color", diffDefault, RGBUsage::Albedo);
    } else {
      base_.reflectance = diffDefault;
    }
    hasDiffuse_ = !base_.reflectance.isBlack();

    if (in.has("reflectivity")) {
      std::string brdf = in.getAttr("reflectivity", "brdf_type", "ggx");
      static const char* kCoatTypes[] = {"ggx", "phong", "torranse_sparrow", "beckmann", "trggx"};
      if (std::find(std::begin(kCoatTypes), std::end(kCoatTypes), brdf) == std::end(kCoatTypes))
        fail(in.loc("reflectivity"), who + ": unsupported reflectivity brdf_type '" + brdf +
                                         "'; valid choices are: ggx, phong, torranse_sparrow, beckmann, trggx"
                                         " (all rendered as GGX)");
      coat_ = in.getSpectral("reflectivity/color", SpectralParam::constant(0.0f), RGBUsage::Albedo);
      float gloss = in.getFloat("reflectivity/glossiness", 1.0f);
      if (!(gloss >= 0.0f && gloss <= 1.0f))
        fail(in.loc("reflectivity/glossiness"), who + ": glossiness " + std::to_string(gloss) +
                                                    " is outside [0, 1]");
      fresnel_ = in.getFloat("reflectivity/fresnel", 1.0f) != 0.0f;
      ior_ = in.getFloat("reflectivity/fresnel_ior", 1.5f);
      if (!(ior_ > 0.0f) || !std::isfinite(ior_))
        fail(in.loc("reflectivity/fresnel_ior"), who + ": fresnel_ior must be > 0");
      in.getAttr("reflectivity/extrusion", "val", "maxcolor");  // legacy 3ds Max option, no effect
      float rough = 1.0f - gloss;
      float alpha = rough * rough;
      ggx_ = GGX(alpha, alpha);
      hasCoat_ = !coat_.isBlack();
      coatAvg_ = std::clamp(coat_.average(), 0.0f, 1.0f);
    }

    if (in.has("transparency")) {
      SpectralParam t = in.getSpectral("transparency/color", SpectralParam::constant(0.0f), RGBUsage::Albedo);
      if (!t.isBlack())
        fail(in.loc("transparency"), who + ": transparency is not supported yet (the <transparency> "
                                           "color is not black)");
      // A black transparency is a no-op; read its usual children so that they count as used.
      in.getAttr("transparency", "brdf_type", "");
      in.getFloat("transparency/glossiness", 1.0f);
      in.getFloat("transparency/ior", 1.5f);
      in.getFloat("transparency/thin_walled", 0.0f);
      in.getVec3("transparency/fog_color", Vec3(1.0f));
      in.getFloat("transparency/fog_multiplier", 0.0f);
    }
    diffAvg_ = std::clamp(base_.reflectance.average(), 0.0f, 1.0f);
  }

  std::string typeName() const override { return "hydra_material"; }
  uint32_t flags() const override {
    uint32_t f = kReflection | kDiffuse;
    if (hasCoat_) f |= ggx_.effectivelySmooth() ? kSpecular : kGlossy;
    return f;
  }
  const SpectralParam* emission() const override { return hasEmission_ ? &emission_ : nullptr; }

  bool sample(const ShadingContext& sc, const Vec3& wo, float uc, Vec2 u, float heroLambda,
              BSDFSample& s) const override {
    Frame f;
    if (!twoSidedFrame(sc, wo, f)) return false;
    Vec3 lo = f.toLocal(wo);
    if (!(lo.z > 0)) return false;
    if (!hasCoat_ && !hasDiffuse_) return false;  // black surface (e.g. an emitter)
    return coated::sample(ggx_, hasCoat_, f, lo, uc, u, coatProbability(lo.z), kLobeCoat, kLobeDiffuse, s);
  }

  float pdf(const ShadingContext& sc, const Vec3& wo, const Vec3& wi) const override {
    Frame f;
    if (!twoSidedFrame(sc, wo, f)) return 0.0f;
    Vec3 lo = f.toLocal(wo);
    if (!(lo.z > 0) || (!hasCoat_ && !hasDiffuse_)) return 0.0f;
    return pdfLocal(lo, f.toLocal(wi), coatProbability(lo.z));
  }

  void eval(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s,
            const SpectralQuery& q, float* out) const override {
    int n = channelCount(q);
    fillChannels(out, n, 0.0f);
    Frame f;
    if (!twoSidedFrame(sc, wo, f)) return;
    Vec3 lo = f.toLocal(wo), li = f.toLocal(wi);
    if (!(lo.z > 0) || !(li.z > 0)) return;
    ChannelBuffer rs(n);
    if (hasCoat_) {
      evalParam(coat_, sc.uv, q, rs.data());
      for (int i = 0; i < n; ++i) rs[i] = std::clamp(rs[i], 0.0f, 1.0f);
    } else {
      fillChannels(rs.data(), n, 0.0f);
    }
    float fo = coatFresnel(lo.z);
    if (hasCoat_ && ggx_.effectivelySmooth()) {
      if (s && (s->flags & kSpecular)) {  // the mirror coat alone: value / pdf = rho_s Fc / pc
        for (int i = 0; i < n; ++i) out[i] = rs[i] * fo;
        sanitizeChannels(out, n);
        return;
      }
    } else if (hasCoat_) {
      Vec3 m = halfVector(lo, li);
      float spec = ggx_.reflectionTerm(lo, li) * coatFresnel(dot(lo, m));
      for (int i = 0; i < n; ++i) out[i] = rs[i] * spec;
    }
    if (hasDiffuse_) {
      ChannelBuffer rd(n);
      base_.albedo(sc, q, rd.data());
      float fi = coatFresnel(li.z);
      float c = li.z * kInvPi;
      for (int i = 0; i < n; ++i) out[i] += rd[i] * c * (1.0f - rs[i] * fo) * (1.0f - rs[i] * fi);
    }
    sanitizeChannels(out, n);
  }

  // Coefficient form: the same model with truncated products,
  //   coat:    coef[rho_s] · Fc(wo.m) D G2 / (4 cos_o)
  //   diffuse: coef[rho_d] ⊙ (1 − (Fo + Fi) coef[rho_s] + Fo Fi coef[rho_s²]) · cos_i / π
  // (coef[rho_s²] = coef[rho_s] ⊙ coef[rho_s], precomputed when rho_s is untextured).
  void prepareCoefficients(int n) override {
    cd_ = CoeffParam(base_.reflectance, n);
    cs_ = CoeffParam(coat_, n);
    if (!coat_.hasTexture()) cs2_ = fourier::product(cs_.base(), cs_.base());
  }
  bool evalCoefficients(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s,
                        fourier::Coeffs& out) const override {
    Frame f;
    if (!twoSidedFrame(sc, wo, f)) return false;
    Vec3 lo = f.toLocal(wo), li = f.toLocal(wi);
    if (!(lo.z > 0) || !(li.z > 0)) return false;
    const int n = cd_.size();
    out.resize(n);
    fourier::Coeffs rs;
    if (hasCoat_) cs_.eval(sc.uv, rs);
    float fo = coatFresnel(lo.z);
    if (hasCoat_ && ggx_.effectivelySmooth()) {
      if (s && (s->flags & kSpecular)) {
        out = rs * fo;
        return true;
      }
    } else if (hasCoat_) {
      float spec = ggx_.reflectionTerm(lo, li) * coatFresnel(dot(lo, halfVector(lo, li)));
      out = rs * spec;
    }
    if (hasDiffuse_) {
      fourier::Coeffs rd;
      cd_.eval(sc.uv, rd);
      float c = li.z * kInvPi;
      if (hasCoat_) {
        float fi = coatFresnel(li.z);
        fourier::Coeffs rs2 = coat_.hasTexture() ? fourier::product(rs, rs) : cs2_;
        fourier::Coeffs w = fourier::Coeffs::constant(n, 1.0f);
        fourier::addScaled(w, rs, -(fo + fi));
        fourier::addScaled(w, rs2, fo * fi);
        rd = fourier::product(rd, w);
      }
      fourier::addScaled(out, rd, c);
    }
    return out.allFinite();
  }
  // Without a coat the value is coef[rho_d](uv) · cos_i / π: the spectrum does not depend on the
  // directions (one throughput product per hit, integrators/fourier_products.h).
  bool evalCoefficientsScaled(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s,
                              fourier::Coeffs& spectrum, float& scale) const override {
    if (hasCoat_ || !hasDiffuse_) {
      scale = 1.0f;
      return evalCoefficients(sc, wo, wi, s, spectrum);
    }
    Frame f;
    if (!twoSidedFrame(sc, wo, f)) return false;
    Vec3 lo = f.toLocal(wo), li = f.toLocal(wi);
    if (!(lo.z > 0) || !(li.z > 0)) return false;
    scale = li.z * kInvPi;
    cd_.eval(sc.uv, spectrum);
    return spectrum.allFinite();
  }
  size_t coefficientMemoryBytes() const override { return cd_.memoryBytes() + cs_.memoryBytes(); }
  std::string coefficientDescription() const override { return "Lambert + dielectric-Fresnel GGX coat"; }
  std::vector<SpectralParam> spectralParams() const override {
    std::vector<SpectralParam> r;
    if (hasDiffuse_) r.push_back(base_.reflectance);
    if (hasCoat_) r.push_back(coat_);
    return r;
  }

 private:
  float coatFresnel(float cosTheta) const {
    return fresnel_ ? fresnelDielectric(std::clamp(cosTheta, 0.0f, 1.0f), ior_) : 1.0f;
  }
  // Probability of sampling the coat, from wo only (so that sample() and pdf() agree).
  float coatProbability(float cosO) const {
    if (!hasCoat_) return 0.0f;
    if (!hasDiffuse_) return 1.0f;
    float ws = coatAvg_ * coatFresnel(cosO);
    float wd = diffAvg_ * (1.0f - ws);
    float p = (ws + wd > 0) ? ws / (ws + wd) : 0.5f;
    return std::clamp(p, 0.05f, 0.95f);
  }
  float pdfLocal(const Vec3& lo, const Vec3& li, float pc) const {
    return coated::pdfLocal(ggx_, hasCoat_, lo, li, pc);
  }

  LambertLobe base_;
  CoeffParam cd_, cs_;
  fourier::Coeffs cs2_;
  SpectralParam coat_, emission_;
  GGX ggx_;
  bool fresnel_ = true, hasCoat_ = false, hasDiffuse_ = false, hasEmission_ = false;
  float ior_ = 1.5f, coatAvg_ = 0, diffAvg_ = 0;
};

}  // namespace

HF_REGISTER_MATERIAL(HydraMaterial, "hydra_material",
                     "legacy Hydra material: Lambert base with an optional GGX dielectric-Fresnel coat");

}  // namespace hf
