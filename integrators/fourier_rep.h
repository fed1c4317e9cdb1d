// The coefficient-space representation for the shared path tracer (hydra_core/path_tracer.h):
// path throughput and radiance are M+1 Fourier coefficients (convention P, hydra_fourier), every
// spectral product is the truncated product, emitters and reflectances are projected once.
// Used by the "fourier" integrator (integrators/fourier.cpp) and the control-variate integrator.
#pragma once
#include <memory>
#include <vector>

#include "hydra_core/film.h"
#include "hydra_core/path_tracer.h"
#include "hydra_fourier/fourier.h"
#include "materials/coefficient_material.h"
#include "materials/spectral_coeffs.h"

namespace hf {

// How a coefficient vector becomes colour.
struct FourierColor {
  fourier::ColorMethod method = fourier::ColorMethod::Zeroth;
  const fourier::ColorMatcher* cm = nullptr;
  const fourier::CosineLut* lut = nullptr;  // for Lut
  fourier::XYZf toXYZ(const fourier::Coeffs& c) const {
    switch (method) {
      case fourier::ColorMethod::Series: return cm->xyzSeries(c);
      case fourier::ColorMethod::Lut: return lut->xyz(c);
      case fourier::ColorMethod::Mese: {
        fourier::XYZ x = cm->xyzMese(c.cast<double>());
        return {float(x.x), float(x.y), float(x.z)};
      }
      default: return cm->xyzZeroth(c);
    }
  }
};

struct FourierRep {
  using Spec = fourier::Coeffs;
  struct Path {};

  int n = 12;
  std::vector<const CoefficientMaterial*> materials;  // by material index (null: no form)
  std::vector<CoeffParam> emitters;                   // by light index
  // Output: either a coefficient framebuffer (colour once at the end) or an RGB film fed with
  // per-sample colour.
  mutable fourier::CoeffFramebuffer* coeffFilm = nullptr;
  mutable RGBFilm* rgbFilm = nullptr;
  int width = 0;
  FourierColor color;

  void startPath(Sampler& s, Path&) const { s.next1D(); }  // same sampler layout as SampledRep
  void setOne(Spec& a, const Path&) const { a = Spec::constant(n, 1.0f); }
  void setZero(Spec& a, const Path&) const { a.resize(n); }
  void emission(int li, const Light&, Vec2 uv, float w, const Path&, Spec& out) const {
    emitters[li].eval(uv, out);
    for (int k = 0; k < fourier::paddedSize(n); ++k) out.c[k] *= w;
  }
  bool bsdf(int mi, const Material&, const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* bs,
            const Path&, Spec& out) const {
    return materials[mi]->evalCoefficients(sc, wo, wi, bs, out);
  }
  void mulScale(Spec& a, const Spec& b, float s) const {
    Spec p;
    fourier::productInto(a, b, p);
    for (int k = 0; k < fourier::paddedSize(n); ++k) a.c[k] = p.c[k] * s;
  }
  void scale(Spec& a, float s) const {
    for (int k = 0; k < fourier::paddedSize(n); ++k) a.c[k] *= s;
  }
  void addProduct(Spec& acc, const Spec& a, const Spec& b, float s) const {
    Spec p;
    fourier::productInto(a, b, p);
    fourier::addScaled(acc, p, s);
  }
  void addProduct3(Spec& acc, const Spec& a, const Spec& b, const Spec& c, float s) const {
    Spec p, q;
    fourier::productInto(a, b, p);
    fourier::productInto(p, c, q);
    fourier::addScaled(acc, q, s);
  }
  // The mean of the throughput spectrum drives Russian roulette.
  float rrValue(const Spec& beta, const Path&) const { return std::max(0.0f, beta.c[0]); }
  float heroLambda(const Path&) const { return 0.5f * (kLambdaMin + kLambdaMax); }
  void terminateSecondary(Path&, Spec&) const {}  // dispersive materials are rejected in prepare()
  void splat(size_t pixel, const Spec& L, const Path&, RenderCounters& ctr) const {
    int x = int(pixel % size_t(width)), y = int(pixel / size_t(width));
    if (coeffFilm) {
      if (!coeffFilm->accumulate(x, y, L)) {
        ++ctr.rejected;
        coeffFilm->accumulate(x, y, Spec::constant(n, 0.0f));
      }
      return;
    }
    fourier::XYZf xyz = color.toXYZ(L);
    Vec3 rgb = xyzToLinearSRGB(Vec3(xyz.x, xyz.y, xyz.z));
    if (!std::isfinite(rgb.x) || !std::isfinite(rgb.y) || !std::isfinite(rgb.z)) {
      ++ctr.rejected;
      rgbFilm->addRejected(pixel);
      return;
    }
    rgbFilm->add(pixel, rgb.x, rgb.y, rgb.z);
  }
};

}  // namespace hf
