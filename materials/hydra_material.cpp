// `hydra_material`: the legacy HydraAPI / 3ds Max material, HydraCore2's model, as a composition of
// reusable lobes (each in its own file) in both the wavelength and the coefficient domain.
//
//   <diffuse brdf_type="lambert|orennayar"><color/><roughness/></diffuse>          lambert.h, oren_nayar.h
//   <reflectivity brdf_type="phong|torranse_sparrow|beckmann|ggx|trggx">           glossy_lobe.h (+ files)
//     <color/><glossiness/><extrusion/><fresnel/><fresnel_ior/><anisotropy rot flip_axis/><energy_fix/>
//   <transparency><color/><glossiness/><ior/><thin_walled/><fog_color/><fog_multiplier/></transparency>
//                                                                                    rough_transmission.h, beer_lambert.h
//   <translucency><color/></translucency>                                            translucency.h
//   <emission><color/><multiplier/><cast_gi/></emission>                             (the area light / surface emits;
//                                                                                    cast_gi 0: not after a diffuse bounce)
//   <opacity smooth skip_shadow><texture/></opacity>                                 hydra_core/shading/opacity.h
//   <displacement type="height_bump|normal_bump"><height_map amount/>|<normal_map><invert/></normal_map>
//                                                                                    hydra_core/shading/shading_normal.h
//   and HydraCore3's simple form <bsdf type="lambert"/><reflectance/>.
//
// Composition (HydraCore2's blend tree, written out as per-point scalar weights of four lobes):
//   D  = the base: Lambert or Oren–Nayar × ρd, or with a translucency colour ρt:
//        ½ρt·Translucent + (1 − max ρt)·Diffuse   (HydraCore2 halves the translucency colour)
//   S  = the reflectivity lobe × ρs (a perfect mirror for an untextured glossiness ≥ 0.995)
//   T  = the transparency lobe × ρT: rough (GGX, alpha = (1 − g)²) or smooth refraction with ior,
//        thin-walled glass (thin_walled = 1 or ior = 0: straight through), Beer–Lambert fog;
//        the rough lobes are divided by their single-scattering albedo (rough_transmission.h), so
//        that a white lossless glass passes everything at every glossiness (HydraCore2's GGX glass
//        applies a tabulated multiple-scattering factor only with energy_fix)
//   αS = ext(ρs) · F(|cos θo|, fresnel_ior) with fresnel = 1, else ext(ρs); ext = max (maxcolor,
//        colored) or luminance of the RGB colour; F the dielectric Fresnel of the view direction.
//   wS = αS with fresnel = 1, else 1 ("the reflection weight is one").
//        present lobes         weights
//        D S T                 S: ext(ρT)·wS,  T: ext(ρT)·(1 − αS),  D: 1 − ext(ρT)
//        S T                   S: wS,          T: 1 − αS
//        D S  (or S, fresnel)  S: wS,          D: 1 − αS
//        D T                   T: 1,           D: 1 − max(ρT)
//        single lobe           1
//   value = Σ w_X ρ_X f_X  (+ wS ρs² fS k for the GGX energy_fix, k = (1 − E)/E), times the fog
//   transmittance exp(−σ d) when wo is inside the object (d = the segment that arrived there).
// The weights depend on wo (and uv), not on wi: exactly what HydraCore2 computes on camera paths,
// but NOT reciprocal; each lobe on its own is (tests/materials/test_legacy_lobes.cpp).
// Sampling picks a lobe with probability ∝ w_X · mean(ρ_X) (from wo and uv only), samples it and
// returns the mixture pdf of the non-delta lobes; a mirror S and a smooth T are delta lobes.
// Coefficient form: the same sum with each ρ_X as coefficients (ρs² and the fog by truncated
// products); directional sampling is shared.
// The parameters are read and checked, and the lobe structure chosen, in hydra_material_params.cpp.
#include <algorithm>
#include <cmath>

#include "hydra_core/base/error.h"
#include "hydra_core/shading/material.h"
#include "materials/coefficient_material.h"
#include "materials/fresnel.h"
#include "materials/hydra_material_params.h"
#include "materials/legacy_glossiness.h"
#include "materials/power_cosine.h"
#include "materials/sampling_util.h"
#include "materials/spectral_coeffs.h"
#include "materials/translucency.h"

namespace hf {

namespace {

enum Lobe { kD = 0, kS = 1, kT = 2, kTr = 3, kLobes = 4 };

// Mean of the three channels, for lobe selection.
float meanRGB(const Vec3& c) { return (c.x + c.y + c.z) / 3.0f; }

class HydraMaterial final : public Material, public CoefficientMaterial, private HydraMaterialParams {
 public:
  explicit HydraMaterial(MaterialInput& in) : HydraMaterialParams(in) {}

  std::string typeName() const override { return "hydra_material"; }
  uint32_t flags() const override { return flags_; }
  const SpectralParam* emission() const override { return hasEmission_ ? &emission_ : nullptr; }
  bool emissionCastsGI() const override { return castGI_; }
  const OpacityMask* opacity() const override { return hasOpacity_ ? &opacity_ : nullptr; }
  const NormalPerturbation* normalPerturbation() const override { return hasBump_ ? &bump_ : nullptr; }
  bool shadowsPassLightWithoutCaustics() const override {
    return (flags_ & kTransmission) && (flags_ & (kSpecular | kGlossy));
  }

  // ------------------------------------------------------------------------------------------
  // Per-point state: frames, weights, lobe parameters (from sc and wo only).
  struct Point {
    Frame f2;        // two-sided frame (n towards wo)
    Frame fS;        // the reflectivity frame (anisotropy axis = x)
    Frame fT;        // oriented frame (n = the shading normal, not flipped)
    Vec3 loD, loS, loT;
    float w[kLobes] = {0, 0, 0, 0};
    float prob[kLobes] = {0, 0, 0, 0};
    GlossyParams gp;
    bool sMirror = false, tSmooth = false, tThin = false;
    float tEta = 1.5f, tAlpha = 0, tCosPower = 0;
    float tComp = 1;  // the rough transmission's albedo compensation 1/E(μo) (rough_transmission.h)
    float ms = 0;  // GGX energy fix k
    bool inside = false;
  };

  bool setup(const ShadingContext& sc, const Vec3& wo, Point& P) const {
    if (!twoSidedFrame(sc, wo, P.f2)) return false;
    P.loD = P.f2.toLocal(wo);
    if (!(P.loD.z > 0)) return false;
    if (!orientedFrame(sc, P.fT)) return false;
    P.loT = P.fT.toLocal(wo);
    P.inside = dot(wo, sc.ng) < 0;
    const TexturePoint& uv = sc;  // where the textures are evaluated
    // S frame and parameters
    if (hasS_) {
      P.fS = P.f2;
      if (sLobe_ && sLobe_->anisotropic()) {
        const float rot = std::clamp(anisoRot_.at(uv), 0.0f, 1.0f) * 2.0f * kPi;
        Vec3 x = P.f2.t, y = P.f2.s;  // HydraCore2: the roughness axis along the bitangent...
        if (flipAxis_) std::swap(x, y);  // ...or, with flip_axis, along the tangent
        if (rot != 0.0f) {
          const float c = std::cos(rot), s = std::sin(rot);
          const Vec3 n = P.f2.n;
          x = x * c + cross(n, x) * s;
          y = cross(n, x);
        } else {
          y = cross(P.f2.n, x);
        }
        P.fS.s = x;
        P.fS.t = y;
      }
      P.loS = P.fS.toLocal(wo);
      P.sMirror = sMirror_;
      float g = gloss_.value;
      if (gloss_.textured) g = std::clamp(gloss_.at(uv), 0.0f, legacy::kMaxTexturedGlossiness);
      P.gp.glossiness = std::clamp(g, 0.0f, 1.0f);
      P.gp.anisotropy = std::clamp(aniso_.at(uv), 0.0f, 1.0f);
      P.gp.energyFix = energyFix_;
      if (!P.sMirror && sLobe_) P.ms = sLobe_->multiScatter(P.gp, P.loS);
    }
    if (hasT_) {
      const float g = std::clamp(tGloss_.at(uv), 0.0f, 1.0f);
      P.tThin = thin_;
      P.tEta = ior_;
      if (thin_) {
        P.tCosPower = legacy::cosPowerFromGlossiness(g);
        P.tSmooth = P.tCosPower >= legacy::kMaxCosPower;
        if (!P.tSmooth) P.tComp = 1.0f / thinTransmissionPass(P.loT.z, g);
      } else {
        P.tAlpha = g >= 0.999f ? 0.0f : legacy::ggxAlpha(g);
        P.tSmooth = P.tAlpha < kDeltaAlpha;
        if (!P.tSmooth && tAlbedo_) P.tComp = tAlbedo_->compensation(P.loT.z, std::sqrt(P.tAlpha));
      }
    }
    // Weights (HydraCore2's blend tree).
    const float cosO = std::min(1.0f, std::abs(P.loD.z));
    float aS = 0, wS = 0;
    if (hasS_) {
      const Vec3 cs = reflColour_.rgb(uv);
      const float ext = lumExtrusion_ ? std::clamp(0.2126f * cs.x + 0.7152f * cs.y + 0.0722f * cs.z, 0.0f, 1.0f)
                                      : maxComponent(cs);
      aS = fresnel_ ? std::clamp(ext * fresnelDielectric(cosO, fresnelIor_), 0.0f, 1.0f) : ext;
      wS = fresnel_ ? aS : 1.0f;
    }
    float wD = 0, wT = 0;
    switch (structure_) {
      case Structure::DST: {
        const Vec3 ct = transColour_.rgb(uv);
        const float aT = lumExtrusion_ ? std::clamp(0.2126f * ct.x + 0.7152f * ct.y + 0.0722f * ct.z, 0.0f, 1.0f)
                                       : maxComponent(ct);
        P.w[kS] = aT * wS;
        wT = aT * (1.0f - aS);
        wD = 1.0f - aT;
        break;
      }
      case Structure::ST: P.w[kS] = wS, wT = 1.0f - aS; break;
      case Structure::DS: P.w[kS] = wS, wD = 1.0f - aS; break;
      case Structure::DT: wT = 1.0f, wD = 1.0f - maxComponent(transColour_.rgb(uv)); break;
      case Structure::T: wT = 1.0f; break;
      case Structure::S: P.w[kS] = 1.0f; break;
      case Structure::D: wD = 1.0f; break;
      case Structure::None: break;
    }
    P.w[kT] = wT;
    if (hasTranslucency_) {
      P.w[kTr] = wD;
      P.w[kD] = hasDiffuse_ ? wD * (1.0f - maxComponent(translColour_.rgb(uv))) : 0.0f;
    } else {
      P.w[kD] = hasDiffuse_ ? wD : 0.0f;
    }
    // Selection probabilities from the weighted mean colours.
    float c[kLobes] = {0, 0, 0, 0};
    if (P.w[kD] > 0) c[kD] = P.w[kD] * std::max(1e-3f, meanRGB(diffColour_.rgb(uv)));
    if (P.w[kS] > 0) c[kS] = P.w[kS] * std::max(1e-3f, meanRGB(reflColour_.rgb(uv))) * (1.0f + P.ms);
    if (P.w[kT] > 0) c[kT] = P.w[kT] * std::max(1e-3f, meanRGB(transColour_.rgb(uv)));
    if (P.w[kTr] > 0) c[kTr] = P.w[kTr] * std::max(1e-3f, meanRGB(translColour_.rgb(uv)) * 0.5f);
    const float sum = c[0] + c[1] + c[2] + c[3];
    if (!(sum > 0) || !std::isfinite(sum)) return false;
    for (int k = 0; k < kLobes; ++k) P.prob[k] = c[k] / sum;
    return true;
  }

  // Scalar (uncoloured) non-delta lobe values f cos θi at wi, and their pdfs.
  struct LobeValues {
    float f[kLobes] = {0, 0, 0, 0};
    float pdf[kLobes] = {0, 0, 0, 0};
    bool tRefracted = false;
  };
  void lobeValues(const Point& P, const Vec3& wi, LobeValues& v, bool wantPdf) const {
    const Vec3 liD = P.f2.toLocal(wi);
    if (P.w[kD] > 0 && liD.z > 0) {
      v.f[kD] = on_.eval(P.loD, liD);
      if (wantPdf) v.pdf[kD] = liD.z * kInvPi;
    }
    if (P.w[kTr] > 0 && liD.z < 0) {
      v.f[kTr] = DiffuseTransmission::eval(P.loD, liD);
      if (wantPdf) v.pdf[kTr] = v.f[kTr];
    }
    if (P.w[kS] > 0 && !P.sMirror && sLobe_) {
      const Vec3 liS = P.fS.toLocal(wi);
      if (liS.z > 0) {
        v.f[kS] = sLobe_->eval(P.gp, P.loS, liS);
        if (wantPdf) v.pdf[kS] = sLobe_->pdf(P.gp, P.loS, liS);
      }
    }
    if (P.w[kT] > 0 && !P.tSmooth) {
      const Vec3 liT = P.fT.toLocal(wi);
      if (P.tThin) {
        // straight-through glossy transmission: a power-cosine lobe around −wo, value/pdf = 1
        const float ca = dot(liT, -P.loT);
        if (liT.z * P.loT.z < 0) {
          v.f[kT] = powerCosinePdf(ca, P.tCosPower);
          if (wantPdf) v.pdf[kT] = v.f[kT];
          v.f[kT] *= P.tComp;
        }
        v.tRefracted = true;
      } else {
        RoughTransmission rt(P.tEta, P.tAlpha);
        v.f[kT] = rt.eval(P.loT, liT, &v.tRefracted) * P.tComp;
        if (wantPdf) v.pdf[kT] = rt.pdf(P.loT, liT);
      }
    }
  }

  float mixturePdf(const Point& P, const LobeValues& v) const {
    float p = 0;
    for (int k = 0; k < kLobes; ++k) p += P.prob[k] * v.pdf[k];
    return p;
  }

  bool sample(const ShadingContext& sc, const Vec3& wo, float uc, Vec2 u, float, BSDFSample& s) const override {
    Point P;
    if (!setup(sc, wo, P)) return false;
    int k = 0;
    float acc = 0;
    for (k = 0; k < kLobes - 1; ++k) {
      acc += P.prob[k];
      if (uc < acc) break;
    }
    while (k > 0 && P.prob[k] == 0) --k;
    if (!(P.prob[k] > 0)) return false;
    s.eta = 1;
    s.wavelengthDependentDirection = false;
    s.lobe = k;
    Vec3 wi;
    switch (k) {
      case kD: {
        Vec3 l = sampleCosineHemisphere(u);
        if (!(l.z > 0)) return false;
        wi = P.f2.toWorld(l);
        s.flags = kReflection | kDiffuse;
        break;
      }
      case kTr: {
        Vec3 l;
        if (!DiffuseTransmission::sample(P.loD, u, l)) return false;
        wi = P.f2.toWorld(l);
        s.flags = kTransmission | kDiffuse;
        break;
      }
      case kS: {
        if (P.sMirror) {
          s.wi = normalize(P.f2.toWorld(Vec3(-P.loD.x, -P.loD.y, P.loD.z)));
          s.pdf = P.prob[kS];
          s.flags = kReflection | kSpecular;
          return true;
        }
        Vec3 l;
        if (!sLobe_ || !sLobe_->sample(P.gp, P.loS, u, l)) return false;
        wi = P.fS.toWorld(l);
        s.flags = kReflection | kGlossy;
        break;
      }
      default: {  // kT
        if (P.tThin) {
          if (P.tSmooth) {
            s.wi = -wo;
            s.pdf = P.prob[kT];
            s.flags = kTransmission | kSpecular;
            s.lobe = kT | 16;  // refracted (coloured)
            return true;
          }
          Vec3 l = samplePowerCosine(-P.loT, P.tCosPower, u);
          if (!(l.z * P.loT.z < 0)) return false;
          wi = P.fT.toWorld(l);
          s.flags = kTransmission | kGlossy;
          break;
        }
        RoughTransmission rt(P.tEta, P.tAlpha);
        RoughTransmission::Sample ts;
        if (!rt.sample(P.loT, u, ts)) return false;
        if (P.tSmooth) {
          s.wi = normalize(P.fT.toWorld(ts.wi));
          s.pdf = P.prob[kT];
          s.flags = (ts.refracted ? kTransmission : kReflection) | kSpecular;
          s.lobe = kT | (ts.refracted ? 16 : 0);
          s.eta = ts.refracted ? ts.etap : 1.0f;
          return true;
        }
        wi = P.fT.toWorld(ts.wi);
        s.flags = (ts.refracted ? kTransmission : kReflection) | kGlossy;
        s.eta = ts.refracted ? ts.etap : 1.0f;
        break;
      }
    }
    s.wi = normalize(wi);
    LobeValues v;
    lobeValues(P, s.wi, v, true);
    s.pdf = mixturePdf(P, v);
    return s.pdf > 0 && std::isfinite(s.pdf);
  }

  float pdf(const ShadingContext& sc, const Vec3& wo, const Vec3& wi) const override {
    Point P;
    if (!setup(sc, wo, P)) return 0.0f;
    LobeValues v;
    lobeValues(P, wi, v, true);
    return mixturePdf(P, v);
  }

  void eval(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s, const SpectralQuery& q,
            float* out) const override {
    const int n = channelCount(q);
    fillChannels(out, n, 0.0f);
    Point P;
    if (!setup(sc, wo, P)) return;
    ChannelBuffer c(n);
    if (s && (s->flags & kSpecular)) {
      const int k = s->lobe & 15;
      if (k == kS && P.sMirror) {
        reflColour_.eval(sc, q, out);
        for (int i = 0; i < n; ++i) out[i] *= P.w[kS];
      } else if (k == kT && P.tSmooth) {
        const bool refracted = (s->lobe & 16) != 0;
        const float wgt = P.w[kT] * (refracted && !P.tThin ? 1.0f / (s->eta * s->eta) : 1.0f);
        if (refracted) {
          transColour_.eval(sc, q, out);
          for (int i = 0; i < n; ++i) out[i] *= wgt;
        } else {
          fillChannels(out, n, wgt);
        }
      }
      applyFog(sc, P, q, out, n);
      sanitizeChannels(out, n);
      return;
    }
    LobeValues v;
    lobeValues(P, wi, v, false);
    auto add = [&](const ColourSlot& slot, float scalar) {
      if (!(scalar > 0)) return;
      slot.eval(sc, q, c.data());
      for (int i = 0; i < n; ++i) out[i] += scalar * c[i];
    };
    add(diffColour_, P.w[kD] * v.f[kD]);
    if (P.w[kTr] > 0 && v.f[kTr] > 0) {
      translColour_.eval(sc, q, c.data());
      for (int i = 0; i < n; ++i) out[i] += P.w[kTr] * v.f[kTr] * 0.5f * c[i];
    }
    if (P.w[kS] * v.f[kS] > 0) {
      reflColour_.eval(sc, q, c.data());
      const float a = P.w[kS] * v.f[kS];
      for (int i = 0; i < n; ++i) out[i] += a * c[i] * (1.0f + c[i] * P.ms);
    }
    if (P.w[kT] * v.f[kT] > 0) {
      if (v.tRefracted) {
        add(transColour_, P.w[kT] * v.f[kT]);
      } else {
        for (int i = 0; i < n; ++i) out[i] += P.w[kT] * v.f[kT];
      }
    }
    applyFog(sc, P, q, out, n);
    sanitizeChannels(out, n);
  }

  // ---- coefficient form
  void prepareCoefficients(int n) override {
    n_ = n;
    cD_ = CoeffParam(diffColour_.p, n);
    cS_ = CoeffParam(reflColour_.p, n);
    cT_ = CoeffParam(transColour_.p, n);
    cTr_ = CoeffParam(translColour_.p, n);
    if (!reflColour_.p.hasTexture()) cS2_ = fourier::product(cS_.base(), cS_.base());
    fog_.prepareCoefficients(n);
    // HydraCore2 clamps colours to [0, 1]; the coefficient form is exact for colours inside it
    // (RGB colours are upsampled into [0, 1] already).
  }

  bool evalCoefficients(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s,
                        fourier::Coeffs& out) const override {
    out.resize(n_);
    Point P;
    if (!setup(sc, wo, P)) return false;
    fourier::Coeffs c;
    if (s && (s->flags & kSpecular)) {
      const int k = s->lobe & 15;
      if (k == kS && P.sMirror) {
        cS_.eval(sc, c);
        fourier::addScaled(out, c, P.w[kS]);
      } else if (k == kT && P.tSmooth) {
        const bool refracted = (s->lobe & 16) != 0;
        const float wgt = P.w[kT] * (refracted && !P.tThin ? 1.0f / (s->eta * s->eta) : 1.0f);
        if (refracted) {
          cT_.eval(sc, c);
          fourier::addScaled(out, c, wgt);
        } else {
          out = fourier::Coeffs::constant(n_, wgt);
        }
      } else {
        return false;
      }
      applyFogCoefficients(sc, P, out);
      return out.allFinite();
    }
    LobeValues v;
    lobeValues(P, wi, v, false);
    bool any = false;
    auto add = [&](const CoeffParam& cp, float scalar) {
      if (!(scalar > 0)) return;
      cp.eval(sc, c);
      fourier::addScaled(out, c, scalar);
      any = true;
    };
    add(cD_, P.w[kD] * v.f[kD]);
    add(cTr_, P.w[kTr] * v.f[kTr] * 0.5f);
    const float a = P.w[kS] * v.f[kS];
    if (a > 0) {
      cS_.eval(sc, c);
      fourier::addScaled(out, c, a);
      if (P.ms > 0) {
        fourier::Coeffs c2 = reflColour_.p.hasTexture() ? fourier::product(c, c) : cS2_;
        fourier::addScaled(out, c2, a * P.ms);
      }
      any = true;
    }
    if (P.w[kT] * v.f[kT] > 0) {
      if (v.tRefracted) {
        add(cT_, P.w[kT] * v.f[kT]);
      } else {
        out.c[0] += P.w[kT] * v.f[kT];
        any = true;
      }
    }
    if (!any) return false;
    applyFogCoefficients(sc, P, out);
    return out.allFinite();
  }

  size_t coefficientMemoryBytes() const override {
    return cD_.memoryBytes() + cS_.memoryBytes() + cT_.memoryBytes() + cTr_.memoryBytes();
  }
  std::string coefficientDescription() const override { return "legacy Hydra lobes (" + description_ + ")"; }
  std::vector<SpectralParam> spectralParams() const override {
    std::vector<SpectralParam> r;
    for (const ColourSlot* c : {&diffColour_, &reflColour_, &transColour_, &translColour_})
      if (c->present) r.push_back(c->p);
    return r;
  }

 private:
  void applyFog(const ShadingContext& sc, const Point& P, const SpectralQuery& q, float* out, int n) const {
    if (!P.inside || !fog_.active() || !(sc.rayDistance > 0)) return;
    ChannelBuffer t(n);
    fog_.eval(sc.rayDistance, q, t.data());
    for (int i = 0; i < n; ++i) out[i] *= t[i];
  }
  void applyFogCoefficients(const ShadingContext& sc, const Point& P, fourier::Coeffs& out) const {
    if (!P.inside || !fog_.active() || !(sc.rayDistance > 0)) return;
    fourier::Coeffs t;
    fog_.evalCoefficients(sc.rayDistance, t);
    out = fourier::product(out, t);
  }

  // coefficient form
  int n_ = 0;
  CoeffParam cD_, cS_, cT_, cTr_;
  fourier::Coeffs cS2_;
};

}  // namespace

HF_REGISTER_MATERIAL(HydraMaterial, "hydra_material",
                     "legacy Hydra material (HydraCore2): diffuse/Oren-Nayar, 5 glossy lobes, glass, translucency, opacity, bump");

}  // namespace hf
