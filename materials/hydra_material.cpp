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
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "hydra_core/base/error.h"
#include "hydra_core/shading/material.h"
#include "hydra_core/shading/opacity.h"
#include "hydra_core/shading/shading_normal.h"
#include "materials/beer_lambert.h"
#include "materials/coefficient_material.h"
#include "materials/fresnel.h"
#include "materials/glossy_lobe.h"
#include "materials/legacy_glossiness.h"
#include "materials/oren_nayar.h"
#include "materials/power_cosine.h"
#include "materials/rough_transmission.h"
#include "materials/sampling_util.h"
#include "materials/spectral_coeffs.h"
#include "materials/translucency.h"

namespace hf {

namespace {

enum Lobe { kD = 0, kS = 1, kT = 2, kTr = 3, kLobes = 4 };

// Mean of the three channels, for lobe selection.
float meanRGB(const Vec3& c) { return (c.x + c.y + c.z) / 3.0f; }
Vec3 clamp01(const Vec3& c) {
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

class HydraMaterial final : public Material, public CoefficientMaterial {
 public:
  explicit HydraMaterial(MaterialInput& in) : who_("hydra_material '" + in.name() + "'") {
    readEmission(in);
    readBase(in);
    readReflectivity(in);
    readTransparency(in);
    readOpacity(in);
    readDisplacement(in);
    compose();
  }

  std::string typeName() const override { return "hydra_material"; }
  uint32_t flags() const override { return flags_; }
  const SpectralParam* emission() const override { return hasEmission_ ? &emission_ : nullptr; }
  bool emissionCastsGI() const override { return castGI_; }
  const OpacityMask* opacity() const override { return hasOpacity_ ? &opacity_ : nullptr; }
  const NormalPerturbation* normalPerturbation() const override { return hasBump_ ? &bump_ : nullptr; }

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
  enum class Structure { None, D, S, T, DS, DT, ST, DST };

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

  // tex_apply_mode="replace": the texture alone (the value is ignored).
  SpectralParam readColour(MaterialInput& in, const std::string& path, const SpectralParam& def, RGBUsage usage) {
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
  ScalarSlot readScalar(MaterialInput& in, const std::string& path, float def) {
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
  static bool isBlack(const SpectralParam& p) {
    if (p.kind() == SpectralParam::Kind::Spectrum) return p.isBlack();
    const Vec3 c = p.baseRGB();
    return std::sqrt(c.x * c.x + c.y * c.y + c.z * c.z) <= 1e-5f;
  }
  float attrFloat(MaterialInput& in, const std::string& path, const std::string& attr, float def) {
    const std::string v = in.getAttr(path, attr, "");
    if (v.empty()) return def;
    char* end = nullptr;
    const float f = std::strtof(v.c_str(), &end);
    if (end == v.c_str() || *end != '\0' || !std::isfinite(f))
      fail(in.loc(path), who_ + ": bad number '" + v + "' in attribute " + attr + " of <" + path + ">");
    return f;
  }

  void readEmission(MaterialInput& in) {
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

  void readBase(MaterialInput& in) {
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

  void readReflectivity(MaterialInput& in) {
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

  void readTransparency(MaterialInput& in) {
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

  void readOpacity(MaterialInput& in) {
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

  void readDisplacement(MaterialInput& in) {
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

  void compose() {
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

  std::string who_;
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
  // coefficient form
  int n_ = 0;
  CoeffParam cD_, cS_, cT_, cTr_;
  fourier::Coeffs cS2_;
};

}  // namespace

HF_REGISTER_MATERIAL(HydraMaterial, "hydra_material",
                     "legacy Hydra material (HydraCore2): diffuse/Oren-Nayar, 5 glossy lobes, glass, translucency, opacity, bump");

}  // namespace hf
