#include "hydra_core/geometry/scene_bounds.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hydra_core/base/number_format.h"
#include "hydra_core/shading/light.h"

namespace hf {

void preprocessLightsWithBounds(Scene& scene, const SourceLoc& where, const std::vector<SourceLoc>& lightLocs) {
  Vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  auto grow = [&](const Vec3& p) {
    for (int k = 0; k < 3; ++k) {
      // NaN fails the comparison too (the mesh readers reject it; a matrix could still make it).
      if (!(std::fabs(p[k]) <= kMaxSceneCoordinate))
        fail(where, "a world-space position reaches (" + formatFloat(p.x) + ", " + formatFloat(p.y) + ", " + formatFloat(p.z) + ")" +
                        ": the renderer supports coordinates up to 1e18 in magnitude (scale the scene or its matrices)");
      lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    }
  };
  for (const Instance& inst : scene.instances)
    for (const Vec3& p : scene.meshes[size_t(inst.mesh)].positions) grow(inst.matrix.point(p));
  for (const auto& l : scene.lights)
    if (const auto* t = l->triangles())
      for (const Triangle& tr : *t) grow(tr.p0), grow(tr.p1), grow(tr.p2);
  Vec3 center(0.0f);
  float radius = 1;
  if (lo.x <= hi.x) {
    center = lo * 0.5f + hi * 0.5f;
    radius = std::max(1e-3f, length(hi * 0.5f - lo * 0.5f));
  }
  for (size_t i = 0; i < scene.lights.size(); ++i) {
    Light& l = *scene.lights[i];
    l.preprocess(center, radius);
    const float p = l.power();
    if (!(p >= 0) || !std::isfinite(p))
      fail(i < lightLocs.size() ? lightLocs[i] : where,
           "light " + std::to_string(i) + " (" + l.typeName() + "): its emitted power " +
               (std::isnan(p) ? std::string("is not a number") : "overflows single precision") + " (scene radius " +
               formatFloat(radius) + "): its intensity, or the scene's size, is out of range");
  }
}

}  // namespace hf
