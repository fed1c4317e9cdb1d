// `rough_conductor` material (HydraCore3): <bsdf type="ggx"/>, <alpha/> or <alpha_u/>+<alpha_v/>,
// <eta/> and <k/> (values, RGB or spectra), optional <reflectance/> tint, optional
// <fresnel type="exact|schlick|belcour"/> (default exact; docs/materials.md):
//   exact   complex-IOR Fresnel (docs/math.md (8.5)); coefficient form: per-angle table (fresnel_coeffs.h)
//   schlick F0 + (1 − F0)(1 − cos)^5, F0 = ((n−1)² + k²)/((n+1)² + k²) (docs/math.md (8.3), (8.4)); coefficients
//           by blendConstant, exact, no table
//   belcour the 4-term Belcour–Bati–Barla decomposition with the project's basis (materials/belcour.h,
//           docs/math.md (8.8), (8.9)); coefficients Σ b_i(cos)·coef[c_i], exact, no table
//   neural  <fresnel type="neural" loc="metal.hfnn"/>: a sine-activated MLP trained on the exact F
//           for this η/k (materials/neural_fresnel.h, docs/neural-fresnel.md) outputs the M+1
//           coefficients; the wavelength domain evaluates that series at the path's wavelengths;
//           a tint multiplies (a truncated product in the coefficient domain)
// The same model is used in both domains, so a Fourier render converges to the spectral render of
// the same choice.
//   f(wo, wi) cos(theta_i) = tint * F(wo.m; eta + i k) * D(m) G2(wo, wi) / (4 cos(theta_o))
// with the exact complex Fresnel per channel / wavelength (docs/math.md (8.5)), anisotropic GGX with
// Smith height-correlated masking-shadowing, and visible-normal sampling (Heitz 2018; docs/math.md (11.1)-(11.4)).
// max(alpha_u, alpha_v) < 1e-3 is a perfect mirror (delta lobe, kSpecular).
// Two-sided like HydraCore3: the normal is flipped to wo's side.
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "hydra_core/base/error.h"
#include "hydra_core/shading/material.h"
#include "materials/belcour.h"
#include "materials/coefficient_material.h"
#include "materials/fresnel.h"
#include "materials/fresnel_coeffs.h"
#include "materials/microfacet.h"
#include "materials/neural_fresnel.h"
#include "materials/spectral_coeffs.h"
#include "materials/sampling_util.h"

namespace hf {

namespace {

float readAlpha(MaterialInput& in, const std::string& path, float def) {
  float a = in.getFloat(path, def);
  if (!(a > 0.0f && a <= 1.0f))
    fail(in.loc(path), "rough_conductor '" + in.name() + "': " + path + " = " + std::to_string(a) +
                           " is outside (0, 1] (use a value such as 1e-4 for a mirror)");
  return a;
}

enum class FresnelType { Exact, Schlick, Belcour, Neural };

FresnelType readFresnelType(MaterialInput& in) {
  std::string t = in.getAttr("fresnel", "type", "exact");
  if (t == "exact") return FresnelType::Exact;
  if (t == "schlick") return FresnelType::Schlick;
  if (t == "belcour") return FresnelType::Belcour;
  if (t == "neural") return FresnelType::Neural;
  fail(in.loc("fresnel"), "rough_conductor '" + in.name() + "': unknown fresnel type '" + t +
                              "'; valid choices are: exact, schlick, belcour, neural");
}

// Wavelength-domain Fresnel of one channel for the chosen model.
inline float fresnelOf(FresnelType t, float cosF, float n, float k) {
  switch (t) {
    case FresnelType::Schlick: return fresnelSchlick(fresnelConductorNormal(n, k), cosF);
    case FresnelType::Belcour: {
      double c[4];
      belcour::conductorCoeffs(n, k, c);
      return belcour::evalModel(cosF, c);
    }
    default: return fresnelConductor(cosF, n, k);
  }
}

class RoughConductor final : public Material, public CoefficientMaterial, public NeuralFresnelSource {
 public:
  explicit RoughConductor(MaterialInput& in) {
    std::string bsdf = in.getAttr("bsdf", "type", "ggx");
    if (bsdf != "ggx")
      fail(in.loc("bsdf"), "rough_conductor '" + in.name() + "': unsupported bsdf type '" + bsdf +
                               "'; valid choices are: ggx");
    float au, av;
    if (in.has("alpha_u") || in.has("alpha_v")) {
      if (in.has("alpha"))
        fail(in.loc("alpha"), "rough_conductor '" + in.name() +
                                  "': give either alpha or alpha_u/alpha_v, not both");
      au = readAlpha(in, "alpha_u", 0.1f);
      av = in.has("alpha_v") ? readAlpha(in, "alpha_v", au) : au;
    } else {
      au = av = readAlpha(in, "alpha", 0.1f);
    }
    ggx_ = GGX(au, av);
    fresnel_ = readFresnelType(in);
    // Defaults (documented in docs/materials.md): eta = 1.5, k = 1, the stand-in values of
    // HydraCore3's spectral_cornell_conductor.xml.
    eta_ = in.getSpectral("eta", SpectralParam::constant(1.5f), RGBUsage::Unbounded);
    k_ = in.getSpectral("k", SpectralParam::constant(1.0f), RGBUsage::Unbounded);
    // The same rule as every other IOR of the project: eta > 0 and k >= 0 at every wavelength
    // (checked where the value is known at load time, i.e. untextured).
    for (const auto& [path, param, positive] : {std::tuple<const char*, const SpectralParam*, bool>{"eta", &eta_, true},
                                                std::tuple<const char*, const SpectralParam*, bool>{"k", &k_, false}}) {
      if (param->hasTexture()) continue;
      for (int l = 360; l <= 830; ++l) {
        float v = param->evalBase(float(l));
        if (!std::isfinite(v) || (positive ? !(v > 0) : v < 0))
          fail(in.loc(path), "rough_conductor '" + in.name() + "': " + path + (positive ? " must be > 0" : " must be >= 0") +
                                 " (got " + std::to_string(v) + " at " + std::to_string(l) + " nm)");
      }
    }
    hasTint_ = in.has("reflectance");
    if (hasTint_) tint_ = in.getSpectral("reflectance", SpectralParam::constant(1.0f), RGBUsage::Albedo);
    loc_ = in.loc();
    name_ = in.name();
    if (fresnel_ == FresnelType::Neural) {
      const std::string who = "rough_conductor '" + name_ + "'";
      if (eta_.hasTexture() || k_.hasTexture())
        fail(in.loc("fresnel"), who + ": a neural Fresnel network is trained for one eta/k; they cannot be textured");
      neural_ = loadNeuralFresnel(in, who, neuralFresnelStack());
      neuralFile_ = in.resolvePath(in.getAttr("fresnel", "loc", ""));
    }
    if (fresnel_ == FresnelType::Belcour && !eta_.hasTexture() && !k_.hasTexture()) {
      // Wavelength domain: c_0..c_3 once on the 1 nm grid (the same values the coefficient form
      // projects), lerped per wavelength; saves the 3 exact Fresnel evaluations per channel.
      belcourGrid_.resize(size_t(kGridN) * 4);
      for (int i = 0; i < kGridN; ++i) {
        float l = kLambdaMin + float(i);
        double c[4];
        belcour::conductorCoeffs(eta_.evalBase(l), k_.evalBase(l), c);
        for (int q = 0; q < 4; ++q) belcourGrid_[size_t(i) * 4 + q] = float(c[q]);
      }
    }
  }
  std::string typeName() const override { return "rough_conductor"; }
  NeuralFresnelStack neuralFresnelStack() const override {
    NeuralFresnelStack s;
    s.kind = NeuralFresnelStack::Kind::Conductor;
    s.media.resize(2);
    for (auto& m : s.media) m.eta.resize(fourier::kGridCount), m.k.resize(fourier::kGridCount);
    for (int i = 0; i < fourier::kGridCount; ++i) {
      const float l = float(fourier::kLambdaMin + i);
      s.media[0].eta[i] = 1.0;
      s.media[0].k[i] = 0.0;
      s.media[1].eta[i] = eta_.evalBase(l);
      s.media[1].k[i] = k_.evalBase(l);
    }
    return s;
  }
  uint32_t flags() const override { return kReflection | (ggx_.effectivelySmooth() ? kSpecular : kGlossy); }

  bool sample(const ShadingContext& sc, const Vec3& wo, float uc, Vec2 u, float heroLambda,
              BSDFSample& s) const override {
    Frame f;
    Vec3 lo;
    if (!twoSidedLocal(sc, wo, f, lo)) return false;
    s.lobe = 0;
    s.eta = 1;
    s.wavelengthDependentDirection = false;
    if (ggx_.effectivelySmooth()) {
      s.wi = normalize(f.toWorld(Vec3(-lo.x, -lo.y, lo.z)));
      s.pdf = 1.0f;
      s.flags = kReflection | kSpecular;
      return true;
    }
    Vec3 m = ggx_.sampleVisibleNormal(lo, u);
    if (!(dot(lo, m) > 0)) return false;
    Vec3 li = reflectAbout(lo, m);
    if (!(li.z > 0)) return false;
    float p = ggx_.reflectionPdf(lo, li);
    if (!(p > 0) || !std::isfinite(p)) return false;
    s.wi = normalize(f.toWorld(li));
    s.pdf = p;
    s.flags = kReflection | kGlossy;
    return true;
  }

  float pdf(const ShadingContext& sc, const Vec3& wo, const Vec3& wi) const override {
    if (ggx_.effectivelySmooth()) return 0.0f;
    Frame f;
    if (!twoSidedFrame(sc, wo, f)) return 0.0f;
    return ggx_.reflectionPdf(f.toLocal(wo), f.toLocal(wi));
  }

  void eval(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s,
            const SpectralQuery& q, float* out) const override {
    int n = channelCount(q);
    fillChannels(out, n, 0.0f);
    Frame f;
    if (!twoSidedFrame(sc, wo, f)) return;
    Vec3 lo = f.toLocal(wo), li = f.toLocal(wi);
    if (!(lo.z > 0) || !(li.z > 0)) return;
    float geom, cosF;
    if (ggx_.effectivelySmooth()) {
      if (!s || !(s->flags & kSpecular)) return;  // a delta lobe has no value for other directions
      geom = 1.0f;                               // value / pdf(=1) = F
      cosF = lo.z;
    } else {
      geom = ggx_.reflectionTerm(lo, li);
      if (!(geom > 0)) return;
      cosF = dot(lo, halfVector(lo, li));
    }
    if (neural_) {
      static constexpr float kRgbLambda[3] = {645.0f, 526.0f, 444.0f};
      neuralFresnelChannels(*neural_, 0, &cosF, q.domain == SpectralQuery::RGB ? kRgbLambda : q.lambda, n, 1.0f, out);
      for (int i = 0; i < n; ++i) out[i] *= geom;
    } else if (!belcourGrid_.empty() && q.domain == SpectralQuery::Wavelengths) {
      float b[4];
      belcour::basis(cosF, b);
      for (int i = 0; i < n; ++i) {
        float t = q.lambda[i] - kLambdaMin;
        if (!(t >= 0.0f && t <= float(kGridN - 1))) {  // outside 360-830 nm: direct
          double c[4];
          belcour::conductorCoeffs(eta_.evalBase(q.lambda[i]), k_.evalBase(q.lambda[i]), c);
          out[i] = geom * float(c[0] + c[1] * b[1] + c[2] * b[2] + c[3] * b[3]);
          continue;
        }
        int j = std::min(int(t), kGridN - 2);
        float w = t - float(j);
        const float* c0 = &belcourGrid_[size_t(j) * 4];
        const float* c1 = c0 + 4;
        float f = 0;
        for (int qq = 0; qq < 4; ++qq) f += (c0[qq] + w * (c1[qq] - c0[qq])) * b[qq];
        out[i] = geom * f;
      }
    } else {
      ChannelBuffer eta(n), k(n);
      evalParam(eta_, sc, q, eta.data());
      evalParam(k_, sc, q, k.data());
      for (int i = 0; i < n; ++i) out[i] = geom * fresnelOf(fresnel_, cosF, eta[i], k[i]);
    }
    if (hasTint_) {
      ChannelBuffer t(n);
      evalParam(tint_, sc, q, t.data());
      for (int i = 0; i < n; ++i) out[i] *= std::clamp(t[i], 0.0f, 1.0f);
    }
    sanitizeChannels(out, n);
  }

  const GGX& distribution() const { return ggx_; }

  // Coefficient form: the Fresnel spectrum from a per-angle coefficient table (docs/math.md (8.7); the
  // untextured tint is baked into it, a textured tint multiplies with a truncated product).
  void prepareCoefficients(int n) override {
    if (eta_.hasTexture() || k_.hasTexture())
      fail(loc_, "rough_conductor '" + name_ + "': textured eta/k have no coefficient (Fourier) form");
    coeffN_ = n;
    if (neural_) checkNeuralCoefficients(*neural_, n, loc_, "rough_conductor '" + name_ + "'", neuralFile_);
    bool bake = hasTint_ && !tint_.hasTexture() && !neural_;  // the network is F alone: a tint multiplies
    const SpectralParam* t = bake ? &tint_ : nullptr;
    if (fresnel_ == FresnelType::Exact) table_.build(eta_, k_, t, n);
    if (fresnel_ == FresnelType::Schlick) schlick_.build(eta_, k_, t, n);
    if (fresnel_ == FresnelType::Belcour) belcour_.build(eta_, k_, t, n);
    if (hasTint_ && !bake) coeffTint_ = CoeffParam(tint_, n);
    texturedTint_ = hasTint_ && !bake;
  }
  bool evalCoefficients(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s,
                        fourier::Coeffs& out) const override {
    Frame f;
    if (!twoSidedFrame(sc, wo, f)) return false;
    Vec3 lo = f.toLocal(wo), li = f.toLocal(wi);
    if (!(lo.z > 0) || !(li.z > 0)) return false;
    float geom, cosF;
    if (ggx_.effectivelySmooth()) {
      if (!s || !(s->flags & kSpecular)) return false;
      geom = 1.0f;
      cosF = lo.z;
    } else {
      geom = ggx_.reflectionTerm(lo, li);
      if (!(geom > 0)) return false;
      cosF = dot(lo, halfVector(lo, li));
    }
    switch (fresnel_) {
      case FresnelType::Schlick: schlick_.eval(cosF, out); break;
      case FresnelType::Belcour: belcour_.eval(cosF, out); break;
      case FresnelType::Neural: neuralFresnelCoeffs(*neural_, 0, &cosF, coeffN_, out); break;
      default: table_.eval(cosF, out);
    }
    if (texturedTint_) {
      fourier::Coeffs t;
      coeffTint_.eval(sc, t);
      out = fourier::product(out, t);
    }
    for (int k = 0; k < out.n; ++k) out[k] *= geom;
    return out.allFinite();
  }
  // Per-material coefficient data (the belcour basis table, belcour::kTableBytes, is shared by
  // all materials and not counted here).
  size_t coefficientMemoryBytes() const override {
    return table_.memoryBytes() + schlick_.memoryBytes() + belcour_.memoryBytes() + coeffTint_.memoryBytes() +
           (neural_ ? neural_->memoryBytes() : 0);
  }
  int coefficientLimit() const override { return neural_ ? neural_->coefficients : 0; }
  std::string coefficientDescription() const override {
    if (neural_) return "neural Fresnel network '" + neuralFile_ + "': " + neural_->describe();
    if (fresnel_ == FresnelType::Schlick)
      return "Schlick Fresnel (blendConstant), " + std::to_string(schlick_.size()) + " coefficients";
    if (fresnel_ == FresnelType::Belcour)
      return "Belcour 4-term Fresnel, 4x" + std::to_string(belcour_.size()) + " coefficients";
    return "exact conductor Fresnel table " + std::to_string(ConductorFresnelTable::kAngles) + "x" +
           std::to_string(table_.size());
  }
  std::vector<SpectralParam> spectralParams() const override {
    // The normal-incidence reflectance spectrum F0(λ) (× tint) stands for the material.
    std::vector<float> l, v;
    for (float x = kLambdaMin; x <= kLambdaMax; x += 5.0f) {
      l.push_back(x);
      float t = hasTint_ ? std::clamp(tint_.evalBase(x), 0.0f, 1.0f) : 1.0f;
      v.push_back(t * fresnelConductor(1.0f, eta_.evalBase(x), k_.evalBase(x)));  // F0: same for all models
    }
    return {SpectralParam::spectrum(std::make_shared<TabulatedSpectrum>(l, v))};
  }

 private:
  GGX ggx_;
  SpectralParam eta_, k_, tint_;
  bool hasTint_ = false;
  SourceLoc loc_;
  std::string name_;
  FresnelType fresnel_ = FresnelType::Exact;
  static constexpr int kGridN = 471;  // 360..830 nm, 1 nm
  std::vector<float> belcourGrid_;    // belcour, untextured η/k: c_0..c_3 per nm (wavelength domain)
  ConductorFresnelTable table_;
  SchlickFresnelCoeffs schlick_;
  BelcourFresnelCoeffs belcour_;
  CoeffParam coeffTint_;
  bool texturedTint_ = false;
  std::shared_ptr<const NeuralFresnelNetwork> neural_;  // <fresnel type="neural"/>
  std::string neuralFile_;
  int coeffN_ = 0;
};

}  // namespace

HF_REGISTER_MATERIAL(RoughConductor, "rough_conductor",
                     "GGX rough conductor, complex Fresnel (eta, k; exact, schlick or belcour), VNDF sampling");

}  // namespace hf
