// The fourier integrator's product folding (integrators/fourier_products.h: deferred emitters,
// one throughput product shared by next-event estimation and the BSDF sample, constant camera
// throughput, and for an RGB framebuffer the colour matrix folded with each emitter's product)
// renders the same image as computing every product as written (fold_products=false), to float
// rounding: the coefficient framebuffer stays exact.
//
// With max_depth = 2 no Russian roulette happens, so both renders follow the same paths and every
// pixel must agree to rounding. With the default depth the roulette compares the throughput's mean
// against a random number, and a last-bit difference may flip a rare decision: there the image
// mean must agree to rounding and all but a handful of pixels to rounding.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include "scene_io/hydra/hydra_loader.h"
#include "hydra_core/render/integrator.h"
#include "tests/integrators/render_util.h"

namespace hf {
namespace {

std::string slurp(const std::string& rel) {
  std::ifstream f(std::string(HF_SOURCE_DIR) + "/" + rel);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Renders `rel` (or, when xml is given, that text in its place) at 24×20, 4 spp.
Image renderWith(const std::string& rel, const std::string& sceneDir, const std::string& xml,
                 std::map<std::string, std::string> params, bool fold, std::string* desc = nullptr) {
  const std::string path = std::string(HF_SOURCE_DIR) + "/" + rel;
  LoadOptions lo;
  if (!sceneDir.empty()) lo.sceneDir = std::string(HF_SOURCE_DIR) + "/" + sceneDir;
  std::string tex;  // a 2×2 RGBA8 .image4ub (8-byte header: width, height)
  {
    const int32_t wh[2] = {2, 2};
    const unsigned char px[16] = {255, 40, 40, 255, 40, 255, 40, 255, 40, 40, 255, 255, 200, 200, 200, 255};
    tex.assign(reinterpret_cast<const char*>(wh), 8);
    tex.append(reinterpret_cast<const char*>(px), 16);
  }
  lo.readFile = [&](const std::string& p) -> std::optional<std::string> {
    if (!xml.empty() && p == path) return xml;
    if (p.size() >= 20 && p.substr(p.size() - 20) == "virtual_sky.image4ub") return tex;
    return std::nullopt;
  };
  auto scene = loadHydraScene(path, lo);
  params["fold_products"] = fold ? "true" : "false";
  ParamSet ps;
  for (const auto& [k, v] : params) ps.set(k, v, SourceLoc{"test", 0});
  auto integ = IntegratorRegistry::instance().create("integrator", "fourier", SourceLoc{"test", 0}, ps);
  ps.checkUnused("integrator 'fourier'");
  RenderOptions opt;
  opt.width = 24;
  opt.height = 20;
  opt.spp = 4;
  opt.seed = 5;
  integ->prepare(*scene, opt);
  integ->render(*scene, opt);
  if (desc) *desc = integ->describe();
  return integ->film().image();
}

struct Agreement {
  double meanRel = 0;   // |mean(a) − mean(b)| / mean(b), worst channel
  int outside = 0;      // channel values differing by more than the tolerance
  double worst = 0;     // worst |a − b| / scale
};
Agreement agreement(const Image& a, const Image& b) {
  Agreement r;
  EXPECT_EQ(a.data.size(), b.data.size());
  double sa[3] = {}, sb[3] = {};
  const size_t px = size_t(a.width) * a.height;
  for (size_t i = 0; i < px; ++i)
    for (int c = 0; c < 3; ++c) sa[c] += a.data[i * a.channels + c], sb[c] += b.data[i * b.channels + c];
  double scale = 0;
  for (int c = 0; c < 3; ++c) {
    scale = std::max(scale, std::fabs(sb[c]) / double(px));
    if (sb[c] != 0) r.meanRel = std::max(r.meanRel, std::fabs(sa[c] - sb[c]) / std::fabs(sb[c]));
  }
  for (size_t i = 0; i < px; ++i)
    for (int c = 0; c < 3; ++c) {
      const double x = a.data[i * a.channels + c], y = b.data[i * b.channels + c];
      const double d = std::fabs(x - y) / std::max(std::fabs(y), scale);
      r.worst = std::max(r.worst, d);
      if (d > 2e-5) ++r.outside;
    }
  return r;
}

void expectSameImage(const std::string& rel, const std::string& sceneDir, const std::string& xml,
                     const std::map<std::string, std::string>& params, const std::string& what) {
  std::string d1, d2;
  Image folded = renderWith(rel, sceneDir, xml, params, true, &d1);
  Image direct = renderWith(rel, sceneDir, xml, params, false, &d2);
  ASSERT_TRUE(test::allFinite(folded)) << what;
  ASSERT_NE(d1, d2);  // the description says which one ran
  double lum = 0;
  for (float v : direct.data) lum += std::fabs(v);
  ASSERT_GT(lum, 0) << what << ": black image (nothing compared)";
  Agreement g = agreement(folded, direct);
  EXPECT_LT(g.meanRel, 1e-5) << what << " (" << d1 << ")";
  EXPECT_EQ(g.outside, 0) << what << ": worst relative difference " << g.worst;
}

const std::map<std::string, std::string> kShallow = {{"max_depth", "2"}};

std::map<std::string, std::string> with(std::map<std::string, std::string> m, const std::string& k, const std::string& v) {
  m[k] = v;
  return m;
}

TEST(FourierProducts, CoefficientFramebufferIsExact) {
  // One untextured area light, diffuse ColorChecker walls (the shared throughput product).
  expectSameImage("scenes/fourier/scene2_peaks.xml", "", "", kShallow, "scene2");
  // Three lamps of different spectra (three deferred emitters per path).
  expectSameImage("scenes/fourier/scene1_lamps.xml", "", "", with(kShallow, "coefficients", "16"), "scene1");
  // Two lamps of different peaked spectra, Lambert walls and a rough gold sphere (shared and
  // unshared throughput products in one path).
  expectSameImage("scenes/fourier/scene3_fl10_rgb_led.xml", "", "", kShallow, "scene3");
  // Rough conductors (direction-dependent spectra: no sharing) under an area light and a sky.
  expectSameImage("scenes/materials/fresnel_spheres_fl11.xml", "", "", with(kShallow, "coefficients", "12"),
                  "fresnel spheres");
  // Legacy hydra_material with textures, a sky and an area light (HydraCore3's scene).
  expectSameImage("scenes/hydracore3/test_035/statex_00001.xml", "scenes/hydracore3/test_035", "",
                  with(kShallow, "coefficients", "9"), "test_035");
}

TEST(FourierProducts, RgbFramebufferFoldedColourIsExact) {
  for (const char* m : {"zeroth", "series", "lut"}) {
    auto p = with(with(kShallow, "framebuffer", "rgb"), "color", m);
    expectSameImage("scenes/fourier/scene2_peaks.xml", "", "", p, std::string("scene2 rgb ") + m);
    expectSameImage("scenes/fourier/scene1_lamps.xml", "", "", with(p, "coefficients", "16"),
                    std::string("scene1 rgb ") + m);
  }
  expectSameImage("scenes/fourier/scene3_fl10_rgb_led.xml", "", "",
                  with(with(kShallow, "framebuffer", "rgb"), "color", "series"), "scene3 rgb series");
  // MESE is not linear: the emitters' products are taken at the splat.
  expectSameImage("scenes/fourier/scene2_peaks.xml", "", "",
                  with(with(kShallow, "framebuffer", "rgb"), "color", "mese"), "scene2 rgb mese");
}

// More emitters than the per-path slots (the oldest slot is multiplied out early), a textured
// (deferred-impossible) sky, and paths that collapse to one wavelength (dispersion).
TEST(FourierProducts, ManyLightsTexturedSkyAndDispersion) {
  std::string s = slurp("scenes/fourier/scene2_peaks.xml");
  {
    // Six copies of the lamp at different places and powers: six emitters.
    const size_t a = s.find("<light id=\"0\""), b = s.find("</light>", a) + 8;
    ASSERT_NE(a, std::string::npos);
    const std::string light = s.substr(a, b - a);
    std::string lights;
    std::string inst;
    for (int i = 0; i < 6; ++i) {
      std::string l = light;
      l.replace(l.find("id=\"0\""), 6, "id=\"" + std::to_string(i) + "\"");
      const size_t m = l.find("<multiplier val=\"16\"");
      l.replace(m, 20, "<multiplier val=\"" + std::to_string(4 + 3 * i) + "\"");
      l.replace(l.find("half_length=\"1\""), 15, "half_length=\"0.3\"");
      l.replace(l.find("half_width=\"1\""), 14, "half_width=\"0.3\"");
      lights += l + "\n";
      inst += "<instance_light id=\"" + std::to_string(i) + "\" light_id=\"" + std::to_string(i) +
              "\" matrix=\"1 0 0 " + std::to_string(-2.5 + i) + " 0 1 0 3.95 0 0 1 " + std::to_string(i % 2 - 0.5) +
              " 0 0 0 1\" lgroup_id=\"-1\" />\n";
    }
    std::string six = s.substr(0, a) + lights + s.substr(b);
    const size_t i0 = six.find("<instance_light"), i1 = six.find("/>", i0) + 2;
    six = six.substr(0, i0) + inst + six.substr(i1);
    expectSameImage("scenes/fourier/scene2_peaks.xml", "", six, kShallow, "six lights");
    expectSameImage("scenes/fourier/scene2_peaks.xml", "", six, with(kShallow, "framebuffer", "rgb"),
                    "six lights rgb");
  }
  std::string f = slurp("scenes/fourier/furnace.xml");
  {
    // A lat-long textured sky (coefficient texture: products at the hit, no deferral).
    std::string t = f;
    t.replace(t.find("<textures_lib>\n</textures_lib>"), 30,
              "<textures_lib>\n<texture id=\"0\" name=\"sky\" loc=\"virtual_sky.image4ub\" offset=\"8\" bytesize=\"16\" "
              "width=\"2\" height=\"2\" channels=\"4\" dl=\"0\" />\n</textures_lib>");
    const size_t c = t.find("<spectrum id=\"0\" type=\"ref\" />", t.find("<lights_lib>"));
    t.replace(c, 30, "<texture id=\"0\" type=\"texref\" />");
    std::string d;
    expectSameImage("scenes/fourier/furnace.xml", "", t, with(kShallow, "coefficients", "12"), "textured sky");
  }
  {
    // A dispersive glass sphere: paths collapse to their hero wavelength after the first refraction.
    const std::string g = test::withMaterials(f, test::kFlintMaterial, test::kFlintIorSpectrum);
    expectSameImage("scenes/fourier/furnace.xml", "", g, {{"coefficients", "12"}, {"max_depth", "4"}},
                    "dispersive glass");
  }
}

// Default depth (Russian roulette on): the same image up to a few flipped roulette decisions.
TEST(FourierProducts, DefaultDepthAgreesUpToRareRouletteFlips) {
  Image folded = renderWith("scenes/fourier/scene2_peaks.xml", "", "", {}, true);
  Image direct = renderWith("scenes/fourier/scene2_peaks.xml", "", "", {}, false);
  Agreement g = agreement(folded, direct);
  EXPECT_LT(g.meanRel, 2e-3);
  EXPECT_LE(g.outside, 6) << "of " << 3 * folded.width * folded.height << " values; worst " << g.worst;
}

}  // namespace
}  // namespace hf
