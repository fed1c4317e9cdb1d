// The fourier integrator against the stock wavelength integrators.
#include <gtest/gtest.h>

#include "hydra_core/spectra/color.h"
#include "hydra_core/film/image_metrics.h"
#include "tests/integrators/render_util.h"

using namespace hf;
using namespace hf::test;

// Furnace: for every colour method, framebuffer and M, fourier equals spectral to noise.
TEST(FourierFurnace, EveryMethodAndSizeMatchesSpectral) {
  Vec3 ref = meanRGB(renderScene("scenes/fourier/furnace.xml", "spectral", {}, 32, 32, 64).image, 10, 10, 22, 22);
  for (const char* fb : {"coefficients", "rgb"})
    for (const char* color : {"series", "lut", "zeroth", "mese"})
      for (int n : {1, 2, 4, 12, 32, 64}) {
        std::map<std::string, std::string> p = {
            {"coefficients", std::to_string(n)}, {"color", color}, {"framebuffer", fb}};
        RenderResult r = renderScene("scenes/fourier/furnace.xml", "fourier", p, 32, 32, 64);
        ASSERT_TRUE(allFinite(r.image)) << r.description;
        Vec3 f = meanRGB(r.image, 10, 10, 22, 22);
        for (int c = 0; c < 3; ++c)
          EXPECT_NEAR(f[c] / ref[c], 1.0f, 0.03f) << r.description << " channel " << c;
      }
}

TEST(FourierAnalytic, PointLightInDiffuseSphere) {
  const double expected = (0.5 / M_PI) * (4.0 / 4.0) / (1 - 0.5);
  RenderResult r = renderScene("scenes/fourier/point_in_sphere.xml", "fourier", {{"coefficients", "8"}}, 32, 32, 64);
  double Y = luminance(meanRGB(r.image));
  EXPECT_NEAR(Y / expected, 1.0, 0.02) << r.description;
}

// Scene 2 (sharp lamp peaks, CIE FL12): fourier's colour error against a spec32 reference shrinks
// as M grows (mean per-pixel CIE76 ΔE, the `compare` metric; the spp is fixed, so the error falls
// to the noise floor).
TEST(FourierConvergence, Scene2ColourErrorShrinksWithM) {
  Image ref = renderScene("scenes/fourier/scene2_peaks.xml", "spec32", {}, 24, 24, 512, 5).image;
  std::vector<double> err;
  for (int n : {4, 8, 16, 32}) {
    Image img = renderScene("scenes/fourier/scene2_peaks.xml", "fourier", {{"coefficients", std::to_string(n)}}, 24,
                            24, 64, 6)
                    .image;
    ASSERT_TRUE(allFinite(img));
    err.push_back(compareImages(img, ref, CropRect{}).meanDeltaE);
    std::cout << "M+1 = " << n << ": mean dE76 = " << err.back() << "\n";
  }
  EXPECT_LT(err[1], 0.5 * err[0]);
  EXPECT_LT(err[2], err[1]);
  EXPECT_LT(err[3], err[1]);
}

TEST(FourierErrors, BadParametersAreClearErrors) {
  // Every shipped material has a coefficient form or is rejected by name; an unknown colour
  // method or framebuffer is a parameter error naming the choices.
  try {
    renderScene("scenes/fourier/furnace.xml", "fourier", {{"color", "fancy"}}, 8, 8, 1);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("zeroth"), std::string::npos) << e.what();
  }
  EXPECT_THROW(renderScene("scenes/fourier/furnace.xml", "fourier", {{"coefficients", "65"}}, 8, 8, 1), Error);
}
