// How the legacy Hydra material (HydraAPI / HydraCore2) turns its artist parameters into lobe
// parameters. Facts of HydraCore2's model (its hydra_drv sources), written out here:
//
//   glossiness -> Phong / Blinn exponent: a piecewise cubic over the ten deciles of glossiness
//                 (exponent 1 at 0, 5 at 0.3, 32 at 0.6, 300 at 0.8, 2700 at 0.9, ...), and
//                 "infinite" (a mirror) from 0.99 on.
//   glossiness -> GGX alpha:  alpha = (1 - glossiness)^2.
//   glossiness -> Beckmann / TR-GGX ("trggx") alpha: roughness r = (1 - glossiness)/2 and
//                 alpha = pbrt-v3's RoughnessToAlpha(r^2) (a quartic in log(max(r^2, 1e-4))),
//                 anisotropy a in [0, 1] shrinks the second axis: alpha_y = RoughnessToAlpha(r^2 (1 - a)^2).
//   an untextured glossiness >= 0.995 is a perfect mirror whatever the brdf_type; a textured one is
//                 glossiness value × max(r, g, b) of the texel, clamped to [0, 0.99] (never a mirror).
//   roughness (Oren-Nayar) -> sigma = roughness · pi/2 (radians).
#pragma once
#include <algorithm>
#include <cmath>

namespace hf::legacy {

constexpr float kMirrorGlossiness = 0.995f;      // untextured glossiness at or above: a mirror
constexpr float kMaxTexturedGlossiness = 0.99f;  // textured glossiness is clamped to [0, 0.99]
constexpr float kMaxCosPower = 1e6f;             // HydraCore2's "mirror" exponent

// Phong / Blinn exponent of a glossiness in [0, 1].
inline float cosPowerFromGlossiness(float g) {
  // Per decile k: c3 x^3 + c2 x^2 + c1 x + c0 with x = g - k/10.
  static const float kCubic[10][4] = {
      {8.88178419700125e-14f, -1.77635683940025e-14f, 5.0f, 1.0f},
      {357.142857142857f, -35.7142857142857f, 5.0f, 1.5f},
      {-2142.85714285714f, 428.571428571429f, 8.57142857142857f, 2.0f},
      {428.571428571431f, -42.8571428571432f, 30.0f, 5.0f},
      {2095.23809523810f, -152.380952380952f, 34.2857142857143f, 8.0f},
      {-4761.90476190476f, 1809.52380952381f, 66.6666666666667f, 12.0f},
      {9914.71215351811f, 1151.38592750533f, 285.714285714286f, 32.0f},
      {45037.7068059246f, 9161.90096119855f, 813.432835820895f, 82.0f},
      {167903.678757035f, 183240.189801913f, 3996.94423223835f, 300.0f},
      {-20281790.7444668f, 6301358.14889336f, 45682.0925553320f, 2700.0f}};
  g = std::clamp(g, 0.0f, 1.0f);
  if (g >= 0.99f) return kMaxCosPower;
  const int k = std::min(9, int(g * 10.0f));
  const float x = g - float(k) * 0.1f;
  const float* c = kCubic[k];
  return ((c[0] * x + c[1]) * x + c[2]) * x + c[3];
}

// pbrt-v3's Beckmann / Trowbridge-Reitz RoughnessToAlpha.
inline float roughnessToAlpha(float roughness) {
  const float x = std::log(std::max(roughness, 1e-4f));
  return 1.62142f + x * (0.819955f + x * (0.1734f + x * (0.0171201f + x * 0.000640711f)));
}

// (alpha_x, alpha_y) of the Beckmann and "trggx" lobes.
inline void beckmannAlphas(float glossiness, float anisotropy, float& ax, float& ay) {
  const float r = 0.5f - 0.5f * std::clamp(glossiness, 0.0f, 1.0f);
  const float a = 1.0f - std::clamp(anisotropy, 0.0f, 1.0f);
  ax = roughnessToAlpha(r * r);
  ay = roughnessToAlpha(r * r * a * a);
}

// alpha of the "ggx" lobe (isotropic in HydraCore2).
inline float ggxAlpha(float glossiness) {
  const float r = 1.0f - std::clamp(glossiness, 0.0f, 1.0f);
  return r * r;
}

// Oren-Nayar A, B of a roughness in [0, 1].
inline void orenNayarAB(float roughness, float& A, float& B) {
  const float s = std::clamp(roughness, 0.0f, 1.0f) * 1.57079632679f;
  const float s2 = s * s;
  A = 1.0f - s2 / (2.0f * (s2 + 0.33f));
  B = 0.45f * s2 / (s2 + 0.09f);
}

}  // namespace hf::legacy
