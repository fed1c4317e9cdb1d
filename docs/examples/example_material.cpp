// docs/examples/example_material.cpp: a material plugin, "tinted_diffuse" (a Lambertian reflector).
#include "hydra_core/shading/material.h"
#include "materials/lambert.h"

namespace hf {
namespace {

class TintedDiffuse final : public Material {
 public:
  explicit TintedDiffuse(MaterialInput& in) {
    lambert_.reflectance = in.getSpectral("reflectance", SpectralParam::constant(0.5f), RGBUsage::Albedo);
  }
  std::string typeName() const override { return "tinted_diffuse"; }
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
HF_REGISTER_MATERIAL(TintedDiffuse, "tinted_diffuse", "Lambertian reflector (example)");
}  // namespace hf
