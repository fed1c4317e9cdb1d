// Hydra area light (type="area"): a one-sided Lambertian emitter of radiance
//   L = emission() · multiplier      (HydraCore3's convention: the colour is radiance; docs/math.md (13.1))
// Shapes, in the light's local frame (instance_light matrix), all emitting towards local −Y like
// HydraCore3's area_light.vsgf:
//   rect:   <size half_length half_width/>, the XZ rectangle |x| <= half_length, |z| <= half_width;
//   disk:   <size radius/>, the XZ disk (64-gon);
//   sphere: <size radius/>, emitting outwards (32 × 16 UV sphere);
//   mesh:   <mesh id/> (HydraAPI mesh lights): the triangles of that geometry_lib mesh under the
//           instance_light matrix, or of the visible mesh instance tied to the light.
// The 3ds Max exporter writes radius, half_length and half_width for every shape: the shape's own
// are used, the others are read and ignored.
// If a visible mesh instance is tied to the light (instance light_id/linst_id), its triangles are
// the emitter instead (one-sided along their vertex normals). Sampling: uniform in area, converted
// to a solid-angle pdf (docs/math.md (12.4)). A textured colour (<color><texture/></color>) is evaluated at the emitting
// triangles' texture coordinates (mesh lights; a rect's uv spans its corners 0..1).
#include <cmath>

#include "light_common.h"

namespace hf {
namespace {

class AreaLight : public Light {
 public:
  explicit AreaLight(LightInput& in) {
    shape_ = in.getAttr("", "shape", "rect");
    in.getAttr("", "distribution", "diffuse");  // only Lambertian area emitters are supported
    lights::Emission e = lights::readEmission(in);
    setEmission(e.color);
    mult_ = e.multiplier;
    std::vector<Triangle> mesh = in.meshTriangles();
    // The shape's size is read even when a mesh replaces it (so that it is never "unknown").
    std::vector<Triangle> local;
    const Mat4& M = in.matrix();
    auto add = [&](Vec3 a, Vec3 b, Vec3 c, Vec3 na, Vec3 nb, Vec3 nc, Vec2 ua, Vec2 ub, Vec2 uc) {
      Triangle t;
      t.p0 = M.point(a), t.p1 = M.point(b), t.p2 = M.point(c);
      t.n0 = M.normal(na), t.n1 = M.normal(nb), t.n2 = M.normal(nc);
      t.uv0 = ua, t.uv1 = ub, t.uv2 = uc;
      local.push_back(t);
    };
    const Vec3 down(0, -1, 0);
    // Size attributes that do not belong to the shape (the exporter writes all of them).
    auto ignoreSize = [&](std::initializer_list<const char*> attrs) {
      if (in.has("size"))
        for (const char* a : attrs) lights::attrFloat(in, "size", a, 0.0f);
    };
    if (shape_ == "rect") {
      ignoreSize({"radius"});
      float hl = lights::attrFloat(in, "size", "half_length", 0.5f);
      float hw = lights::attrFloat(in, "size", "half_width", 0.5f);
      check(in, hl > 0 && hw > 0, "rect area light needs positive size half_length and half_width");
      Vec3 p00(-hl, 0, -hw), p10(hl, 0, -hw), p11(hl, 0, hw), p01(-hl, 0, hw);
      add(p00, p10, p11, down, down, down, {0, 0}, {1, 0}, {1, 1});
      add(p00, p11, p01, down, down, down, {0, 0}, {1, 1}, {0, 1});
    } else if (shape_ == "disk") {
      ignoreSize({"half_length", "half_width"});
      float r = lights::attrFloat(in, "size", "radius", 0.5f);
      check(in, r > 0, "disk area light needs a positive size radius");
      const int N = 64;
      for (int i = 0; i < N; ++i) {
        float a0 = 2 * kPi * i / N, a1 = 2 * kPi * (i + 1) / N;
        Vec3 q0(r * std::cos(a0), 0, r * std::sin(a0)), q1(r * std::cos(a1), 0, r * std::sin(a1));
        add(Vec3(0.0f), q0, q1, down, down, down, {0.5f, 0.5f},
            {0.5f + 0.5f * std::cos(a0), 0.5f + 0.5f * std::sin(a0)},
            {0.5f + 0.5f * std::cos(a1), 0.5f + 0.5f * std::sin(a1)});
      }
    } else if (shape_ == "sphere") {
      ignoreSize({"half_length", "half_width"});
      float r = lights::attrFloat(in, "size", "radius", 0.5f);
      check(in, r > 0, "sphere area light needs a positive size radius");
      const int NU = 32, NV = 16;
      auto P = [&](int i, int j) {
        float th = kPi * j / NV, ph = 2 * kPi * i / NU;
        return Vec3(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
      };
      for (int j = 0; j < NV; ++j)
        for (int i = 0; i < NU; ++i) {
          Vec3 a = P(i, j), b = P(i + 1, j), c = P(i + 1, j + 1), d = P(i, j + 1);
          Vec2 ua{float(i) / NU, float(j) / NV}, ub{float(i + 1) / NU, float(j) / NV},
              uc{float(i + 1) / NU, float(j + 1) / NV}, ud{float(i) / NU, float(j + 1) / NV};
          if (j > 0) add(a * r, c * r, b * r, a, c, b, ua, uc, ub);
          if (j < NV - 1) add(a * r, d * r, c * r, a, d, c, ua, ud, uc);
        }
    } else if (shape_ == "mesh") {
      // The loader provides the triangles (tied visible instance, else <mesh id> under the matrix).
      in.getAttr("mesh", "id", "");
      ignoreSize({"radius", "half_length", "half_width"});
      if (mesh.empty())
        fail(in.loc(), "mesh area light '" + in.name() + "' needs <mesh id=\"...\"/> (a geometry_lib mesh) or a mesh instance tied to it");
    } else {
      fail(in.loc(), "area light shape must be rect, disk, sphere or mesh, got '" + shape_ + "'");
    }
    set_.build(mesh.empty() ? std::move(local) : std::move(mesh));
    if (!(set_.area() > 0)) fail(in.loc(), "area light '" + in.name() + "' has zero area");
  }

  std::string typeName() const override { return "area"; }
  const std::vector<Triangle>* triangles() const override { return &set_.triangles(); }

  bool sample(const Vec3& p, Vec2 u, LightSample& s) const override {
    Vec3 q, qErr;
    Vec2 uv;
    int i = set_.sample(u, q, uv, &qErr);
    if (i < 0) return false;
    Vec3 d = q - p;
    float d2 = dot(d, d);
    if (!(d2 > 0)) return false;
    float dist = std::sqrt(d2);
    Vec3 wi = d / dist;
    float cosL = -dot(wi, set_.normal(i));
    if (!(cosL > 1e-7f)) return false;  // back side: one-sided emitter
    s.wi = wi;
    s.dist = dist;
    s.pdf = d2 / (cosL * set_.area());
    s.weight = mult_;
    s.uv = uv;
    s.delta = false;
    s.p = q;
    s.n = set_.normal(i);
    s.pError = qErr;
    s.triangle = i;
    return std::isfinite(s.pdf);
  }

  float evalHit(const Vec3& p, const Vec3& wi, const Vec3& q, const Vec3& nq, int tri, Vec2* uv,
                float* pdf) const override {
    *pdf = 0;
    if (tri < 0 || size_t(tri) >= set_.triangles().size()) return 0;
    float cosL = -dot(wi, set_.normal(tri));
    if (!(cosL > 1e-7f)) return 0;
    Vec3 d = q - p;
    *pdf = dot(d, d) / (cosL * set_.area());
    if (uv) *uv = set_.uvAt(tri, q);
    return mult_;
  }

  float power() const override { return mult_ * emission().average() * set_.area() * kPi; }

 private:
  static void check(LightInput& in, bool ok, const std::string& msg) {
    if (!ok) fail(in.loc("size"), msg);
  }
  std::string shape_;
  float mult_ = 1;
  lights::TriangleSet set_;
};

}  // namespace

HF_REGISTER_LIGHT(AreaLight, "area", "one-sided Lambertian area emitter: rect, disk, sphere, mesh or its visible mesh");

}  // namespace hf
