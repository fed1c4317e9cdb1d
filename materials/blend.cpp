// `blend` material (HydraCore3): <weight val/> (value or texture), <bsdf_1 id/>, <bsdf_2 id/>:
//   result = w · mat2 + (1 − w) · mat1,
// where w is a scalar per surface point: the weight parameter evaluated in RGB at uv (value ×
// texel), averaged over the three channels and clamped to [0, 1]. Blends nest (a child may be a
// blend). The ids are resolved by the loader (MaterialInput::getMaterial): forward references are
// built on demand; a missing id, a missing <bsdf_k> and a cycle are "file:line" errors there.
//
// Sampling picks mat2 with probability w (else mat1) and samples it. For a non-delta sample the
// pdf is the mixture w·pdf2 + (1−w)·pdf1 and eval the mixture of both children's values; for a
// delta lobe the pdf is the chosen child's lobe probability times its selection probability and
// eval the chosen child's delta value times its weight (so value/pdf is the child's). The child
// that produced a sample is remembered in BSDFSample::lobe (child lobe · 2 + child index).
// Coefficient form: the same weighted sums of the children's coefficient forms.
#include <algorithm>
#include <cmath>

#include "hydra_core/base/error.h"
#include "hydra_core/shading/material.h"
#include "materials/coefficient_material.h"
#include "materials/sampling_util.h"

namespace hf {

namespace {

class Blend final : public Material, public CoefficientMaterial {
 public:
  explicit Blend(MaterialInput& in) {
    const std::string who = "blend '" + in.name() + "'";
    weight_ = in.getSpectral("weight", SpectralParam::constant(0.5f), RGBUsage::Albedo);
    if (!weight_.hasTexture()) {
      Vec3 w = weight_.baseRGB();
      float v = weight_.kind() == SpectralParam::Kind::Constant ? weight_.constantValue() : (w.x + w.y + w.z) / 3;
      if (!(v >= 0.0f && v <= 1.0f))
        fail(in.loc("weight"), who + ": weight " + std::to_string(v) + " is outside [0, 1]");
    }
    for (int k = 0; k < 2; ++k) {
      std::string path = k == 0 ? "bsdf_1" : "bsdf_2";
      if (!in.has(path)) fail(in.loc(), who + " needs <" + path + " id=\"...\"/>");
      child_[k] = in.getMaterial(path);
      if (!child_[k]) fail(in.loc(path), who + ": <" + path + "> does not name a material");
      if (child_[k] == this) fail(in.loc(path), who + ": <" + path + "> refers to the blend itself (cycle)");
    }
    flags_ = child_[0]->flags() | child_[1]->flags();
    loc_ = in.loc();
    name_ = in.name();
  }
  std::string typeName() const override { return "blend"; }
  uint32_t flags() const override { return flags_; }
  const Material* child(int k) const { return child_[k]; }

  float weightAt(const ShadingContext& sc) const {
    if (weight_.kind() == SpectralParam::Kind::Constant && !weight_.hasTexture())
      return std::clamp(weight_.constantValue(), 0.0f, 1.0f);
    float rgb[3];
    weight_.eval(sc, SpectralQuery{SpectralQuery::RGB, nullptr, 3}, rgb);
    float w = (rgb[0] + rgb[1] + rgb[2]) / 3.0f;
    return std::isfinite(w) ? std::clamp(w, 0.0f, 1.0f) : 0.0f;
  }

  bool sample(const ShadingContext& sc, const Vec3& wo, float uc, Vec2 u, float heroLambda,
              BSDFSample& s) const override {
    const float w = weightAt(sc);
    int k;
    float pk;
    if (uc < w) {
      k = 1;
      pk = w;
      uc = w > 0 ? uc / w : 0.0f;
    } else {
      k = 0;
      pk = 1.0f - w;
      uc = pk > 0 ? (uc - w) / pk : 0.0f;
    }
    if (!(pk > 0)) return false;
    uc = std::clamp(uc, 0.0f, 0.99999994f);
    if (!child_[k]->sample(sc, wo, uc, u, heroLambda, s)) return false;
    s.lobe = s.lobe * 2 + k;
    if (s.flags & kSpecular) {
      s.pdf *= pk;
    } else {
      s.pdf = mixturePdf(sc, wo, s.wi, w);
    }
    return s.pdf > 0 && std::isfinite(s.pdf);
  }

  float pdf(const ShadingContext& sc, const Vec3& wo, const Vec3& wi) const override {
    return mixturePdf(sc, wo, wi, weightAt(sc));
  }

  void eval(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s,
            const SpectralQuery& q, float* out) const override {
    const int n = channelCount(q);
    const float w = weightAt(sc);
    if (s && (s->flags & kSpecular)) {
      const int k = s->lobe & 1;
      BSDFSample cs = *s;
      cs.lobe = s->lobe >> 1;
      child_[k]->eval(sc, wo, wi, &cs, q, out);
      const float wk = k ? w : 1.0f - w;
      for (int i = 0; i < n; ++i) out[i] *= wk;
      sanitizeChannels(out, n);
      return;
    }
    ChannelBuffer b(n);
    fillChannels(out, n, 0.0f);
    if (w < 1.0f) child_[0]->eval(sc, wo, wi, nullptr, q, out);
    for (int i = 0; i < n; ++i) out[i] *= 1.0f - w;
    if (w > 0.0f) {
      child_[1]->eval(sc, wo, wi, nullptr, q, b.data());
      for (int i = 0; i < n; ++i) out[i] += w * b[i];
    }
    sanitizeChannels(out, n);
  }

  // ---- coefficient form
  void prepareCoefficients(int n) override {
    n_ = n;
    for (int k = 0; k < 2; ++k) {
      // The children are scene materials of their own (the integrator prepares them too);
      // preparing them here as well makes the blend usable on its own. prepare is idempotent.
      auto* c = dynamic_cast<CoefficientMaterial*>(const_cast<Material*>(child_[k]));
      if (!c)
        fail(loc_, "blend '" + name_ + "': child material of type '" + child_[k]->typeName() +
                       "' has no coefficient (Fourier) form");
      c->prepareCoefficients(n);
      cchild_[k] = c;
    }
  }
  bool evalCoefficients(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s,
                        fourier::Coeffs& out) const override {
    const float w = weightAt(sc);
    if (s && (s->flags & kSpecular)) {
      const int k = s->lobe & 1;
      BSDFSample cs = *s;
      cs.lobe = s->lobe >> 1;
      if (!cchild_[k]->evalCoefficients(sc, wo, wi, &cs, out)) return false;
      out = out * (k ? w : 1.0f - w);
      return true;
    }
    out.resize(n_);
    bool any = false;
    fourier::Coeffs c;
    if (w < 1.0f && cchild_[0]->evalCoefficients(sc, wo, wi, nullptr, c)) {
      fourier::addScaled(out, c, 1.0f - w);
      any = true;
    }
    if (w > 0.0f && cchild_[1]->evalCoefficients(sc, wo, wi, nullptr, c)) {
      fourier::addScaled(out, c, w);
      any = true;
    }
    return any && out.allFinite();
  }
  size_t coefficientMemoryBytes() const override { return 0; }  // the children report their own
  std::string coefficientDescription() const override { return "weighted sum of the children's coefficient forms"; }
  std::vector<SpectralParam> spectralParams() const override {
    std::vector<SpectralParam> r;
    for (int k = 0; k < 2; ++k)
      if (auto* c = dynamic_cast<const CoefficientMaterial*>(child_[k]))
        for (auto& p : c->spectralParams()) r.push_back(p);
    return r;
  }

 private:
  float mixturePdf(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, float w) const {
    float p = 0;
    if (w < 1.0f) p += (1.0f - w) * child_[0]->pdf(sc, wo, wi);
    if (w > 0.0f) p += w * child_[1]->pdf(sc, wo, wi);
    return p;
  }

  SpectralParam weight_;
  const Material* child_[2] = {nullptr, nullptr};
  const CoefficientMaterial* cchild_[2] = {nullptr, nullptr};
  uint32_t flags_ = 0;
  int n_ = 0;
  SourceLoc loc_;
  std::string name_;
};

}  // namespace

HF_REGISTER_MATERIAL(Blend, "blend", "w * bsdf_2 + (1 - w) * bsdf_1 (weight value or texture; blends nest)");

}  // namespace hf
