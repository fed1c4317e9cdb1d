// World geometry for rendering: every instance flattened into world space (one Embree triangle
// geometry per instance; flattening measured faster than two-level instancing for our scene sizes
// and keeps shading data in world space), plus the emitting triangles of area lights that have no
// visible mesh instance. Shading data (normals, uvs, material and light index) lives beside it.
#pragma once
#include <embree3/rtcore.h>

#include <atomic>
#include <vector>

#include "hydra_core/geometry/camera.h"
#include "hydra_core/shading/material.h"
#include "hydra_core/render/scene.h"

namespace hf {

struct SurfaceHit {
  float t = 0;
  Vec3 p, ng, ns;
  Vec3 pError;  // absolute floating-point error bound of p (per component; hydra_core/geometry/ray_offset.h)
  Vec2 uv;
  Vec3 tangent;
  Vec3 dpdu, dpdv;    // world dp/du, dp/dv; only for materials with a normal perturbation, else 0
  int material = -1;  // index into Scene::materials (-1: none = black)
  int light = -1;     // index into Scene::lights if this surface emits
  int lightTriangle = -1;  // triangle index within that light's triangle list
  int geometry = -1, primitive = -1;
};

class Accel : public RayQuery {
 public:
  explicit Accel(const Scene& scene);
  ~Accel();
  Accel(const Accel&) = delete;
  Accel& operator=(const Accel&) = delete;

  // Closest hit. cameraVisibility: the ray is a camera ray or continues a purely specular chain
  // from the camera, so surfaces of lights with visible="0" are passed through.
  bool intersect(const Ray& ray, SurfaceHit& hit, bool cameraVisibility = false) const;
  // Whether anything blocks the ray in (tmin, tmax). A shadow ray towards a sample on an area
  // light passes (light, lightTriangle): hits on that very triangle are ignored (by identity, not
  // by distance), so the emitter never occludes its own sample.
  bool occluded(const Ray& ray, int light = -1, int lightTriangle = -1) const;
  // RayQuery (texture.h), for textures that trace rays at the hit (AmbOcc).
  bool occludedBy(const Vec3& o, const Vec3& d, float tmax, int onlyGeometry) const override;
  Vec3 boundsCenter() const { return center_; }
  float boundsRadius() const { return radius_; }
  size_t triangleCount() const { return triangles_; }
  RTCScene embreeScene() const { return scene_; }

 private:
  struct Geom {
    std::vector<Vec3> P, N, T;
    std::vector<Vec2> UV;
    std::vector<uint32_t> idx;
    std::vector<int> material;  // per triangle
    int light = -1;
    int lightTriangleOffset = 0;  // first triangle of this instance in the light's triangle list
    std::vector<const OpacityMask*> opacity;  // per triangle (nullptr: opaque); empty if none has one
    std::vector<bool> derivatives;            // per triangle: compute dpdu/dpdv; empty if none needs them
    Vec2 uvAt(unsigned prim, float u, float v) const;
  };
  static void intersectFilter(const RTCFilterFunctionNArguments* args);
  static void occludedFilter(const RTCFilterFunctionNArguments* args);
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  std::vector<Geom> geoms_;
  // Per light: (first light triangle, Embree geometry id) of each geometry holding its triangles,
  // sorted by the first triangle.
  std::vector<std::vector<std::pair<int, unsigned>>> lightGeoms_;
  std::vector<char> geomInvisible_;  // per geometry: belongs to a light with visible="0"
  bool anyInvisible_ = false;
  Vec3 center_;
  float radius_ = 1;
  size_t triangles_ = 0;
};

}  // namespace hf
