// `gltf` material (HydraCore3): the glTF 2.0 metallic-roughness model with an optional clear coat.
//   <color/> (base colour C(λ): value/RGB/spectrum/texture, default 0.5), <metalness/> ([0,1], 0),
//   <coat/> ([0,1], 0), <glossiness/> or <roughness/> ([0,1]; roughness = 1 − glossiness, default
//   roughness 0.5), <fresnel_ior/> (> 0, 1.5), optional packed <glossiness_metalness_coat> texture
//   whose texel (r, g, b) multiplies (glossiness, metalness, coat) per point.
//
// Model (glTF 2.0 spec appendix B, Schlick Fresnel on the half vector h):
//   α = roughness² (clamped ≥ 1e-3: the lobe is never a delta), F0_d = ((ior − 1)/(ior + 1))²,
//   F0(λ) = (1 − m) F0_d + m C(λ)                            (lerp dielectric ↔ metal by metalness m)
//   base  = F0(λ) + (1 − F0(λ)) (1 − wo·h)⁵ · D G2 / (4 cos θo)          (GGX specular)
//         + (1 − m) (1 − S(F0_d, wo·h)) C(λ) cos θi / π                  (diffuse)
//   coat (weight c, scalar Schlick Fc(x) = c · S(F0_d, x), same GGX lobe):
//   f cos θi = Fc(wo·h) D G2/(4 cos θo) + (1 − Fc(cos θo)) (1 − Fc(cos θi)) · base
// with S(F0, x) = F0 + (1 − F0)(1 − x)⁵. Reciprocal (wo·h = wi·h).
// Sampling: the GGX lobe (VNDF) with probability p (from the estimated lobe weights at cos θo,
// clamped to [0.05, 0.95] when both lobes exist), else cosine-weighted; pdf = the mixture.
// Coefficient form: Schlick is affine in F0, so coef[F(θ)] = blendConstant(coef[F0], (1−x)⁵, 1)
// (MATH §8.1) and every other factor is a scalar: exact up to float rounding.
#include <algorithm>
#include <cmath>

#include "hydra_core/error.h"
#include "hydra_core/material.h"
#include "materials/coefficient_material.h"
#include "materials/fresnel.h"
#include "materials/microfacet.h"
#include "materials/sampling_util.h"
#include "materials/spectral_coeffs.h"

namespace hf {

namespace {

constexpr int kLobeDiffuse = 0;
constexpr int kLobeSpecular = 1;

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
  }
  std::string typeName() const override { return "gltf"; }
  uint32_t flags() const override { return kReflection | kDiffuse | kGlossy; }

  struct Point {
    float metal, coat;
    GGX ggx;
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
    float a = std::max(r * r, kDeltaAlpha);
    return {m, c, GGX(a, a)};
  }

  bool sample(const ShadingContext& sc, const Vec3& wo, float uc, Vec2 u, float heroLambda,
              BSDFSample& s) const override {
    Frame f;
    if (!twoSidedFrame(sc, wo, f)) return false;
    Vec3 lo = f.toLocal(wo);
    if (!(lo.z > 0)) return false;
    Point P = point(sc);
    float ps = specProbability(P, lo.z);
    s.eta = 1;
    s.wavelengthDependentDirection = false;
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
    s.pdf = pdfLocal(P, lo, f.toLocal(s.wi), ps);
    return s.pdf > 0 && std::isfinite(s.pdf);
  }

  float pdf(const ShadingContext& sc, const Vec3& wo, const Vec3& wi) const override {
    Frame f;
    if (!twoSidedFrame(sc, wo, f)) return 0.0f;
    Vec3 lo = f.toLocal(wo);
    if (!(lo.z > 0)) return 0.0f;
    Point P = point(sc);
    return pdfLocal(P, lo, f.toLocal(wi), specProbability(P, lo.z));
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
    t.diff = (1.0f - P.metal) * (1.0f - fresnelSchlick(f0d_, vh)) * li.z * kInvPi * keep;
    t.coatSpec = P.coat * fresnelSchlick(f0d_, vh) * geom;
    return true;
  }

  void eval(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s,
            const SpectralQuery& q, float* out) const override {
    int n = channelCount(q);
    fillChannels(out, n, 0.0f);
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
  float specProbability(const Point& P, float cosO) const {
    float fs = fresnelSchlick((1.0f - P.metal) * f0d_ + P.metal * colorAvg_, cosO);
    float fc = P.coat * fresnelSchlick(f0d_, cosO);
    float ws = fc + (1.0f - fc) * fs;
    float wd = (1.0f - fc) * (1.0f - P.metal) * (1.0f - fresnelSchlick(f0d_, cosO)) * colorAvg_;
    if (!(wd > 0)) return 1.0f;
    return std::clamp(ws / (ws + wd), 0.05f, 0.95f);
  }
  static float pdfLocal(const Point& P, const Vec3& lo, const Vec3& li, float ps) {
    if (!(lo.z > 0) || !(li.z > 0)) return 0.0f;
    return ps * P.ggx.reflectionPdf(lo, li) + (1.0f - ps) * li.z * kInvPi;
  }

  SpectralParam color_, packed_;
  float metal_ = 0, coat_ = 0, gloss_ = 0.5f, f0d_ = 0.04f, colorAvg_ = 0.5f;
  bool hasPacked_ = false;
  int n_ = 0;
  CoeffParam coefC_;
};

}  // namespace

HF_REGISTER_MATERIAL(Gltf, "gltf", "glTF 2.0 metallic-roughness (Lambert + GGX, Schlick Fresnel) with a clear coat");

}  // namespace hf
