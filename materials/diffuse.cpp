// `diffuse` material (HydraCore3): <bsdf type="lambert"/>, <reflectance val=... (texture/spectrum)/>.
// Lambertian reflection R/pi, two-sided (the normal is flipped to wo's side), cosine-weighted
// hemisphere sampling. The reflectance is clamped to [0, 1] per channel at evaluation.
#include <algorithm>

#include "hydra_core/base/error.h"
#include "hydra_core/shading/material.h"
#include "materials/coefficient_material.h"
#include "materials/lambert.h"
#include "materials/spectral_coeffs.h"
#include "materials/sampling_util.h"

namespace hf {

namespace {

class DiffuseMaterial final : public Material, public CoefficientMaterial {
 public:
  explicit DiffuseMaterial(MaterialInput& in) {
    std::string bsdf = in.getAttr("bsdf", "type", "lambert");
    if (bsdf != "lambert")
      fail(in.loc("bsdf"), "diffuse material '" + in.name() + "': unsupported bsdf type '" + bsdf +
                               "'; valid choices are: lambert");
    lambert_.reflectance = in.getSpectral("reflectance", SpectralParam::constant(0.5f), RGBUsage::Albedo);
  }
  std::string typeName() const override { return "diffuse"; }
  uint32_t flags() const override { return kReflection | kDiffuse; }
  bool sample(const ShadingContext& sc, const Vec3& wo, float uc, Vec2 u, float heroLambda,
              BSDFSample& s) const override {
    return lambert_.sample(sc, wo, u, s);
  }
  float pdf(const ShadingContext& sc, const Vec3& wo, const Vec3& wi) const override {
    return lambert_.pdf(sc, wo, wi);
  }
  void eval(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s,
            const SpectralQuery& q, float* out) const override {
    lambert_.eval(sc, wo, wi, q, out);
  }

  // Coefficient form: coef[R](uv) · cos θi / π (R is not clamped in coefficient space).
  void prepareCoefficients(int n) override { coeffR_ = CoeffParam(lambert_.reflectance, n); }
  bool evalCoefficients(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s,
                        fourier::Coeffs& out) const override {
    Frame f;
    if (!twoSidedFrame(sc, wo, f)) return false;
    float c = LambertLobe::pdfLocal(f.toLocal(wo), f.toLocal(wi));
    if (!(c > 0)) return false;
    coeffR_.eval(sc, out);
    for (int k = 0; k < out.n; ++k) out[k] *= c;
    return true;
  }
  // R(uv) does not depend on the directions: the scale is cos θi / π.
  bool evalCoefficientsScaled(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s,
                              fourier::Coeffs& spectrum, float& scale) const override {
    if (!evalScaleOfConstantSpectrum(sc, wo, wi, s, scale)) return false;
    coeffR_.eval(sc, spectrum);
    return true;
  }
  // (cos θi/π for either reflectance; the name says what the Fourier path uses it for)
  bool evalScaleOfConstantSpectrum(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample*,
                                   float& scale) const override {
    Frame f;
    if (!twoSidedFrame(sc, wo, f)) return false;
    scale = LambertLobe::pdfLocal(f.toLocal(wo), f.toLocal(wi));
    return scale > 0;
  }
  const fourier::Coeffs* constantSpectrum() const override { return coeffR_.textured() ? nullptr : &coeffR_.base(); }
  size_t coefficientMemoryBytes() const override { return coeffR_.memoryBytes(); }
  std::string coefficientDescription() const override { return "Lambert, projected reflectance"; }
  std::vector<SpectralParam> spectralParams() const override { return {lambert_.reflectance}; }

 private:
  LambertLobe lambert_;
  CoeffParam coeffR_;
};

}  // namespace

HF_REGISTER_MATERIAL(DiffuseMaterial, "diffuse", "Lambertian diffuse reflector (bsdf type lambert)");

}  // namespace hf
