// Stochastic opacity's per-candidate uniform number: see opacity.h.
#include "hydra_core/shading/opacity.h"

#include <cstring>

#include "hydra_core/sampling/sampler.h"

namespace hf {

float opacityHash(const Vec3& org, const Vec3& dir, uint32_t geometry, uint32_t primitive) {
  uint32_t b[6];
  std::memcpy(b, &org, sizeof(float) * 3);
  std::memcpy(b + 3, &dir, sizeof(float) * 3);
  uint64_t h = mix64((uint64_t(geometry) << 32) ^ primitive ^ 0x5851F42D4C957F2Dull);
  for (uint32_t v : b) h = mix64(h ^ v);
  return float(h >> 40) * 0x1.0p-24f;
}

}  // namespace hf
