// The coefficient-space (Fourier) face of a material. A material plugin that can be rendered by
// the Fourier integrators also derives from CoefficientMaterial; the integrator looks it up once
// per material (dynamic_cast) and fails with a clear error for a material that has no coefficient
// form. hydra_core knows nothing of this interface.
//
// Conventions are those of Material::eval (hydra_core/shading/material.h): the value is f(wo,wi)·|cos θi|
// (for a delta lobe chosen by sample(), the lobe weight), here as M+1 convention-P coefficients
// (hydra_fourier/coeffs.h) of its spectrum. Directional sampling and pdfs are shared with the
// wavelength domain (Material::sample / Material::pdf).
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "hydra_core/shading/material.h"
#include "hydra_fourier/coeffs.h"

namespace hf {

class CoefficientMaterial {
 public:
  virtual ~CoefficientMaterial() = default;
  // Builds what the coefficient form needs for n = M+1 coefficients (projected parameters,
  // coefficient textures, Fresnel tables). Called once by a Fourier integrator before rendering,
  // and only then: a scene rendered with a wavelength integrator builds none of it.
  virtual void prepareCoefficients(int n) = 0;
  // Cosine-weighted BSDF value as coefficients; false = black (out unspecified).
  virtual bool evalCoefficients(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s,
                                fourier::Coeffs& out) const = 0;
  // The same value as scale · spectrum. A material whose spectrum does not depend on the directions
  // (Lambert: R(uv), scale cos θi/π) returns it unscaled, so that a Fourier path can take ONE
  // truncated product β·spectrum for next-event estimation and the BSDF sample at a hit
  // (integrators/fourier_products.h). Default: evalCoefficients with scale 1.
  virtual bool evalCoefficientsScaled(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s,
                                      fourier::Coeffs& spectrum, float& scale) const {
    scale = 1.0f;
    return evalCoefficients(sc, wo, wi, s, spectrum);
  }
  // The spectrum evalCoefficientsScaled gives at EVERY hit where it returns true, when it never
  // changes (an untextured Lambert reflectance), else nullptr. A Fourier path then multiplies by it
  // through a prepared operand (hydra_fourier/product_operand.h: the same bits, fewer operations).
  // Valid after prepareCoefficients.
  virtual const fourier::Coeffs* constantSpectrum() const { return nullptr; }
  // For a material with a constantSpectrum(): the scale of evalCoefficientsScaled alone (the same
  // result; the spectrum, which would be constantSpectrum(), is not copied out). Default: through
  // evalCoefficientsScaled.
  virtual bool evalScaleOfConstantSpectrum(const ShadingContext& sc, const Vec3& wo, const Vec3& wi,
                                           const BSDFSample* s, float& scale) const {
    fourier::Coeffs scratch;
    return evalCoefficientsScaled(sc, wo, wi, s, scratch, scale);
  }
  // Memory of the coefficient-space data (tables, textures), for the log.
  virtual size_t coefficientMemoryBytes() const { return 0; }
  // One line describing the coefficient form (e.g. "exact Fresnel LUT 90x16").
  virtual std::string coefficientDescription() const { return {}; }
  // The reflectance-like spectra of this material, used to choose M for a scene (the Fourier
  // integrator checks the colour error of each light × each of these at a candidate M).
  virtual std::vector<SpectralParam> spectralParams() const { return {}; }
  // The most coefficients (M+1) this form can give, 0 = any: a neural Fresnel network's output size.
  // The automatic choice of M stays within it; a larger explicit request fails in prepareCoefficients.
  virtual int coefficientLimit() const { return 0; }
};

}  // namespace hf
