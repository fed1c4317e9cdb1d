// `thin_film` material (HydraCore3): a stack of thin layers on a substrate, with Airy interference.
//   <bsdf type="ggx"/>, <alpha/> ([0, 1], default 0.1; 0, or anything < 1e-3, is a smooth, delta
//   film, as HydraCore3 reads it: its documentation's example writes <alpha val="0.0"/>),
//   <eta/>, <k/> (substrate n + ik; default 1.5, 0), <ext_ior/> (outside, real, default 1),
//   <transparent val="0|1"/> (the substrate is a dielectric and light is transmitted into it),
//   <layers><layer><thickness val="nm"/><eta/><k/></layer>...</layers> (top layer first),
//   <thickness_map min="nm" max="nm"><texture .../></thickness_map>: the TOP layer's thickness is
//   min + t (max − min), t = the texel (mean of r, g, b, clamped to [0, 1]) at uv.
//
// Wavelength domain (the reference): R(θ, λ) and T(θ, λ) from the recursive Airy formula
// (materials/airy.h, docs/math.md (8.11)-(8.13)), evaluated per channel. RGB domain: at 645, 526 and 444 nm (an
// approximation: a film has no meaningful 3-channel form).
//   rough (not transparent): f cos θi = R(wo·m, λ) D G2 / (4 cos θo), VNDF sampling, two-sided;
//   smooth: delta reflection, value R(cos θo, λ); transparent smooth: reflection with probability
//     R/(R+T) at the hero wavelength (550 nm in RGB), transmission (refracted by the substrate's
//     real index; the layers do not change the exit direction) with value T (η_o/η_i)² (radiance
//     convention of `dielectric`); from the substrate side the stack is reversed. A spectral
//     substrate/outside index makes the refraction dispersive (wavelengthDependentDirection).
//   transparent + rough is not supported (error).
// <fresnel type="exact|neural" loc="net.hfnn"/> (default exact; docs/neural-fresnel.md): neural
// replaces the Airy evaluation of R and T (not the hero-wavelength lobe choice of sample()) by a
// sine-activated MLP over (cos θ, top-layer thickness, top-layer η) that outputs the M+1
// coefficients (materials/neural_fresnel.h); the wavelength domain evaluates that series at the
// path's wavelengths. The network is checked against this stack and its reachable inputs at load.
// Coefficient domain: tables (materials/airy.h AngleThicknessTable) of 180 angles × K thickness
// samples × (M+1) coefficients of R (outside) and, when transparent, T (outside) and R, T (from the
// substrate), built only in prepareCoefficients for this material's stack. K = 1 without a
// thickness map, else samples every ≤ 5 nm across [min, max] (2..128). Bilinear in (θ, d) (docs/math.md (8.7)).
#include <algorithm>
#include <cmath>
#include <memory>

#include "hydra_core/base/error.h"
#include "hydra_core/shading/material.h"
#include "materials/airy.h"
#include "materials/coefficient_material.h"
#include "materials/microfacet.h"
#include "materials/neural_fresnel.h"
#include "materials/sampling_util.h"

namespace hf {

namespace {

constexpr int kLobeReflect = 0;
constexpr int kLobeTransmit = 1;
constexpr float kRgbLambda[3] = {645.0f, 526.0f, 444.0f};

struct Layer {
  double thickness = 0;
  SpectralParam eta, k;
};


class ThinFilm final : public Material, public CoefficientMaterial, public NeuralFresnelSource {
 public:
  explicit ThinFilm(MaterialInput& in) {
    const std::string who = "thin_film '" + in.name() + "'";
    std::string bsdf = in.getAttr("bsdf", "type", "ggx");
    if (bsdf != "ggx") fail(in.loc("bsdf"), who + ": unsupported bsdf type '" + bsdf + "'; valid choices are: ggx");
    float a = in.getFloat("alpha", 0.1f);
    if (!(a >= 0.0f && a <= 1.0f))
      fail(in.loc("alpha"), who + ": alpha = " + std::to_string(a) + " is outside [0, 1] (0 is a smooth film)");
    ggx_ = GGX(a, a);
    auto spectral = [&](const std::string& p, float def, bool positive) {
      SpectralParam s = in.getSpectral(p, SpectralParam::constant(def), RGBUsage::Unbounded);
      if (s.hasTexture()) fail(in.loc(p), who + ": " + p + " cannot be textured");
      for (int i = 0; i < fourier::kGridCount; ++i) {
        float v = s.evalBase(float(fourier::kLambdaMin + i));
        if (!std::isfinite(v) || (positive ? !(v > 0) : v < 0))
          fail(in.loc(p), who + ": " + p + (positive ? " must be > 0" : " must be >= 0") + " (got " +
                              std::to_string(v) + " at " + std::to_string(int(fourier::kLambdaMin) + i) + " nm)");
      }
      return s;
    };
    subEta_ = spectral("eta", 1.5f, true);
    subK_ = spectral("k", 0.0f, false);
    ext_ = in.getFloat("ext_ior", 1.0f);
    if (!(ext_ > 0.0f) || !std::isfinite(ext_)) fail(in.loc("ext_ior"), who + ": ext_ior must be > 0");
    transparent_ = in.getFloat("transparent", 0.0f) != 0.0f;
    for (int i = 0; in.has("layers/layer[" + std::to_string(i) + "]"); ++i) {
      const std::string p = "layers/layer[" + std::to_string(i) + "]";
      Layer L;
      if (!in.has(p + "/thickness")) fail(in.loc(p), who + ": layer " + std::to_string(i) + " needs <thickness val=\"nm\"/>");
      L.thickness = in.getFloat(p + "/thickness", 0.0f);
      if (!(L.thickness >= 0) || !std::isfinite(L.thickness))
        fail(in.loc(p + "/thickness"), who + ": layer " + std::to_string(i) + " thickness " +
                                           std::to_string(L.thickness) + " nm is negative");
      L.eta = spectral(p + "/eta", 1.33f, true);
      L.k = spectral(p + "/k", 0.0f, false);
      layers_.push_back(std::move(L));
    }
    if (in.has("layers") && layers_.empty()) fail(in.loc("layers"), who + ": <layers> has no <layer>");
    if (in.has("thickness_map")) {
      if (layers_.empty()) fail(in.loc("thickness_map"), who + ": a thickness_map needs at least one <layer>");
      auto num = [&](const char* attr) {
        std::string v = in.getAttr("thickness_map", attr, "");
        char* end = nullptr;
        double d = std::strtod(v.c_str(), &end);
        if (v.empty() || end == v.c_str() || *end != 0 || !std::isfinite(d))
          fail(in.loc("thickness_map"), who + ": thickness_map needs a numeric '" + attr + "' attribute (nm)");
        return d;
      };
      tMin_ = num("min");
      tMax_ = num("max");
      if (tMin_ < 0) fail(in.loc("thickness_map"), who + ": thickness_map min " + std::to_string(tMin_) + " nm is negative");
      if (tMax_ < tMin_) fail(in.loc("thickness_map"), who + ": thickness_map max < min");
      map_ = in.getSpectral("thickness_map", SpectralParam::constant(1.0f), RGBUsage::Unbounded);
      hasMap_ = true;
    }
    if (transparent_) {
      if (!ggx_.effectivelySmooth())
        fail(in.loc("transparent"), who + ": a transparent rough film is not supported yet (use alpha < 1e-3)");
      for (int i = 0; i < fourier::kGridCount; ++i)
        if (subK_.evalBase(float(fourier::kLambdaMin + i)) != 0.0f)
          fail(in.loc("k"), who + ": a transparent film needs a dielectric substrate (k = 0)");
    }
    float lo = 1e30f, hi = -1e30f;
    for (int i = 0; i < fourier::kGridCount; ++i) {
      float e = subEta_.evalBase(float(fourier::kLambdaMin + i));
      lo = std::min(lo, e);
      hi = std::max(hi, e);
    }
    dispersive_ = transparent_ && hi - lo > 1e-6f * hi;
    loc_ = in.loc();
    who_ = who;
    const std::string fresnel = in.getAttr("fresnel", "type", "exact");
    if (fresnel == "neural") {
      neural_ = loadNeuralFresnel(in, who, neuralFresnelStack());
      neuralFile_ = in.resolvePath(in.getAttr("fresnel", "loc", ""));
      filmEta_ = layers_[0].eta.evalBase(550.0f);
    } else if (fresnel != "exact") {
      fail(in.loc("fresnel"), who + ": unknown fresnel type '" + fresnel + "'; valid choices are: exact, neural");
    }
  }

  NeuralFresnelStack neuralFresnelStack() const override {
    NeuralFresnelStack s;
    s.kind = NeuralFresnelStack::Kind::ThinFilm;
    s.transparent = transparent_;
    const int L = int(layers_.size());
    s.media.resize(L + 2);
    for (auto& m : s.media) m.eta.resize(fourier::kGridCount), m.k.resize(fourier::kGridCount);
    for (int i = 0; i < fourier::kGridCount; ++i) {
      const float l = float(fourier::kLambdaMin + i);
      s.media[0].eta[i] = ext_;
      s.media[0].k[i] = 0;
      for (int j = 0; j < L; ++j) {
        s.media[1 + j].eta[i] = layers_[j].eta.evalBase(l);
        s.media[1 + j].k[i] = layers_[j].k.evalBase(l);
      }
      s.media[L + 1].eta[i] = subEta_.evalBase(l);
      s.media[L + 1].k[i] = subK_.evalBase(l);
    }
    for (int j = 0; j < L; ++j) s.media[1 + j].thickness = layers_[j].thickness;
    if (L > 0) {
      s.dMin = hasMap_ ? tMin_ : layers_[0].thickness;
      s.dMax = hasMap_ ? tMax_ : layers_[0].thickness;
      s.eta = layers_[0].eta.evalBase(550.0f);
      for (double v : s.media[1].eta) s.etaConstant = s.etaConstant && std::abs(v - s.eta) <= 1e-6 * s.eta;
    }
    return s;
  }
  // The network's output block of a lobe: R_ext, T_ext, R_int, T_int.
  int neuralBlock(int lobe, bool outside) const {
    if (!transparent_) return 0;
    return (outside ? 0 : 2) + (lobe == kLobeReflect ? 0 : 1);
  }

  std::string typeName() const override { return "thin_film"; }
  uint32_t flags() const override {
    if (ggx_.effectivelySmooth()) return kReflection | kSpecular | (transparent_ ? kTransmission : 0u);
    return kReflection | kGlossy;
  }
  bool smooth() const { return ggx_.effectivelySmooth(); }

  // The stack's media at one wavelength, ordered for incidence from outside (fromOutside) or from
  // the substrate; m and t hold layers_.size() + 2 entries.
  void media(float l, double d0, bool fromOutside, Complex* m, double* t) const {
    const int L = int(layers_.size());
    Complex sub(subEta_.evalBase(l), subK_.evalBase(l));
    for (int j = 0; j < L; ++j) {
      int dst = fromOutside ? j + 1 : L - j;
      m[dst] = Complex(layers_[j].eta.evalBase(l), layers_[j].k.evalBase(l));
      t[dst] = j == 0 ? d0 : layers_[j].thickness;
    }
    m[0] = fromOutside ? Complex(ext_) : Complex(sub.real());
    m[L + 1] = fromOutside ? sub : Complex(ext_);
    t[0] = t[L + 1] = 0;
  }
  // Airy R and T for given media; the transmitted value includes the radiance factor (η_o/η_i)².
  static AiryResult airyOf(double lambda, double cosTheta, const Complex* m, const double* t, int count) {
    AiryResult r = airyStack(lambda, cosTheta, m, t, count);
    double ratio = m[0].real() / m[count - 1].real();  // η_o / η_i
    r.T *= ratio * ratio;
    return r;
  }
  AiryResult airy(double lambda, double cosTheta, double d0, bool fromOutside) const {
    const int count = int(layers_.size()) + 2;
    Complex ms[18];
    double ts[18];
    std::vector<Complex> mh;
    std::vector<double> th;
    Complex* m = ms;
    double* t = ts;
    if (count > 18) {  // deep stacks only: the heap
      mh.resize(count);
      th.resize(count);
      m = mh.data();
      t = th.data();
    }
    media(float(lambda), d0, fromOutside, m, t);
    return airyOf(lambda, cosTheta, m, t, count);
  }
  double topThickness(const ShadingContext& sc) const {
    if (layers_.empty()) return 0;
    if (!hasMap_) return layers_[0].thickness;
    float rgb[3];
    map_.eval(sc, SpectralQuery{SpectralQuery::RGB, nullptr, 3}, rgb);
    float tt = (rgb[0] + rgb[1] + rgb[2]) / 3.0f;
    tt = std::isfinite(tt) ? std::clamp(tt, 0.0f, 1.0f) : 0.0f;
    return tMin_ + tt * (tMax_ - tMin_);
  }
  float etaRelAt(float lambda, bool fromOutside) const {  // η_i / η_o (real parts)
    float e = subEta_.evalBase(lambda) / ext_;
    return fromOutside ? e : 1.0f / e;
  }

  bool sample(const ShadingContext& sc, const Vec3& wo, float uc, Vec2 u, float heroLambda,
              BSDFSample& s) const override {
    Frame f;
    if (!(transparent_ ? orientedFrame(sc, f) : twoSidedFrame(sc, wo, f))) return false;
    Vec3 lo = f.toLocal(wo);
    if (!(lo.z != 0) || !std::isfinite(lo.z)) return false;
    s.eta = 1;
    s.wavelengthDependentDirection = false;
    if (!smooth()) {
      if (!(lo.z > 0)) return false;
      Vec3 m = ggx_.sampleVisibleNormal(lo, u);
      if (!(dot(lo, m) > 0)) return false;
      Vec3 li = reflectAbout(lo, m);
      if (!(li.z > 0)) return false;
      s.wi = normalize(f.toWorld(li));
      s.pdf = ggx_.reflectionPdf(lo, f.toLocal(s.wi));
      s.flags = kReflection | kGlossy;
      s.lobe = kLobeReflect;
      return s.pdf > 0 && std::isfinite(s.pdf);
    }
    const Vec3 mirror = normalize(f.toWorld(Vec3(-lo.x, -lo.y, lo.z)));
    if (!transparent_) {
      s.wi = mirror;
      s.pdf = 1.0f;
      s.flags = kReflection | kSpecular;
      s.lobe = kLobeReflect;
      return true;
    }
    const bool outside = lo.z > 0;
    const float lh = heroLambda > 0 ? heroLambda : 550.0f;
    AiryResult rt = airy(lh, std::abs(lo.z), topThickness(sc), outside);
    const double rr = rt.R, tt = rt.T;  // T includes the radiance factor; the lobe weight is the energy
    const float etaRel = etaRelAt(lh, outside);
    const double tEnergy = tt * double(etaRel) * etaRel;  // undo the radiance factor (η_o/η_i)²
    if (!(rr + tEnergy > 0)) return false;
    const float pr = float(rr / (rr + tEnergy));
    if (uc < pr) {
      s.wi = mirror;
      s.pdf = pr;
      s.flags = kReflection | kSpecular;
      s.lobe = kLobeReflect;
      return pr > 0;
    }
    const float sin2T = (1.0f - lo.z * lo.z) / (etaRel * etaRel);
    if (sin2T >= 1.0f) return false;
    const float cosT = std::sqrt(1.0f - sin2T);
    s.wi = normalize(f.toWorld(Vec3(-lo.x / etaRel, -lo.y / etaRel, outside ? -cosT : cosT)));
    s.pdf = 1.0f - pr;
    s.flags = kTransmission | kSpecular;
    s.lobe = kLobeTransmit;
    s.eta = etaRel;
    s.wavelengthDependentDirection = dispersive_ && heroLambda > 0;
    return s.pdf > 0;
  }

  float pdf(const ShadingContext& sc, const Vec3& wo, const Vec3& wi) const override {
    if (smooth()) return 0.0f;
    Frame f;
    if (!twoSidedFrame(sc, wo, f)) return 0.0f;
    return ggx_.reflectionPdf(f.toLocal(wo), f.toLocal(wi));
  }

  // The geometry of an evaluation: the lobe, cos θ for the film and the scalar microfacet factor.
  bool geometry(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s, int& lobe,
                bool& outside, float& cosF, float& geom) const {
    Frame f;
    if (!(transparent_ ? orientedFrame(sc, f) : twoSidedFrame(sc, wo, f))) return false;
    Vec3 lo = f.toLocal(wo), li = f.toLocal(wi);
    outside = lo.z > 0;
    if (smooth()) {
      if (!s || !(s->flags & kSpecular)) return false;
      lobe = s->lobe;
      cosF = std::abs(lo.z);
      geom = 1.0f;
      return cosF > 0;
    }
    if (!(lo.z > 0) || !(li.z > 0)) return false;
    lobe = kLobeReflect;
    geom = ggx_.reflectionTerm(lo, li);
    cosF = dot(lo, halfVector(lo, li));
    return geom > 0 && cosF > 0;
  }

  void eval(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s,
            const SpectralQuery& q, float* out) const override {
    const int n = channelCount(q);
    fillChannels(out, n, 0.0f);
    int lobe;
    bool outside;
    float cosF, geom;
    if (!geometry(sc, wo, wi, s, lobe, outside, cosF, geom)) return;
    const double d0 = topThickness(sc);
    if (neural_) {
      const int block = neuralBlock(lobe, outside);
      const float x[3] = {cosF, float(d0), filmEta_};
      neuralFresnelChannels(*neural_, block, x, q.domain == SpectralQuery::RGB ? kRgbLambda : q.lambda, n,
                            block % 2 == 0 ? 1.0f : -1.0f, out);
      for (int i = 0; i < n; ++i) out[i] *= geom;
      sanitizeChannels(out, n);
      return;
    }
    for (int i = 0; i < n; ++i) {
      float l = q.domain == SpectralQuery::RGB ? kRgbLambda[i] : q.lambda[i];
      AiryResult r = airy(l, cosF, d0, outside);
      out[i] = geom * float(lobe == kLobeReflect ? r.R : r.T);
    }
    sanitizeChannels(out, n);
  }

  // ---- coefficient form
  void prepareCoefficients(int n) override {
    n_ = n;
    if (neural_) {
      checkNeuralCoefficients(*neural_, n, loc_, who_, neuralFile_);
      return;
    }
    int K = 1;
    double dMin = layers_.empty() ? 0 : layers_[0].thickness, dMax = dMin;
    if (hasMap_) {
      dMin = tMin_;
      dMax = tMax_;
      K = std::clamp(int(std::ceil((tMax_ - tMin_) / 5.0)) + 1, 2, 128);
    }
    // The media on the 1 nm grid once per side (the thickness of the top layer is set per node).
    const int count = int(layers_.size()) + 2;
    for (int side = 0; side < (transparent_ ? 2 : 1); ++side) {
      const bool outside = side == 0;
      std::vector<Complex> gm(size_t(fourier::kGridCount) * count);
      std::vector<double> gt(size_t(fourier::kGridCount) * count);
      for (int i = 0; i < fourier::kGridCount; ++i)
        media(float(fourier::kLambdaMin + i), 0.0, outside, &gm[size_t(i) * count], &gt[size_t(i) * count]);
      const int top = outside ? 1 : count - 2;  // index of the top layer in this order
      auto fn = [&](double c, double l, double d, double* out) {
        const int i = std::clamp(int(std::lround(l - fourier::kLambdaMin)), 0, fourier::kGridCount - 1);
        double t[64];
        std::vector<double> th;
        double* tp = t;
        if (count > 64) {
          th.resize(count);
          tp = th.data();
        }
        for (int j = 0; j < count; ++j) tp[j] = gt[size_t(i) * count + j];
        if (count > 2) tp[top] = d;
        AiryResult r = airyOf(l, c, &gm[size_t(i) * count], tp, count);
        // One output per table built: the reflectance, and the transmittance only where the film
        // is transparent (buildMany's buffer holds one value per table).
        out[0] = r.R;
        if (transparent_) out[1] = r.T;
      };
      AngleThicknessTable* tabs[2] = {outside ? &rExt_ : &rInt_, outside ? &tExt_ : &tInt_};
      AngleThicknessTable::buildMany(tabs, transparent_ ? 2 : 1, fn, n, dMin, dMax, K);
    }
  }
  bool evalCoefficients(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s,
                        fourier::Coeffs& out) const override {
    int lobe;
    bool outside;
    float cosF, geom;
    if (!geometry(sc, wo, wi, s, lobe, outside, cosF, geom)) return false;
    if (neural_) {
      const float x[3] = {cosF, float(topThickness(sc)), filmEta_};
      neuralFresnelCoeffs(*neural_, neuralBlock(lobe, outside), x, n_, out);
      if (geom != 1.0f) out = out * geom;
      return out.allFinite();
    }
    const AngleThicknessTable& t = !transparent_ ? rExt_
                                   : lobe == kLobeReflect ? (outside ? rExt_ : rInt_)
                                                          : (outside ? tExt_ : tInt_);
    t.eval(cosF, float(topThickness(sc)), out);
    if (geom != 1.0f) out = out * geom;
    return out.allFinite();
  }
  size_t coefficientMemoryBytes() const override {
    return rExt_.memoryBytes() + tExt_.memoryBytes() + rInt_.memoryBytes() + tInt_.memoryBytes() +
           (neural_ ? neural_->memoryBytes() : 0);
  }
  int coefficientLimit() const override { return neural_ ? neural_->coefficients : 0; }
  std::string coefficientDescription() const override {
    if (neural_) return "neural Fresnel network '" + neuralFile_ + "': " + neural_->describe();
    int blocks = transparent_ ? 4 : 1;
    return "Airy thin film (" + std::to_string(layers_.size()) + " layer(s)) tables " + std::to_string(blocks) + " x " +
           std::to_string(AngleThicknessTable::kAngles) + " angles x " + std::to_string(rExt_.thicknessSamples()) +
           " thickness x " + std::to_string(n_) + " coefficients";
  }
  std::vector<SpectralParam> spectralParams() const override {
    // Normal-incidence film reflectance (mid thickness) stands for the material when choosing M.
    std::vector<float> l, v;
    double d = hasMap_ ? 0.5 * (tMin_ + tMax_) : (layers_.empty() ? 0 : layers_[0].thickness);
    for (float x = kLambdaMin; x <= kLambdaMax; x += 2.0f) {
      l.push_back(x);
      v.push_back(float(airy(x, 1.0, d, true).R));
    }
    return {SpectralParam::spectrum(std::make_shared<TabulatedSpectrum>(l, v))};
  }
  const AngleThicknessTable& tableRExt() const { return rExt_; }

 private:
  GGX ggx_;
  SpectralParam subEta_, subK_, map_;
  float ext_ = 1.0f;
  bool transparent_ = false, hasMap_ = false, dispersive_ = false;
  double tMin_ = 0, tMax_ = 0;
  std::vector<Layer> layers_;
  SourceLoc loc_;
  std::string who_;
  int n_ = 0;
  AngleThicknessTable rExt_, tExt_, rInt_, tInt_;
  std::shared_ptr<const NeuralFresnelNetwork> neural_;  // <fresnel type="neural"/>
  std::string neuralFile_;
  float filmEta_ = 0;
};

}  // namespace

HF_REGISTER_MATERIAL(ThinFilm, "thin_film",
                     "Airy thin-film stack (one or more layers) on a conductor/dielectric substrate, GGX or smooth");

}  // namespace hf
