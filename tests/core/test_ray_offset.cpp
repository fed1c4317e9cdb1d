// Robust ray spawning (hydra_core/geometry/ray_offset.h), the identity-based shadow test of Accel, normal
// transformation (Mat4::normal) and camera visibility of lights.
#include <gtest/gtest.h>

#include <random>

#include "hydra_core/geometry/accel.h"
#include "hydra_core/render/path_tracer.h"
#include "hydra_core/geometry/ray_offset.h"
#include "test_loader_util.h"

namespace hf {
namespace {

// Normals transform with the inverse transpose: for a rotation + non-uniform scale the transformed
// normal stays orthogonal to the transformed tangent plane (a transposed cofactor product turned
// rotated normals the wrong way and made the emitters of rotated area lights face away).
TEST(MatrixNormal, StaysOrthogonalToTransformedTangents) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> U(-1, 1);
  for (int k = 0; k < 100; ++k) {
    Mat4 m;
    for (int i = 0; i < 12; ++i) m.m[i] = U(rng) + (i % 5 == 0 ? 1.5f : 0.0f);
    if (!(std::abs(m.det3()) > 0.1f)) continue;
    Vec3 n = normalize(Vec3(U(rng), U(rng), U(rng)));
    Frame f = Frame::fromNormal(n);
    Vec3 nt = m.normal(n);
    EXPECT_NEAR(length(nt), 1.0f, 1e-5f);
    EXPECT_NEAR(dot(nt, normalize(m.vector(f.s))), 0.0f, 1e-4f);
    EXPECT_NEAR(dot(nt, normalize(m.vector(f.t))), 0.0f, 1e-4f);
    EXPECT_GT(dot(nt, m.vector(n)), 0.0f);  // the same side as the transformed normal direction
  }
  // A rotation by 60° about Z: the normal rotates with the geometry.
  Mat4 r;
  const float c = 0.5f, s = std::sqrt(3.0f) / 2;
  r.m[0] = c, r.m[1] = -s, r.m[4] = s, r.m[5] = c;
  Vec3 n = r.normal({0, -1, 0});
  EXPECT_NEAR(n.x, s, 1e-6f);
  EXPECT_NEAR(n.y, -c, 1e-6f);
}

TEST(RayOffset, NextFloat) {
  EXPECT_GT(nextFloatUp(1.0f), 1.0f);
  EXPECT_LT(nextFloatDown(1.0f), 1.0f);
  EXPECT_GT(nextFloatUp(-1.0f), -1.0f);
  EXPECT_LT(nextFloatDown(-1.0f), -1.0f);
  EXPECT_GT(nextFloatUp(0.0f), 0.0f);
  EXPECT_LT(nextFloatDown(0.0f), 0.0f);
  EXPECT_GT(nextFloatUp(-0.0f), 0.0f);
  EXPECT_EQ(nextFloatUp(1000.0f) - 1000.0f, std::ldexp(1.0f, -14));  // one ulp in [512, 1024)
}

// The offset origin lies strictly on the requested side of the triangle's plane (evaluated in
// double), for triangles of every size and at every distance from the origin.
TEST(RayOffset, OriginIsOnTheRequestedSideOfThePlane) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> U(0, 1), S(-1, 1);
  for (float scale : {1e-3f, 1.0f, 10.0f, 1000.0f, 1e5f})
    for (float size : {1e-3f, 1.0f, 100.0f})
      for (int k = 0; k < 2000; ++k) {
        Vec3 c(S(rng) * scale, S(rng) * scale, S(rng) * scale);
        Vec3 p0 = c + Vec3(S(rng), S(rng), S(rng)) * size, p1 = c + Vec3(S(rng), S(rng), S(rng)) * size,
             p2 = c + Vec3(S(rng), S(rng), S(rng)) * size;
        Vec3 ng = cross(p1 - p0, p2 - p0);
        if (!(length(ng) > 1e-6f * size * size)) continue;
        ng = normalize(ng);
        float b1 = U(rng), b2 = U(rng);
        if (b1 + b2 > 1) b1 = 1 - b1, b2 = 1 - b2;
        float b0 = 1 - b1 - b2;
        Vec3 p = p0 * b0 + p1 * b1 + p2 * b2;
        Vec3 err = barycentricError(p0, p1, p2, b0, b1, b2);
        // signed distance of a point to the plane, in double
        auto side = [&](const Vec3& q) {
          double e1[3] = {double(p1.x) - p0.x, double(p1.y) - p0.y, double(p1.z) - p0.z};
          double e2[3] = {double(p2.x) - p0.x, double(p2.y) - p0.y, double(p2.z) - p0.z};
          double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
          double d[3] = {double(q.x) - p0.x, double(q.y) - p0.y, double(q.z) - p0.z};
          return n[0] * d[0] + n[1] * d[1] + n[2] * d[2];
        };
        for (float sgn : {1.0f, -1.0f}) {
          Vec3 o = offsetRayOrigin(p, err, ng, ng * sgn);
          ASSERT_GT(side(o) * sgn, 0.0) << "scale " << scale << " size " << size;
        }
      }
}

// A mesh scene through the loader (in memory).
struct OffsetScene : ::testing::Test {
  test::Vfs vfs;
  std::unique_ptr<Scene> load(const std::string& lights, const std::string& instances, const std::string& extraMeshes = "") {
    return vfs.load(R"(<materials_lib><material id="0" name="m" type="diffuse"><reflectance val="0.5"/></material></materials_lib>
<geometry_lib><mesh id="0" name="quad" type="vsgf" loc="quad.vsgf"/>)" + extraMeshes + R"(</geometry_lib>
<lights_lib>)" + lights + R"(</lights_lib>
<scenes><scene id="0">)" + instances + R"(</scene></scenes>)");
  }
};

// Rays spawned from hits on a plane far from the origin, in directions 0.01°..1° above or below
// it, never hit the plane again.
TEST_F(OffsetScene, SpawnedRaysNeverReHitTheirSurface) {
  Mesh quad = test::quadMesh();
  for (auto& p : quad.positions) p = p * 500.0f;  // 1000 x 1000 units
  vfs.files["vfs/quad.vsgf"] = writeVsgf(quad);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> U(0, 1);
  for (float t : {0.0f, 10.0f, 1000.0f, 30000.0f}) {
    char m[160];
    std::snprintf(m, sizeof m, "<instance id=\"0\" mesh_id=\"0\" matrix=\"1 0 0 %g 0 0.8 -0.6 %g 0 0.6 0.8 %g 0 0 0 1\"/>", t,
                  t, -t);
    auto s = load("", m);
    Accel accel(*s);
    int hits = 0, rehits = 0;
    for (int k = 0; k < 4000; ++k) {
      Ray r;
      Vec3 target = s->instances[0].matrix.point(Vec3((U(rng) - 0.5f) * 900, 0, (U(rng) - 0.5f) * 900));
      r.o = target + Vec3(U(rng) - 0.5f, 1.0f, U(rng) - 0.5f) * 50.0f;
      r.d = normalize(target - r.o);
      SurfaceHit h;
      if (!accel.intersect(r, h)) continue;
      ++hits;
      Frame f = Frame::fromNormal(h.ng);
      for (float sgn : {1.0f, -1.0f}) {
        float elev = 1.745e-4f * std::pow(100.0f, U(rng));  // 0.01°..1°, log-uniform
        float phi = 2 * kPi * U(rng);
        Vec3 w = f.toWorld(Vec3(std::cos(elev) * std::cos(phi), std::cos(elev) * std::sin(phi), sgn * std::sin(elev)));
        Ray sp;
        sp.o = offsetRayOrigin(h.p, h.pError, h.ng, w);
        sp.d = w;
        SurfaceHit h2;
        rehits += accel.intersect(sp, h2);
      }
    }
    EXPECT_GT(hits, 3000) << t;
    EXPECT_EQ(rehits, 0) << "translation " << t;
  }
}

// The sampled light triangle is ignored by identity; the light's other triangles still occlude:
// a light mesh of two triangles one above the other, both emitting down.
TEST_F(OffsetScene, ShadowRayIgnoresOnlyTheSampledTriangle) {
  vfs.files["vfs/quad.vsgf"] = writeVsgf(test::quadMesh());  // normals −Y: emits down when a light
  Mesh two;
  two.positions = {{-1, 2, -1}, {1, 2, -1}, {0, 2, 1}, {-0.2f, 1, -0.2f}, {0.2f, 1, -0.2f}, {0, 1, 0.2f}};
  two.normals.assign(6, Vec3(0, -1, 0));
  two.texcoords.assign(6, Vec2());
  two.indices = {0, 2, 1, 3, 5, 4};
  two.materialIds = {0, 0};
  vfs.files["vfs/two.vsgf"] = writeVsgf(two);
  auto s = load(R"(<light id="0" name="L" type="area" shape="rect"><size half_length="1" half_width="1"/>
    <intensity><color val="1"/><multiplier val="1"/></intensity></light>)",
                R"(<instance id="0" mesh_id="0" matrix="10 0 0 0 0 1 0 0 0 0 10 0 0 0 0 1"/>
                   <instance id="1" mesh_id="1" light_id="0" linst_id="0" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/>
                   <instance_light id="0" light_id="0" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/>)",
                R"(<mesh id="1" name="two" type="vsgf" loc="two.vsgf"/>)");
  Accel accel(*s);
  const Light& L = *s->lights[0];
  ASSERT_EQ(L.triangles()->size(), 2u);
  // The floor point below both triangles.
  Ray down;
  down.o = {0.01f, 0.5f, 0.02f};
  down.d = {0, -1, 0};
  SurfaceHit h;
  ASSERT_TRUE(accel.intersect(down, h));
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> U(0, 1);
  int upperSeen = 0, upperBlocked = 0, lower = 0, lowerBlocked = 0;
  for (int k = 0; k < 2000; ++k) {
    LightSample ls;
    if (!L.sample(h.p, {U(rng), U(rng)}, ls)) continue;
    ASSERT_GE(ls.triangle, 0);
    bool occ = accel.occluded(shadowRay(h, ls), 0, ls.triangle);
    if (ls.triangle == 1) {
      ++lower, lowerBlocked += occ;
    } else {
      // the upper triangle is hidden behind the lower one where the ray crosses it
      Vec3 x = h.p + ls.wi * ((1 - h.p.y) / ls.wi.y);  // where the ray crosses y = 1
      bool behind = false;
      {
        const Vec3 a = two.positions[3], b = two.positions[4], c = two.positions[5];
        auto edge = [](Vec3 p, Vec3 q, Vec3 r) { return (q.x - p.x) * (r.z - p.z) - (q.z - p.z) * (r.x - p.x); };
        float e0 = edge(a, b, x), e1 = edge(b, c, x), e2 = edge(c, a, x);
        behind = (e0 > 0 && e1 > 0 && e2 > 0) || (e0 < 0 && e1 < 0 && e2 < 0);
      }
      if (behind) {
        upperBlocked += occ;
        EXPECT_TRUE(occ);
      } else {
        upperSeen += !occ;
        EXPECT_FALSE(occ);
      }
    }
  }
  EXPECT_GT(lower, 50);
  EXPECT_EQ(lowerBlocked, 0);
  EXPECT_GT(upperBlocked, 50);
  EXPECT_GT(upperSeen, 500);
}

}  // namespace
}  // namespace hf
