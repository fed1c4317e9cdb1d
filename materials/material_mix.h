// A mixture of two materials with a per-point weight w(sc, wo) in [0, 1]:
//   value = w · second + (1 − w) · first
// in both the wavelength and the coefficient domain. Sampling picks the second with probability w
// (else the first) and samples it; a non-delta sample gets the mixture pdf, a delta sample the
// chosen child's lobe probability times its selection probability (value/pdf is the child's).
// BSDFSample::lobe remembers the child (child lobe · 2 + child index). With
// ChildNormals::Perturbed a child's own normal perturbation (bump / normal map) is applied to its
// copy of the shading context, as HydraCore2 pushes normal maps down to the leaves of its blends
// (hydra_blend, hydra_blend.cpp); with ChildNormals::Shared every child sees the mixture's shading
// context as it is (blend, blend.cpp, as HydraCore3).
#pragma once
#include <algorithm>
#include <cmath>

#include "hydra_core/base/error.h"
#include "hydra_core/shading/material.h"
#include "hydra_core/shading/shading_normal.h"
#include "materials/coefficient_material.h"
#include "materials/sampling_util.h"

namespace hf {

class MaterialMix : public Material, public CoefficientMaterial {
 public:
  enum class ChildNormals { Perturbed, Shared };
  MaterialMix(const Material* first, const Material* second, SourceLoc loc, std::string who,
              ChildNormals normals = ChildNormals::Perturbed)
      : perturbChildren_(normals == ChildNormals::Perturbed), loc_(std::move(loc)), who_(std::move(who)) {
    child_[0] = first;
    child_[1] = second;
    flags_ = first->flags() | second->flags();
  }
  // Weight of the second material at a point, from wo (not wi).
  virtual float weightAt(const ShadingContext& sc, const Vec3& wo) const = 0;

  uint32_t flags() const override { return flags_; }

  bool sample(const ShadingContext& sc, const Vec3& wo, float uc, Vec2 u, float heroLambda,
              BSDFSample& s) const override {
    const float w = weight(sc, wo);
    int k;
    float pk;
    if (uc < w) {
      k = 1, pk = w, uc = w > 0 ? uc / w : 0.0f;
    } else {
      k = 0, pk = 1.0f - w, uc = pk > 0 ? (uc - w) / pk : 0.0f;
    }
    if (!(pk > 0)) return false;
    uc = std::clamp(uc, 0.0f, 0.99999994f);
    ShadingContext c = childContext(sc, k);
    if (!child_[k]->sample(c, wo, uc, u, heroLambda, s)) return false;
    s.lobe = s.lobe * 2 + k;
    if (s.flags & kSpecular)
      s.pdf *= pk;
    else
      s.pdf = mixturePdf(sc, wo, s.wi, w);
    return s.pdf > 0 && std::isfinite(s.pdf);
  }
  float pdf(const ShadingContext& sc, const Vec3& wo, const Vec3& wi) const override {
    return mixturePdf(sc, wo, wi, weight(sc, wo));
  }
  void eval(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s, const SpectralQuery& q,
            float* out) const override {
    const int n = channelCount(q);
    const float w = weight(sc, wo);
    if (s && (s->flags & kSpecular)) {
      const int k = s->lobe & 1;
      BSDFSample cs = *s;
      cs.lobe = s->lobe >> 1;
      child_[k]->eval(childContext(sc, k), wo, wi, &cs, q, out);
      for (int i = 0; i < n; ++i) out[i] *= k ? w : 1.0f - w;
      sanitizeChannels(out, n);
      return;
    }
    fillChannels(out, n, 0.0f);
    ChannelBuffer b(n);
    for (int k = 0; k < 2; ++k) {
      const float wk = k ? w : 1.0f - w;
      if (!(wk > 0)) continue;
      child_[k]->eval(childContext(sc, k), wo, wi, nullptr, q, b.data());
      for (int i = 0; i < n; ++i) out[i] += wk * b[i];
    }
    sanitizeChannels(out, n);
  }

  void prepareCoefficients(int n) override {
    n_ = n;
    for (int k = 0; k < 2; ++k) {
      auto* c = dynamic_cast<CoefficientMaterial*>(const_cast<Material*>(child_[k]));
      if (!c)
        fail(loc_, who_ + ": child material of type '" + child_[k]->typeName() + "' has no coefficient (Fourier) form");
      c->prepareCoefficients(n);  // idempotent; the integrator prepares scene materials too
      cchild_[k] = c;
    }
  }
  bool evalCoefficients(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s,
                        fourier::Coeffs& out) const override {
    const float w = weight(sc, wo);
    if (s && (s->flags & kSpecular)) {
      const int k = s->lobe & 1;
      BSDFSample cs = *s;
      cs.lobe = s->lobe >> 1;
      if (!cchild_[k]->evalCoefficients(childContext(sc, k), wo, wi, &cs, out)) return false;
      out = out * (k ? w : 1.0f - w);
      return true;
    }
    out.resize(n_);
    bool any = false;
    fourier::Coeffs c;
    for (int k = 0; k < 2; ++k) {
      const float wk = k ? w : 1.0f - w;
      if (wk > 0 && cchild_[k]->evalCoefficients(childContext(sc, k), wo, wi, nullptr, c)) {
        fourier::addScaled(out, c, wk);
        any = true;
      }
    }
    return any && out.allFinite();
  }
  std::vector<SpectralParam> spectralParams() const override {
    std::vector<SpectralParam> r;
    for (const Material* m : child_)
      if (auto* c = dynamic_cast<const CoefficientMaterial*>(m))
        for (auto& p : c->spectralParams()) r.push_back(p);
    return r;
  }
  std::string coefficientDescription() const override { return "weighted sum of the children's coefficient forms"; }

 protected:
  const Material* child(int k) const { return child_[k]; }

 private:
  float weight(const ShadingContext& sc, const Vec3& wo) const {
    const float w = weightAt(sc, wo);
    return std::isfinite(w) ? std::clamp(w, 0.0f, 1.0f) : 0.0f;
  }
  ShadingContext childContext(const ShadingContext& sc, int k) const {
    ShadingContext c = sc;
    if (perturbChildren_) applyNormalPerturbation(*child_[k], c);
    return c;
  }
  float mixturePdf(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, float w) const {
    float p = 0;
    if (w < 1.0f) p += (1.0f - w) * child_[0]->pdf(childContext(sc, 0), wo, wi);
    if (w > 0.0f) p += w * child_[1]->pdf(childContext(sc, 1), wo, wi);
    return p;
  }

  const Material* child_[2] = {nullptr, nullptr};
  const CoefficientMaterial* cchild_[2] = {nullptr, nullptr};
  uint32_t flags_ = 0;
  int n_ = 0;
  bool perturbChildren_ = true;
  SourceLoc loc_;
  std::string who_;
};

}  // namespace hf
