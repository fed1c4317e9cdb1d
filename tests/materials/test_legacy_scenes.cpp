// The legacy hydra_material in the renderer, one small generated scene per feature (all files in
// memory: meshes written as .vsgf, textures as .image4ub), rendered in spectral, spec32 and fourier:
//   - white furnace: every lobe alone reflects at most what it receives (≤ 1), lossless glass
//     (smooth, rough, thin) and GGX with the energy fix return all of it (= 1);
//   - fog: a clear slab (ior 1) with fog_color/fog_multiplier transmits exp(−σ d) (Beer–Lambert);
//   - rough transmission at glossiness → 1 renders as smooth glass (and as `dielectric`);
//   - emission: colour × multiplier × texture, tex_apply_mode replace;
//   - opacity: cut-out and smooth (stochastic) masks seen through, skip_shadow;
//   - displacement: height_bump amount, normal_bump invert x / y, swap_xy;
//   - glossiness and anisotropy-rotation textures equal the untextured material at the texel value;
//   - coefficient form = the projection of the wavelength form (every coefficient, every lobe);
//   - leniency with hydra_material (unused / used procedural textures, --strict, misspellings).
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
// Furnace: every lobe alone.

struct FurnaceCase {
  const char* name;
  std::string body;
  float lo, hi;  // expected range of centre / sky
};

std::vector<FurnaceCase> furnaceCases() {
  const std::string refl = R"(<reflectivity brdf_type="%"><color val="1 1 1"/><glossiness val="0.5"/><fresnel val="0"/>
      <fresnel_ior val="1.5"/><extrusion val="maxcolor"/></reflectivity>)";
  auto lobe = [&](const std::string& brdf) {
    std::string s = refl;
    s.replace(s.find('%'), 1, brdf);
    return s;
  };
  const std::string glass = R"(<transparency><color val="1 1 1"/><glossiness val="%"/><ior val="1.5"/>
      <thin_walled val="#"/><fog_color val="1 1 1"/><fog_multiplier val="0"/></transparency>)";
  auto glassOf = [&](const std::string& g, const std::string& thin) {
    std::string s = glass;
    s.replace(s.find('%'), 1, g);
    s.replace(s.find('#'), 1, thin);
    return s;
  };
  return {
      {"lambert", R"(<diffuse brdf_type="lambert"><color val="1 1 1"/></diffuse>)", 0.97f, 1.02f},
      {"orennayar", R"(<diffuse brdf_type="orennayar"><color val="1 1 1"/><roughness val="0.8"/></diffuse>)", 0.5f, 1.02f},
      {"phong", lobe("phong"), 0.5f, 1.02f},
      {"torranse_sparrow", lobe("torranse_sparrow"), 0.5f, 1.02f},
      {"beckmann", lobe("beckmann"), 0.5f, 1.02f},
      {"ggx", lobe("ggx"), 0.5f, 1.02f},
      {"trggx anisotropic", R"(<reflectivity brdf_type="trggx"><color val="1 1 1"/><glossiness val="0.5"/>
          <fresnel val="0"/><anisotropy val="0.7" rot="0.2" flip_axis="0"/></reflectivity>)", 0.5f, 1.02f},
      {"ggx energy_fix", R"(<reflectivity brdf_type="ggx"><color val="1 1 1"/><glossiness val="0.3"/><fresnel val="0"/>
          <energy_fix val="1"/></reflectivity>)", 0.96f, 1.02f},
      {"mirror + fresnel coat on lambert", R"(<diffuse><color val="1 1 1"/></diffuse><reflectivity brdf_type="ggx">
          <color val="1 1 1"/><glossiness val="1"/><fresnel val="1"/><fresnel_ior val="1.5"/></reflectivity>)", 0.96f, 1.02f},
      {"translucency", R"(<diffuse><color val="0 0 0"/></diffuse><translucency><color val="1 1 1"/></translucency>)", 0.2f, 1.02f},
      {"smooth glass", glassOf("1", "0"), 0.97f, 1.03f},
      {"rough glass", glassOf("0.7", "0"), 0.96f, 1.03f},
      {"thin glass", glassOf("1", "1"), 0.97f, 1.03f},
      {"rough thin glass", glassOf("0.8", "1"), 0.97f, 1.03f},
  };
}

TEST(LegacyScenes, FurnaceEveryLobeAtMostOneLosslessGlassExactlyOne) {
  for (const auto& c : furnaceCases()) {
    GenScene g;
    g.objects.push_back({sphereMesh(1.0f), withId(mat(c.body), 0)});
    auto scene = g.load();
    for (const char* integ : kIntegrators) {
      const float v = centreOverSky(render(*scene, integ, 128));
      std::cout << c.name << " " << integ << ": " << v << "\n";
      EXPECT_GE(v, c.lo) << c.name << " " << integ;
      EXPECT_LE(v, c.hi) << c.name << " " << integ;
    }
  }
}

// A furnace whose background is an emissive hydra_material that no light represents (the corpus's
// furnaces: <emission> with cast_gi 0 and a black sky): the automatic M must count that emission
// as a light spectrum. It saw no light at all and chose M+1 = 2, which turned the grey background
// 5.8 dE76 away from spec32; now the background (camera rays on the emitter: no noise) agrees.
TEST(LegacyScenes, AutomaticMCountsEmissiveMaterials) {
  GenScene g;
  g.sky = 0;
  g.objects.push_back({sphereMesh(1.0f), withId(mat(R"(<diffuse brdf_type="lambert"><color val="0.8 0.8 0.8"/></diffuse>)"), 0)});
  g.objects.push_back({sphereMesh(12.0f, 12, 24),
                       withId(mat(R"(<emission><color val="0.5 0.5 0.5"/><cast_gi val="0"/></emission>)"), 1)});
  auto scene = g.load();
  auto run = [&](const std::string& integrator, std::string* describe) {
    auto integ = IntegratorRegistry::instance().create("integrator", integrator, SourceLoc{"test", 0}, ParamSet{});
    RenderOptions opt;
    opt.width = opt.height = 24;
    opt.spp = 4;
    integ->prepare(*scene, opt);
    integ->render(*scene, opt);
    if (describe) *describe = integ->describe();
    return integ->film().image();
  };
  std::string d;
  const Image f = run("fourier", &d);
  const Image s = run("spec32", nullptr);
  EXPECT_EQ(d.find("M+1 = 2 "), std::string::npos) << d;
  CropRect corner;
  corner.enabled = true;
  corner.x1 = corner.y1 = 3;  // background only
  const double de = compareImages(f, s, corner).meanDeltaE;
  std::cout << d << "\nbackground fourier vs spec32: dE76 " << de << "\n";
  EXPECT_LT(de, 1.0);
}

// ---------------------------------------------------------------------------------------------
// Lossless glass in a white furnace, smooth and rough (up to glossiness 0, alpha 1), in a sky and
// in an emissive enclosure with cast_gi = 0 (the corpus's furnace scenes: glass sees the emitter
// through specular and glossy chains, a diffuse surface does not): the centre of the sphere over
// the background is 1 within 4 standard errors of the 64 centre pixels (independent samples) and
// 1.5 % (the bilinear albedo table of the rough lobe, rough_transmission.h). Before the albedo
// compensation the sphere at glossiness 0 rendered at about 0.6 of the background.

struct RatioStat {
  double mean = 0, se = 0;
};
RatioStat centreRatioStat(const Image& img) {
  double k = 0;
  int kc = 0;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x) {
      if ((x - 11.5) * (x - 11.5) + (y - 11.5) * (y - 11.5) < 100.0) continue;
      k += lum(img, x, y, x + 1, y + 1);
      ++kc;
    }
  const double bg = k / kc;
  double s = 0, s2 = 0;
  for (int y = 8; y < 16; ++y)
    for (int x = 8; x < 16; ++x) {
      const double v = lum(img, x, y, x + 1, y + 1) / bg;
      s += v;
      s2 += v * v;
    }
  RatioStat r;
  r.mean = s / 64;
  r.se = std::sqrt(std::max(0.0, s2 / 64 - r.mean * r.mean) / 63);
  return r;
}

const char* kEnclosure = R"(<material id="1" name="wall" type="hydra_material"><emission><color val="1 1 1"/>
    <cast_gi val="0"/></emission></material>)";

TEST(LegacyScenes, LosslessGlassDisappearsInAWhiteFurnaceAtEveryRoughness) {
  struct Case {
    const char* name;
    std::string body;
  };
  const std::string glass = R"(<transparency><color val="1 1 1"/><glossiness val="%"/><ior val="1.5"/>
      <thin_walled val="#"/></transparency>)";
  auto glassOf = [&](const std::string& g, const std::string& thin) {
    std::string s = glass;
    s.replace(s.find('%'), 1, g);
    s.replace(s.find('#'), 1, thin);
    return s;
  };
  const std::vector<Case> cases = {
      {"smooth glass", glassOf("1", "0")},
      {"rough glass g=0.6", glassOf("0.6", "0")},
      {"rough glass g=0.3", glassOf("0.3", "0")},
      {"rough glass g=0", glassOf("0", "0")},
      {"rough thin glass g=0", glassOf("0", "1")},
      {"glass with a fresnel reflection, g=0.2", glassOf("0.2", "0") + R"(<reflectivity brdf_type="ggx"><color val="1 1 1"/>
          <glossiness val="0.2"/><fresnel val="1"/><fresnel_ior val="1.5"/><energy_fix val="1"/></reflectivity>)"},
  };
  for (const auto& c : cases)
    for (bool enclosure : {false, true}) {
      GenScene g;
      g.depth = 64;
      g.objects.push_back({sphereMesh(1.0f), withId(mat(c.body), 0)});
      if (enclosure) {
        g.sky = 0;
        g.objects.push_back({boxMesh(Vec3(-8.0f), Vec3(8.0f)), kEnclosure});
      }
      auto scene = g.load();
      for (const char* integ : kIntegrators) {
        const RatioStat r = centreRatioStat(render(*scene, integ, 256));
        std::cout << c.name << (enclosure ? " (emissive box, cast_gi 0) " : " (sky) ") << integ << ": " << r.mean
                  << " +- " << r.se << "\n";
        EXPECT_NEAR(r.mean, 1.0, 4 * r.se + 0.015) << c.name << " " << integ << (enclosure ? " box" : " sky");
      }
    }
}

// cast_gi = 0: an emissive enclosure lights a white Lambert sphere (a furnace, = 1) only with
// cast_gi 1; with 0 the sphere is black while the camera still sees the walls.
TEST(LegacyScenes, EmissionCastGIZeroIsNotSeenAfterADiffuseBounce) {
  for (const char* castGI : {"1", "0"}) {
    GenScene g;
    g.depth = 32;
    g.sky = 0;
    g.objects.push_back({sphereMesh(1.0f), withId(mat(R"(<diffuse brdf_type="lambert"><color val="1 1 1"/></diffuse>)"), 0)});
    g.objects.push_back({boxMesh(Vec3(-8.0f), Vec3(8.0f)),
                         std::string(R"(<material id="1" name="wall" type="hydra_material"><emission><color val="1 1 1"/><cast_gi val=")") +
                             castGI + R"("/></emission></material>)"});
    auto scene = g.load(true);  // strict: nothing unsupported
    for (const char* integ : kIntegrators) {
      const Image img = render(*scene, integ, 64);
      const float bg = lum(img, 0, 0, 3, 3);
      EXPECT_NEAR(bg, 1.0f, 0.02f) << integ;  // (spectral: 4 wavelengths of an upsampled white)
      const float v = centreOverSky(img);
      if (castGI[0] == '1') EXPECT_NEAR(v, 1.0f, 0.03f) << integ;
      else EXPECT_EQ(v, 0.0f) << integ;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Fog: a slab of clear glass (ior 1: no refraction, no Fresnel) of thickness d seen face-on in a
// uniform sky transmits exp(−σ d), σ = (1 − fog_color) · fog_multiplier (HydraCore2).

TEST(LegacyScenes, FogIsBeerLambertThroughASlab) {
  struct Case {
    float fog, mult, d;
  };
  for (Case c : {Case{0.5f, 2.0f, 0.5f}, Case{0.2f, 1.0f, 1.0f}, Case{0.9f, 3.0f, 0.8f}}) {
    GenScene g;
    g.fov = 20;
    g.objects.push_back({boxMesh(Vec3(-3, -3, -c.d / 2), Vec3(3, 3, c.d / 2)),
                         withId(mat("<transparency><color val=\"1 1 1\"/><glossiness val=\"1\"/><ior val=\"1\"/>"
                                    "<fog_color val=\"" + std::to_string(c.fog) + " " + std::to_string(c.fog) + " " +
                                    std::to_string(c.fog) + "\"/><fog_multiplier val=\"" + std::to_string(c.mult) +
                                    "\"/></transparency>"), 0)});
    auto scene = g.load();
    GenScene clear;  // the same sky without the slab
    clear.fov = 20;
    clear.objects.push_back({quadXY(100, 100, 101, 101, -50), withId(mat("<diffuse><color val=\"0 0 0\"/></diffuse>"), 0)});
    auto sky = clear.load();
    const double expected = std::exp(-(1.0 - c.fog) * c.mult * c.d);
    for (const char* integ : kIntegrators) {
      const float v = lum(render(*scene, integ, 16), 8, 8, 16, 16) / lum(render(*sky, integ, 16), 8, 8, 16, 16);
      std::cout << "fog " << c.fog << " x" << c.mult << " d=" << c.d << " " << integ << ": " << v << " (analytic "
                << expected << ")\n";
      EXPECT_NEAR(v, expected, 0.01 * expected) << integ;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Rough transmission at glossiness → 1 renders as smooth glass: a glass sphere (written as the
// exporter writes glass: a Fresnel reflectivity and a transparency of the same glossiness) in front
// of a half-bright emissive wall, glossiness 0.96 (GGX α = 0.0016, the rough code path) against
// glossiness 1 (smooth) over the whole image; glossiness 0.5 differs (the test can fail). Near
// normal incidence (the centre) glossiness 1 is `dielectric`: HydraCore2's transmission has no
// Fresnel factor of its own, the Fresnel blend of the reflectivity supplies it.

float meanAbsDiff(const Image& a, const Image& b) {
  double s = 0;
  for (size_t i = 0; i < a.data.size(); ++i) s += std::abs(a.data[i] - b.data[i]);
  return float(s / a.data.size());
}

TEST(LegacyScenes, RoughTransmissionAtGlossinessOneIsSmoothGlass) {
  auto sceneWith = [](const std::string& sphereMat) {
    auto g = std::make_unique<GenScene>();
    g->sky = 0;
    g->objects.push_back({sphereMesh(1.0f), withId(sphereMat, 0)});
    g->objects.push_back({quadXY(0, -4, 4, 4, -3),
                          withId(mat("<emission><color val=\"1 1 1\"/><multiplier val=\"1\"/></emission>"), 1)});
    return g;
  };
  auto glass = [](const std::string& gl) {
    return mat("<reflectivity brdf_type=\"ggx\"><color val=\"1 1 1\"/><glossiness val=\"" + gl +
               "\"/><fresnel val=\"1\"/><fresnel_ior val=\"1.5\"/></reflectivity><transparency><color val=\"1 1 1\"/>"
               "<glossiness val=\"" + gl + "\"/><ior val=\"1.5\"/></transparency>");
  };
  auto g1 = sceneWith(glass("1")), g96 = sceneWith(glass("0.96")), g5 = sceneWith(glass("0.5"));
  auto gd = sceneWith("<material id=\"@\" name=\"d\" type=\"dielectric\"><int_ior val=\"1.5\"/><ext_ior val=\"1\"/></material>");
  auto s1 = g1->load(), s96 = g96->load(), s5 = g5->load(), sd = gd->load();
  for (const char* integ : kIntegrators) {
    Image i1 = render(*s1, integ, 64, 11), i1b = render(*s1, integ, 64, 12);
    const float noise = meanAbsDiff(i1, i1b);
    const float d96 = meanAbsDiff(i1, render(*s96, integ, 64, 12));
    const float d5 = meanAbsDiff(i1, render(*s5, integ, 64, 12));
    const float c1 = lum(i1, 9, 8, 15, 16), cd = lum(render(*sd, integ, 64, 12), 9, 8, 15, 16);
    std::cout << integ << ": noise " << noise << ", g=0.96 " << d96 << ", g=0.5 " << d5 << "; centre " << c1
              << " dielectric " << cd << "\n";
    EXPECT_LT(d96, 1.3f * noise + 0.004f) << integ;
    EXPECT_GT(d5, 2.0f * noise + 0.01f) << integ;
    EXPECT_NEAR(c1, cd, 0.015f * cd) << integ;
  }
}

}  // namespace
}  // namespace hf
