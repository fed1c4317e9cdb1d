// Small helpers shared by the material plugins: the two-sided local shading frame, cosine-weighted
// hemisphere sampling, per-channel scratch buffers and output sanitising.
#pragma once
#include <cmath>
#include <limits>
#include <vector>

#include "hydra_core/shading/material.h"
#include "hydra_core/base/math.h"
#include "hydra_core/sampling/sampler.h"

namespace hf {

// Number of channels a SpectralQuery asks for (RGB: always 3).
inline int channelCount(const SpectralQuery& q) { return q.domain == SpectralQuery::RGB ? 3 : q.n; }

// Scratch storage for n channels: on the stack up to kStack channels, on the heap beyond.
class ChannelBuffer {
 public:
  static constexpr int kStack = 32;
  explicit ChannelBuffer(int n) {
    if (n > kStack) {
      heap_.resize(size_t(n));
      p_ = heap_.data();
    } else {
      p_ = stack_;
    }
  }
  ChannelBuffer(const ChannelBuffer&) = delete;
  ChannelBuffer& operator=(const ChannelBuffer&) = delete;
  float* data() { return p_; }
  float& operator[](int i) { return p_[i]; }

 private:
  float stack_[kStack];
  std::vector<float> heap_;
  float* p_;
};

// SpectralParam::eval with the query normalised: an RGB query always asks for 3 channels (some
// callers leave q.n at 0 in the RGB domain).
// tp is the hit (a ShadingContext; procedural textures read all of it).
inline void evalParam(const SpectralParam& p, const TexturePoint& tp, const SpectralQuery& q, float* out) {
  if (q.domain == SpectralQuery::RGB && q.n != 3) {
    SpectralQuery q3{SpectralQuery::RGB, nullptr, 3};
    p.eval(tp, q3, out);
  } else {
    p.eval(tp, q, out);
  }
}

inline void fillChannels(float* out, int n, float v) {
  for (int i = 0; i < n; ++i) out[i] = v;
}
// BSDF values are finite and non-negative: anything else (NaN, Inf, negative) becomes 0.
inline void sanitizeChannels(float* out, int n) {
  for (int i = 0; i < n; ++i)
    if (!(out[i] >= 0.0f && out[i] < std::numeric_limits<float>::infinity())) out[i] = 0.0f;
}

inline bool isUnitish(const Vec3& v) {
  float l2 = dot(v, v);
  return std::isfinite(l2) && std::abs(l2 - 1.0f) < 1e-2f;
}

// The shading frame of sc, flipped to the side of wo (two-sided shading as in HydraCore3: the normal
// faces the viewer). Flipping n and t together keeps the frame right-handed and the tangent s (the
// alpha_u direction) unchanged. A degenerate shading normal falls back to the geometric normal, a
// degenerate tangent frame is rebuilt from the normal. Returns false if no usable normal exists or
// wo lies in the tangent plane (or is not finite).
// The shading frame, not flipped (transmissive materials need to know the side); a broken frame
// is rebuilt from the shading or geometric normal.
inline bool orientedFrame(const ShadingContext& sc, Frame& f) {
  f = sc.frame;
  if (isUnitish(f.n) && isUnitish(f.s) && isUnitish(f.t) && std::abs(dot(f.s, f.n)) < 1e-2f) return true;
  Vec3 n = isUnitish(sc.frame.n) ? sc.frame.n : (isUnitish(sc.ns) ? sc.ns : sc.ng);
  if (!isUnitish(n)) return false;
  f = Frame::fromNormal(normalize(n));
  return true;
}

inline bool twoSidedFrame(const ShadingContext& sc, const Vec3& wo, Frame& f) {
  f = sc.frame;
  if (!isUnitish(f.n)) {
    Vec3 n = isUnitish(sc.ns) ? sc.ns : sc.ng;
    if (!isUnitish(n)) return false;
    f = Frame::fromNormal(normalize(n));
  } else if (!isUnitish(f.s) || !isUnitish(f.t) || std::abs(dot(f.s, f.n)) > 1e-2f) {
    f = Frame::fromNormalTangent(normalize(f.n), f.s);
  }
  float c = dot(wo, f.n);
  if (!std::isfinite(c) || c == 0.0f) return false;
  if (c < 0) {
    f.n = -f.n;
    f.t = -f.t;
  }
  return true;
}

// twoSidedFrame, and wo in it (lo): false also where wo is not above the surface in that frame.
inline bool twoSidedLocal(const ShadingContext& sc, const Vec3& wo, Frame& f, Vec3& lo) {
  if (!twoSidedFrame(sc, wo, f)) return false;
  lo = f.toLocal(wo);
  return lo.z > 0;
}

// Cosine-weighted hemisphere sampling: hf::sampleCosineHemisphere (hydra_core/sampling/sampler.h).
inline float cosineHemispherePdf(float cosTheta) { return cosTheta > 0 ? cosTheta * kInvPi : 0.0f; }

// Mirror reflection of w about the unit normal n (both pointing away from the surface).
inline Vec3 reflectAbout(const Vec3& w, const Vec3& n) { return n * (2.0f * dot(w, n)) - w; }

}  // namespace hf
