// Wavelength-sampling representations for the path tracer (see path_tracer.h for the Rep policy).
//
// SampledRep<C>: C wavelengths per camera sample, all spaced by Δλ/C with a random offset
// (Wilkie et al. 2014 hero rotation for C = 4; the same construction is a stratified sampling of
// the visible range for C = 32), each marginally uniform over 360-830 nm (pdf 1/470), or with
// `wavelengths=visible` pbrt-v4's visible-importance distribution (docs/math.md (6.2)). Only the first
// (hero) wavelength drives dispersion; terminateSecondary() keeps it alone, weighted by C.
// (docs/math.md (6.1); terminateSecondary: (6.4).)
// Colour: XYZ = Σ_j L(λ_j) cmf(λ_j) / (C p(λ_j)) / ∫ȳ (docs/math.md (6.3)), converted to linear sRGB per sample.
//
// RGBRep: three linear-sRGB channels (what HydraCore3 renders without --spectral); spectra are
// turned into RGB once (SpectralParam::baseRGB).
#pragma once
#include <array>
#include <cmath>

#include "hydra_core/spectra/color.h"
#include "hydra_core/film/film.h"
#include "hydra_core/shading/light.h"
#include "hydra_core/shading/material.h"
#include "hydra_core/render/path_tracer.h"
#include "hydra_core/sampling/sampler.h"

namespace hf {

enum class WavelengthSampling { Uniform, Visible };

// pbrt-v4's visible-wavelength importance density (docs/math.md (6.2)), on [360, 830] nm.
inline float visibleWavelengthPdf(float l) {
  if (l < kLambdaMin || l > kLambdaMax) return 0;
  float c = std::cosh(0.0072f * (l - 538.0f));
  return 0.0039398042f / (c * c);
}
inline float sampleVisibleWavelength(float u) {
  return 538.0f - 138.888889f * std::atanh(0.85691062f - 1.82750197f * u);
}

template <int C>
struct SampledRep {
  struct alignas(32) Spec {
    float v[C];
  };
  struct Path {
    float lambda[C];
    float invPdf[C];  // 1 / p(λ_j), zero for terminated secondaries
    int cell[C];      // ⌊λ_j − 360⌋ (0..469) and remainder: 1 nm grid look-ups (SpectralQuery)
    float frac[C];
  };
  WavelengthSampling sampling = WavelengthSampling::Uniform;
  mutable RGBFilm* film = nullptr;

  void startPath(Sampler& s, Path& p) const {
    float u = s.next1D();
    for (int j = 0; j < C; ++j) {
      float uj = u + float(j) / float(C);
      if (uj >= 1) uj -= 1;
      if (sampling == WavelengthSampling::Uniform) {
        p.lambda[j] = kLambdaMin + uj * kLambdaRange;
        p.invPdf[j] = kLambdaRange;
      } else {
        float l = clampv(sampleVisibleWavelength(uj), kLambdaMin, kLambdaMax);
        p.lambda[j] = l;
        p.invPdf[j] = 1.0f / visibleWavelengthPdf(l);
      }
      float x = clampv(p.lambda[j] - kLambdaMin, 0.0f, float(kCieCount - 1));
      p.cell[j] = std::min(int(x), kCieCount - 2);
      p.frac[j] = x - float(p.cell[j]);
    }
  }
  void setOne(Spec& a, const Path&) const {
    for (int j = 0; j < C; ++j) a.v[j] = 1;
  }
  void setZero(Spec& a, const Path&) const {
    for (int j = 0; j < C; ++j) a.v[j] = 0;
  }
  SpectralQuery query(const Path& p) const {
    return SpectralQuery{SpectralQuery::Wavelengths, p.lambda, C, p.cell, p.frac};
  }
  void emission(int, const Light& light, Vec2 uv, float w, const Path& p, Spec& out) const {
    light.emission().eval(uv, query(p), out.v);
    for (int j = 0; j < C; ++j) out.v[j] *= w;
  }
  void surfaceEmission(int, const SpectralParam& e, Vec2 uv, const Path& p, Spec& out) const {
    e.eval(uv, query(p), out.v);
  }
  bool bsdf(int, const Material& m, const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* bs,
            const Path& p, Spec& out) const {
    m.eval(sc, wo, wi, bs, query(p), out.v);
    float sum = 0;  // values are >= 0 (materials guarantee it): any positive <=> sum > 0
    for (int j = 0; j < C; ++j) sum += out.v[j];
    return sum > 0;
  }
  void mulScale(Spec& a, const Spec& b, float s, Path&) const {
    for (int j = 0; j < C; ++j) a.v[j] *= b.v[j] * s;
  }
  void scale(Spec& a, float s, Path&) const {
    for (int j = 0; j < C; ++j) a.v[j] *= s;
  }
  void addProduct(Spec& acc, const Spec& a, const Spec& b, float s, Path&) const {
    for (int j = 0; j < C; ++j) acc.v[j] += a.v[j] * b.v[j] * s;
  }
  void addProduct3(Spec& acc, const Spec& a, const Spec& b, const Spec& c, float s, Path&) const {
    for (int j = 0; j < C; ++j) acc.v[j] += a.v[j] * b.v[j] * c.v[j] * s;
  }
  float rrValue(const Spec& beta, const Path&) const {
    // 4-lane max so that the compiler emits packed max instructions
    float m[4] = {0, 0, 0, 0};
    for (int j = 0; j < C; j += 4)
      for (int l = 0; l < 4 && j + l < C; ++l) m[l] = beta.v[j + l] > m[l] ? beta.v[j + l] : m[l];
    return std::max(std::max(m[0], m[1]), std::max(m[2], m[3]));
  }
  float heroLambda(const Path& p) const { return p.lambda[0]; }
  void terminateSecondary(Path& p, Spec& beta) const {
    bool already = true;
    for (int j = 1; j < C; ++j) already = already && p.invPdf[j] == 0;
    if (already) return;
    for (int j = 1; j < C; ++j) {
      beta.v[j] = 0;
      p.invPdf[j] = 0;
    }
    p.invPdf[0] *= float(C);
  }
  Vec3 toXYZ(const Spec& L, const Path& p) const {
    // Inline 1 nm lerp of the CMFs (the wavelengths are inside 360..830 by construction).
    const float* tx = cieX();
    const float* ty = cieY();
    const float* tz = cieZ();
    float X = 0, Y = 0, Z = 0;
    for (int j = 0; j < C; ++j) {
      const int i = p.cell[j];
      const float f = p.frac[j];
      float w = L.v[j] * p.invPdf[j];
      X += w * (tx[i] + f * (tx[i + 1] - tx[i]));
      Y += w * (ty[i] + f * (ty[i + 1] - ty[i]));
      Z += w * (tz[i] + f * (tz[i + 1] - tz[i]));
    }
    float k = 1.0f / (float(C) * kCieYIntegral);
    return {X * k, Y * k, Z * k};
  }
  void splat(size_t pixel, const Spec& L, const Path& p, RenderCounters& ctr) const {
    Vec3 rgb = xyzToLinearSRGB(toXYZ(L, p));
    if (!std::isfinite(rgb.x) || !std::isfinite(rgb.y) || !std::isfinite(rgb.z)) {
      ++ctr.rejected;
      film->addRejected(pixel);
      return;
    }
    film->add(pixel, rgb.x, rgb.y, rgb.z);
  }
};

struct RGBRep {
  struct Spec {
    float v[3];
  };
  struct Path {};
  mutable RGBFilm* film = nullptr;
  static constexpr SpectralQuery kQuery{SpectralQuery::RGB, nullptr, 3};

  void startPath(Sampler& s, Path&) const { s.next1D(); }  // same dimension layout as SampledRep
  void setOne(Spec& a, const Path&) const { a.v[0] = a.v[1] = a.v[2] = 1; }
  void setZero(Spec& a, const Path&) const { a.v[0] = a.v[1] = a.v[2] = 0; }
  void emission(int, const Light& light, Vec2 uv, float w, const Path&, Spec& out) const {
    light.emission().eval(uv, kQuery, out.v);
    for (float& x : out.v) x *= w;
  }
  void surfaceEmission(int, const SpectralParam& e, Vec2 uv, const Path&, Spec& out) const {
    e.eval(uv, kQuery, out.v);
  }
  bool bsdf(int, const Material& m, const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* bs,
            const Path&, Spec& out) const {
    m.eval(sc, wo, wi, bs, kQuery, out.v);
    return out.v[0] > 0 || out.v[1] > 0 || out.v[2] > 0;
  }
  void mulScale(Spec& a, const Spec& b, float s, Path&) const {
    for (int j = 0; j < 3; ++j) a.v[j] *= b.v[j] * s;
  }
  void scale(Spec& a, float s, Path&) const {
    for (float& x : a.v) x *= s;
  }
  void addProduct(Spec& acc, const Spec& a, const Spec& b, float s, Path&) const {
    for (int j = 0; j < 3; ++j) acc.v[j] += a.v[j] * b.v[j] * s;
  }
  void addProduct3(Spec& acc, const Spec& a, const Spec& b, const Spec& c, float s, Path&) const {
    for (int j = 0; j < 3; ++j) acc.v[j] += a.v[j] * b.v[j] * c.v[j] * s;
  }
  float rrValue(const Spec& b, const Path&) const { return std::max(b.v[0], std::max(b.v[1], b.v[2])); }
  float heroLambda(const Path&) const { return 0; }
  void terminateSecondary(Path&, Spec&) const {}
  void splat(size_t pixel, const Spec& L, const Path&, RenderCounters& ctr) const {
    if (!std::isfinite(L.v[0]) || !std::isfinite(L.v[1]) || !std::isfinite(L.v[2])) {
      ++ctr.rejected;
      film->addRejected(pixel);
      return;
    }
    film->add(pixel, L.v[0], L.v[1], L.v[2]);
  }
};

}  // namespace hf
