// hydra_material in generated scenes: emission, opacity, displacement and normal maps, texture
// maps of glossiness and rotation, the coefficient form, and leniency with real exported scenes.
#include <gtest/gtest.h>
#include <cmath>
#include <cstring>
#include <functional>
#include <iostream>
#include <map>
#include "scene_io/hydra/hydra_loader.h"
#include "hydra_core/film/image_metrics.h"
#include "hydra_core/render/integrator.h"
#include "hydra_core/shading/opacity.h"
#include "hydra_core/render/scene.h"
#include "hydra_core/shading/shading_normal.h"
#include "hydra_fourier/projection.h"
#include "materials/coefficient_material.h"
#include "tests/core/test_loader_util.h"
#include "tests/integrators/render_util.h"
#include "tests/materials/bsdf_test_util.h"
#include "legacy_scene_util.h"

namespace hf {
namespace {

// ---------------------------------------------------------------------------------------------
// Emission: colour × multiplier × texture (multiply), the texture alone × multiplier (replace).

TEST(LegacyScenes, EmissionMultiplierAndTextures) {
  auto sceneWith = [](const std::string& emission) {
    auto g = std::make_unique<GenScene>();
    g->sky = 0;
    g->fov = 40;
    g->textures = R"(<texture id="1" name="t" loc="t.image4ub" offset="8" />)";
    g->vfs.files["vfs/t.image4ub"] = twoTexels(255, 0);
    g->objects.push_back({quadXY(-2, -2, 2, 2, 0), withId(mat("<emission>" + emission + "</emission>"), 0)});
    return g;
  };
  auto plain = sceneWith(R"(<color val="1 1 1"/><multiplier val="1"/>)");
  auto mult = sceneWith(R"(<color val="0.5 0.5 0.5"><texture id="1" type="texref"/></color><multiplier val="4"/>)");
  auto repl = sceneWith(
      R"(<color val="0.5 0.5 0.5" tex_apply_mode="replace"><texture id="1" type="texref"/></color><multiplier val="4"/>)");
  auto sp = plain->load(), sm = mult->load(), sr = repl->load();
  for (const char* integ : kIntegrators) {
    Image p = render(*sp, integ, 4), m = render(*sm, integ, 4), r = render(*sr, integ, 4);
    // left third of the image: the white texel (u < 0.5); right third: the black one
    const float base = lum(p, 2, 4, 8, 20);
    EXPECT_NEAR(lum(m, 2, 4, 8, 20) / base, 2.0f, 0.02f) << integ;  // 0.5 x 4 x 1
    EXPECT_NEAR(lum(m, 16, 4, 22, 20) / base, 0.0f, 0.01f) << integ;
    EXPECT_NEAR(lum(r, 2, 4, 8, 20) / base, 4.0f, 0.04f) << integ;  // 1 x 4 (colour ignored)
    EXPECT_NEAR(lum(r, 16, 4, 22, 20) / base, 0.0f, 0.01f) << integ;
    EXPECT_NEAR(lum(p, 16, 4, 22, 20) / base, 1.0f, 0.01f) << integ;
  }
}

// ---------------------------------------------------------------------------------------------
// Opacity: a black diffuse quad in front of an emissive wall; the cut-out mask (texel > 0.5) hides
// the wall where opaque, the smooth mask lets (1 − opacity) through; skip_shadow keeps it visible
// but out of shadow rays.

TEST(LegacyScenes, OpacityCutoutSmoothAndSkipShadow) {
  auto sceneWith = [](const std::string& opacity, uint8_t left, uint8_t right) {
    auto g = std::make_unique<GenScene>();
    g->sky = 0;
    g->fov = 40;
    g->textures = R"(<texture id="1" name="t" loc="t.image4ub" offset="8" />)";
    g->vfs.files["vfs/t.image4ub"] = twoTexels(left, right);
    g->objects.push_back({quadXY(-3, -3, 3, 3, 0.5f), withId(mat("<diffuse><color val=\"0 0 0\"/></diffuse>" + opacity), 0)});
    g->objects.push_back({quadXY(-6, -6, 6, 6, -1),
                          withId(mat("<emission><color val=\"1 1 1\"/><multiplier val=\"1\"/></emission>"), 1)});
    return g;
  };
  auto cut = sceneWith(R"(<opacity smooth="0"><texture id="1" type="texref" input_gamma="1"/></opacity>)", 255, 0);
  auto cutGrey = sceneWith(R"(<opacity smooth="0"><texture id="1" type="texref" input_gamma="1"/></opacity>)", 166, 89);
  auto smooth = sceneWith(R"(<opacity smooth="1"><texture id="1" type="texref" input_gamma="1"/></opacity>)", 191, 64);
  auto none = sceneWith("", 0, 0);
  auto sc = cut->load(), sg = cutGrey->load(), ss = smooth->load(), sn = none->load();
  // skip_shadow reaches the mask the ray tracer uses.
  auto skip = sceneWith(R"(<opacity><skip_shadow val="1"/></opacity>)", 0, 0)->load();
  const OpacityMask* mask = skip->materials[skip->materialIndexById.at(0)]->opacity();
  ASSERT_NE(mask, nullptr);
  EXPECT_FALSE(mask->shadows);
  EXPECT_EQ(sc->materials[sc->materialIndexById.at(0)]->opacity()->shadows, true);
  EXPECT_EQ(sn->materials[sn->materialIndexById.at(0)]->opacity(), nullptr);
  for (const char* integ : kIntegrators) {
    Image ic = render(*sc, integ, 4), ig = render(*sg, integ, 4), is = render(*ss, integ, 256), in = render(*sn, integ, 4);
    EXPECT_NEAR(lum(in, 2, 4, 8, 20), 0.0f, 1e-4f) << integ;  // opaque black quad everywhere
    const float bright = lum(ic, 16, 4, 22, 20);              // transparent half: the wall
    EXPECT_GT(bright, 0.5f) << integ;
    EXPECT_NEAR(lum(ic, 2, 4, 8, 20), 0.0f, 1e-4f) << integ;   // opaque half
    EXPECT_NEAR(lum(ig, 2, 4, 8, 20), 0.0f, 1e-4f) << integ;   // 0.65 > 0.5: opaque
    EXPECT_NEAR(lum(ig, 16, 4, 22, 20), bright, 0.01f * bright) << integ;  // 0.35 < 0.5: cut out
    EXPECT_NEAR(lum(is, 2, 4, 8, 20) / bright, 1.0f - 191 / 255.0f, 0.03f) << integ;
    EXPECT_NEAR(lum(is, 16, 4, 22, 20) / bright, 1.0f - 64 / 255.0f, 0.03f) << integ;
  }
}

// ---------------------------------------------------------------------------------------------
// Displacement through the XML: height_bump's slope grows as amount² (HydraCore2 bakes
// 0.75·255·(amount/2)²·min(w,h)/2000 per texel), amount 0 is no bump; normal_bump's invert x / y
// negate the tangent-space x / y and swap_xy exchanges them.

TEST(LegacyScenes, DisplacementHeightAmountAndNormalMapFlags) {
  auto load = [](const std::string& displacement, const std::string& tex) {
    auto g = std::make_unique<GenScene>();
    g->textures = R"(<texture id="1" name="t" loc="t.image4ub" offset="8"/>)";
    g->vfs.files["vfs/t.image4ub"] = tex;
    g->objects.push_back({quadXY(-1, -1, 1, 1, 0), withId(mat("<diffuse><color val=\"0.5 0.5 0.5\"/></diffuse>" + displacement), 0)});
    return g->load();
  };
  // a linear ramp in u over 8 texels
  std::vector<uint8_t> ramp;
  for (int x = 0; x < 8; ++x)
    for (int c = 0; c < 4; ++c) ramp.push_back(c == 3 ? 255 : uint8_t(x * 30));
  auto slope = [&](const char* amount) {
    auto s = load(std::string("<displacement type=\"height_bump\"><height_map amount=\"") + amount +
                      "\"><texture id=\"1\" type=\"texref\"/></height_map></displacement>",
                  image4ub(8, 1, ramp));
    const NormalPerturbation* p = s->materials[0]->normalPerturbation();
    if (!p) return Vec3(0, 0, 1);
    return p->tangentSpaceNormal(Vec2(0.5f, 0.5f));
  };
  const Vec3 a1 = slope("0.5"), a2 = slope("1.0");
  EXPECT_LT(a1.x, 0.0f);  // height rises with u: the normal leans to −u
  EXPECT_NEAR(a1.y, 0.0f, 1e-5f);
  EXPECT_NEAR((a2.x / a2.z) / (a1.x / a1.z), 4.0f, 0.05f);
  const Vec3 a0 = slope("0");
  EXPECT_EQ(a0.z, 1.0f);
  {
    auto s = load(R"(<displacement type="height_bump"><height_map amount="0"><texture id="1" type="texref"/></height_map></displacement>)",
                  image4ub(8, 1, ramp));
    EXPECT_EQ(s->materials[0]->normalPerturbation(), nullptr);
  }
  // normal map texel (0.75, 0.25, 1) in [0,1] -> tangent (0.5, -0.5, 1) before normalisation
  const std::string nm = image4ub(1, 1, {191, 64, 255, 255});
  auto normal = [&](const std::string& invert) {
    auto s = load("<displacement type=\"normal_bump\"><normal_map>" + invert +
                      "<texture id=\"1\" type=\"texref\" input_gamma=\"1\"/></normal_map></displacement>",
                  nm);
    const NormalPerturbation* p = s->materials[0]->normalPerturbation();
    EXPECT_NE(p, nullptr);
    return p ? p->tangentSpaceNormal(Vec2(0.5f, 0.5f)) : Vec3(0, 0, 1);
  };
  const Vec3 n0 = normal(R"(<invert x="0" y="0"/>)");
  EXPECT_GT(n0.x, 0.2f);
  EXPECT_LT(n0.y, -0.2f);
  const Vec3 nx = normal(R"(<invert x="1" y="0"/>)"), ny = normal(R"(<invert x="0" y="1"/>)"),
             sw = normal(R"(<invert x="0" y="0" swap_xy="1"/>)");
  EXPECT_NEAR(nx.x, -n0.x, 1e-5f);
  EXPECT_NEAR(nx.y, n0.y, 1e-5f);
  EXPECT_NEAR(ny.x, n0.x, 1e-5f);
  EXPECT_NEAR(ny.y, -n0.y, 1e-5f);
  EXPECT_NEAR(sw.x, n0.y, 1e-5f);
  EXPECT_NEAR(sw.y, n0.x, 1e-5f);
}

// ---------------------------------------------------------------------------------------------
// Glossiness and rotation textures: the textured material equals, texel for texel, the untextured
// one at val × max(r, g, b) of the texel.

void evalAt(const Material& m, Vec2 uv, float* out) {
  ShadingContext sc = test::makeContext(Vec3(0, 0, 1));
  sc.uv = uv;
  sc.dpdu = Vec3(1, 0, 0);
  sc.dpdv = Vec3(0, 1, 0);
  const Vec3 wo = normalize(Vec3(0.4f, 0.1f, 0.9f)), wi = normalize(Vec3(-0.3f, 0.35f, 0.8f));
  m.eval(sc, wo, wi, nullptr, SpectralQuery{SpectralQuery::RGB, nullptr, 3}, out);
}

TEST(LegacyScenes, GlossinessAndRotationTexturesEqualTheirTexelValues) {
  auto load = [](const std::string& refl, bool textured) {
    auto g = std::make_unique<GenScene>();
    if (textured) {
      g->textures = R"(<texture id="1" name="t" loc="t.image4ub" offset="8"/>)";
      g->vfs.files["vfs/t.image4ub"] = twoTexels(255, 102);  // 1.0 and 0.4 (input_gamma 1)
    }
    g->objects.push_back({quadXY(-1, -1, 1, 1, 0), withId(mat(refl), 0)});
    return g->load();
  };
  const Vec2 left(0.25f, 0.5f), right(0.75f, 0.5f);
  auto ggx = [](const std::string& g) {
    return "<reflectivity brdf_type=\"ggx\"><color val=\"0.8 0.8 0.8\"/><glossiness val=\"" + g +
           "</glossiness><fresnel val=\"0\"/></reflectivity>";
  };
  auto st = load(ggx("0.9\"><texture id=\"1\" type=\"texref\" input_gamma=\"1\"/>"), true);
  auto s9 = load(ggx("0.9\">"), false), s36 = load(ggx("0.36\">"), false);
  float a[3], b[3];
  evalAt(*st->materials[0], left, a);
  evalAt(*s9->materials[0], left, b);
  EXPECT_NEAR(a[0], b[0], 1e-3f * b[0]);
  evalAt(*st->materials[0], right, a);
  evalAt(*s36->materials[0], right, b);
  EXPECT_NEAR(a[0], b[0], 1e-2f * b[0]);
  evalAt(*s9->materials[0], right, b);
  EXPECT_GT(std::abs(a[0] - b[0]), 0.05f * b[0]);  // and differs from the untextured 0.9
  // anisotropy rotation: rot="1" × texel
  auto tr = [](const std::string& rot, const std::string& tex) {
    return "<reflectivity brdf_type=\"trggx\"><color val=\"0.8 0.8 0.8\"/><glossiness val=\"0.6\"/><fresnel val=\"0\"/>"
           "<anisotropy val=\"0.8\" rot=\"" + rot + "\" flip_axis=\"0\">" + tex + "</anisotropy></reflectivity>";
  };
  auto rt = load(tr("1", R"(<texture_rot id="1" type="texref" input_gamma="1"/>)"), true);
  auto r4 = load(tr("0.4", ""), false), r1 = load(tr("1", ""), false), r0 = load(tr("0", ""), false);
  evalAt(*rt->materials[0], right, a);
  evalAt(*r4->materials[0], right, b);
  EXPECT_NEAR(a[0], b[0], 1e-2f * b[0]);
  evalAt(*r0->materials[0], right, b);
  EXPECT_GT(std::abs(a[0] - b[0]), 0.05f * b[0]);
  evalAt(*rt->materials[0], left, a);
  evalAt(*r1->materials[0], left, b);
  EXPECT_NEAR(a[0], b[0], 1e-3f * b[0]);
}

// ---------------------------------------------------------------------------------------------
// Coefficient form = the projection of the wavelength form, every coefficient, for every lobe,
// coloured (RGB upsampled) parameters, textures, fog and the energy fix.

TEST(LegacyScenes, CoefficientFormIsTheProjectedWavelengthForm) {
  struct Case {
    const char* name;
    std::string body;
    bool inside;  // wo inside the object (fog)
  };
  const std::vector<Case> cases = {
      {"lambert", R"(<diffuse><color val="0.2 0.6 0.3"/></diffuse>)", false},
      {"orennayar", R"(<diffuse brdf_type="orennayar"><color val="0.7 0.3 0.2"/><roughness val="0.5"/></diffuse>)", false},
      {"phong", R"(<reflectivity brdf_type="phong"><color val="0.3 0.5 0.9"/><glossiness val="0.6"/></reflectivity>)", false},
      {"torranse_sparrow", R"(<reflectivity brdf_type="torranse_sparrow"><color val="0.9 0.5 0.2"/><glossiness val="0.6"/></reflectivity>)", false},
      {"beckmann", R"(<reflectivity brdf_type="beckmann"><color val="0.4 0.8 0.2"/><glossiness val="0.5"/></reflectivity>)", false},
      {"ggx energy fix", R"(<reflectivity brdf_type="ggx"><color val="0.9 0.6 0.3"/><glossiness val="0.3"/><energy_fix val="1"/></reflectivity>)", false},
      {"trggx", R"(<reflectivity brdf_type="trggx"><color val="0.6 0.6 0.9"/><glossiness val="0.5"/><anisotropy val="0.5" rot="0.1"/></reflectivity>)", false},
      {"plastic (fresnel coat)", R"(<diffuse><color val="0.1 0.2 0.8"/></diffuse><reflectivity brdf_type="phong"><color val="1 1 1"/>
          <glossiness val="0.8"/><fresnel val="1"/><fresnel_ior val="1.5"/></reflectivity>)", false},
      {"translucency", R"(<diffuse><color val="0.3 0.3 0.1"/></diffuse><translucency><color val="0.2 0.7 0.4"/></translucency>)", false},
      {"textured diffuse", R"(<diffuse><color val="0.8 0.4 0.9"><texture id="1" type="texref"/></color></diffuse>)", false},
      {"rough glass with fog", R"(<transparency><color val="0.6 0.9 0.7"/><glossiness val="0.6"/><ior val="1.5"/>
          <fog_color val="0.2 0.8 0.5"/><fog_multiplier val="1.5"/></transparency>)", true},
      {"rough thin glass", R"(<transparency><color val="0.9 0.4 0.6"/><glossiness val="0.7"/><thin_walled val="1"/></transparency>)", false},
  };
  for (const auto& c : cases) {
    GenScene g;
    g.textures = R"(<texture id="1" name="t" loc="t.image4ub" offset="8"/>)";
    g.vfs.files["vfs/t.image4ub"] = image4ub(2, 1, {250, 120, 40, 255, 30, 200, 90, 255});
    g.objects.push_back({quadXY(-1, -1, 1, 1, 0), withId(mat(c.body), 0)});
    auto scene = g.load();
    Material& m = *scene->materials[0];
    auto* cm = dynamic_cast<CoefficientMaterial*>(&m);
    ASSERT_NE(cm, nullptr);
    const int n = 12;
    cm->prepareCoefficients(n);
    ShadingContext sc = test::makeContext(Vec3(0, 0, 1));
    sc.uv = Vec2(0.25f, 0.5f);  // a texel centre (bilinear weights of RGB texels are not linear in the spectrum)
    sc.rayDistance = 0.7f;
    Vec3 wo = normalize(Vec3(0.3f, 0.2f, 0.9f));
    if (c.inside) wo = -wo;
    for (Vec3 wi : {normalize(Vec3(-0.3f, 0.4f, 0.8f)), normalize(Vec3(-0.2f, -0.1f, -0.9f)), normalize(Vec3(-0.6f, 0.1f, 0.5f))}) {
      float lambdas[fourier::kGridCount], out[fourier::kGridCount];
      for (int i = 0; i < fourier::kGridCount; ++i) lambdas[i] = float(fourier::kLambdaMin + i);
      m.eval(sc, wo, wi, nullptr, SpectralQuery{SpectralQuery::Wavelengths, lambdas, fourier::kGridCount}, out);
      fourier::CoeffsD proj = fourier::projectGrid(out, n);
      fourier::Coeffs co;
      const bool any = cm->evalCoefficients(sc, wo, wi, nullptr, co);
      double scale = 0;
      for (int i = 0; i < fourier::kGridCount; ++i) scale = std::max(scale, double(out[i]));
      if (!any) {
        EXPECT_LT(scale, 1e-6) << c.name;
        continue;
      }
      ASSERT_EQ(co.n, n);
      for (int k = 0; k < n; ++k)
        EXPECT_NEAR(co[k], proj[k], 0.01 * scale + 1e-6) << c.name << " coefficient " << k;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Leniency with hydra_material: an unused procedural texture loads silently; one a material uses
// (an unknown exporter file) is one located warning and an error under --strict; a misspelled
// hydra_material parameter is an error naming it.

std::string procTexture(int id, const std::string& cfile) {
  return "<texture id=\"" + std::to_string(id) + "\" name=\"p\" type=\"proc\">\n"
         "  <code file=\"c:/[Hydra]/pluginFiles/ProceduralTextures/" + cfile + "\" main=\"main\" loc=\"data/proc" +
         std::to_string(id) + ".c\">\n"
         "    <generated><return type=\"float4\"/></generated>\n  </code>\n</texture>\n";
}

TEST(LegacyScenes, LeniencyWithHydraMaterial) {
  {
    GenScene g;
    g.textures = procTexture(1, "falloff.c") + procTexture(2, "my_noise.c");
    g.objects.push_back({quadXY(-1, -1, 1, 1, 0), withId(mat("<diffuse><color val=\"0.5 0.5 0.5\"/></diffuse>"), 0)});
    auto s = g.load();
    EXPECT_TRUE(s->warnings.empty()) << s->warnings.front().str();
    EXPECT_NO_THROW(g.load(true));
  }
  {
    GenScene g;
    g.textures = procTexture(2, "my_noise.c");
    g.objects.push_back({quadXY(-1, -1, 1, 1, 0),
                         withId(mat("<diffuse><color val=\"0.5 0.5 0.5\">\n<texture id=\"2\" type=\"texref_proc\"/></color></diffuse>"), 0)});
    auto s = g.load();
    const std::string xml = g.vfs.files["vfs/scene.xml"];
    int line = 1;
    for (size_t i = 0; i < xml.find("<texture id=\"2\" type=\"texref_proc\""); ++i) line += xml[i] == '\n';
    ASSERT_EQ(s->warnings.size(), 1u);
    EXPECT_EQ(s->warnings[0].loc.file, "vfs/scene.xml");
    EXPECT_EQ(s->warnings[0].loc.line, line);
    EXPECT_NE(s->warnings[0].message.find("my_noise.c"), std::string::npos) << s->warnings[0].message;
    try {
      g.load(true);
      FAIL() << "no error under strict";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("vfs/scene.xml:" + std::to_string(line) + ": ", 0), 0u) << e.what();
    }
  }
  {  // transparent shadows with caustics off (HydraCore2) are not implemented: one located warning
     // for a glass under method_caustic none, none for pathtracing or without glass
    for (const char* method : {"none", "pathtracing"})
      for (bool glass : {true, false}) {
        GenScene g;
        g.objects.push_back({sphereMesh(1.0f, 8, 16),
                             withId(mat(glass ? R"(<transparency><color val="1 1 1"/><glossiness val="1"/><ior val="1.5"/></transparency>)"
                                              : R"(<diffuse><color val="0.5 0.5 0.5"/></diffuse>)"),
                                    0)});
        g.extraSettings = std::string("\n<method_caustic>") + method + "</method_caustic>";
        auto s = g.load();
        const bool warn = glass && std::string(method) == "none";
        ASSERT_EQ(s->warnings.size(), warn ? 1u : 0u) << method << " " << glass;
        if (warn) {
          EXPECT_NE(s->warnings[0].message.find("transparent"), std::string::npos) << s->warnings[0].message;
          EXPECT_EQ(s->warnings[0].str().rfind("vfs/scene.xml:", 0), 0u) << s->warnings[0].str();
          EXPECT_THROW(g.load(true), Error);
        }
      }
  }
  {  // emission cast_gi 0 is implemented (EmissionCastGIZeroIsNotSeenAfterADiffuseBounce): no warning
    GenScene g;
    g.objects.push_back({quadXY(-1, -1, 1, 1, 0),
                         withId(mat("<emission><color val=\"1 1 1\"/>\n<cast_gi val=\"0\"/></emission>"), 0)});
    auto s = g.load();
    EXPECT_EQ(s->warnings.size(), 0u);
    EXPECT_NO_THROW(g.load(true));
  }
  {
    GenScene g;
    g.objects.push_back({quadXY(-1, -1, 1, 1, 0),
                         withId(mat("<reflectivity brdf_type=\"ggx\"><color val=\"1 1 1\"/><glosiness val=\"0.5\"/></reflectivity>"), 0)});
    try {
      g.load();
      FAIL() << "a misspelled parameter loaded";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("glosiness"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace hf
