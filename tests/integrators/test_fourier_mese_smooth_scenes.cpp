// color=mese on the shipped smooth-lamp scenes (docs/fourier.md, "MESE on smooth spectra"): at the
// automatic M, MESE's image mean is within 1 % per channel of spec32's and of the zeroth colour's of
// the same film, and its mean ΔE76 no more than 1.1 × the zeroth colour's; with a fixed M at which
// MESE is biased (CIE A, M+1 = 12) the render summary warns.
#include <gtest/gtest.h>

#include <cstdio>

#include "hydra_core/film/image_metrics.h"
#include "tests/integrators/render_util.h"

using namespace hf;
using namespace hf::test;

namespace {

struct Render {
  Image image;
  std::string description;
  std::vector<std::string> summary;
};

Render render(const Scene& scene, const std::map<std::string, std::string>& params, int w, int h, int spp,
              uint64_t seed) {
  auto integ = makeIntegrator("fourier", params);
  const RenderOptions opt = renderOptions(w, h, spp, seed);
  integ->prepare(scene, opt);
  integ->render(scene, opt);
  return {integ->film().image(), integ->describe(), integ->summary()};
}


}  // namespace

// Image mean per channel: MESE / spec32 within 1 % + two standard errors (from 4 seeds of the
// fourier render and 2 seeds of the reference); MESE / zeroth of the same film within 1 % (the same
// samples: no noise tolerance); mean ΔE76 against the reference ≤ 1.1 × the zeroth colour's.
TEST(FourierMeseSmoothScenes, ImageMeanAtTheAutomaticM) {
  const int W = 32, H = 32, spp = 128, refSpp = 384;
  for (const char* name : {"scenes/fourier/a_colorchecker.xml", "scenes/fourier/led_colorchecker.xml"}) {
    auto scene = loadScene(name);
    RenderResult ref1 = renderLoaded(*scene, "spec32", {}, W, H, refSpp, 101);
    RenderResult ref2 = renderLoaded(*scene, "spec32", {}, W, H, refSpp, 102);
    const Vec3 r1 = meanRGB(ref1.image), r2 = meanRGB(ref2.image), ref = (r1 + r2) * 0.5f;
    std::vector<double> ratio[3], sameFilm[3], dm, dz;
    std::string description;
    for (uint64_t seed = 1; seed <= 4; ++seed) {
      const Render m = render(*scene, {{"color", "mese"}}, W, H, spp, seed);
      const Render z = render(*scene, {{"color", "zeroth"}}, W, H, spp, seed);
      description = m.description;
      for (const std::string& l : m.summary) EXPECT_EQ(l.find("WARNING"), std::string::npos) << name << ": " << l;
      const Vec3 mm = meanRGB(m.image), mz = meanRGB(z.image);
      for (int c = 0; c < 3; ++c) ratio[c].push_back(mm[c] / ref[c]), sameFilm[c].push_back(mm[c] / mz[c]);
      dm.push_back(compareImages(m.image, ref1.image, CropRect{}).meanDeltaE);
      dz.push_back(compareImages(z.image, ref1.image, CropRect{}).meanDeltaE);
    }
    std::printf("%s (%s), %dx%d %d spp, 4 seeds, spec32 %d spp x 2:\n", name, description.c_str(), W, H, spp, refSpp);
    for (int c = 0; c < 3; ++c) {
      // The reference's own noise: half the difference of its two seeds is its standard error.
      const double refErr = 0.5 * std::abs(r1[c] - r2[c]) / ref[c];
      const double tol = 0.01 + 2 * std::sqrt(stdErr(ratio[c]) * stdErr(ratio[c]) + refErr * refErr);
      std::printf("  channel %c: MESE / spec32 %.4f +- %.4f (reference +- %.4f), MESE / zeroth (same film) %.4f\n",
                  "RGB"[c], meanOf(ratio[c]), stdErr(ratio[c]), refErr, meanOf(sameFilm[c]));
      EXPECT_LE(std::abs(meanOf(ratio[c]) - 1), tol) << name << " channel " << c;
      for (double v : sameFilm[c]) EXPECT_LE(std::abs(v - 1), 0.01) << name << " channel " << c;
    }
    std::printf("  mean dE76 vs spec32: MESE %.3f, zeroth %.3f\n", meanOf(dm), meanOf(dz));
    EXPECT_LE(meanOf(dm), 1.1 * meanOf(dz)) << name;
  }
}

// A fixed M at which MESE is biased on the scene's spectra (CIE A, M+1 = 12, the zeroth colour's
// automatic choice): the blue image mean is 2-4 % above the zeroth colour's of the same film, and
// the summary says so; the automatic M for color=mese is larger than the zeroth colour's.
TEST(FourierMeseSmoothScenes, FixedMWhereMeseIsBiasedWarns) {
  auto scene = loadScene("scenes/fourier/a_colorchecker.xml");
  const Render m = render(*scene, {{"color", "mese"}, {"coefficients", "12"}}, 32, 32, 16, 1);
  const Render z = render(*scene, {{"color", "zeroth"}, {"coefficients", "12"}}, 32, 32, 16, 1);
  const double blue = meanRGB(m.image)[2] / meanRGB(z.image)[2];
  std::string warning;
  for (const std::string& l : m.summary)
    if (l.rfind("mese check", 0) == 0) warning = l;
  std::printf("CIE A at M+1 = 12: blue MESE / zeroth %.4f; %s\n", blue, warning.c_str());
  EXPECT_GT(blue, 1.02);
  EXPECT_LT(blue, 1.04);
  EXPECT_NE(warning.find("WARNING"), std::string::npos);
  EXPECT_NE(warning.find("M+1 = 12"), std::string::npos);
  const Render zAuto = render(*scene, {{"color", "zeroth"}}, 8, 8, 1, 1);
  const Render mAuto = render(*scene, {{"color", "mese"}}, 8, 8, 1, 1);
  EXPECT_NE(zAuto.description.find("M+1 = 12 "), std::string::npos) << zAuto.description;
  EXPECT_EQ(mAuto.description.find("M+1 = 12 "), std::string::npos) << mAuto.description;
  for (const std::string& l : mAuto.summary) EXPECT_EQ(l.rfind("mese check", 0), std::string::npos) << l;
}
