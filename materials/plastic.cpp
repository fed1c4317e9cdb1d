// `plastic` material (HydraCore3): a diffuse base under a rough dielectric coat.
//   <reflectance/> (base albedo, value/RGB/spectrum/texture), <int_ior/> (1.49), <ext_ior/> (1.0),
//   <alpha/> (GGX, (0, 1], default 0.1; < 1e-3 is a smooth coat), <nonlinear val="0|1"/>,
//   <fresnel type="exact|schlick|belcour"/> (default exact; belcour = the 4-term preintegrable
//   decomposition of materials/belcour.h fitted to the exact dielectric Fresnel of η).
// IORs are scalars here (η = int_ior/ext_ior); a spectral plastic IOR is not supported.
//
// Model (the standard "Fresnel on entry and exit" approximation, Mitsuba's plastic/roughplastic):
//   f cos θi = F(wo·m) D G2 / (4 cos θo)                                   (coat, Cook–Torrance)
//            + (1 − F(cos θo)) (1 − F(cos θi)) · R_eff(λ) cos θi / π         (base)
//   R_eff = R / (η² (1 − F̄_int))          (nonlinear = 0: linear in R)
//   R_eff = R / (η² (1 − R F̄_int))        (nonlinear = 1: internal scattering shifts the colour)
// F̄_ext = ∫ F(μ) 2μ dμ is the hemispherical average of the chosen Fresnel from outside and
// F̄_int := 1 − (1 − F̄_ext)/η² (the identity that holds for the exact Fresnel), so that for R = 1
// the base reflects exactly 1 − F(cos θo) of the light: energy is conserved up to the coat's
// microfacet (multiple-scattering) loss. Both lobes are reciprocal. The macro-surface cosines are
// used for the base's Fresnel factors, the microfacet cosine wo·m for the coat.
// Sampling: the coat lobe (VNDF) with probability p = F(cos θo) / (F(cos θo) + (1 − F(cos θo)) R̄)
// clamped to [0.05, 0.95] (R̄ = average albedo), else the cosine-weighted base; pdf is the mixture.
//
// Coefficient form: every Fresnel factor is a scalar (the IOR is real and constant), so the
// coat is a scalar times the constant spectrum and the base is a scalar times coef[R_eff]
// (linear: coef[R] scaled; nonlinear: the projection of R/(1 − R F̄_int), untextured R only).
#include <algorithm>
#include <cmath>

#include "hydra_core/base/error.h"
#include "hydra_core/shading/material.h"
#include "hydra_fourier/projection.h"
#include "materials/belcour.h"
#include "materials/coefficient_material.h"
#include "materials/fresnel.h"
#include "materials/coated_diffuse.h"
#include "materials/microfacet.h"
#include "materials/sampling_util.h"
#include "materials/spectral_coeffs.h"

namespace hf {

namespace {

constexpr int kLobeBase = 0;
constexpr int kLobeCoat = 1;

class Plastic final : public Material, public CoefficientMaterial {
 public:
  explicit Plastic(MaterialInput& in) {
    const std::string who = "plastic '" + in.name() + "'";
    std::string bsdf = in.getAttr("bsdf", "type", "ggx");
    if (bsdf != "ggx")
      fail(in.loc("bsdf"), who + ": unsupported bsdf type '" + bsdf + "'; valid choices are: ggx");
    reflectance_ = in.getSpectral("reflectance", SpectralParam::constant(0.5f), RGBUsage::Albedo);
    float ii = in.getFloat("int_ior", 1.49f), ei = in.getFloat("ext_ior", 1.0f);
    if (!(ii > 0) || !std::isfinite(ii)) fail(in.loc("int_ior"), who + ": int_ior must be > 0");
    if (!(ei > 0) || !std::isfinite(ei)) fail(in.loc("ext_ior"), who + ": ext_ior must be > 0");
    eta_ = ii / ei;
    float a = in.getFloat("alpha", 0.1f);
    if (!(a > 0.0f && a <= 1.0f))
      fail(in.loc("alpha"), who + ": alpha = " + std::to_string(a) + " is outside (0, 1]");
    ggx_ = GGX(a, a);
    nonlinear_ = in.getFloat("nonlinear", 0.0f) != 0.0f;
    std::string fr = in.getAttr("fresnel", "type", "exact");
    if (fr != "exact" && fr != "schlick" && fr != "belcour")
      fail(in.loc("fresnel"), who + ": unsupported fresnel type '" + fr + "'; valid choices are: exact, schlick, belcour");
    schlick_ = fr == "schlick";
    belcour_ = fr == "belcour";
    if (belcour_) belcour::conductorCoeffs(eta_, 0.0f, belcourC_);
    f0_ = dielectricF0(eta_);
    // F̄_ext by Gauss–Legendre-free midpoint quadrature in μ (2000 nodes: error ~1e-7).
    double acc = 0;
    const int N = 2000;
    for (int i = 0; i < N; ++i) {
      double mu = (i + 0.5) / N;
      acc += fresnel(float(mu)) * 2.0 * mu / N;
    }
    fAvgExt_ = float(acc);
    fAvgInt_ = 1.0f - (1.0f - fAvgExt_) / (eta_ * eta_);
    albedoAvg_ = std::clamp(reflectance_.average(), 0.0f, 1.0f);
    loc_ = in.loc();
    name_ = in.name();
  }
  std::string typeName() const override { return "plastic"; }
  uint32_t flags() const override {
    return kReflection | kDiffuse | (ggx_.effectivelySmooth() ? kSpecular : kGlossy);
  }

  bool sample(const ShadingContext& sc, const Vec3& wo, float uc, Vec2 u, float heroLambda,
              BSDFSample& s) const override {
    Frame f;
    Vec3 lo;
    if (!twoSidedLocal(sc, wo, f, lo)) return false;
    return coated::sample(ggx_, true, f, lo, uc, u, coatProbability(lo.z), kLobeCoat, kLobeBase, s);
  }

  float pdf(const ShadingContext& sc, const Vec3& wo, const Vec3& wi) const override {
    Frame f;
    if (!twoSidedFrame(sc, wo, f)) return 0.0f;
    Vec3 lo = f.toLocal(wo);
    if (!(lo.z > 0)) return 0.0f;
    return pdfLocal(lo, f.toLocal(wi), coatProbability(lo.z));
  }

  // Scalar weights of the two lobes for (wo, wi): value = coat + base · R_eff.
  bool weights(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s, float& coat,
               float& base) const {
    coat = base = 0;
    Frame f;
    if (!twoSidedFrame(sc, wo, f)) return false;
    Vec3 lo = f.toLocal(wo), li = f.toLocal(wi);
    if (!(lo.z > 0) || !(li.z > 0)) return false;
    const float fo = fresnel(lo.z);
    if (ggx_.effectivelySmooth()) {
      if (s && (s->flags & kSpecular)) {  // the mirror coat alone: value / pdf = F / pc
        coat = fo;
        return true;
      }
    } else {
      coat = ggx_.reflectionTerm(lo, li) * fresnel(dot(lo, halfVector(lo, li)));
    }
    base = (1.0f - fo) * (1.0f - fresnel(li.z)) * li.z * kInvPi / (eta_ * eta_);
    return true;
  }

  void eval(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s,
            const SpectralQuery& q, float* out) const override {
    int n = channelCount(q);
    fillChannels(out, n, 0.0f);
    float coat, base;
    if (!weights(sc, wo, wi, s, coat, base)) return;
    ChannelBuffer r(n);
    if (base > 0) {
      evalParam(reflectance_, sc, q, r.data());
      for (int i = 0; i < n; ++i) r[i] = effective(std::clamp(r[i], 0.0f, 1.0f));
    }
    for (int i = 0; i < n; ++i) out[i] = coat + (base > 0 ? base * r[i] : 0.0f);
    sanitizeChannels(out, n);
  }

  // ---- coefficient form
  void prepareCoefficients(int n) override {
    n_ = n;
    if (nonlinear_) {
      if (reflectance_.hasTexture())
        fail(loc_, "plastic '" + name_ + "': a textured reflectance with nonlinear = 1 has no coefficient (Fourier) form");
      reff_ = CoeffParam();
      reffBase_ = fourier::projectFunction(
                      [this](double l) { return effective(std::clamp(reflectance_.evalBase(float(l)), 0.0f, 1.0f)); }, n)
                      .cast<float>();
    } else {
      reff_ = CoeffParam(reflectance_, n);
    }
  }
  bool evalCoefficients(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s,
                        fourier::Coeffs& out) const override {
    float coat, base;
    if (!weights(sc, wo, wi, s, coat, base)) return false;
    if (base > 0) {
      if (nonlinear_) out = reffBase_;
      else {
        reff_.eval(sc, out);
        out = out * (1.0f / (1.0f - fAvgInt_));
      }
      out = out * base;
    } else {
      out.resize(n_);
    }
    out.c[0] += coat;
    return out.allFinite();
  }
  size_t coefficientMemoryBytes() const override { return reff_.memoryBytes(); }
  std::string coefficientDescription() const override {
    return std::string("GGX dielectric coat (") + (schlick_ ? "Schlick" : belcour_ ? "Belcour" : "exact") +
           " Fresnel, scalar) over a Lambert base" + (nonlinear_ ? " (nonlinear, projected R/(1-R Fint))" : "");
  }
  std::vector<SpectralParam> spectralParams() const override { return {reflectance_}; }

  float fresnel(float cosTheta) const {
    cosTheta = std::clamp(cosTheta, 0.0f, 1.0f);
    if (belcour_) return std::clamp(belcour::evalModel(cosTheta, belcourC_), 0.0f, 1.0f);
    return schlick_ ? fresnelSchlick(f0_, cosTheta) : fresnelDielectric(cosTheta, eta_);
  }
  float effective(float r) const {
    return nonlinear_ ? r / (1.0f - r * fAvgInt_) : r / (1.0f - fAvgInt_);
  }

 private:
  float coatProbability(float cosO) const {
    float fo = fresnel(cosO);
    float wd = (1.0f - fo) * albedoAvg_;
    float p = fo + wd > 0 ? fo / (fo + wd) : 0.5f;
    return std::clamp(p, 0.05f, 0.95f);
  }
  float pdfLocal(const Vec3& lo, const Vec3& li, float pc) const {
    return coated::pdfLocal(ggx_, true, lo, li, pc);
  }

  SpectralParam reflectance_;
  SourceLoc loc_;
  std::string name_;
  GGX ggx_;
  float eta_ = 1.49f, f0_ = 0.04f, fAvgExt_ = 0, fAvgInt_ = 0, albedoAvg_ = 0.5f;
  bool nonlinear_ = false, schlick_ = false, belcour_ = false;
  double belcourC_[4] = {0, 0, 0, 0};
  int n_ = 0;
  CoeffParam reff_;
  fourier::Coeffs reffBase_;
};

}  // namespace

HF_REGISTER_MATERIAL(Plastic, "plastic",
                     "rough plastic: GGX dielectric coat (exact or Schlick Fresnel) over a Lambert base");

}  // namespace hf
