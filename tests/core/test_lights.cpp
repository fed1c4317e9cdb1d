// Light plugins: pdf consistency (Monte Carlo: ∫ pdf dω over the light's solid angle equals the
// probability that sample() succeeds, = 1 for a planar emitter seen from the front), IES parsing
// and profiles, spot falloff, sky sampling, directional lights.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <random>

#include "scene_io/hydra/hydra_loader.h"
#include "scene_io/hydra/ies.h"
#include "test_loader_util.h"

namespace hf {
namespace {

std::string sceneWithLight(const std::string& light, const std::string& lightMatrix = "1 0 0 0 0 1 0 2 0 0 1 0 0 0 0 1",
                           const std::string& textures = "") {
  return "<textures_lib>" + textures + "</textures_lib>" +
         R"(<materials_lib><material id="0" name="m" type="diffuse"><bsdf type="lambert"/><reflectance val="0.5"/></material></materials_lib>
<geometry_lib><mesh id="0" name="quad" type="vsgf" loc="quad.vsgf"/></geometry_lib>
<lights_lib>)" + light + R"(</lights_lib>
<scenes><scene id="0"><instance id="0" mesh_id="0" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/>
<instance_light id="0" light_id="0" matrix=")" + lightMatrix + R"("/></scene></scenes>)";
}

struct LightTest : ::testing::Test {
  test::Vfs vfs;
  void SetUp() override {
    vfs.files["vfs/quad.vsgf"] = writeVsgf(test::quadMesh());
  }
  std::unique_ptr<Scene> load(const std::string& xml) {
    // The loader needs a registered material for the floor; build none if "diffuse" is absent.
    bool haveDiffuse = MaterialRegistry::instance().has("diffuse");
    return vfs.load(xml, haveDiffuse);
  }
};

// Nearest ray-triangle hit (Möller-Trumbore); returns the triangle index or -1.
int intersect(const std::vector<Triangle>& tris, const Vec3& o, const Vec3& d, Vec3& q) {
  float best = std::numeric_limits<float>::infinity();
  int hit = -1;
  for (size_t i = 0; i < tris.size(); ++i) {
    const Triangle& t = tris[i];
    Vec3 e1 = t.p1 - t.p0, e2 = t.p2 - t.p0, pv = cross(d, e2);
    float det = dot(e1, pv);
    if (std::abs(det) < 1e-12f) continue;
    float inv = 1 / det;
    Vec3 tv = o - t.p0;
    float u = dot(tv, pv) * inv;
    if (u < 0 || u > 1) continue;
    Vec3 qv = cross(tv, e1);
    float v = dot(d, qv) * inv;
    if (v < 0 || u + v > 1) continue;
    float tt = dot(e2, qv) * inv;
    if (tt > 1e-5f && tt < best) best = tt, hit = int(i);
  }
  if (hit >= 0) q = o + d * best;
  return hit;
}

// ∫ pdf dω by uniform sphere sampling of evalHit, against the success rate of sample().
void checkAreaPdf(const Light& L, const Vec3& p, int n = 200000) {
  const auto* tris = L.triangles();
  ASSERT_TRUE(tris && !tris->empty());
  std::mt19937 rng(12345);
  std::uniform_real_distribution<float> U(0, 1);
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    float z = 1 - 2 * U(rng), r = std::sqrt(std::max(0.0f, 1 - z * z)), ph = 2 * kPi * U(rng);
    Vec3 d{r * std::cos(ph), z, r * std::sin(ph)};
    Vec3 q;
    int t = intersect(*tris, p, d, q);
    double v = 0;
    if (t >= 0) {
      float pdf = 0;
      Vec2 uv;
      float w = L.evalHit(p, d, q, Vec3(0.0f), t, &uv, &pdf);
      if (w > 0) v = 4 * kPi * pdf;
    }
    sum += v, sum2 += v * v;
  }
  double mean = sum / n, sd = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n);
  // Success probability of sample() and pdf agreement with evalHit for the sampled points.
  int ok = 0;
  const int m = 20000;
  for (int i = 0; i < m; ++i) {
    LightSample s;
    if (!L.sample(p, {U(rng), U(rng)}, s)) continue;
    ++ok;
    EXPECT_FALSE(s.delta);
    Vec3 q;
    int t = intersect(*tris, p, s.wi, q);
    ASSERT_GE(t, 0);
    EXPECT_NEAR(length(q - p), s.dist, 1e-3f * s.dist);
    float pdf = 0;
    Vec2 uv;
    L.evalHit(p, s.wi, q, Vec3(0.0f), t, &uv, &pdf);
    EXPECT_NEAR(pdf, s.pdf, 1e-3f * s.pdf);
  }
  double succ = double(ok) / m, sdS = std::sqrt(succ * (1 - succ) / m);
  EXPECT_NEAR(mean, succ, 5 * (sd + sdS) + 1e-3) << "integral " << mean << " +- " << sd << ", success " << succ;
}

TEST_F(LightTest, AreaRectPdfIntegratesToOne) {
  auto s = load(sceneWithLight(R"(<light id="0" name="a" type="area" shape="rect" distribution="diffuse">
      <size half_length="1" half_width="0.5"/><intensity><color val="1 1 1"/><multiplier val="4"/></intensity></light>)",
                               // rotated 30° about X, at y = 2
                               "1 0 0 0.2 0 0.8660254 -0.5 2 0 0.5 0.8660254 0 0 0 0 1"));
  ASSERT_EQ(s->lights.size(), 1u);
  const Light& L = *s->lights[0];
  checkAreaPdf(L, {0.3f, 0, 0.2f});
  // The rect: 2 x 1 = area 2; power = mult * avg * area * π.
  EXPECT_NEAR(L.power(), 4 * L.emission().average() * 2 * kPi, 1e-3f);
  // Emits towards -Y only: from above nothing.
  LightSample ls;
  EXPECT_FALSE(L.sample({0, 5, 0}, {0.5f, 0.5f}, ls));
  // Directly below the centre of an unrotated rect: pdf = d² / (cos · A).
  auto s2 = load(sceneWithLight(R"(<light id="0" name="a" type="area" shape="rect"><size half_length="1" half_width="0.5"/>
      <intensity><color val="1"/><multiplier val="1"/></intensity></light>)"));
  float pdf = 0;
  Vec2 uv;
  int tri = -1;
  Vec3 q;
  tri = intersect(*s2->lights[0]->triangles(), {0, 0, 0}, {0, 1, 0}, q);
  ASSERT_GE(tri, 0);
  float w = s2->lights[0]->evalHit({0, 0, 0}, {0, 1, 0}, q, {0, -1, 0}, tri, &uv, &pdf);
  EXPECT_FLOAT_EQ(w, 1.0f);
  EXPECT_NEAR(pdf, 4.0f / 2.0f, 1e-5f);
  EXPECT_NEAR(q.y, 2.0f, 1e-6f);
}

TEST_F(LightTest, AreaDiskAndSpherePdf) {
  auto d = load(sceneWithLight(R"(<light id="0" name="d" type="area" shape="disk"><size radius="0.7"/>
      <intensity><color val="1"/><multiplier val="1"/></intensity></light>)"));
  checkAreaPdf(*d->lights[0], {0.5f, 0.5f, -0.3f});
  auto sp = load(sceneWithLight(R"(<light id="0" name="s" type="area" shape="sphere"><size radius="0.5"/>
      <intensity><color val="1"/><multiplier val="1"/></intensity></light>)"));
  checkAreaPdf(*sp->lights[0], {0.2f, 0, 0.1f});
  // A far point sees about half of the sphere.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> U(0, 1);
  int ok = 0;
  for (int i = 0; i < 4000; ++i) {
    LightSample ls;
    ok += sp->lights[0]->sample({0, -50, 0}, {U(rng), U(rng)}, ls);
  }
  EXPECT_NEAR(ok / 4000.0, 0.5, 0.05);
}

TEST(Ies, ParsesHydraTestFile) {
  std::ifstream f(std::string(HF_SOURCE_DIR) + "/scenes/hydracore3/test_228/data/ies_0.ies");
  ASSERT_TRUE(f);
  std::string text((std::istreambuf_iterator<char>(f)), {});
  IesProfile p = parseIes(text, "ies_0.ies");
  EXPECT_EQ(p.vertical.size(), 37u);
  EXPECT_EQ(p.horizontal.size(), 1u);
  EXPECT_FLOAT_EQ(p.maxCandela, 8564.0f);
  EXPECT_FLOAT_EQ(p.lumens, 13172.61f);
  EXPECT_NEAR(p.eval(0, 0), 8379.0f / 8564.0f, 1e-6f);
  EXPECT_NEAR(p.eval(10, 123), 1.0f, 1e-6f);
  EXPECT_NEAR(p.eval(1.25f, 0), 0.5f * (8379.0f + 8409.0f) / 8564.0f, 1e-5f);  // linear in θ
  EXPECT_EQ(p.eval(95, 0), 0.0f);   // beyond the last vertical angle (90°): dark
  EXPECT_EQ(p.eval(170, 0), 0.0f);
  float integral = p.integral();
  EXPECT_GT(integral, 0.5f);
  EXPECT_LT(integral, 2 * kPi);  // a down-light: less than the hemisphere at full intensity
}

TEST(Ies, SymmetriesAndErrors) {
  // Quadrant symmetry: horizontal 0, 45, 90; values differ per plane.
  std::string t = "IESNA:LM-63-2002\n[TEST] x\nTILT=NONE\n1 1000 2 2 3 1 2 0 0 0\n1 1 100\n0 90\n0 45 90\n"
                  "10 10\n20 20\n40 40\n";
  IesProfile p = parseIes(t, "q.ies");
  EXPECT_NEAR(p.eval(45, 0), 0.25f, 1e-6f);
  EXPECT_NEAR(p.eval(45, 45), 0.5f, 1e-6f);
  EXPECT_NEAR(p.eval(45, 90), 1.0f, 1e-6f);
  EXPECT_NEAR(p.eval(45, 135), 0.5f, 1e-6f);
  EXPECT_NEAR(p.eval(45, 270), 1.0f, 1e-6f);
  EXPECT_NEAR(p.eval(45, 315), 0.5f, 1e-6f);
  EXPECT_NEAR(p.eval(45, 22.5f), 0.375f, 1e-6f);
  EXPECT_FLOAT_EQ(p.maxCandela, 80.0f);  // multiplier 2
  // Errors with file:line.
  try {
    parseIes("IESNA\nTILT=NONE\n1 1000 1 2 1 1 2 0 0 0\n1 1 100\n0 9x0\n0\n1 1\n", "bad.ies");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.ies:5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parseIes("IESNA\n1 2 3\n", "notilt.ies"), Error);
  EXPECT_THROW(parseIes("IESNA\nTILT=NONE\n1 1000 1 2 1 3 2 0 0 0\n1 1 100\n0 90\n0\n1 1\n", "typeA.ies"), Error);
  EXPECT_THROW(parseIes("IESNA\nTILT=NONE\n1 1000 1 3 1 1 2 0 0 0\n1 1 100\n0 90\n0\n1 1\n", "short.ies"), Error);
}

TEST_F(LightTest, PointIesLightFromScene) {
  vfs.files["vfs/data/p.ies"] =
      "IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 3 1 1 2 0 0 0\n1 1 100\n0 45 90\n0\n100 50 0\n";
  auto s = load(sceneWithLight(R"(<light id="0" name="p" type="point" shape="point" distribution="ies" visible="1" mat_id="0">
      <intensity><color val="1 1 1"/><multiplier val="10"/></intensity>
      <ies data="x.ies" loc="data/p.ies" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/></light>)",
                               "1 0 0 0 0 1 0 4 0 0 1 0 0 0 0 1"));
  const Light& L = *s->lights[0];
  EXPECT_TRUE(L.isDelta());
  LightSample ls;
  ASSERT_TRUE(L.sample({0, 0, 0}, {0, 0}, ls));  // straight below: θ = 0, profile 1
  EXPECT_NEAR(ls.weight, 10.0f / 16.0f, 1e-5f);
  EXPECT_NEAR(ls.wi.y, 1.0f, 1e-6f);
  ASSERT_TRUE(L.sample({4, 0, 0}, {0, 0}, ls));  // θ = 45°: profile 0.5, d² = 32
  EXPECT_NEAR(ls.weight, 10.0f * 0.5f / 32.0f, 1e-5f);
  EXPECT_FALSE(L.sample({0, 8, 0}, {0, 0}, ls));  // above: dark
  // Rotating the light by 90° about Z turns the nadir to +X... (−Y -> +X)
  auto r = load(sceneWithLight(R"(<light id="0" name="p" type="point" distribution="ies">
      <intensity><color val="1"/><multiplier val="1"/></intensity><ies loc="data/p.ies"/></light>)",
                               "0 -1 0 0 1 0 0 0 0 0 1 0 0 0 0 1"));
  ASSERT_TRUE(r->lights[0]->sample({3, 0, 0}, {0, 0}, ls));
  EXPECT_NEAR(ls.weight, 1.0f / 9.0f, 1e-5f);
  EXPECT_FALSE(r->lights[0]->sample({-3, 0, 0}, {0, 0}, ls));
}

TEST_F(LightTest, SpotFalloff) {
  auto s = load(sceneWithLight(R"(<light id="0" name="s" type="point" distribution="spot">
      <falloff_angle val="60"/><falloff_angle2 val="40"/>
      <intensity><color val="1"/><multiplier val="1"/></intensity></light>)",
                               "1 0 0 0 0 1 0 1 0 0 1 0 0 0 0 1"));
  const Light& L = *s->lights[0];
  auto at = [&](float deg) {
    float t = deg * kPi / 180;
    LightSample ls;
    Vec3 p{std::sin(t), 1 - std::cos(t), 0};  // unit distance from the light at (0, 1, 0)
    return L.sample(p, {0, 0}, ls) ? ls.weight : 0.0f;
  };
  EXPECT_NEAR(at(0), 1.0f, 1e-5f);
  EXPECT_NEAR(at(15), 1.0f, 1e-5f);  // inside the inner half-angle 20°
  float mid = at(25);
  EXPECT_GT(mid, 0.0f);
  EXPECT_LT(mid, 1.0f);
  EXPECT_GT(at(22), at(28));
  EXPECT_EQ(at(35), 0.0f);  // outside the outer half-angle 30°
}

TEST_F(LightTest, OmniAndDirectional) {
  auto o = load(sceneWithLight(R"(<light id="0" name="o" type="point" distribution="omni">
      <intensity><color val="1"/><multiplier val="2"/></intensity></light>)"));
  EXPECT_NEAR(o->lights[0]->power(), 4 * kPi * 2 * o->lights[0]->emission().average(), 1e-4f);
  auto d = load(sceneWithLight(R"(<light id="0" name="sun" type="directional" shape="point">
      <size inner_radius="0" outer_radius="10"/><intensity><color val="1 0.9 0.8"/><multiplier val="3"/></intensity></light>)",
                               "1 0 0 0 0 1 0 10 0 0 1 0 0 0 0 1"));
  const Light& L = *d->lights[0];
  EXPECT_TRUE(L.isDelta());
  EXPECT_EQ(L.typeName(), "directional");
  LightSample ls;
  // HydraCore2's beam: at 7.07 from the axis (between inner 0 and outer 10) the irradiance is
  // multiplier · smoothstep: t = (7.07 − 10) / (0 − 10), t² (3 − 2t).
  ASSERT_TRUE(L.sample({5, 0, 5}, {0.3f, 0.3f}, ls));
  EXPECT_NEAR(ls.wi.y, 1.0f, 1e-6f);
  EXPECT_TRUE(std::isinf(ls.dist));
  const float t = (std::sqrt(50.0f) - 10.0f) / (0.0f - 10.0f);
  EXPECT_NEAR(ls.weight, 3.0f * t * t * (3 - 2 * t), 1e-5f);
  ASSERT_TRUE(L.sample({0, -4, 0}, {0.3f, 0.3f}, ls));  // on the axis
  EXPECT_FLOAT_EQ(ls.weight, 3.0f);
  EXPECT_FALSE(L.sample({10.5f, 0, 0}, {0.3f, 0.3f}, ls));  // outside the outer radius
  EXPECT_FALSE(L.sample({0, 11, 0}, {0.3f, 0.3f}, ls));     // behind the light
  EXPECT_GT(L.power(), 0.0f);
}

TEST_F(LightTest, DirectionalSoftShadowCone) {
  // <angle_radius> (degrees) spreads the direction uniformly over a cone around the axis; without
  // it, 0.25 · shadow_softness (HydraCore2); the irradiance is unchanged.
  for (auto [xml, deg] : {std::pair{std::string("<shadow_softness val=\"1\"/><angle_radius val=\"2\"/>"), 2.0f},
                          std::pair{std::string("<shadow_softness val=\"4\"/>"), 1.0f}}) {
    auto d = load(sceneWithLight(R"(<light id="0" name="sun" type="directional" shape="point" distribution="directional">
      <intensity><color val="1"/><multiplier val="2"/></intensity>)" + xml + "</light>",
                                 "1 0 0 0 0 1 0 10 0 0 1 0 0 0 0 1"));
    const Light& L = *d->lights[0];
    const float cosA = std::cos(deg * kPi / 180.0f);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> U(0, 1);
    Vec3 mean(0.0f);
    double gap = 0;  // mean of 1 − cos θ, in double (1 − cos is ~1e-4: a float sum of cos θ loses it)
    float minCos = 1;
    const int n = 4000;
    for (int i = 0; i < n; ++i) {
      LightSample ls;
      ASSERT_TRUE(L.sample({1, 0, 2}, {U(rng), U(rng)}, ls));
      EXPECT_FLOAT_EQ(ls.weight, 2.0f);
      EXPECT_TRUE(ls.delta);
      minCos = std::min(minCos, ls.wi.y);
      mean += ls.wi;
      gap += 1.0 - double(ls.wi.y);
    }
    EXPECT_GE(minCos, cosA - 1e-6f) << deg;
    EXPECT_LT(minCos, 1.0f - 0.8f * (1.0f - cosA)) << deg;  // the cone is filled out to its edge
    mean = mean / float(n);
    EXPECT_NEAR(mean.x, 0.0f, 0.01f * (1 - cosA) + 2e-3f);
    // uniform in cos θ on [cos α, 1]: E[1 − cos θ] = (1 − cos α) / 2, σ of the mean (1 − cos α) / √(12 n)
    EXPECT_NEAR(gap / n, 0.5 * (1.0 - cosA), 0.025 * (1.0 - cosA)) << deg;
  }
}

TEST_F(LightTest, ExporterSizeAttributesAndMeshLights) {
  // The 3ds Max exporter writes radius, half_length and half_width for rect and point lights.
  auto r = load(sceneWithLight(R"(<light id="0" name="rect" type="area" shape="rect" distribution="diffuse">
      <size radius="0.05" half_length="0.5" half_width="0.25"/><intensity><color val="1"/><multiplier val="1"/></intensity></light>)"));
  float area = 0;
  for (const auto& tr : *r->lights[0]->triangles()) area += 0.5f * length(cross(tr.p1 - tr.p0, tr.p2 - tr.p0));
  EXPECT_NEAR(area, 1.0f * 0.5f, 1e-5f);
  auto p = load(sceneWithLight(R"(<light id="0" name="pt" type="point" shape="point" distribution="uniform">
      <size radius="1" half_length="1" half_width="1"/><intensity><color val="1"/><multiplier val="1"/></intensity></light>)"));
  EXPECT_TRUE(p->lights[0]->isDelta());
  // A misspelled size attribute is still an error.
  EXPECT_NE(vfs.error(sceneWithLight(R"(<light id="0" name="rect" type="area" shape="rect">
      <size radius="0.05" half_lenght="0.5" half_width="0.25"/><intensity><color val="1"/></intensity></light>)")).find("half_lenght"),
            std::string::npos);
  // shape="mesh" with <mesh id/> and no visible instance tied to it: that mesh under the
  // instance_light matrix emits (the 2x2 quad scaled by 2 in x and z, at y = 2: area 16).
  auto m = load(sceneWithLight(R"(<light id="0" name="ml" type="area" shape="mesh" distribution="diffuse">
      <mesh id="0"/><intensity><color val="1 0.5 0.25"/><multiplier val="3"/></intensity></light>)",
                               "2 0 0 0 0 1 0 2 0 0 2 0 0 0 0 1"));
  const Light& ML = *m->lights[0];
  ASSERT_TRUE(ML.triangles());
  area = 0;
  for (const auto& tr : *ML.triangles()) {
    area += 0.5f * length(cross(tr.p1 - tr.p0, tr.p2 - tr.p0));
    EXPECT_NEAR(tr.p0.y, 2.0f, 1e-6f);
  }
  EXPECT_NEAR(area, 16.0f, 1e-4f);
  EXPECT_NEAR(ML.power(), 3.0f * ML.emission().average() * 16.0f * kPi, 1e-2f);
  checkAreaPdf(ML, {0.3f, 0.0f, -0.2f}, 50000);  // quad normals −y: it lights the floor below
  EXPECT_NE(vfs.error(sceneWithLight(R"(<light id="0" name="ml" type="area" shape="mesh"><mesh id="7"/>
      <intensity><color val="1"/></intensity></light>)")).find("mesh light mesh id 7 is not in geometry_lib"),
            std::string::npos);
}

TEST_F(LightTest, MeshLightTextureAtTheTrianglesUv) {
  // A textured mesh light: emission at a hit is the texture at the emitting triangle's uv.
  std::string img(8 + 2 * 1 * 4, '\0');
  int32_t wh[2] = {2, 1};
  std::memcpy(&img[0], wh, 8);
  const unsigned char px[8] = {255, 0, 0, 255, 0, 0, 255, 255};
  std::memcpy(&img[8], px, 8);
  vfs.files["vfs/rb.image4ub"] = img;
  auto m = load(sceneWithLight(R"(<light id="0" name="ml" type="area" shape="mesh" distribution="diffuse"><mesh id="0"/>
      <intensity><color val="1 1 1" tex_apply_mode="multiply"><texture id="3" type="texref" input_gamma="1"/></color>
      <multiplier val="1"/></intensity></light>)",
                               "1 0 0 0 0 1 0 2 0 0 1 0 0 0 0 1", R"(<texture id="3" name="rb" loc="rb.image4ub" offset="8"/>)"));
  const Light& L = *m->lights[0];
  ASSERT_TRUE(L.emission().hasTexture());
  // The quad's uv (0,0)..(1,1) spans x = −1..1: x = −0.5 has u = 0.25 (the red texel), x = 0.5 blue.
  for (auto [x, red] : {std::pair{-0.5f, true}, std::pair{0.5f, false}}) {
    const Vec3 q(x, 2.0f, 0.1f), p(x, 0.0f, 0.1f);
    Vec3 hit;
    const int tri = intersect(*L.triangles(), p, {0, 1, 0}, hit);
    ASSERT_GE(tri, 0);
    Vec2 uv;
    float pdf;
    EXPECT_GT(L.evalHit(p, {0, 1, 0}, q, {0, -1, 0}, tri, &uv, &pdf), 0.0f);
    float rgb[3];
    L.emission().eval(uv, SpectralQuery{SpectralQuery::RGB, nullptr, 3}, rgb);
    EXPECT_NEAR(rgb[0], red ? 1.0f : 0.0f, 1e-4f) << x;
    EXPECT_NEAR(rgb[2], red ? 0.0f : 1.0f, 1e-4f) << x;
  }
}

TEST_F(LightTest, SkyConstantAndTextured) {
  auto c = load(sceneWithLight(R"(<light id="0" name="env" type="sky" shape="point" distribution="uniform" visible="0" mat_id="0">
      <intensity><color val="0.2 0.3 0.4"/><multiplier val="2"/></intensity></light>)"));
  const Light& S = *c->lights[0];
  EXPECT_TRUE(S.isEnvironment());
  EXPECT_FALSE(S.visible());
  float pdf;
  Vec2 uv;
  EXPECT_FLOAT_EQ(S.evalEscape({0, 1, 0}, &uv, &pdf), 2.0f);
  EXPECT_NEAR(pdf, 1 / (4 * kPi), 1e-7f);
  EXPECT_NEAR(uv.y, 1.0f, 1e-6f);  // zenith = the last row (HydraCore2: row 0 = the nadir)
  LightSample ls;
  ASSERT_TRUE(S.sample({0, 0, 0}, {0.3f, 0.6f}, ls));
  EXPECT_NEAR(ls.pdf, 1 / (4 * kPi), 1e-7f);
  EXPECT_EQ(S.backTexture(), nullptr);

  // A 4x2 texture with one bright texel: importance sampled; pdfs consistent.
  std::string img(8 + 4 * 2 * 4, '\0');
  int32_t wh[2] = {4, 2};
  std::memcpy(&img[0], wh, 8);
  for (int i = 0; i < 8; ++i) img[8 + 4 * i] = img[8 + 4 * i + 1] = img[8 + 4 * i + 2] = char(i == 5 ? 255 : 20), img[8 + 4 * i + 3] = char(255);
  vfs.files["vfs/sky.image4ub"] = img;
  auto t = load(sceneWithLight(R"(<light id="0" name="env" type="sky"><intensity><color val="1 1 1">
      <texture id="0" type="texref"/></color><multiplier val="1"/></intensity><back><texture id="0" type="texref"/></back></light>)",
                               "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1",
                               R"(<texture id="0" name="sky" loc="sky.image4ub" offset="8" width="4" height="2"/>)"));
  const Light& T = *t->lights[0];
  ASSERT_NE(T.backTexture(), nullptr);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> U(0, 1);
  double integ = 0, invPdf = 0;
  const int n = 100000;
  int bright = 0, poles = 0;
  for (int i = 0; i < n; ++i) {
    float z = 1 - 2 * U(rng), r = std::sqrt(std::max(0.0f, 1 - z * z)), ph = 2 * kPi * U(rng);
    T.evalEscape({r * std::cos(ph), z, r * std::sin(ph)}, &uv, &pdf);
    integ += 4 * kPi * pdf;
    LightSample s2;
    if (!T.sample({0, 0, 0}, {U(rng), U(rng)}, s2)) {  // only at the poles (sin θ rounds to 0)
      ++poles;
      continue;
    }
    float p2;
    T.evalEscape(s2.wi, &uv, &p2);
    EXPECT_NEAR(p2, s2.pdf, 1e-3f * s2.pdf);
    invPdf += 1 / s2.pdf;
    int x = std::min(3, int(s2.uv.x * 4)), y = std::min(1, int(s2.uv.y * 2));
    bright += (y * 4 + x) == 5;
  }
  EXPECT_NEAR(integ / n, 1.0, 0.02);
  EXPECT_LT(poles, n / 1000);
  EXPECT_NEAR(invPdf / (n - poles), 4 * kPi, 0.05 * 4 * kPi);
  EXPECT_GT(bright, n / 4);  // the bright texel is sampled far more often than 1/8
}

// HydraCore2's lat-long convention (sphereMapTo2DTexCoord): u = atan2(x, z) / 2π, v = acos(−y) / π
// on the texels as stored; a texref u offset turns the sky about +Y, and the importance sampling
// follows the translated texture (the bright texel is sampled most; pdfs consistent).
TEST_F(LightTest, SkyLatLongFollowsHydraCore2AndItsTexrefShift) {
  auto c = load(sceneWithLight(R"(<light id="0" name="env" type="sky"><intensity><color val="1 1 1"/><multiplier val="1"/></intensity></light>)"));
  const Light& S = *c->lights[0];
  Vec2 uv;
  float pdf;
  S.evalEscape({0, 0, 1}, &uv, &pdf);
  EXPECT_NEAR(uv.x, 0.0f, 1e-6f);
  EXPECT_NEAR(uv.y, 0.5f, 1e-6f);
  S.evalEscape({1, 0, 0}, &uv, &pdf);
  EXPECT_NEAR(uv.x, 0.25f, 1e-6f);
  S.evalEscape({0, 0, -1}, &uv, &pdf);
  EXPECT_NEAR(uv.x, 0.5f, 1e-6f);
  S.evalEscape({0.0f, -0.8f, 0.6f}, &uv, &pdf);  // below the horizon: v < ½
  EXPECT_NEAR(uv.y, std::acos(0.8f) / kPi, 1e-5f);

  // 4 x 2 texture, one bright texel (x = 1, y = 1: the upper hemisphere, u in [¼, ½) of the
  // texture); texref u offset −0.25: the direction uv u in [½, ¾) looks it up, i.e. −Z .. −X.
  std::string img(8 + 4 * 2 * 4, '\0');
  int32_t wh[2] = {4, 2};
  std::memcpy(&img[0], wh, 8);
  for (int i = 0; i < 8; ++i) img[8 + 4 * i] = img[8 + 4 * i + 1] = img[8 + 4 * i + 2] = char(i == 5 ? 255 : 10), img[8 + 4 * i + 3] = char(255);
  vfs.files["vfs/sky.image4ub"] = img;
  auto t = load(sceneWithLight(R"(<light id="0" name="env" type="sky"><intensity><color val="1 1 1">
      <texture id="0" type="texref" matrix="1 0 0 -0.25 0 1 0 0 0 0 1 0 0 0 0 1"/></color><multiplier val="1"/></intensity></light>)",
                               "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1",
                               R"(<texture id="0" name="sky" loc="sky.image4ub" offset="8" width="4" height="2"/>)"));
  const Light& T = *t->lights[0];
  float rgb[3];
  T.evalEscape(normalize(Vec3(-0.5f, 0.70710678f, -0.5f)), &uv, &pdf);  // u = 5/8, v = 3/4: that texel's centre
  T.emission().eval(uv, SpectralQuery{SpectralQuery::RGB, nullptr, 3}, rgb);
  EXPECT_GT(rgb[0], 0.99f);
  const float pdfBright = pdf;
  T.evalEscape(normalize(Vec3(0.5f, 0.70710678f, 0.5f)), &uv, &pdf);  // u = 1/8: texel x = 3 (dim)
  T.emission().eval(uv, SpectralQuery{SpectralQuery::RGB, nullptr, 3}, rgb);
  EXPECT_LT(rgb[0], 0.01f);
  EXPECT_GT(pdfBright, 5 * pdf);  // sampled according to the shifted texture
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> U(0, 1);
  double integ = 0;
  int bright = 0, n = 40000, ok = 0;
  for (int i = 0; i < n; ++i) {
    float z = 1 - 2 * U(rng), r = std::sqrt(std::max(0.0f, 1 - z * z)), ph = 2 * kPi * U(rng);
    T.evalEscape({r * std::cos(ph), z, r * std::sin(ph)}, &uv, &pdf);
    integ += 4 * kPi * pdf;
    LightSample s;
    if (!T.sample({0, 0, 0}, {U(rng), U(rng)}, s)) continue;
    ++ok;
    float p2;
    T.evalEscape(s.wi, &uv, &p2);
    EXPECT_NEAR(p2, s.pdf, 1e-3f * s.pdf);
    bright += s.wi.y > 0 && s.wi.z < 0 && s.wi.x < 0;
  }
  EXPECT_NEAR(integ / n, 1.0, 0.03);
  EXPECT_GT(bright, ok / 2);
}

// Each spot angle must be in (0, 360]: a negative falloff_angle was accepted (only the larger of the
// two was checked) while 0 and 400 were rejected.
TEST_F(LightTest, SpotAnglesOutOfRangeAreErrors) {
  auto spot = [](const std::string& a1, const std::string& a2) {
    return sceneWithLight("<light id=\"0\" name=\"s\" type=\"point\" distribution=\"spot\"><falloff_angle val=\"" + a1 +
                              "\"/><falloff_angle2 val=\"" + a2 +
                              "\"/><intensity><color val=\"1\"/><multiplier val=\"1\"/></intensity></light>",
                          "1 0 0 0 0 1 0 1 0 0 1 0 0 0 0 1");
  };
  EXPECT_NO_THROW(load(spot("60", "40")));
  for (const auto& [a1, a2] : std::vector<std::pair<std::string, std::string>>{
           {"-30", "40"}, {"60", "-30"}, {"0", "40"}, {"400", "40"}, {"60", "0"}}) {
    try {
      load(spot(a1, a2));
      ADD_FAILURE() << "falloff_angle " << a1 << ", falloff_angle2 " << a2 << " accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("must be in (0, 360] degrees"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
// A point light's distribution is one of HydraAPI's five; anything else (a typo) is an error at the
// light naming the valid values and the nearest one, never silently a cosine emitter.
TEST_F(LightTest, UnknownPointDistributionIsAnErrorNamingTheChoices) {
  auto point = [](const std::string& d) {
    return sceneWithLight("<light id=\"0\" name=\"p\" type=\"point\" distribution=\"" + d +
                              "\"><intensity><color val=\"1\"/><multiplier val=\"1\"/></intensity></light>",
                          "1 0 0 0 0 1 0 1 0 0 1 0 0 0 0 1");
  };
  for (const char* ok : {"uniform", "omni", "spot", "diffuse"}) EXPECT_NO_THROW(load(point(ok))) << ok;
  for (const auto& [typo, near] : std::vector<std::pair<std::string, std::string>>{
           {"omnii", "omni"}, {"spto", "spot"}, {"unifrom", "uniform"}, {"lambert", ""}}) {
    try {
      load(point(typo));
      ADD_FAILURE() << "distribution=\"" << typo << "\" accepted";
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("distribution=\"" + typo + "\" is not one of: uniform, omni, spot, ies, diffuse"), std::string::npos) << m;
      EXPECT_NE(m.find(":"), std::string::npos) << m;  // located
      if (!near.empty()) EXPECT_NE(m.find("did you mean '" + near + "'"), std::string::npos) << m;
      EXPECT_EQ(m.find("falloff_angle"), std::string::npos) << m;
    }
  }
}

}  // namespace hf
