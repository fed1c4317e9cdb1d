// The Lambertian lobe shared by `diffuse` and `hydra_material`: value R cos(theta_i)/pi, two-sided,
// cosine-weighted sampling. R is clamped to [0, 1] per channel.
#pragma once
#include <algorithm>

#include "hydra_core/shading/material.h"
#include "materials/sampling_util.h"

namespace hf {

struct LambertLobe {
  SpectralParam reflectance = SpectralParam::constant(0.5f);

  bool sample(const ShadingContext& sc, const Vec3& wo, Vec2 u, BSDFSample& s) const {
    Frame f;
    if (!twoSidedFrame(sc, wo, f)) return false;
    Vec3 l = sampleCosineHemisphere(u);
    float p = cosineHemispherePdf(l.z);
    if (!(p > 0)) return false;
    s.wi = normalize(f.toWorld(l));
    s.pdf = p;
    s.flags = kReflection | kDiffuse;
    s.lobe = 0;
    s.eta = 1;
    s.wavelengthDependentDirection = false;
    return true;
  }
  // Local-frame pdf (both directions in the frame already flipped to wo's side).
  static float pdfLocal(const Vec3& wo, const Vec3& wi) {
    return (wo.z > 0 && wi.z > 0) ? wi.z * kInvPi : 0.0f;
  }
  float pdf(const ShadingContext& sc, const Vec3& wo, const Vec3& wi) const {
    Frame f;
    if (!twoSidedFrame(sc, wo, f)) return 0.0f;
    return pdfLocal(f.toLocal(wo), f.toLocal(wi));
  }
  // Writes R(uv) clamped to [0,1] into out (n channels).
  void albedo(const ShadingContext& sc, const SpectralQuery& q, float* out) const {
    int n = channelCount(q);
    evalParam(reflectance, sc, q, out);
    for (int i = 0; i < n; ++i) out[i] = std::clamp(out[i], 0.0f, 1.0f);
    sanitizeChannels(out, n);
  }
  void eval(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const SpectralQuery& q,
            float* out) const {
    int n = channelCount(q);
    Frame f;
    float c = 0;
    if (twoSidedFrame(sc, wo, f)) c = pdfLocal(f.toLocal(wo), f.toLocal(wi));  // = cos_i / pi
    if (!(c > 0)) {
      fillChannels(out, n, 0.0f);
      return;
    }
    albedo(sc, q, out);
    for (int i = 0; i < n; ++i) out[i] *= c;
  }
};

}  // namespace hf
