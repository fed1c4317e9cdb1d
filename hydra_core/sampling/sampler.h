// Counter-based random numbers: every value is a pure function of (seed, pixel, sample index,
// dimension), so the image for a given seed does not depend on the thread count or tile order.
#pragma once
#include <cstdint>

#include "hydra_core/base/math.h"

namespace hf {

// SplitMix64 finaliser: a well-mixed 64-bit bijection.
inline uint64_t mix64(uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

class Sampler {
 public:
  Sampler(uint64_t seed, uint64_t pixel, uint64_t sampleIndex)
      : key_(mix64(mix64(seed ^ 0x243F6A8885A308D3ull) ^ pixel) ^ mix64(sampleIndex + 0x13198A2E03707344ull)) {}
  // Uniform in [0, 1).
  float next1D() {
    uint64_t v = mix64(key_ + 0xA4093822299F31D0ull * (++dim_));
    return float(v >> 40) * 0x1.0p-24f;
  }
  Vec2 next2D() {
    float a = next1D();
    return {a, next1D()};
  }
  uint32_t dimension() const { return dim_; }

 private:
  uint64_t key_;
  uint32_t dim_ = 0;
};

// Warps (docs/math.md (17.2)).
inline Vec3 sampleCosineHemisphere(Vec2 u) {
  // concentric disk mapping, then lift
  float a = 2 * u.x - 1, b = 2 * u.y - 1;
  float r, phi;
  if (a == 0 && b == 0) return {0, 0, 1};
  if (std::abs(a) > std::abs(b)) {
    r = a;
    phi = (kPi / 4) * (b / a);
  } else {
    r = b;
    phi = (kPi / 2) - (kPi / 4) * (a / b);
  }
  float x = r * std::cos(phi), y = r * std::sin(phi);
  return {x, y, safeSqrt(1 - x * x - y * y)};
}
inline Vec3 sampleUniformSphere(Vec2 u) {
  float z = 1 - 2 * u.x;
  float r = safeSqrt(1 - z * z);
  float phi = 2 * kPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi), z};
}
inline Vec2 sampleUniformDisk(Vec2 u) {
  float r = std::sqrt(u.x), phi = 2 * kPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi)};
}
// docs/math.md (12.2).
inline float powerHeuristic(float a, float b) {
  float a2 = a * a, b2 = b * b;
  if (!(a2 + b2 > 0)) return 0;
  if (std::isinf(a2)) return 1;
  return a2 / (a2 + b2);
}

}  // namespace hf
