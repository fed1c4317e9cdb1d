// The shading-normal perturbation hook (hydra_core/shading/shading_normal.h): height bumps by finite
// differences tilt the normal analytically for a linear height field; normal maps decode tangent
// space; the frame follows dp/du, dp/dv.
#include <gtest/gtest.h>

#include <memory>

#include "hydra_core/shading/shading_normal.h"

namespace hf {
namespace {

// w x h texture whose value at texture coordinate t is  a + bu * t.x + bv * t.y  (exact at texel
// centres, so bilinear interpolation reproduces it between them).
TextureRef linearHeight(int w, int h, float a, float bu, float bv) {
  std::vector<Vec4> tex(size_t(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float v = a + bu * (x + 0.5f) / w + bv * (y + 0.5f) / h;
      tex[size_t(y) * w + x] = {v, v, v, 1};
    }
  TextureRef r;
  r.texture = std::make_shared<Texture>(w, h, tex, "ramp");
  r.modeU = r.modeV = AddressMode::Clamp;
  return r;
}

ShadingContext flatContext(Vec3 dpdu, Vec3 dpdv) {
  ShadingContext sc;
  sc.ng = sc.ns = Vec3(0, 0, 1);
  sc.frame = Frame::fromNormal(sc.ns);
  sc.dpdu = dpdu;
  sc.dpdv = dpdv;
  sc.uv = Vec2(0.4f, 0.6f);
  return sc;
}

void expectVec(const Vec3& a, const Vec3& b, float tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(ShadingNormal, LinearHeightFieldTiltsTheNormalAnalytically) {
  const float bu = 0.2f, bv = -0.1f, ku = 3.0f, kv = 2.0f;
  NormalPerturbation p = NormalPerturbation::height(linearHeight(16, 8, 0.3f, bu, bv), ku, kv);
  ShadingContext sc = flatContext(Vec3(2, 0, 0), Vec3(0, 5, 0));
  p.apply(sc);
  expectVec(sc.ns, normalize(Vec3(-ku * bu, -kv * bv, 1)), 1e-4f);
  expectVec(sc.frame.n, sc.ns, 1e-6f);
  EXPECT_NEAR(dot(sc.frame.s, sc.frame.n), 0.0f, 1e-5f);
  EXPECT_GT(sc.frame.s.x, 0.8f);  // the tangent still follows dp/du (projected onto the new plane)
}

TEST(ShadingNormal, FrameFollowsTheUvParametrisation) {
  const float bu = 0.25f, k = 2.0f;
  NormalPerturbation p = NormalPerturbation::height(linearHeight(8, 8, 0.0f, bu, 0.0f), k, k);
  // u runs along world -y, v along +x: the tilt is towards +y (against dp/du).
  ShadingContext sc = flatContext(Vec3(0, -1, 0), Vec3(1, 0, 0));
  p.apply(sc);
  expectVec(sc.ns, normalize(Vec3(0, k * bu, 1)), 1e-4f);
  // A mirrored mapping (dp/dv = -y, ramp in v) flips the bitangent.
  NormalPerturbation pv = NormalPerturbation::height(linearHeight(8, 8, 0.0f, 0.0f, bu), k, k);
  ShadingContext a = flatContext(Vec3(1, 0, 0), Vec3(0, 1, 0)), b = flatContext(Vec3(1, 0, 0), Vec3(0, -1, 0));
  pv.apply(a);
  pv.apply(b);
  EXPECT_NEAR(a.ns.y, -b.ns.y, 1e-5f);
  EXPECT_LT(a.ns.y, -0.1f);
}

TEST(ShadingNormal, ConstantHeightAndMinimumTangentZ) {
  NormalPerturbation flat = NormalPerturbation::height(linearHeight(8, 8, 0.7f, 0, 0), 10, 10);
  ShadingContext sc = flatContext(Vec3(1, 0, 0), Vec3(0, 1, 0));
  flat.apply(sc);
  expectVec(sc.ns, Vec3(0, 0, 1), 1e-6f);
  NormalPerturbation steep = NormalPerturbation::height(linearHeight(8, 8, 0.0f, 1.0f, 0), 100, 100);
  steep.minTangentZ = 0.65f;
  Vec3 n = steep.tangentSpaceNormal(Vec2(0.5f, 0.5f));
  EXPECT_NEAR(n.z, 0.65f, 1e-5f);
  EXPECT_NEAR(length(n), 1.0f, 1e-5f);
  EXPECT_LT(n.x, 0.0f);
}

TEST(ShadingNormal, NormalMapDecodesTangentSpace) {
  const Vec3 want = normalize(Vec3(0.3f, -0.2f, 0.9f));
  std::vector<Vec4> tex(4, Vec4{0.5f * want.x + 0.5f, 0.5f * want.y + 0.5f, 0.5f * want.z + 0.5f, 1});
  TextureRef r;
  r.texture = std::make_shared<Texture>(2, 2, tex, "nmap");
  NormalPerturbation p = NormalPerturbation::normalMap(r);
  expectVec(p.tangentSpaceNormal(Vec2(0.3f, 0.3f)), want, 1e-5f);
  // Tangent frame: T = +x, B = +y here; world = tangent space.
  ShadingContext sc = flatContext(Vec3(1, 0, 0), Vec3(0, 1, 0));
  p.apply(sc);
  expectVec(sc.ns, want, 1e-5f);
  p.invertX = true;
  expectVec(p.tangentSpaceNormal(Vec2(0.3f, 0.3f)), Vec3(-want.x, want.y, want.z), 1e-5f);
  p.invertX = false;
  p.invertY = true;
  expectVec(p.tangentSpaceNormal(Vec2(0.3f, 0.3f)), Vec3(want.x, -want.y, want.z), 1e-5f);
  p.invertY = false;
  p.swapXY = true;
  expectVec(p.tangentSpaceNormal(Vec2(0.3f, 0.3f)), Vec3(want.y, want.x, want.z), 1e-5f);
  p.swapXY = false;
  p.scale = 0.0f;  // glTF scale 0: flat
  expectVec(p.tangentSpaceNormal(Vec2(0.3f, 0.3f)), Vec3(0, 0, 1), 1e-6f);
  // HydraCore2 reads z as b itself.
  p.scale = 1.0f;
  p.unsignedZ = true;
  expectVec(p.tangentSpaceNormal(Vec2(0.3f, 0.3f)), normalize(Vec3(want.x, want.y, 0.5f * want.z + 0.5f)), 1e-5f);
}

TEST(ShadingNormal, DegenerateInputsLeaveTheContext) {
  NormalPerturbation p = NormalPerturbation::height(linearHeight(4, 4, 0, 1, 1), 1, 1);
  ShadingContext sc = flatContext(Vec3(0), Vec3(0));  // no uv parametrisation: frame.s is the tangent
  p.apply(sc);
  EXPECT_TRUE(std::isfinite(sc.ns.x) && std::isfinite(sc.ns.y) && std::isfinite(sc.ns.z));
  EXPECT_NEAR(length(sc.ns), 1.0f, 1e-5f);
  ShadingContext bad;
  bad.ns = bad.ng = Vec3(0);
  p.apply(bad);
  EXPECT_EQ(bad.ns.x, 0.0f);
}

}  // namespace
}  // namespace hf
