// The coefficient-space representation for the shared path tracer (hydra_core/path_tracer.h):
// path throughput and radiance are M+1 Fourier coefficients (convention P, hydra_fourier), every
// spectral product is the truncated product, emitters and reflectances are projected once.
// Used by the "fourier" integrator (integrators/fourier.cpp) and the control-variate integrator.
#pragma once
#include <atomic>
#include <memory>
#include <vector>

#include "hydra_core/film.h"
#include "hydra_core/path_tracer.h"
#include "hydra_fourier/fourier.h"
#include "materials/coefficient_material.h"
#include "materials/spectral_coeffs.h"

namespace hf {

// Per-sample MESE (framebuffer=rgb, color=mese): how many samples needed shrinkage or the linear
// fallback (thread-safe; the summary prints it). Defined in fourier_common.cpp.
struct MeseSampleTally {
  std::atomic<uint64_t> shrunk{0}, fallback{0}, empty{0};
  std::atomic<double> maxShrink{0};
};
fourier::XYZf meseSampleXYZ(const fourier::ColorMatcher& cm, const fourier::Coeffs& c, MeseSampleTally* tally);

// How a coefficient vector becomes colour.
struct FourierColor {
  fourier::ColorMethod method = fourier::ColorMethod::Zeroth;
  const fourier::ColorMatcher* cm = nullptr;
  const fourier::CosineLut* lut = nullptr;  // for Lut
  MeseSampleTally* meseTally = nullptr;     // for Mese
  fourier::XYZf toXYZ(const fourier::Coeffs& c) const {
    switch (method) {
      case fourier::ColorMethod::Series: return cm->xyzSeries(c);
      case fourier::ColorMethod::Lut: return lut->xyz(c);
      case fourier::ColorMethod::Mese: return meseSampleXYZ(*cm, c, meseTally);
      default: return cm->xyzZeroth(c);
    }
  }
};

struct FourierRep {
  using Spec = fourier::Coeffs;
  // After a dispersive event (sample().wavelengthDependentDirection) a path cannot carry a
  // coefficient vector any more: it collapses to its hero wavelength λ (sampled uniformly per
  // camera sample, MATH.md §6) and continues as a scalar (stored in c[0]); its radiance from then
  // on is accumulated in Lhero and splatted as the projection of a spectral line at λ,
  // c_k = Lhero · (1/p(λ)) · cos(kφ(λ)) / Δλ, an unbiased estimate of the coefficients.
  struct Path {
    float lambda = 550;
    float invPdf = kLambdaRange;
    bool collapsed = false;
    float Lhero = 0;
  };

  int n = 12;
  std::vector<const CoefficientMaterial*> materials;  // by material index
  std::vector<CoeffParam> emitters;                   // by light index
  std::vector<CoeffParam> surfaceEmitters;            // by material index (emissive materials without a light)
  // Output: either a coefficient framebuffer (colour once at the end) or an RGB film fed with
  // per-sample colour.
  mutable SampleFilm* coeffFilm = nullptr;  // n channels: exact sums of the coefficients
  mutable RGBFilm* rgbFilm = nullptr;
  int width = 0;
  FourierColor color;

  void startPath(Sampler& s, Path& p) const {
    p = Path{};
    p.lambda = kLambdaMin + s.next1D() * kLambdaRange;  // same sampler layout as SampledRep
  }
  void setOne(Spec& a, const Path&) const { a = Spec::constant(n, 1.0f); }
  void setZero(Spec& a, const Path&) const { a.resize(n); }
  void emission(int li, const Light& light, Vec2 uv, float w, const Path& p, Spec& out) const {
    if (p.collapsed) {
      float v = 0;
      light.emission().eval(uv, SpectralQuery{SpectralQuery::Wavelengths, &p.lambda, 1}, &v);
      out = Spec::constant(n, v * w);
      return;
    }
    emitters[li].eval(uv, out);
    for (int k = 0; k < fourier::paddedSize(n); ++k) out.c[k] *= w;
  }
  void surfaceEmission(int mi, const SpectralParam& e, Vec2 uv, const Path& p, Spec& out) const {
    if (p.collapsed) {
      float v = 0;
      e.eval(uv, SpectralQuery{SpectralQuery::Wavelengths, &p.lambda, 1}, &v);
      out = Spec::constant(n, v);
      return;
    }
    if (mi >= int(surfaceEmitters.size()) || surfaceEmitters[mi].size() == 0) {
      out = Spec::constant(n, 0.0f);  // not prepared (prepare builds one per emissive material)
      return;
    }
    surfaceEmitters[mi].eval(uv, out);
  }
  bool bsdf(int mi, const Material& m, const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* bs,
            const Path& p, Spec& out) const {
    if (p.collapsed) {
      float v = 0;
      m.eval(sc, wo, wi, bs, SpectralQuery{SpectralQuery::Wavelengths, &p.lambda, 1}, &v);
      out = Spec::constant(n, v);
      return v > 0;
    }
    return materials[mi]->evalCoefficients(sc, wo, wi, bs, out);
  }
  void mulScale(Spec& a, const Spec& b, float s, Path& p) const {
    if (p.collapsed) {
      a.c[0] *= b.c[0] * s;
      return;
    }
    Spec r;
    fourier::productInto(a, b, r);
    for (int k = 0; k < fourier::paddedSize(n); ++k) a.c[k] = r.c[k] * s;
  }
  void scale(Spec& a, float s, Path&) const {
    for (int k = 0; k < fourier::paddedSize(n); ++k) a.c[k] *= s;
  }
  void addProduct(Spec& acc, const Spec& a, const Spec& b, float s, Path& p) const {
    if (p.collapsed) {
      p.Lhero += a.c[0] * b.c[0] * s;
      return;
    }
    Spec r;
    fourier::productInto(a, b, r);
    fourier::addScaled(acc, r, s);
  }
  void addProduct3(Spec& acc, const Spec& a, const Spec& b, const Spec& c, float s, Path& p) const {
    if (p.collapsed) {
      p.Lhero += a.c[0] * b.c[0] * c.c[0] * s;
      return;
    }
    Spec r, q;
    fourier::productInto(a, b, r);
    fourier::productInto(r, c, q);
    fourier::addScaled(acc, q, s);
  }
  // Russian roulette is driven by the MAXIMUM of the throughput spectrum (over the 32 stratum
  // centres of SeriesMaxProbe), as spec32/spectral (max over their wavelengths), pbrt-v4 and
  // Mitsuba do. Driving it by the mean c₀ terminated coloured paths too often: unbiased, but
  // +11% mean ΔE on ColorChecker scenes (docs/INTEGRATORS.md, "Russian roulette").
  fourier::SeriesMaxProbe rrProbe;  // built for n in prepareScene
  float rrValue(const Spec& beta, const Path& p) const {
    if (p.collapsed || rrProbe.size() != beta.n) return std::max(0.0f, beta.c[0]);
    return std::max(0.0f, rrProbe.max(beta));
  }
  float heroLambda(const Path& p) const { return p.lambda; }
  void terminateSecondary(Path& p, Spec& beta) const {
    if (p.collapsed) return;
    float v = std::max(0.0f, float(fourier::evalSeries(beta, p.lambda)));
    beta = Spec::constant(n, v);
    p.collapsed = true;
  }
  void splat(size_t pixel, const Spec& Lin, const Path& p, RenderCounters& ctr) const {
    const Spec* L = &Lin;
    Spec withLine;
    if (p.Lhero != 0) {
      withLine = Lin;
      const double a = double(p.Lhero) * p.invPdf / kLambdaRange, phi = fourier::phaseOf(p.lambda);
      for (int k = 0; k < n; ++k) withLine.c[k] += float(a * std::cos(k * phi));
      L = &withLine;
    }
    if (coeffFilm) {
      if (!L->allFinite()) {
        ++ctr.rejected;
        coeffFilm->addRejected(pixel);
        return;
      }
      coeffFilm->add(pixel, L->c);
      return;
    }
    fourier::XYZf xyz = color.toXYZ(*L);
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
