// `diffuse` material (HydraCore3): <bsdf type="lambert"/>, <reflectance val=... (texture/spectrum)/>.
// Lambertian reflection R/pi, two-sided (the normal is flipped to wo's side), cosine-weighted
// hemisphere sampling. The reflectance is clamped to [0, 1] per channel at evaluation.
#include <algorithm>

#include "hydra_core/error.h"
#include "hydra_core/material.h"
#include "materials/lambert.h"
#include "materials/sampling_util.h"

namespace hf {

namespace {

class DiffuseMaterial final : public Material {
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

 private:
  LambertLobe lambert_;
};

}  // namespace

HF_REGISTER_MATERIAL(DiffuseMaterial, "diffuse", "Lambertian diffuse reflector (bsdf type lambert)");

}  // namespace hf
