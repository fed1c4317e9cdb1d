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

namespace hf {
namespace {

// ---------------------------------------------------------------------------------------------
// Generated geometry.

Mesh sphereMesh(float r, int nTheta = 48, int nPhi = 96) {
  Mesh m;
  for (int i = 0; i <= nTheta; ++i)
    for (int j = 0; j <= nPhi; ++j) {
      const float th = kPi * float(i) / float(nTheta), ph = 2 * kPi * float(j) / float(nPhi);
      Vec3 n(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
      m.positions.push_back(n * r);
      m.normals.push_back(n);
      m.texcoords.push_back(Vec2(float(j) / nPhi, float(i) / nTheta));
    }
  auto id = [&](int i, int j) { return uint32_t(i * (nPhi + 1) + j); };
  for (int i = 0; i < nTheta; ++i)
    for (int j = 0; j < nPhi; ++j) {
      m.indices.insert(m.indices.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.indices.insert(m.indices.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  m.materialIds.assign(m.indices.size() / 3, 0);
  return m;
}

// An axis-aligned box [lo, hi] with outward normals (flat faces), material 0.
Mesh boxMesh(Vec3 lo, Vec3 hi) {
  Mesh m;
  auto face = [&](Vec3 n, Vec3 a, Vec3 b, Vec3 c, Vec3 d) {  // a b c d counter-clockwise seen from outside
    uint32_t k = uint32_t(m.positions.size());
    for (Vec3 p : {a, b, c, d}) {
      m.positions.push_back(p);
      m.normals.push_back(n);
    }
    m.texcoords.insert(m.texcoords.end(), {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)});
    m.indices.insert(m.indices.end(), {k, k + 1, k + 2, k, k + 2, k + 3});
  };
  const float x0 = lo.x, y0 = lo.y, z0 = lo.z, x1 = hi.x, y1 = hi.y, z1 = hi.z;
  face({0, 0, 1}, {x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1});
  face({0, 0, -1}, {x1, y0, z0}, {x0, y0, z0}, {x0, y1, z0}, {x1, y1, z0});
  face({1, 0, 0}, {x1, y0, z1}, {x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1});
  face({-1, 0, 0}, {x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, {x0, y1, z0});
  face({0, 1, 0}, {x0, y1, z1}, {x1, y1, z1}, {x1, y1, z0}, {x0, y1, z0});
  face({0, -1, 0}, {x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1});
  m.materialIds.assign(m.indices.size() / 3, 0);
  return m;
}

// A quad [x0,x1] x [y0,y1] in the plane z, facing +z, uv (0,0) at (x0,y0) .. (1,1) at (x1,y1).
Mesh quadXY(float x0, float y0, float x1, float y1, float z) {
  Mesh m;
  m.positions = {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
  m.normals.assign(4, Vec3(0, 0, 1));
  m.texcoords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.indices = {0, 1, 2, 0, 2, 3};
  m.materialIds = {0, 0};
  return m;
}

// A .image4ub file: w x h RGBA8 texels, row 0 first.
std::string image4ub(int w, int h, const std::vector<uint8_t>& rgba) {
  std::string s(8 + rgba.size(), '\0');
  int32_t wh[2] = {w, h};
  std::memcpy(&s[0], wh, 8);
  std::memcpy(&s[8], rgba.data(), rgba.size());
  return s;
}
// 16 x 1: the left half grey a, the right half grey b (bilinear lookups inside u in [1/32, 15/32]
// and [17/32, 31/32] see one value).
std::string twoTexels(uint8_t a, uint8_t b) {
  std::vector<uint8_t> t;
  for (int x = 0; x < 16; ++x)
    for (int c = 0; c < 4; ++c) t.push_back(c == 3 ? 255 : (x < 8 ? a : b));
  return image4ub(16, 1, t);
}

// ---------------------------------------------------------------------------------------------
// A generated scene: objects (mesh + material XML each), optional sky, camera on +z.

struct Object {
  Mesh mesh;
  std::string material;  // <material id="K" ...> with K = the object's index
};

struct GenScene {
  std::vector<Object> objects;
  std::string textures;   // <texture> entries
  std::string extraLights;
  float sky = 1.0f;       // uniform sky radiance (0: none)
  float fov = 45.0f, camZ = 4.0f;
  int depth = 12;
  test::Vfs vfs;

  std::string xml() {
    std::string mats, geo, inst;
    for (size_t i = 0; i < objects.size(); ++i) {
      const std::string k = std::to_string(i);
      vfs.files["vfs/m" + k + ".vsgf"] = writeVsgf(objects[i].mesh);
      mats += objects[i].material + "\n";
      geo += "<mesh id=\"" + k + "\" name=\"m" + k + "\" type=\"vsgf\" loc=\"m" + k + ".vsgf\"/>\n";
      inst += "<instance id=\"" + k + "\" mesh_id=\"" + k + "\" rmap_id=\"" + k +
              "\" matrix=\"1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\"/>\n";
    }
    std::string remaps = "<remap_lists>";
    for (size_t i = 0; i < objects.size(); ++i)
      remaps += "<remap_list id=\"" + std::to_string(i) + "\" size=\"2\" val=\"0 " + std::to_string(i) + "\"/>";
    remaps += "</remap_lists>\n";
    std::string lights = "<lights_lib>\n";
    if (sky > 0)
      lights += "<light id=\"0\" name=\"sky\" type=\"sky\" shape=\"point\" distribution=\"uniform\" visible=\"1\">"
                "<intensity><color val=\"1 1 1\"><spectrum id=\"0\" type=\"ref\"/></color><multiplier val=\"" +
                std::to_string(sky) + "\"/></intensity></light>\n";
    lights += extraLights + "</lights_lib>\n";
    std::string s = "<?xml version=\"1.0\"?>\n<textures_lib>\n" + textures +
                    "</textures_lib>\n<spectra_lib><spectrum id=\"0\" name=\"flat\" value=\"360 1 830 1\"/></spectra_lib>\n"
                    "<materials_lib>\n" + mats + "</materials_lib>\n<geometry_lib>\n" + geo + "</geometry_lib>\n" + lights +
                    "<cam_lib><camera id=\"0\" name=\"c\" type=\"uvn\"><fov>" + std::to_string(fov) +
                    "</fov><nearClipPlane>0.01</nearClipPlane><farClipPlane>100</farClipPlane><position>0 0 " +
                    std::to_string(camZ) + "</position><look_at>0 0 0</look_at><up>0 1 0</up></camera></cam_lib>\n"
                    "<render_lib><render_settings type=\"HydraModern\" id=\"0\"><width>24</width><height>24</height>"
                    "<trace_depth>" + std::to_string(depth) + "</trace_depth><diff_trace_depth>" + std::to_string(depth) +
                    "</diff_trace_depth><maxRaysPerPixel>16</maxRaysPerPixel>" + extraSettings + "</render_settings></render_lib>\n"
                    "<scenes><scene id=\"0\" name=\"s\">" + remaps + inst;
    if (sky > 0) s += "<instance_light id=\"0\" light_id=\"0\" matrix=\"1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\"/>";
    s += extraInstances + "</scene></scenes>\n";
    return s;
  }
  std::string extraInstances;
  std::string extraSettings;  // more <render_settings> children

  std::unique_ptr<Scene> load(bool strict = false) {
    const std::string x = xml();
    vfs.files["vfs/scene.xml"] = x;
    LoadOptions o = vfs.options();
    o.strict = strict;
    return loadHydraScene("vfs/scene.xml", o);
  }
};

const char* kIntegrators[] = {"spectral", "spec32", "fourier"};

Image render(Scene& scene, const std::string& integrator, int spp, uint64_t seed = 7, int size = 24) {
  std::map<std::string, std::string> params;
  if (integrator == "fourier") params["coefficients"] = "12";
  Image img = test::renderLoaded(scene, integrator, params, size, size, spp, seed).image;
  for (float v : img.data) EXPECT_TRUE(std::isfinite(v));
  return img;
}

float lum(const Image& img, int x0, int y0, int x1, int y1) {
  double s = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const float* p = img.at(x, y);
      s += 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    }
  return float(s / (double(x1 - x0) * (y1 - y0)));
}
// Centre 8x8 (inside the r = 1 sphere's silhouette, r ≈ 7.7 px) over the pixels outside r = 10 px.
float centreOverSky(const Image& img) {
  double k = 0;
  int kc = 0;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x) {
      if ((x - 11.5) * (x - 11.5) + (y - 11.5) * (y - 11.5) < 100.0) continue;
      const float* p = img.at(x, y);
      k += 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
      ++kc;
    }
  return float(lum(img, 8, 8, 16, 16) / (k / kc));
}

std::string mat(const std::string& body, const std::string& extraAttr = "") {
  return "<material id=\"@\" name=\"x\" type=\"hydra_material\"" + extraAttr + ">" + body + "</material>";
}
// Replaces the id placeholder by k.
std::string withId(std::string m, int k) {
  size_t p = m.find("id=\"@\"");
  if (p != std::string::npos) m.replace(p, 6, "id=\"" + std::to_string(k) + "\"");
  return m;
}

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
    return integ->image();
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
