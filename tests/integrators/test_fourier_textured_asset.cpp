// The Fourier path on a real textured asset (scenes/gltf_samples/WaterBottle: the Khronos Water
// Bottle with its four textures, emissive included, reduced to 256²): the automatic M stays small
// while the image stays within the colour target of spec32, and the textures cost no coefficient
// memory per texel.
#include <gtest/gtest.h>

#include <string>

#include "hydra_core/film/image_metrics.h"
#include "hydra_core/spectra/spectral_param.h"
#include "materials/coefficient_material.h"
#include "render_util.h"
#include "scene_io/gltf/gltf_loader.h"

namespace hf {
namespace {

const char* const kWaterBottle = "scenes/gltf_samples/WaterBottle/WaterBottle.glb";

int chosenCoefficients(const Integrator& integ) {
  const std::string d = integ.describe();
  const size_t at = d.find("M+1 = ");
  EXPECT_NE(at, std::string::npos) << d;
  return at == std::string::npos ? -1 : std::stoi(d.substr(at + 6));
}

TEST(FourierTexturedAsset, AutomaticMIsSmallAndTheImageAgreesWithSpec32) {
  setTextureMemoryLog(nullptr);
  auto scene = loadGltfScene(test::scenePath(kWaterBottle));
  const int W = 48, H = 48, spp = 48;
  auto fourier = test::makeIntegrator("fourier", {});
  const RenderOptions opt = test::renderOptions(W, H, spp);
  fourier->prepare(*scene, opt);
  // Every texel of the base colour and emissive textures is looked at, weighted by its area: a few
  // near-black or extreme texels (on this asset at most 0.1 % of a texture's texels miss target_de
  // at the chosen M) do not decide, so the choice stays well below max_coefficients.
  const int n = chosenCoefficients(*fourier);
  EXPECT_GE(n, 8);
  EXPECT_LE(n, 16);
  fourier->render(*scene, opt);
  const Image f = fourier->film().image();
  const Image ref = test::renderLoaded(*scene, "spec32", {}, W, H, 4 * spp, /*seed=*/5).image;
  // The noise floor: spec32 itself at the same samples, another seed.
  const Image spec32 = test::renderLoaded(*scene, "spec32", {}, W, H, spp, /*seed=*/3).image;
  const double dF = compareImages(f, ref, {}).meanDeltaE, floor = compareImages(spec32, ref, {}).meanDeltaE;
  std::printf("water bottle %dx%d: M+1 = %d; mean dE76 against spec32 at %d spp: fourier %.3f, spec32 %.3f (%d spp)\n", W, H,
              n, 4 * spp, dF, floor, spp);
  // Colour agreement within the noise, plus a small bias.
  EXPECT_LT(dF, floor + 0.25);
  // A control: too few coefficients are visibly wrong, so the bound above can fail.
  const Image coarse = test::renderLoaded(*scene, "fourier", {{"coefficients", "3"}}, W, H, spp).image;
  EXPECT_GT(compareImages(coarse, ref, {}).meanDeltaE, floor + 0.5);
}

TEST(FourierTexturedAsset, TexturesCostNoCoefficientMemoryPerTexel) {
  setTextureMemoryLog(nullptr);
  auto scene = loadGltfScene(test::scenePath(kWaterBottle));
  auto fourier = test::makeIntegrator("fourier", {{"coefficients", "12"}});
  fourier->prepare(*scene, test::renderOptions(8, 8, 1));
  size_t texels = 0, coefficientBytes = 0;
  for (const auto& m : scene->materials) {
    auto* cm = dynamic_cast<const CoefficientMaterial*>(m.get());
    if (!cm) continue;
    coefficientBytes += cm->coefficientMemoryBytes();
    for (const SpectralParam& p : cm->spectralParams())
      if (p.hasTexture() && p.texture().texture) texels += size_t(p.texture().texture->width()) * p.texture().texture->height();
  }
  ASSERT_GT(texels, 0u);
  // Coefficient textures held 12 floats (48 bytes) per texel; now the materials hold fixed tables only.
  EXPECT_LT(double(coefficientBytes) / double(texels), 1.0) << coefficientBytes << " bytes for " << texels << " texels";
}

}  // namespace
}  // namespace hf
