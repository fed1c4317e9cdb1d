// Dielectric, plastic, blend, gltf and thin_film in the renderer: white-furnace scenes (scenes/fourier/furnace.xml with the
// sphere's material replaced). A lossless object in a uniform sky of radiance 1 is invisible:
// every pixel is 1 at every wavelength. This checks the η² radiance convention of `dielectric`
// (radiance is η² inside and 1 again outside), dispersion (hero collapse in the fourier
// integrator, secondary termination in spectral) and the lossless transparent thin film, in the
// wavelength and the coefficient integrators.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "hydra_core/spectra/color.h"
#include "scene_io/hydra/hydra_loader.h"
#include "hydra_core/render/integrator.h"
#include "hydra_core/render/scene.h"
#include "tests/integrators/render_util.h"

namespace hf {
namespace {

std::string furnaceWith(const std::string& material) {
  return test::withMaterials(test::sourceText("scenes/fourier/furnace.xml"), material);
}

// Mean linear RGB of the central pixels (inside the sphere's silhouette) divided by that of the
// pixels outside the silhouette (the sky seen directly: the sRGB of a flat spectrum is not (1,1,1)).
Vec3 renderCentre(const std::string& xml, const std::string& integrator, const std::map<std::string, std::string>& params,
                  int spp, uint64_t* rejected = nullptr) {
  const std::string path = std::string(HF_SOURCE_DIR) + "/scenes/fourier/transport_furnace_virtual.xml";
  LoadOptions lo;
  lo.readFile = [&](const std::string& p) -> std::optional<std::string> {
    if (p == path) return xml;
    return std::nullopt;
  };
  auto scene = loadHydraScene(path, lo);
  const Image img = test::renderLoaded(*scene, integrator, params, 24, 24, spp, 3).image;
  double s[3] = {0, 0, 0};
  int cnt = 0;
  for (int y = 8; y < 16; ++y)
    for (int x = 8; x < 16; ++x) {
      for (int c = 0; c < 3; ++c) {
        EXPECT_TRUE(std::isfinite(img.at(x, y)[c]));
        s[c] += img.at(x, y)[c];
      }
      ++cnt;
    }
  double k[3] = {0, 0, 0};
  int kc = 0;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x) {
      if ((x - 11.5) * (x - 11.5) + (y - 11.5) * (y - 11.5) < 10.0 * 10.0) continue;  // the sphere is r ≈ 7.7 px
      for (int c = 0; c < 3; ++c) k[c] += img.at(x, y)[c];
      ++kc;
    }
  return Vec3(float(s[0] / cnt / (k[0] / kc)), float(s[1] / cnt / (k[1] / kc)), float(s[2] / cnt / (k[2] / kc)));
}

const char* kGlass = R"(<material id="0" name="glass" type="dielectric"><int_ior val="1.5"/><ext_ior val="1"/></material>)";
const char* kBubble = R"(<material id="0" name="bubble" type="thin_film"><alpha val="0.0001"/><eta val="1.5"/><k val="0"/>
  <transparent val="1"/><layers><layer><thickness val="450"/><eta val="1.33"/></layer></layers></material>)";

struct IntegratorRun {
  const char* integrator;
  std::map<std::string, std::string> params;
};

TEST(TransportRender, LosslessObjectsVanishInTheFurnace) {
  std::vector<IntegratorRun> runs = {{"spectral", {}}, {"fourier", {{"coefficients", "12"}}}};
  struct Mat {
    const char* name;
    std::string xml;
    double tol;
  };
  std::vector<Mat> mats = {{"glass", furnaceWith(kGlass), 0.02},
                           {"dispersive glass", test::dispersiveFurnace(), 0.03},
                           {"thin-film bubble", furnaceWith(kBubble), 0.02}};
  for (const auto& m : mats)
    for (const auto& r : runs) {
      Vec3 c = renderCentre(m.xml, r.integrator, r.params, 256);
      std::cout << m.name << " " << r.integrator << ": " << c.x << " " << c.y << " " << c.z << "\n";
      for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(c[ch], 1.0f, m.tol) << m.name << " " << r.integrator << " ch " << ch;
    }
}

}  // namespace
}  // namespace hf
