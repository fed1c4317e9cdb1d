// `gltf` material (HydraCore3): the glTF 2.0 metallic-roughness model with an optional clear coat.
//   <color/> (base colour C(λ): value/RGB/spectrum/texture, default 0.5), <metalness/> ([0,1], 0),
//   <coat/> ([0,1], 0), <glossiness/> or <roughness/> ([0,1]; roughness = 1 − glossiness, default
//   roughness 0.5), <fresnel_ior/> (> 0, 1.5), optional packed <glossiness_metalness_coat> texture
//   whose texel (r, g, b) multiplies (glossiness, metalness, coat) per point.
// glTF-native parameters (what the glTF loader writes, docs/gltf.md):
//   <metallic_roughness><texture input_gamma="1"/></metallic_roughness>: glTF's packed texture, texel
//     G multiplies the roughness, B the metalness; <normal_map><texture input_gamma="1"/></normal_map>
//     and <normal_scale val/>: a tangent-space normal map (n = 2 texel − 1, x and y times the scale,
//     in the triangle's uv frame); <alpha_mode val="opaque|mask|blend"/>,
//     <alpha val><texture/></alpha> (factor × texel alpha), <alpha_cutoff val/> (mask, default 0.5):
//     the cut-out (mask: kept where alpha >= cutoff) or stochastic opacity (blend);
//     (the normal map is a NormalPerturbation and alpha an OpacityMask, the core's hooks:
//     shading_normal.h, opacity.h); <transmission val><texture input_gamma="1"/></transmission> (factor × texel R, [0, 1]): a
//     fraction t of the diffuse part becomes a smooth dielectric transmission (refraction with
//     η = fresnel_ior through the shading normal, tinted by C(λ)), see below.
//
// Model (glTF 2.0 spec appendix B, Schlick Fresnel on the half vector h):
//   α = roughness² (clamped ≥ 1e-3: the lobe is never a delta), F0_d = ((ior − 1)/(ior + 1))²,
//   F0(λ) = (1 − m) F0_d + m C(λ)                            (lerp dielectric ↔ metal by metalness m)
//   base  = F0(λ) + (1 − F0(λ)) (1 − wo·h)⁵ · D G2 / (4 cos θo)          (GGX specular)
//         + (1 − m) (1 − S(F0_d, wo·h)) C(λ) cos θi / π                  (diffuse)
//   coat (weight c, scalar Schlick Fc(x) = c · S(F0_d, x), same GGX lobe):
//   f cos θi = Fc(wo·h) D G2/(4 cos θo) + (1 − Fc(cos θo)) (1 − Fc(cos θi)) · base
// with S(F0, x) = F0 + (1 − F0)(1 − x)⁵. Reciprocal (wo·h = wi·h).
// Transmission t (delta lobe, the diffuse term above is multiplied by 1 − t):
//   value = t (1 − m) (1 − S(F0_d, |cos θo|)) · coat terms · C(λ) · (η_o/η_i)², direction refracted
//   (total internal reflection: mirrored, without the η factor);
// it is chosen with probability pt (its estimated weight among the lobes, clamped to [0.05, 0.95]
// when other lobes exist); the non-delta pdf is (1 − pt) × the mixture below.
// Sampling: the GGX lobe (VNDF) with probability p (from the estimated lobe weights at cos θo,
// clamped to [0.05, 0.95] when both lobes exist), else cosine-weighted; pdf = the mixture.
// Coefficient form: Schlick is affine in F0, so coef[F(θ)] = blendConstant(coef[F0], (1−x)⁵, 1)
// (docs/math.md (8.4)) and every other factor is a scalar: exact up to float rounding.
#include <algorithm>
#include <cmath>

#include "hydra_core/base/error.h"
#include "hydra_core/shading/material.h"
#include "hydra_core/shading/opacity.h"
#include "hydra_core/shading/shading_normal.h"
#include "materials/coefficient_material.h"
#include "materials/fresnel.h"
#include "materials/microfacet.h"
#include "materials/sampling_util.h"
#include "materials/spectral_coeffs.h"

namespace hf {

namespace {

constexpr int kLobeDiffuse = 0;
constexpr int kLobeSpecular = 1;
constexpr int kLobeTransmit = 2;

inline float pow5(float x) {
  float x2 = x * x;
  return x2 * x2 * x;
}

class Gltf final : public Material, public CoefficientMaterial {
 public:
  explicit Gltf(MaterialInput& in) {
    const std::string who = "gltf '" + in.name() + "'";
    color_ = in.getSpectral("color", SpectralParam::constant(0.5f), RGBUsage::Albedo);
    auto unit = [&](const std::string& p, float def) {
      float v = in.getFloat(p, def);
      if (!(v >= 0.0f && v <= 1.0f)) fail(in.loc(p), who + ": " + p + " = " + std::to_string(v) + " is outside [0, 1]");
      return v;
    };
    metal_ = unit("metalness", 0.0f);
    coat_ = unit("coat", 0.0f);
    if (in.has("glossiness") && in.has("roughness"))
      fail(in.loc("roughness"), who + ": give either glossiness or roughness, not both");
    gloss_ = in.has("glossiness") ? unit("glossiness", 0.5f) : 1.0f - unit("roughness", 0.5f);
    float ior = in.getFloat("fresnel_ior", 1.5f);
    if (!(ior > 0.0f) || !std::isfinite(ior)) fail(in.loc("fresnel_ior"), who + ": fresnel_ior must be > 0");
    f0d_ = dielectricF0(ior);
    hasPacked_ = in.has("glossiness_metalness_coat");
    if (hasPacked_)
      packed_ = in.getSpectral("glossiness_metalness_coat", SpectralParam::constant(1.0f), RGBUsage::Unbounded);
    colorAvg_ = std::clamp(color_.average(), 0.0f, 1.0f);
    // glTF-native parameters.
    auto textureOf = [&](const std::string& p, TextureRef& out) {
      if (!in.has(p)) return false;
      SpectralParam t = in.getSpectral(p, SpectralParam::constant(1.0f), RGBUsage::Unbounded);
      if (!t.hasTexture() || !t.texture().texture) fail(in.loc(p), who + ": <" + p + "> needs a <texture/>");
      out = t.texture();
      return true;
    };
    hasMR_ = textureOf("metallic_roughness", mr_);
    hasNormalMap_ = textureOf("normal_map", normalMap_);
    normalScale_ = in.getFloat("normal_scale", 1.0f);
    if (!std::isfinite(normalScale_)) fail(in.loc("normal_scale"), who + ": normal_scale must be a finite number");
    const std::string mode = in.getAttr("alpha_mode", "val", "opaque");
    if (mode == "opaque") alphaMode_ = AlphaOpaque;
    else if (mode == "mask") alphaMode_ = AlphaMask;
    else if (mode == "blend") alphaMode_ = AlphaBlend;
    else fail(in.loc("alpha_mode"), who + ": alpha_mode must be opaque, mask or blend, got '" + mode + "'");
    if (in.has("alpha")) {
      SpectralParam a = in.getSpectral("alpha", SpectralParam::constant(1.0f), RGBUsage::Unbounded);
      alphaValue_ = a.kind() == SpectralParam::Kind::Constant ? a.constantValue() : a.average();
      if (!(alphaValue_ >= 0.0f && alphaValue_ <= 1.0f)) fail(in.loc("alpha"), who + ": alpha must be in [0, 1]");
      if (a.hasTexture()) alphaTex_ = a.texture(), hasAlphaTex_ = true;
    }
    alphaCutoff_ = in.getFloat("alpha_cutoff", 0.5f);
    if (!std::isfinite(alphaCutoff_)) fail(in.loc("alpha_cutoff"), who + ": alpha_cutoff must be a number");
    if (in.has("transmission")) {
      SpectralParam t = in.getSpectral("transmission", SpectralParam::constant(0.0f), RGBUsage::Unbounded);
      trans_ = t.kind() == SpectralParam::Kind::Constant ? t.constantValue() : t.average();
      if (!(trans_ >= 0.0f && trans_ <= 1.0f)) fail(in.loc("transmission"), who + ": transmission must be in [0, 1]");
      if (t.hasTexture()) transTex_ = t.texture(), hasTransTex_ = true;
    }
    ior_ = ior;
    // glTF alpha through the core's opacity hook (opacity.h): MASK = cut-off test, BLEND =
    // stochastic opacity; the value is alpha x the base colour texture's alpha channel.
    mask_.mode = alphaMode_ == AlphaBlend ? OpacityMask::Mode::Stochastic : OpacityMask::Mode::Cutoff;
    mask_.channel = OpacityMask::Channel::Alpha;
    mask_.factor = alphaValue_;
    mask_.cutoff = alphaCutoff_;
    if (hasAlphaTex_) mask_.setTexture(alphaTex_);
    // The normal map through the core's shading-normal hook (shading_normal.h), applied by the
    // path tracer before this material is sampled or evaluated.
    if (hasNormalMap_) {
      normalPert_ = NormalPerturbation::normalMap(normalMap_);
      normalPert_.scale = normalScale_;
    }
  }
  std::string typeName() const override { return "gltf"; }
  uint32_t flags() const override {
    return kReflection | kDiffuse | kGlossy | (trans_ > 0 ? (kTransmission | kSpecular) : 0u);
  }
  const OpacityMask* opacity() const override { return alphaMode_ != AlphaOpaque ? &mask_ : nullptr; }
  const NormalPerturbation* normalPerturbation() const override { return hasNormalMap_ ? &normalPert_ : nullptr; }

  struct Point {
    float metal, coat;
    GGX ggx;
    float trans = 0;
  };
  Point point(const ShadingContext& sc) const {
    float g = gloss_, m = metal_, c = coat_;
    if (hasPacked_) {
      float t[3];
      packed_.eval(sc, SpectralQuery{SpectralQuery::RGB, nullptr, 3}, t);
      g = std::clamp(g * t[0], 0.0f, 1.0f);
      m = std::clamp(m * t[1], 0.0f, 1.0f);
      c = std::clamp(c * t[2], 0.0f, 1.0f);
    }
    float r = 1.0f - g;
    if (hasMR_) {
      Vec4 t = mr_.sample(sc);
      r = std::clamp(r * t.y, 0.0f, 1.0f);
      m = std::clamp(m * t.z, 0.0f, 1.0f);
    }
    float a = std::max(r * r, kDeltaAlpha);
    Point P{m, c, GGX(a, a)};
    P.trans = trans_;
    if (hasTransTex_ && trans_ > 0) P.trans = std::clamp(trans_ * transTex_.sample(sc).x, 0.0f, 1.0f);
    return P;
  }

  bool sample(const ShadingContext& sc, const Vec3& wo, float uc, Vec2 u, float heroLambda,
              BSDFSample& s) const override {
    Frame f;
    Vec3 lo;
    if (!twoSidedLocal(sc, wo, f, lo)) return false;
    Point P = point(sc);
    const float pt = transProbability(P, lo.z);
    s.eta = 1;
    s.wavelengthDependentDirection = false;
    if (uc < pt) return sampleTransmission(sc, wo, P, pt, s);
    uc = pt > 0 ? std::min((uc - pt) / (1.0f - pt), 0.99999994f) : uc;
    float ps = specProbability(P, lo.z);
    Vec3 li;
    if (uc < ps) {
      Vec3 m = P.ggx.sampleVisibleNormal(lo, u);
      if (!(dot(lo, m) > 0)) return false;
      li = reflectAbout(lo, m);
      s.lobe = kLobeSpecular;
      s.flags = kReflection | kGlossy;
    } else {
      li = sampleCosineHemisphere(u);
      s.lobe = kLobeDiffuse;
      s.flags = kReflection | kDiffuse;
    }
    if (!(li.z > 0)) return false;
    s.wi = normalize(f.toWorld(li));
    s.pdf = (1.0f - pt) * pdfLocal(P, lo, f.toLocal(s.wi), ps);
    return s.pdf > 0 && std::isfinite(s.pdf);
  }

  float pdf(const ShadingContext& sc, const Vec3& wo, const Vec3& wi) const override {
    Frame f;
    if (!twoSidedFrame(sc, wo, f)) return 0.0f;
    Vec3 lo = f.toLocal(wo);
    if (!(lo.z > 0)) return 0.0f;
    Point P = point(sc);
    return (1.0f - transProbability(P, lo.z)) * pdfLocal(P, lo, f.toLocal(wi), specProbability(P, lo.z));
  }

  // The transmission lobe: refraction through the (unflipped) shading normal.
  bool sampleTransmission(const ShadingContext& sc, const Vec3& wo, const Point& P, float pt, BSDFSample& s) const {
    Frame f;
    if (!orientedFrame(sc, f)) return false;
    Vec3 lo = f.toLocal(wo);
    if (!(lo.z != 0.0f) || !std::isfinite(lo.z)) return false;
    const float etaRel = lo.z > 0 ? ior_ : 1.0f / ior_;  // η_i / η_o
    const float sin2T = (1.0f - lo.z * lo.z) / (etaRel * etaRel);
    s.lobe = kLobeTransmit;
    s.pdf = pt;
    if (sin2T >= 1.0f) {  // total internal reflection
      s.wi = normalize(f.toWorld(Vec3(-lo.x, -lo.y, lo.z)));
      s.flags = kReflection | kSpecular;
      s.eta = 1;
      return true;
    }
    const float cosT = std::sqrt(std::max(0.0f, 1.0f - sin2T));
    s.wi = normalize(f.toWorld(Vec3(-lo.x / etaRel, -lo.y / etaRel, lo.z > 0 ? -cosT : cosT)));
    s.flags = kTransmission | kSpecular;
    s.eta = etaRel;
    return true;
  }
  // The scalar factor of the transmission lobe's value (× C(λ)).
  float transmissionWeight(const ShadingContext& sc, const Vec3& wo, const BSDFSample& s) const {
    Frame f;
    if (!orientedFrame(sc, f)) return 0.0f;
    const float co = std::abs(dot(wo, f.n)), ci = std::abs(dot(s.wi, f.n));
    Point P = point(sc);
    float keep = (1.0f - P.coat * fresnelSchlick(f0d_, co)) * (1.0f - P.coat * fresnelSchlick(f0d_, ci));
    float w = P.trans * (1.0f - P.metal) * (1.0f - fresnelSchlick(f0d_, co)) * keep;
    if (s.flags & kTransmission) w /= s.eta * s.eta;
    return std::isfinite(w) ? w : 0.0f;
  }

  // The scalar factors of the model for (wo, wi):
  //   value(λ) = spec · F(λ) + diff · C(λ) + coatSpec,   F(λ) = F0(λ) + (1 − F0(λ)) w5.
  struct Terms {
    float spec = 0, diff = 0, coatSpec = 0, w5 = 0, metal = 0;
  };
  bool terms(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, Terms& t) const {
    Frame f;
    if (!twoSidedFrame(sc, wo, f)) return false;
    Vec3 lo = f.toLocal(wo), li = f.toLocal(wi);
    if (!(lo.z > 0) || !(li.z > 0)) return false;
    Point P = point(sc);
    Vec3 h = halfVector(lo, li);
    float vh = std::clamp(dot(lo, h), 0.0f, 1.0f);
    float geom = P.ggx.reflectionTerm(lo, li);
    t.w5 = pow5(1.0f - vh);
    t.metal = P.metal;
    float keep = (1.0f - P.coat * fresnelSchlick(f0d_, lo.z)) * (1.0f - P.coat * fresnelSchlick(f0d_, li.z));
    t.spec = geom * keep;
    t.diff = (1.0f - P.trans) * (1.0f - P.metal) * (1.0f - fresnelSchlick(f0d_, vh)) * li.z * kInvPi * keep;
    t.coatSpec = P.coat * fresnelSchlick(f0d_, vh) * geom;
    return true;
  }

  void eval(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s,
            const SpectralQuery& q, float* out) const override {
    int n = channelCount(q);
    fillChannels(out, n, 0.0f);
    if (s && s->lobe == kLobeTransmit) {
      const float w = transmissionWeight(sc, wo, *s);
      ChannelBuffer c(n);
      evalParam(color_, sc, q, c.data());
      for (int i = 0; i < n; ++i) out[i] = w * std::clamp(c[i], 0.0f, 1.0f);
      sanitizeChannels(out, n);
      return;
    }
    Terms t;
    if (!terms(sc, wo, wi, t)) return;
    ChannelBuffer c(n);
    evalParam(color_, sc, q, c.data());
    for (int i = 0; i < n; ++i) {
      float C = std::clamp(c[i], 0.0f, 1.0f);
      float F0 = (1.0f - t.metal) * f0d_ + t.metal * C;
      float F = F0 + (1.0f - F0) * t.w5;
      out[i] = t.spec * F + t.diff * C + t.coatSpec;
    }
    sanitizeChannels(out, n);
  }

  // ---- coefficient form
  void prepareCoefficients(int n) override {
    n_ = n;
    coefC_ = CoeffParam(color_, n);
  }
  bool evalCoefficients(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s,
                        fourier::Coeffs& out) const override {
    if (s && s->lobe == kLobeTransmit) {
      coefC_.eval(sc, out);
      out = out * transmissionWeight(sc, wo, *s);
      return out.allFinite();
    }
    Terms t;
    if (!terms(sc, wo, wi, t)) return false;
    fourier::Coeffs C;
    coefC_.eval(sc, C);
    // F0 = m C + (1 − m) F0_d;  F = (1 − w5) F0 + w5;  out = spec F + diff C + coatSpec
    fourier::Coeffs F0 = C * t.metal;
    F0.c[0] += (1.0f - t.metal) * f0d_;
    fourier::Coeffs F = fourier::blendConstant(F0, t.w5, 1.0f);
    out = F * t.spec;
    fourier::addScaled(out, C, t.diff);
    out.c[0] += t.coatSpec;
    return out.allFinite();
  }
  size_t coefficientMemoryBytes() const override { return coefC_.memoryBytes(); }
  std::string coefficientDescription() const override { return "glTF metallic-roughness, Schlick (affine, exact)"; }
  std::vector<SpectralParam> spectralParams() const override { return {color_}; }

 private:
  float transProbability(const Point& P, float cosO) const {
    if (!(P.trans > 0)) return 0.0f;
    float fs = fresnelSchlick((1.0f - P.metal) * f0d_ + P.metal * colorAvg_, cosO);
    float fc = P.coat * fresnelSchlick(f0d_, cosO);
    float ws = fc + (1.0f - fc) * fs;
    float base = (1.0f - fc) * (1.0f - P.metal) * (1.0f - fresnelSchlick(f0d_, cosO)) * std::max(colorAvg_, 1e-3f);
    float wt = base * P.trans, wd = base * (1.0f - P.trans);
    if (!(wt > 0)) return 0.0f;
    return std::clamp(wt / (ws + wd + wt), 0.05f, 0.95f);
  }
  float specProbability(const Point& P, float cosO) const {
    float fs = fresnelSchlick((1.0f - P.metal) * f0d_ + P.metal * colorAvg_, cosO);
    float fc = P.coat * fresnelSchlick(f0d_, cosO);
    float ws = fc + (1.0f - fc) * fs;
    float wd = (1.0f - fc) * (1.0f - P.metal) * (1.0f - P.trans) * (1.0f - fresnelSchlick(f0d_, cosO)) * colorAvg_;
    if (!(wd > 0)) return 1.0f;
    return std::clamp(ws / (ws + wd), 0.05f, 0.95f);
  }
  static float pdfLocal(const Point& P, const Vec3& lo, const Vec3& li, float ps) {
    if (!(lo.z > 0) || !(li.z > 0)) return 0.0f;
    return ps * P.ggx.reflectionPdf(lo, li) + (1.0f - ps) * li.z * kInvPi;
  }

  enum AlphaMode { AlphaOpaque, AlphaMask, AlphaBlend };
  SpectralParam color_, packed_;
  float metal_ = 0, coat_ = 0, gloss_ = 0.5f, f0d_ = 0.04f, colorAvg_ = 0.5f, ior_ = 1.5f;
  bool hasPacked_ = false;
  TextureRef mr_, normalMap_, alphaTex_, transTex_;
  bool hasMR_ = false, hasNormalMap_ = false, hasAlphaTex_ = false, hasTransTex_ = false;
  float normalScale_ = 1, alphaValue_ = 1, alphaCutoff_ = 0.5f, trans_ = 0;
  AlphaMode alphaMode_ = AlphaOpaque;
  OpacityMask mask_;
  NormalPerturbation normalPert_;
  int n_ = 0;
  CoeffParam coefC_;
};

}  // namespace

HF_REGISTER_MATERIAL(Gltf, "gltf", "glTF 2.0 metallic-roughness (Lambert + GGX, Schlick Fresnel) with a clear coat");

}  // namespace hf
