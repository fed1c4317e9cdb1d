// GGX directional albedo table: see ggx_albedo.h.
#include "materials/ggx_albedo.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "materials/microfacet.h"

namespace hf {

namespace {

constexpr int kN = 32;   // nodes per axis
constexpr int kS = 64;   // strata per dimension

struct AlbedoTable {
  std::array<float, kN * kN> e{};
  AlbedoTable() {
    for (int j = 0; j < kN; ++j) {
      const float r = float(j) / (kN - 1);
      const float a = std::max(r * r, kMinAlpha);
      const GGX g(a, a);
      for (int i = 0; i < kN; ++i) {
        const float mu = std::max(1e-3f, float(i) / (kN - 1));
        const Vec3 wo(std::sqrt(1 - mu * mu), 0.0f, mu);
        double sum = 0;
        for (int y = 0; y < kS; ++y)
          for (int x = 0; x < kS; ++x) {
            const Vec2 u((x + 0.5f) / kS, (y + 0.5f) / kS);
            const Vec3 m = g.sampleVisibleNormal(wo, u);
            const float om = dot(wo, m);
            if (!(om > 0)) continue;
            const Vec3 wi = m * (2 * om) - wo;
            if (!(wi.z > 0)) continue;
            sum += g.G2(wo, wi) / g.G1(wo);
          }
        e[size_t(j) * kN + i] = float(sum / (kS * kS));
      }
    }
  }
};

const AlbedoTable& table() {
  static const AlbedoTable t;  // thread-safe one-time initialisation
  return t;
}

}  // namespace

float ggxAlbedo(float cosTheta, float roughness) {
  const AlbedoTable& t = table();
  const float x = std::clamp(cosTheta, 0.0f, 1.0f) * (kN - 1), y = std::clamp(roughness, 0.0f, 1.0f) * (kN - 1);
  const int i0 = std::min(int(x), kN - 2), j0 = std::min(int(y), kN - 2);
  const float fx = x - i0, fy = y - j0;
  auto at = [&](int i, int j) { return t.e[size_t(j) * kN + i]; };
  const float a = at(i0, j0) + fx * (at(i0 + 1, j0) - at(i0, j0));
  const float b = at(i0, j0 + 1) + fx * (at(i0 + 1, j0 + 1) - at(i0, j0 + 1));
  return a + fy * (b - a);
}

}  // namespace hf
