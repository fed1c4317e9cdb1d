// The cut-out opacity hook (hydra_core/shading/opacity.h): Embree filters reject the candidate hits that a
// material's OpacityMask does not block, for intersect() and occluded(); surfaces without a mask are
// untouched.
#include <gtest/gtest.h>

#include <memory>

#include "hydra_core/geometry/accel.h"
#include "hydra_core/shading/opacity.h"
#include "hydra_core/render/scene.h"

namespace hf {
namespace {

class MaskedMaterial final : public Material {
 public:
  explicit MaskedMaterial(const OpacityMask* m) : mask_(m) {}
  std::string typeName() const override { return "masked"; }
  uint32_t flags() const override { return kReflection | kDiffuse; }
  bool sample(const ShadingContext&, const Vec3&, float, Vec2, float, BSDFSample&) const override { return false; }
  float pdf(const ShadingContext&, const Vec3&, const Vec3&) const override { return 0; }
  void eval(const ShadingContext&, const Vec3&, const Vec3&, const BSDFSample*, const SpectralQuery& q,
            float* out) const override {
    for (int i = 0; i < (q.domain == SpectralQuery::RGB ? 3 : q.n); ++i) out[i] = 0;
  }
  const OpacityMask* opacity() const override { return mask_; }

 private:
  const OpacityMask* mask_;
};

// A unit quad [0,1]^2 in the plane z = zPlane, uv = (x, y), material index mat.
Mesh quad(float zPlane, uint32_t matId) {
  Mesh m;
  m.positions = {{0, 0, zPlane}, {1, 0, zPlane}, {1, 1, zPlane}, {0, 1, zPlane}};
  m.normals.assign(4, Vec3(0, 0, 1));
  m.texcoords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.indices = {0, 1, 2, 0, 2, 3};
  m.materialIds = {matId, matId};
  return m;
}

struct MaskScene {
  Scene scene;
  std::unique_ptr<Accel> accel;
  MaskScene(const OpacityMask* front, bool backWall) {
    scene.materials.push_back(std::make_unique<MaskedMaterial>(front));
    scene.materials.push_back(std::make_unique<MaskedMaterial>(nullptr));
    scene.materialIndexById = {{0, 0}, {1, 1}};
    scene.meshes.push_back(quad(0.0f, 0));
    if (backWall) scene.meshes.push_back(quad(-1.0f, 1));
    for (int i = 0; i < int(scene.meshes.size()); ++i) {
      Instance inst;
      inst.mesh = i;
      scene.instances.push_back(inst);
    }
    accel = std::make_unique<Accel>(scene);
  }
  // Fraction of an n x n grid of rays (down -z through the quad) that hit the front quad / are occluded
  // before z = -0.5.
  void fractions(int n, double& hitFront, double& occluded, double& hitBack) const {
    long hf = 0, oc = 0, hb = 0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        Ray r;
        r.o = Vec3((i + 0.5f) / n, (j + 0.5f) / n, 1.0f);
        r.d = Vec3(0, 0, -1);
        SurfaceHit h;
        if (accel->intersect(r, h)) {
          if (h.material == 0) ++hf;
          if (h.material == 1) ++hb;
        }
        Ray s = r;
        s.tmax = 1.5f;
        if (accel->occluded(s)) ++oc;
      }
    hitFront = double(hf) / (double(n) * n);
    occluded = double(oc) / (double(n) * n);
    hitBack = double(hb) / (double(n) * n);
  }
};

// 4x1 texture, clamp addressing: the bilinear value falls from 1 to 0 between the centres of
// texels 0 and 1 (u = 0.125 .. 0.375), crossing 0.5 at u = 0.25.
TextureRef edgeTexture() {
  TextureRef t;
  std::vector<Vec4> tex = {{1, 1, 1, 1}, {0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}};
  t.texture = std::make_shared<Texture>(4, 1, tex, "edge");
  t.modeU = t.modeV = AddressMode::Clamp;
  return t;
}

TEST(OpacityHook, CutoffLetsExactlyTheTransparentPartThrough) {
  OpacityMask m;
  m.setTexture(edgeTexture());
  MaskScene s(&m, true);
  double front, occ, back;
  s.fractions(200, front, occ, back);
  EXPECT_DOUBLE_EQ(front, 0.25);  // u < 0.25 is opaque: exactly 50 of 200 columns
  EXPECT_DOUBLE_EQ(occ, 0.25);
  EXPECT_DOUBLE_EQ(back, 0.75);   // the others see the wall behind
}

TEST(OpacityHook, AlphaChannelAndCutoff) {
  OpacityMask m;
  TextureRef t = edgeTexture();
  std::vector<Vec4> tex = {{0, 0, 0, 1}, {1, 1, 1, 0}, {1, 1, 1, 0}, {1, 1, 1, 0}};  // rgb says the opposite
  t.texture = std::make_shared<Texture>(4, 1, tex, "alpha");
  m.setTexture(t);
  m.channel = OpacityMask::Channel::Alpha;
  m.cutoff = 0.75f;  // alpha >= 0.75 where u <= 0.125 + 0.0625
  MaskScene s(&m, false);
  double front, occ, back;
  s.fractions(160, front, occ, back);
  EXPECT_NEAR(front, 0.1875, 1.0 / 160);
  EXPECT_EQ(front, occ);
}

TEST(OpacityHook, StochasticTransmitsTheFractionalPart) {
  OpacityMask m;
  m.mode = OpacityMask::Mode::Stochastic;
  m.factor = 0.3f;
  MaskScene s(&m, true);
  double front, occ, back;
  const int n = 300;
  s.fractions(n, front, occ, back);
  const double sigma = std::sqrt(0.3 * 0.7 / (n * n));
  EXPECT_NEAR(front, 0.3, 4 * sigma);
  EXPECT_NEAR(occ, 0.3, 4 * sigma);
  EXPECT_NEAR(back, 0.7, 4 * sigma);
  // Deterministic: the same rays decide the same way.
  double f2, o2, b2;
  s.fractions(n, f2, o2, b2);
  EXPECT_EQ(front, f2);
  EXPECT_EQ(occ, o2);
}

TEST(OpacityHook, SkipShadowIsSeenButCastsNoShadow) {
  OpacityMask m;
  m.shadows = false;
  MaskScene s(&m, false);
  double front, occ, back;
  s.fractions(50, front, occ, back);
  EXPECT_EQ(front, 1.0);
  EXPECT_EQ(occ, 0.0);
}

TEST(OpacityHook, OpaqueMasksAndMaskFreeMaterialsNeedNoFilter) {
  OpacityMask opaque;  // factor 1, no texture, shadows: never rejects
  EXPECT_TRUE(opaque.alwaysOpaque());
  MaskScene s(&opaque, true);
  double front, occ, back;
  s.fractions(40, front, occ, back);
  EXPECT_EQ(front, 1.0);
  EXPECT_EQ(occ, 1.0);
  MaskScene none(nullptr, true);
  none.fractions(40, front, occ, back);
  EXPECT_EQ(front, 1.0);
}

TEST(OpacityHook, HashIsUniform) {
  // 16 bins of the per-candidate uniform number over many distinct rays.
  std::vector<int> bins(16, 0);
  const int n = 32000;
  for (int k = 0; k < n; ++k) {
    float u = opacityHash(Vec3(k * 0.001f, 0.5f, 1.0f), Vec3(0, 0, -1), 3, uint32_t(k % 7));
    ASSERT_GE(u, 0.0f);
    ASSERT_LT(u, 1.0f);
    bins[int(u * 16)]++;
  }
  for (int b : bins) EXPECT_NEAR(b, n / 16.0, 5 * std::sqrt(n / 16.0));
}

}  // namespace
}  // namespace hf
