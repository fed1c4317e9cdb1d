#include "hydra_core/geometry/accel.h"

#include <algorithm>
#include <cstring>

#include "hydra_core/geometry/ray_offset.h"
#include "hydra_core/shading/opacity.h"

namespace hf {

namespace {

// An intersection context that carries what the context filter (below) needs. The Embree
// context must be the first member: the filter gets a pointer to it.
struct FilterContext {
  RTCIntersectContext ctx;
  unsigned ignoreGeom = RTC_INVALID_GEOMETRY_ID, ignorePrim = RTC_INVALID_GEOMETRY_ID;
  const char* invisible = nullptr;  // per geometry, for camera-visibility rays
};

void filterHits(const RTCFilterFunctionNArguments* args) {
  const FilterContext* fc = reinterpret_cast<const FilterContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    unsigned g = RTCHitN_geomID(args->hit, args->N, i);
    if ((g == fc->ignoreGeom && RTCHitN_primID(args->hit, args->N, i) == fc->ignorePrim) ||
        (fc->invisible && fc->invisible[g]))
      args->valid[i] = 0;
  }
}

}  // namespace

static void embreeError(void*, RTCError code, const char* str) {
  fail(std::string("Embree error ") + std::to_string(int(code)) + ": " + (str ? str : ""));
}

Accel::Accel(const Scene& scene) {
  device_ = rtcNewDevice("threads=0");
  if (!device_) fail("could not create the Embree device");
  rtcSetDeviceErrorFunction(device_, embreeError, nullptr);
  scene_ = rtcNewScene(device_);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);

  Vec3 lo(1e30f), hi(-1e30f);
  auto grow = [&](const Vec3& p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  };

  std::vector<bool> lightHasMesh(scene.lights.size(), false);
  for (const Instance& inst : scene.instances) {
    if (inst.mesh < 0 || inst.mesh >= int(scene.meshes.size())) continue;
    const Mesh& m = scene.meshes[inst.mesh];
    if (m.indices.empty()) continue;
    Geom g;
    g.P.reserve(m.positions.size());
    for (const Vec3& p : m.positions) {
      g.P.push_back(inst.matrix.point(p));
      grow(g.P.back());
    }
    if (!m.normals.empty())
      for (const Vec3& n : m.normals) g.N.push_back(inst.matrix.normal(n));
    if (!m.tangents.empty())
      for (const Vec3& t : m.tangents) g.T.push_back(normalize(inst.matrix.vector(t)));
    g.UV = m.texcoords;
    g.idx = m.indices;
    g.material.resize(m.triangleCount());
    for (size_t t = 0; t < m.triangleCount(); ++t)
      g.material[t] = scene.resolveMaterial(inst, t < m.materialIds.size() ? m.materialIds[t] : 0u);
    for (size_t t = 0; t < m.triangleCount(); ++t) {
      const int mi = g.material[t];
      if (mi < 0 || mi >= int(scene.materials.size()) || !scene.materials[mi]) continue;
      const Material& mat = *scene.materials[mi];
      const OpacityMask* om = mat.opacity();
      if (om && !om->alwaysOpaque()) {
        if (g.opacity.empty()) g.opacity.assign(m.triangleCount(), nullptr);
        g.opacity[t] = om;
      }
      if (mat.normalPerturbation()) {
        if (g.derivatives.empty()) g.derivatives.assign(m.triangleCount(), false);
        g.derivatives[t] = true;
      }
    }
    g.light = inst.light;
    g.lightTriangleOffset = inst.lightTriangleOffset;
    if (inst.light >= 0) lightHasMesh[inst.light] = true;
    geoms_.push_back(std::move(g));
  }
  // Area lights without a visible mesh instance: their own triangles become geometry.
  for (size_t li = 0; li < scene.lights.size(); ++li) {
    const auto* tris = scene.lights[li]->triangles();
    if (!tris || tris->empty() || lightHasMesh[li]) continue;
    Geom g;
    for (const Triangle& t : *tris) {
      uint32_t b = uint32_t(g.P.size());
      g.P.insert(g.P.end(), {t.p0, t.p1, t.p2});
      g.N.insert(g.N.end(), {t.n0, t.n1, t.n2});
      g.UV.insert(g.UV.end(), {t.uv0, t.uv1, t.uv2});
      g.idx.insert(g.idx.end(), {b, b + 1, b + 2});
      g.material.push_back(-1);
      grow(t.p0), grow(t.p1), grow(t.p2);
    }
    g.light = int(li);
    geoms_.push_back(std::move(g));
  }

  lightGeoms_.assign(scene.lights.size(), {});
  geomInvisible_.assign(geoms_.size(), 0);
  for (size_t gi = 0; gi < geoms_.size(); ++gi) {
    const Geom& g = geoms_[gi];
    if (g.light < 0) continue;
    lightGeoms_[g.light].emplace_back(g.lightTriangleOffset, unsigned(gi));
    if (!scene.lights[g.light]->visible()) geomInvisible_[gi] = 1, anyInvisible_ = true;
  }
  for (auto& v : lightGeoms_) std::sort(v.begin(), v.end());
  // Shadow rays and camera-visibility rays pass a per-ray filter in their context.
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);

  for (size_t gi = 0; gi < geoms_.size(); ++gi) {
    Geom& g = geoms_[gi];
    RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    float* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                            3 * sizeof(float), g.P.size()));
    for (size_t i = 0; i < g.P.size(); ++i) {
      vb[3 * i] = g.P[i].x;
      vb[3 * i + 1] = g.P[i].y;
      vb[3 * i + 2] = g.P[i].z;
    }
    size_t nt = g.idx.size() / 3;
    uint32_t* ib = static_cast<uint32_t*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), nt));
    for (size_t i = 0; i < g.idx.size(); ++i) {
      if (g.idx[i] >= g.P.size()) fail("mesh index out of range while building geometry");
      ib[i] = g.idx[i];
    }
    if (!g.opacity.empty()) {
      rtcSetGeometryUserData(geom, &g);  // geoms_ is not resized after this loop
      rtcSetGeometryIntersectFilterFunction(geom, &Accel::intersectFilter);
      rtcSetGeometryOccludedFilterFunction(geom, &Accel::occludedFilter);
    }
    rtcCommitGeometry(geom);
    unsigned id = rtcAttachGeometry(scene_, geom);
    rtcReleaseGeometry(geom);
    if (id != gi) fail("unexpected Embree geometry id");
    triangles_ += nt;
  }
  rtcCommitScene(scene_);
  if (triangles_ == 0) {
    center_ = Vec3(0);
    radius_ = 1;
  } else {
    center_ = (lo + hi) * 0.5f;
    radius_ = std::max(1e-3f, length(hi - lo) * 0.5f);
  }
}

Accel::~Accel() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
}

bool Accel::intersect(const Ray& ray, SurfaceHit& hit, bool cameraVisibility) const {
  FilterContext fc;
  rtcInitIntersectContext(&fc.ctx);
  if (cameraVisibility && anyInvisible_) {
    fc.invisible = geomInvisible_.data();
    fc.ctx.filter = filterHits;
  }
  RTCRayHit rh;
  rh.ray.org_x = ray.o.x;
  rh.ray.org_y = ray.o.y;
  rh.ray.org_z = ray.o.z;
  rh.ray.dir_x = ray.d.x;
  rh.ray.dir_y = ray.d.y;
  rh.ray.dir_z = ray.d.z;
  rh.ray.tnear = ray.tmin;
  rh.ray.tfar = ray.tmax;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.flags = 0;
  rh.ray.time = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &fc.ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;

  const Geom& g = geoms_[rh.hit.geomID];
  unsigned prim = rh.hit.primID;
  uint32_t i0 = g.idx[3 * prim], i1 = g.idx[3 * prim + 1], i2 = g.idx[3 * prim + 2];
  float u = rh.hit.u, v = rh.hit.v, w = 1 - u - v;
  hit.t = rh.ray.tfar;
  hit.p = g.P[i0] * w + g.P[i1] * u + g.P[i2] * v;
  hit.pError = barycentricError(g.P[i0], g.P[i1], g.P[i2], w, u, v);
  Vec3 ng = cross(g.P[i1] - g.P[i0], g.P[i2] - g.P[i0]);
  float ngl = length(ng);
  ng = ngl > 0 ? ng / ngl : Vec3(0, 0, 1);
  if (!g.N.empty()) {
    Vec3 ns = g.N[i0] * w + g.N[i1] * u + g.N[i2] * v;
    float l = length(ns);
    ns = (l > 1e-12f && std::isfinite(l)) ? ns / l : ng;
    if (dot(ng, ns) < 0) ng = -ng;  // file normals define the outside
    hit.ns = ns;
  } else {
    hit.ns = ng;
  }
  hit.ng = ng;
  hit.uv = g.uvAt(prim, u, v);
  hit.dpdu = hit.dpdv = Vec3(0);
  if (!g.derivatives.empty() && g.derivatives[prim] && !g.UV.empty()) {
    const Vec3 e1 = g.P[i1] - g.P[i0], e2 = g.P[i2] - g.P[i0];
    const Vec2 d1 = g.UV[i1] - g.UV[i0], d2 = g.UV[i2] - g.UV[i0];
    const float det = d1.x * d2.y - d1.y * d2.x;
    if (std::abs(det) > 1e-20f && std::isfinite(det)) {
      const float r = 1.0f / det;
      hit.dpdu = (e1 * d2.y - e2 * d1.y) * r;
      hit.dpdv = (e2 * d1.x - e1 * d2.x) * r;
    }
  }
  if (!g.T.empty())
    hit.tangent = g.T[i0] * w + g.T[i1] * u + g.T[i2] * v;
  else
    hit.tangent = Vec3(0);
  hit.material = g.material[prim];
  hit.light = g.light;
  hit.lightTriangle = g.light >= 0 ? g.lightTriangleOffset + int(prim) : -1;
  hit.geometry = int(rh.hit.geomID);
  hit.primitive = int(prim);
  return true;
}

Vec2 Accel::Geom::uvAt(unsigned prim, float u, float v) const {
  if (UV.empty()) return {u, v};
  const uint32_t i0 = idx[3 * prim], i1 = idx[3 * prim + 1], i2 = idx[3 * prim + 2];
  return UV[i0] * (1 - u - v) + UV[i1] * u + UV[i2] * v;
}

// Opacity filters: a candidate hit that the triangle's mask does not block is rejected (valid = 0)
// and Embree continues to the next candidate. The uniform number of stochastic masks is a hash of
// the ray and the candidate (opacity.h).
namespace {
template <class GeomT>
void opacityFilter(const RTCFilterFunctionNArguments* args, bool shadow) {
  const GeomT* g = static_cast<const GeomT*>(args->geometryUserPtr);
  const unsigned N = args->N;
  for (unsigned i = 0; i < N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned prim = RTCHitN_primID(args->hit, N, i);
    const OpacityMask* m = prim < g->opacity.size() ? g->opacity[prim] : nullptr;
    if (!m) continue;
    if (shadow && !m->shadows) {
      args->valid[i] = 0;
      continue;
    }
    const Vec2 uv = g->uvAt(prim, RTCHitN_u(args->hit, N, i), RTCHitN_v(args->hit, N, i));
    float r = 0;
    if (m->mode == OpacityMask::Mode::Stochastic) {
      const Vec3 o(RTCRayN_org_x(args->ray, N, i), RTCRayN_org_y(args->ray, N, i), RTCRayN_org_z(args->ray, N, i));
      const Vec3 d(RTCRayN_dir_x(args->ray, N, i), RTCRayN_dir_y(args->ray, N, i), RTCRayN_dir_z(args->ray, N, i));
      r = opacityHash(o, d, RTCHitN_geomID(args->hit, N, i), prim);
    }
    if (!m->blocks(uv, r)) args->valid[i] = 0;
  }
}
}  // namespace

void Accel::intersectFilter(const RTCFilterFunctionNArguments* args) { opacityFilter<Geom>(args, false); }
void Accel::occludedFilter(const RTCFilterFunctionNArguments* args) { opacityFilter<Geom>(args, true); }

bool Accel::occluded(const Ray& ray, int light, int lightTriangle) const {
  FilterContext fc;
  rtcInitIntersectContext(&fc.ctx);
  if (light >= 0 && light < int(lightGeoms_.size()) && lightTriangle >= 0 && !lightGeoms_[light].empty()) {
    const auto& v = lightGeoms_[light];
    auto it = std::upper_bound(v.begin(), v.end(), std::make_pair(lightTriangle, ~0u));
    if (it != v.begin()) {
      --it;
      fc.ignoreGeom = it->second;
      fc.ignorePrim = unsigned(lightTriangle - it->first);
      fc.ctx.filter = filterHits;
    }
  }
  RTCRay r;
  r.org_x = ray.o.x;
  r.org_y = ray.o.y;
  r.org_z = ray.o.z;
  r.dir_x = ray.d.x;
  r.dir_y = ray.d.y;
  r.dir_z = ray.d.z;
  r.tnear = ray.tmin;
  r.tfar = ray.tmax;
  r.mask = 0xFFFFFFFFu;
  r.flags = 0;
  r.time = 0;
  rtcOccluded1(scene_, &fc.ctx, &r);
  return r.tfar < 0;  // Embree sets tfar = -inf on a hit
}

bool Accel::occludedBy(const Vec3& o, const Vec3& d, float tmax, int onlyGeometry) const {
  Ray r;
  r.o = o;
  r.d = d;
  r.tmin = 0;
  r.tmax = tmax;
  if (onlyGeometry < 0) return occluded(r);
  // Only hits on one geometry count: step through the others (bounded).
  for (int i = 0; i < 64; ++i) {
    SurfaceHit h;
    if (!intersect(r, h)) return false;
    if (h.geometry == onlyGeometry) return true;
    r.tmin = h.t * (1.0f + 1e-5f) + 1e-7f;
    if (!(r.tmin < r.tmax)) return false;
  }
  return false;
}

}  // namespace hf
