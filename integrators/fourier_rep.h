// The coefficient-space representation for the shared path tracer (hydra_core/render/path_tracer.h):
// path throughput and radiance are M+1 Fourier coefficients (convention P, hydra_fourier), every
// spectral product is the truncated product, emitters and reflectances are projected once.
// Used by the "fourier" integrator (integrators/fourier.cpp) and the control-variate integrator.
#pragma once
#include <atomic>
#include <memory>
#include <vector>

#include "hydra_core/film/film.h"
#include "hydra_core/render/path_tracer.h"
#include "hydra_fourier/fourier.h"
#include "materials/coefficient_material.h"
#include "materials/spectral_coeffs.h"
#include "integrators/fourier_products.h"

namespace hf {

// Per-sample MESE (framebuffer=rgb, color=mese): how many samples needed shrinkage or the linear
// fallback (thread-safe; the summary prints it). Defined in fourier_common.cpp.
struct MeseSampleTally {
  std::atomic<uint64_t> shrunk{0}, fallback{0}, empty{0};
  std::atomic<double> maxShrink{0};
};
fourier::XYZf meseSampleXYZ(const fourier::ColorMatcher& cm, const fourier::Coeffs& c, MeseSampleTally* tally);

// How a coefficient vector becomes colour. The linear methods (zeroth, series, lut) apply their
// 3×(M+1) matrix (hydra_fourier linearColor: the cost of zeroth); MESE reconstructs per wavelength.
struct FourierColor {
  fourier::ColorMethod method = fourier::ColorMethod::Zeroth;
  const fourier::ColorMatcher* cm = nullptr;
  const fourier::CosineLut* lut = nullptr;  // for Lut
  fourier::LinearColor linear;              // the matrix of a linear method
  MeseSampleTally* meseTally = nullptr;     // for Mese
  bool isLinear() const { return fourier::isLinearMethod(method); }
  fourier::XYZf toXYZ(const fourier::Coeffs& c) const {
    if (isLinear()) return linear.apply(c);
    return meseSampleXYZ(*cm, c, meseTally);
  }
};

struct FourierRep {
  // Value = scale·c, or scale·(an untextured emitter's coefficients) (fourier_products.h).
  using Spec = FourierSpec;
  // After a dispersive event (sample().wavelengthDependentDirection) a path cannot carry a
  // coefficient vector any more: it collapses to its hero wavelength λ (sampled uniformly per
  // camera sample, docs/math.md (6.5)) and continues as a scalar (stored in c[0]); its radiance from then
  // on is accumulated in Lhero and splatted as the projection of a spectral line at λ,
  // c_k = Lhero · (1/p(λ)) · cos(kφ(λ)) / Δλ, an unbiased estimate of the coefficients.
  struct Path {
    float lambda = 550;
    float invPdf = kLambdaRange;
    bool collapsed = false;
    float Lhero = 0;
    ProductFolding fold;  // deferred emitters and the product memo (fourier_products.h)
  };

  int n = 12;
  std::vector<const CoefficientMaterial*> materials;  // by material index
  std::vector<CoeffParam> emitters;                   // by light index
  // Fewer products per path (fourier_products.h); false = one product per spectral product of the
  // path tracer, as written (the reference the folded sums are tested against).
  bool foldProducts = true;
  // Per light, for an RGB framebuffer with a linear colour method: A·P(E), the colour matrix
  // folded with the product by the light's (untextured) emission E; empty otherwise.
  std::vector<fourier::LinearColor> emitterColor;
  std::vector<CoeffParam> surfaceEmitters;            // by material index (emissive materials without a light)
  // Prepared product operands (hydra_fourier/product_operand.h; folded products only, empty
  // entries where there is none): materials with a constant spectrum, untextured emitters.
  std::vector<fourier::ProductOperand> materialOperands;  // by material index
  std::vector<fourier::ProductOperand> emitterOperands;   // by light index
  // Output: either a coefficient framebuffer (colour once at the end) or an RGB film fed with
  // per-sample colour.
  mutable SampleFilm* coeffFilm = nullptr;  // n channels: exact sums of the coefficients
  mutable RGBFilm* rgbFilm = nullptr;
  int width = 0;
  FourierColor color;

  void startPath(Sampler& s, Path& p) const {
    // (field by field: Path{} would zero the folding buffers)
    p.lambda = kLambdaMin + s.next1D() * kLambdaRange;  // same sampler layout as SampledRep
    p.invPdf = kLambdaRange;
    p.collapsed = false;
    p.Lhero = 0;
    p.fold.reset();
  }
  void setOne(Spec& a, const Path&) const {
    a.c.resize(n);  // (in place: no temporary and no copy of the whole 68-float storage)
    a.c.c[0] = 1.0f;
    a.scale = 1.0f, a.emitter = -1, a.constant = true, a.op = nullptr, a.stamp = 1;  // (ProductFolding::reset)
  }
  void setZero(Spec& a, const Path&) const {
    a.c.resize(n);
    a.scale = 1.0f, a.emitter = -1, a.constant = true, a.op = nullptr, a.stamp = 0;
  }
  void emission(int li, const Light& light, Vec2 uv, float w, const Path& p, Spec& out) const {
    out.scale = 1.0f, out.emitter = -1, out.constant = false, out.op = nullptr, out.stamp = 0;
    if (p.collapsed) {
      float v = 0;
      light.emission().eval(uv, SpectralQuery{SpectralQuery::Wavelengths, &p.lambda, 1}, &v);
      out.c = fourier::Coeffs::constant(n, v * w);
      out.constant = true;
      return;
    }
    if (foldProducts) {
      out.scale = w;
      if (!emitters[li].textured()) {
        out.emitter = li;  // deferred: c is not filled
        return;
      }
      emitters[li].eval(uv, out.c);
      return;
    }
    emitters[li].eval(uv, out.c);
    for (int k = 0; k < fourier::paddedSize(n); ++k) out.c.c[k] *= w;
  }
  void surfaceEmission(int mi, const SpectralParam& e, Vec2 uv, const Path& p, Spec& out) const {
    out.scale = 1.0f, out.emitter = -1, out.constant = false, out.op = nullptr, out.stamp = 0;
    if (p.collapsed) {
      float v = 0;
      e.eval(uv, SpectralQuery{SpectralQuery::Wavelengths, &p.lambda, 1}, &v);
      out.c = fourier::Coeffs::constant(n, v);
      out.constant = true;
      return;
    }
    if (mi >= int(surfaceEmitters.size()) || surfaceEmitters[mi].size() == 0) {
      out.c = fourier::Coeffs::constant(n, 0.0f);  // not prepared (prepare builds one per emissive material)
      out.constant = true;
      return;
    }
    surfaceEmitters[mi].eval(uv, out.c);
  }
  bool bsdf(int mi, const Material& m, const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* bs,
            const Path& p, Spec& out) const {
    out.scale = 1.0f, out.emitter = -1, out.constant = false, out.op = nullptr, out.stamp = 0;
    if (p.collapsed) {
      float v = 0;
      m.eval(sc, wo, wi, bs, SpectralQuery{SpectralQuery::Wavelengths, &p.lambda, 1}, &v);
      out.c = fourier::Coeffs::constant(n, v);
      out.constant = true;
      return v > 0;
    }
    if (foldProducts) {
      if (size_t(mi) < materialOperands.size() && !materialOperands[size_t(mi)].empty()) {
        // The material's constant spectrum: its prepared operand stands for the value (out.c is
        // not filled; valueOf reads the operand), only the scale is evaluated.
        out.op = &materialOperands[size_t(mi)];
        out.c.n = out.op->size();
        return materials[mi]->evalScaleOfConstantSpectrum(sc, wo, wi, bs, out.scale);
      }
      return materials[mi]->evalCoefficientsScaled(sc, wo, wi, bs, out.c, out.scale);
    }
    return materials[mi]->evalCoefficients(sc, wo, wi, bs, out.c);
  }
  // a = a·b·s (a: the throughput, b: a BSDF value).
  void mulScale(Spec& a, const Spec& b, float s, Path& p) const {
    if (p.collapsed) {
      a.c.c[0] *= b.c.c[0] * b.scale * s;
      a.stamp = 0;
      return;
    }
    if (!foldProducts) {
      Spec r;
      fourier::productInto(a.c, b.c, r.c);
      for (int k = 0; k < fourier::paddedSize(n); ++k) a.c.c[k] = r.c.c[k] * s;
      a.constant = false;
      a.stamp = 0;
      return;
    }
    const float w = b.scale * s;
    if (a.constant) {  // (a₀, 0, ...)·b = a₀·b
      const float a0 = a.c.c[0];
      const fourier::Coeffs& bv = valueOf(b);
      a.c.n = bv.n;
      kernelsScale(a.c, bv, a0 * w);  // = copy then scale in place, without the full-storage copy
      a.constant = b.constant;
      a.stamp = p.fold.newStamp();
      return;
    }
    const fourier::Coeffs& prod = p.fold.product(a, b);  // shared with the NEE of this hit
    a.c.n = n;
    kernelsScale(a.c, prod, w);
    a.constant = false;
    a.stamp = p.fold.newStamp();
  }
  void scale(Spec& a, float s, Path& p) const {
    fourier::scaleInPlace(a.c, s);
    a.stamp = p.collapsed ? 0 : p.fold.newStamp();
  }
  // L += a·b·s (a: the throughput, b: an emission).
  void addProduct(Spec& acc, const Spec& a, const Spec& b, float s, Path& p) const {
    if (p.collapsed) {
      p.Lhero += a.c.c[0] * b.c.c[0] * b.scale * s;
      return;
    }
    if (!foldProducts) {
      Spec r;
      fourier::productInto(a.c, b.c, r.c);
      fourier::addScaled(acc.c, r.c, s);
      acc.constant = false;
      return;
    }
    addTimesEmission(acc, a.c, a.constant, b, b.scale * s, p);
  }
  // L += a·b·c·s (a: the throughput, b: a BSDF value, c: an emission; next-event estimation).
  void addProduct3(Spec& acc, const Spec& a, const Spec& b, const Spec& c, float s, Path& p) const {
    if (p.collapsed) {
      p.Lhero += a.c.c[0] * b.c.c[0] * b.scale * c.c.c[0] * c.scale * s;
      return;
    }
    if (!foldProducts) {
      Spec r, q;
      fourier::productInto(a.c, b.c, r.c);
      fourier::productInto(r.c, c.c, q.c);
      fourier::addScaled(acc.c, q.c, s);
      acc.constant = false;
      return;
    }
    const float w = b.scale * c.scale * s;
    if (a.constant) {
      addTimesEmission(acc, valueOf(b), b.constant, c, a.c.c[0] * w, p);
      return;
    }
    addTimesEmission(acc, p.fold.product(a, b), false, c, w, p);
  }
  // The same operations on plain coefficient vectors, every product as written (no folding):
  // for integrators that embed this representation in their own (spectral_cv.cpp).
  void setOne(fourier::Coeffs& a, const Path&) const { a = fourier::Coeffs::constant(n, 1.0f); }
  void setZero(fourier::Coeffs& a, const Path&) const { a.resize(n); }
  void emission(int li, const Light& light, Vec2 uv, float w, const Path& p, fourier::Coeffs& out) const {
    if (p.collapsed) {
      float v = 0;
      light.emission().eval(uv, SpectralQuery{SpectralQuery::Wavelengths, &p.lambda, 1}, &v);
      out = fourier::Coeffs::constant(n, v * w);
      return;
    }
    emitters[li].eval(uv, out);
    for (int k = 0; k < fourier::paddedSize(n); ++k) out.c[k] *= w;
  }
  void surfaceEmission(int mi, const SpectralParam& e, Vec2 uv, const Path& p, fourier::Coeffs& out) const {
    if (p.collapsed) {
      float v = 0;
      e.eval(uv, SpectralQuery{SpectralQuery::Wavelengths, &p.lambda, 1}, &v);
      out = fourier::Coeffs::constant(n, v);
      return;
    }
    if (mi >= int(surfaceEmitters.size()) || surfaceEmitters[mi].size() == 0) {
      out = fourier::Coeffs::constant(n, 0.0f);  // not prepared (prepare builds one per emissive material)
      return;
    }
    surfaceEmitters[mi].eval(uv, out);
  }
  bool bsdf(int mi, const Material& m, const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* bs,
            const Path& p, fourier::Coeffs& out) const {
    if (p.collapsed) {
      float v = 0;
      m.eval(sc, wo, wi, bs, SpectralQuery{SpectralQuery::Wavelengths, &p.lambda, 1}, &v);
      out = fourier::Coeffs::constant(n, v);
      return v > 0;
    }
    return materials[mi]->evalCoefficients(sc, wo, wi, bs, out);
  }
  void mulScale(fourier::Coeffs& a, const fourier::Coeffs& b, float s, Path& p) const {
    if (p.collapsed) {
      a.c[0] *= b.c[0] * s;
      return;
    }
    fourier::Coeffs r;
    fourier::productInto(a, b, r);
    for (int k = 0; k < fourier::paddedSize(n); ++k) a.c[k] = r.c[k] * s;
  }
  void scale(fourier::Coeffs& a, float s, Path&) const {
    for (int k = 0; k < fourier::paddedSize(n); ++k) a.c[k] *= s;
  }
  void addProduct(fourier::Coeffs& acc, const fourier::Coeffs& a, const fourier::Coeffs& b, float s, Path& p) const {
    if (p.collapsed) {
      p.Lhero += a.c[0] * b.c[0] * s;
      return;
    }
    fourier::Coeffs r;
    fourier::productInto(a, b, r);
    fourier::addScaled(acc, r, s);
  }
  void addProduct3(fourier::Coeffs& acc, const fourier::Coeffs& a, const fourier::Coeffs& b, const fourier::Coeffs& c, float s, Path& p) const {
    if (p.collapsed) {
      p.Lhero += a.c[0] * b.c[0] * c.c[0] * s;
      return;
    }
    fourier::Coeffs r, q;
    fourier::productInto(a, b, r);
    fourier::productInto(r, c, q);
    fourier::addScaled(acc, q, s);
  }
  // Russian roulette (docs/math.md (12.5)) is driven by the MAXIMUM of the throughput spectrum (over the 32 stratum
  // centres of SeriesMaxProbe), as spec32/spectral (max over their wavelengths), pbrt-v4 and
  // Mitsuba do. Driving it by the mean c₀ terminated coloured paths too often: unbiased, but
  // +11% mean ΔE on ColorChecker scenes (docs/integrators.md, "Russian roulette").
  fourier::SeriesMaxProbe rrProbe;  // built for n in prepareScene
  float rrValue(const Spec& beta, const Path& p) const {
    if (p.collapsed || rrProbe.size() != beta.c.n) return std::max(0.0f, beta.c.c[0]);
    return std::max(0.0f, rrProbe.max(beta.c));
  }
  float heroLambda(const Path& p) const { return p.lambda; }
  void terminateSecondary(Path& p, Spec& beta) const {
    if (p.collapsed) return;
    float v = std::max(0.0f, float(fourier::evalSeries(beta.c, p.lambda)));
    beta.c = fourier::Coeffs::constant(n, v);
    beta.constant = true;
    beta.stamp = 0;
    p.collapsed = true;
  }
  void splat(size_t pixel, const Spec& Lin, const Path& p, RenderCounters& ctr) const {
    const fourier::Coeffs* L = &Lin.c;
    fourier::Coeffs withLine;
    if (p.Lhero != 0) {
      withLine = Lin.c;
      const double a = double(p.Lhero) * p.invPdf / kLambdaRange, phi = fourier::phaseOf(p.lambda);
      for (int k = 0; k < n; ++k) withLine.c[k] += float(a * std::cos(k * phi));
      L = &withLine;
    }
    if (!coeffFilm && color.isLinear() && !emitterColor.empty()) {
      // Colour folded with the deferred emitters' products: XYZ = A·L + Σ (A·P(E_i))·T_i (docs/math.md (3.6)).
      fourier::XYZf xyz = color.linear.apply(*L);
      for (int i = 0; i < p.fold.used; ++i) {
        const fourier::XYZf e = emitterColor[size_t(p.fold.emitter[i])].apply(p.fold.weight[i]);
        xyz.x += e.x, xyz.y += e.y, xyz.z += e.z;
      }
      splatXYZ(pixel, xyz, ctr);
      return;
    }
    fourier::Coeffs total;
    if (p.fold.used > 0) {
      // L untouched (zero: every contribution went to the deferred emitters, as with one untextured
      // light): the first product is the total (0 + x, the same bits up to the sign of a zero).
      const bool zero = L == &Lin.c && Lin.constant && Lin.c.c[0] == 0.0f;
      int i = 0;
      if (zero) emitterProduct(p.fold.emitter[i++], p.fold.weight[0], total);
      else total.assignPadded(*L);
      fourier::Coeffs prod;
      for (; i < p.fold.used; ++i) {
        emitterProduct(p.fold.emitter[i], p.fold.weight[i], prod);
        fourier::addScaled(total, prod, 1.0f);
      }
      L = &total;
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
    splatXYZ(pixel, color.toXYZ(*L), ctr);
  }

 private:
  // The coefficients a Spec stands for (its prepared operand's when it has one: then c is not filled).
  static const fourier::Coeffs& valueOf(const Spec& b) { return b.op ? b.op->operand() : b.c; }
  // out = t·E_e (e an untextured emitter), through its prepared operand when it has one.
  void emitterProduct(int e, const fourier::Coeffs& t, fourier::Coeffs& out) const {
    if (size_t(e) < emitterOperands.size() && !emitterOperands[size_t(e)].empty())
      emitterOperands[size_t(e)].multiply(t, out);
    else
      fourier::productInto(t, emitters[size_t(e)].base(), out);
  }
  static void kernelsScale(fourier::Coeffs& out, const fourier::Coeffs& a, float s) {
    fourier::scaledPadded(out.c, a.c, s, fourier::paddedSize(a.n));
    for (int k = fourier::paddedSize(a.n); k < fourier::paddedSize(a.n) + 4; ++k) out.c[k] = 0.0f;
  }
  void splatXYZ(size_t pixel, const fourier::XYZf& xyz, RenderCounters& ctr) const {
    Vec3 rgb = xyzToLinearSRGB(Vec3(xyz.x, xyz.y, xyz.z));
    if (!std::isfinite(rgb.x) || !std::isfinite(rgb.y) || !std::isfinite(rgb.z)) {
      ++ctr.rejected;
      rgbFilm->addRejected(pixel);
      return;
    }
    rgbFilm->add(pixel, rgb.x, rgb.y, rgb.z);
  }
  // acc += t·e·w with e an emission Spec: deferred (Σ w·t per emitter) when e is an untextured
  // emitter, a product otherwise. tConstant: t is a multiple of (1, 0, ...).
  void addTimesEmission(Spec& acc, const fourier::Coeffs& t, bool tConstant, const Spec& e, float w, Path& p) const {
    if (e.emitter < 0) {
      acc.constant = false;
      if (tConstant) {
        fourier::addScaled(acc.c, e.c, t.c[0] * w);
      } else {
        fourier::Coeffs prod;
        fourier::productInto(t, e.c, prod);
        fourier::addScaled(acc.c, prod, w);
      }
      return;
    }
    ProductFolding& f = p.fold;
    int i = f.find(e.emitter);
    if (i >= 0) {
      if (tConstant) f.weight[i].c[0] += t.c[0] * w;
      else fourier::addScaled(f.weight[i], t, w);
      return;
    }
    if (f.used == ProductFolding::kSlots) {  // all slots busy: multiply out the last one
      i = ProductFolding::kSlots - 1;
      fourier::Coeffs prod;
      emitterProduct(f.emitter[i], f.weight[i], prod);
      fourier::addScaled(acc.c, prod, 1.0f);
      acc.constant = false;
    } else {
      i = f.used++;
    }
    f.emitter[i] = e.emitter;
    f.weight[i].n = n;
    kernelsScale(f.weight[i], t, w);
  }
};

}  // namespace hf
