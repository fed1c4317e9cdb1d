// `dielectric` material (HydraCore3): smooth glass, <int_ior/> (inside) and <ext_ior/> (outside), each
// a value or a spectrum (<spectrum id type="ref"/>: dispersion). Defaults 1.5 and 1.0.
//
// Model: one specular interface with the exact unpolarised dielectric Fresnel reflectance
// F(cos θo, η), η = int_ior(λ)/ext_ior(λ) (docs/math.md (8.1)). The normal is NOT flipped: the side of wo
// (shading normal) says whether the path is outside (cos θo > 0) or inside. sample() picks
//   reflection    with probability F (hero wavelength),  value F,
//   transmission  with probability 1 − F,                value (1 − F) (η_o/η_i)²,
// where η_o / η_i are the indices on wo's / wi's side (docs/math.md (8.2)). Radiance convention (pbrt-v4 "Radiance"
// mode): radiance is divided by (η_i/η_o)² when it enters a denser medium along the camera path,
// i.e. the camera-path throughput is multiplied by (η_o/η_i)². Energy check: R + T·(η_i/η_o)² = 1.
//
// Dispersion: when η(λ) is not constant, the refracted direction depends on λ. sample() uses the
// hero wavelength's η for the transmitted direction and sets wavelengthDependentDirection; the
// path tracer then terminates the secondary wavelengths (the Fourier integrator collapses the path
// to the hero) BEFORE evaluating this sample (hydra_core/render/path_tracer.h). Reflection keeps all
// wavelengths (its direction does not depend on λ; the lobe probability F(λ_hero) enters the pdf
// and value/pdf = F(λ)/F(λ_hero) keeps every wavelength unbiased).
// RGB domain (heroLambda = 0): the scalar η(550 nm) for all three channels (no dispersion).
//
// Coefficient form: constant η → F (and (1−F)(η_o/η_i)²) are scalars times the constant spectrum.
// Spectral η → per-angle tables (180 angles × (M+1), both sides) of R(θ, λ) and T(θ, λ) (the latter
// only used if an integrator evaluates the transmitted lobe before collapsing).
#include <algorithm>
#include <cmath>

#include "hydra_core/base/error.h"
#include "hydra_core/shading/material.h"
#include "materials/airy.h"
#include "materials/coefficient_material.h"
#include "materials/fresnel.h"
#include "materials/sampling_util.h"

namespace hf {

namespace {

constexpr int kLobeReflect = 0;
constexpr int kLobeTransmit = 1;

// Reads an IOR parameter: untextured, > 0 at every wavelength of the 1 nm grid.
SpectralParam readIor(MaterialInput& in, const std::string& type, const std::string& path, float def) {
  SpectralParam p = in.getSpectral(path, SpectralParam::constant(def), RGBUsage::Unbounded);
  if (p.hasTexture()) fail(in.loc(path), type + " '" + in.name() + "': " + path + " cannot be textured");
  for (int i = 0; i < fourier::kGridCount; ++i) {
    float v = p.evalBase(float(fourier::kLambdaMin + i));
    if (!(v > 0.0f) || !std::isfinite(v))
      fail(in.loc(path), type + " '" + in.name() + "': " + path + " must be > 0 (got " + std::to_string(v) +
                             " at " + std::to_string(int(fourier::kLambdaMin) + i) + " nm)");
  }
  return p;
}


class Dielectric final : public Material, public CoefficientMaterial {
 public:
  explicit Dielectric(MaterialInput& in) {
    intIor_ = readIor(in, "dielectric", "int_ior", 1.5f);
    extIor_ = readIor(in, "dielectric", "ext_ior", 1.0f);
    float lo = 1e30f, hi = -1e30f;
    for (int i = 0; i < fourier::kGridCount; ++i) {
      float e = etaAt(float(fourier::kLambdaMin + i));
      lo = std::min(lo, e);
      hi = std::max(hi, e);
    }
    dispersive_ = hi - lo > 1e-6f * hi;
    eta550_ = etaAt(550.0f);
  }
  std::string typeName() const override { return "dielectric"; }
  uint32_t flags() const override { return kReflection | kTransmission | kSpecular; }
  bool dispersive() const { return dispersive_; }

  bool sample(const ShadingContext& sc, const Vec3& wo, float uc, Vec2 u, float heroLambda,
              BSDFSample& s) const override {
    Frame f;
    if (!orientedFrame(sc, f)) return false;
    Vec3 lo = f.toLocal(wo);
    if (!(lo.z != 0.0f) || !std::isfinite(lo.z)) return false;
    const bool useHero = dispersive_ && heroLambda > 0;
    const float eta = useHero ? etaAt(heroLambda) : eta550_;
    const float F = fresnelDielectric(lo.z, eta);
    s.wavelengthDependentDirection = false;
    if (uc < F) {
      s.wi = normalize(f.toWorld(Vec3(-lo.x, -lo.y, lo.z)));
      s.pdf = F;
      s.flags = kReflection | kSpecular;
      s.lobe = kLobeReflect;
      s.eta = 1;
      return F > 0;
    }
    const float etaRel = lo.z > 0 ? eta : 1.0f / eta;  // η_i / η_o
    const float sin2T = (1.0f - lo.z * lo.z) / (etaRel * etaRel);
    if (sin2T >= 1.0f) return false;  // cannot happen: F = 1 under total internal reflection
    const float cosT = std::sqrt(std::max(0.0f, 1.0f - sin2T));
    Vec3 lt(-lo.x / etaRel, -lo.y / etaRel, lo.z > 0 ? -cosT : cosT);
    s.wi = normalize(f.toWorld(lt));
    s.pdf = 1.0f - F;
    s.flags = kTransmission | kSpecular;
    s.lobe = kLobeTransmit;
    s.eta = etaRel;
    s.wavelengthDependentDirection = useHero;
    return s.pdf > 0;
  }

  float pdf(const ShadingContext&, const Vec3&, const Vec3&) const override { return 0.0f; }

  void eval(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s,
            const SpectralQuery& q, float* out) const override {
    const int n = channelCount(q);
    fillChannels(out, n, 0.0f);
    if (!s || !(s->flags & kSpecular)) return;  // delta lobes only
    Frame f;
    if (!orientedFrame(sc, f)) return;
    const float cosO = dot(wo, f.n);
    if (!(cosO != 0.0f)) return;
    const bool perChannel = dispersive_ && q.domain == SpectralQuery::Wavelengths && q.lambda;
    for (int i = 0; i < n; ++i) {
      float eta = perChannel ? etaAt(q.lambda[i]) : eta550_;
      out[i] = lobeValue(s->lobe, cosO, eta);
    }
    sanitizeChannels(out, n);
  }

  // ---- coefficient form
  void prepareCoefficients(int n) override {
    n_ = n;
    if (!dispersive_) return;
    auto R = [this](double c, double l, bool outside) {
      return double(fresnelDielectric(float(outside ? c : -c), etaAt(float(l))));
    };
    rOut_.build([&](double c, double l, double) { return R(c, l, true); }, n);
    rIn_.build([&](double c, double l, double) { return R(c, l, false); }, n);
    tOut_.build([&](double c, double l, double) { double e = etaAt(float(l)); return (1 - R(c, l, true)) / (e * e); }, n);
    tIn_.build([&](double c, double l, double) { double e = etaAt(float(l)); return (1 - R(c, l, false)) * e * e; }, n);
  }
  bool evalCoefficients(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s,
                        fourier::Coeffs& out) const override {
    if (!s || !(s->flags & kSpecular)) return false;
    Frame f;
    if (!orientedFrame(sc, f)) return false;
    const float cosO = dot(wo, f.n);
    if (!(cosO != 0.0f)) return false;
    if (!dispersive_) {
      out = fourier::Coeffs::constant(n_, lobeValue(s->lobe, cosO, eta550_));
      return out[0] > 0;
    }
    const AngleThicknessTable& t = s->lobe == kLobeReflect ? (cosO > 0 ? rOut_ : rIn_) : (cosO > 0 ? tOut_ : tIn_);
    t.eval(std::abs(cosO), 0.0f, out);
    return out.allFinite();
  }
  size_t coefficientMemoryBytes() const override {
    return rOut_.memoryBytes() + rIn_.memoryBytes() + tOut_.memoryBytes() + tIn_.memoryBytes();
  }
  std::string coefficientDescription() const override {
    if (!dispersive_) return "smooth dielectric, constant IOR (scalar Fresnel)";
    return "smooth dielectric, spectral IOR: R/T tables 4 x " + std::to_string(AngleThicknessTable::kAngles) + "x" +
           std::to_string(n_) + " (transmission collapses to the hero wavelength)";
  }

  float etaAt(float lambda) const { return intIor_.evalBase(lambda) / extIor_.evalBase(lambda); }

 private:
  static float lobeValue(int lobe, float cosO, float eta) {
    float F = fresnelDielectric(cosO, eta);
    if (lobe == kLobeReflect) return F;
    float etaRel = cosO > 0 ? eta : 1.0f / eta;
    return (1.0f - F) / (etaRel * etaRel);
  }

  SpectralParam intIor_, extIor_;
  bool dispersive_ = false;
  float eta550_ = 1.5f;
  int n_ = 0;
  AngleThicknessTable rOut_, rIn_, tOut_, tIn_;
};

}  // namespace

HF_REGISTER_MATERIAL(Dielectric, "dielectric",
                     "smooth dielectric (glass): exact Fresnel, specular reflection/refraction, dispersion");

}  // namespace hf
