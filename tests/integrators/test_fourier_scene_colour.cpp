// Colour accuracy of the fourier integrator on whole scenes, against spec32 references:
//   * MESE on a lamp of narrow emission lines (the spectra MESE is meant for) is never black and is
//     as accurate as the zeroth colour; its per-pixel / per-sample counts add up over progressive
//     passes and are reproduced by converting the coefficient EXR;
//   * on a smooth lamp (CIE A, ColorChecker walls) fourier is no less accurate than spec32 at the
//     same spp (statistics over seeds);
//   * the automatic M accounts for textured reflectances (a saturated colour-chart texture).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include <unistd.h>

#include "hydra_core/spectra/color.h"
#include "hydra_core/film/image_metrics.h"
#include "integrators/fourier_common.h"
#include "scene_io/image/output_files.h"
#include "tests/integrators/render_util.h"

using namespace hf;
using namespace hf::test;

namespace {

// The counts of the "mese ..." summary line: {total, exact, shrunk, fallback, empty}.
struct Counts {
  unsigned long long total = 0, exact = 0, shrunk = 0, fallback = 0, empty = 0;
  std::string what;
  bool operator==(const Counts& o) const {
    return total == o.total && exact == o.exact && shrunk == o.shrunk && fallback == o.fallback && empty == o.empty;
  }
};
Counts parseMese(const std::vector<std::string>& summary) {
  Counts c;
  for (const std::string& l : summary) {
    if (l.rfind("mese ", 0) != 0) continue;
    char what[32] = {0};
    double beta = 0;
    int got = std::sscanf(l.c_str(),
                          "mese %llu %31[a-z]: %llu exact, %llu with moments shrunk toward the uniform spectrum "
                          "(largest beta %lf), %llu linear (zeroth) fallback, %llu without energy",
                          &c.total, what, &c.exact, &c.shrunk, &beta, &c.fallback, &c.empty);
    EXPECT_EQ(got, 7) << l;
    c.what = what;
  }
  return c;
}


Vec3 lab(const Vec3& rgb) {
  Vec3 xyz = linearSRGBToXYZ(rgb);
  const double w[3] = {0.95047, 1.0, 1.08883};
  auto f = [](double t) { return t > 216.0 / 24389.0 ? std::cbrt(t) : (24389.0 / 27.0 * t + 16) / 116.0; };
  const double fx = f(xyz.x / w[0]), fy = f(xyz.y / w[1]), fz = f(xyz.z / w[2]);
  return Vec3(float(116 * fy - 16), float(500 * (fx - fy)), float(200 * (fy - fz)));
}

}  // namespace

// The Cornell box lit by three Gaussian emission lines (σ = 1.5 nm; the automatic M+1 is 32, the
// moments of most pixels are not positive definite): MESE shrinks them toward the uniform spectrum
// and is within 1.5x the zeroth colour's ΔE against spec32; never a black or non-finite pixel.
TEST(FourierSceneColour, MeseOnLineLampIsAsAccurateAsZeroth) {
  const char* scene = "scenes/fourier/lines_lamp.xml";
  const int W = 32, H = 32;
  Image ref = renderScene(scene, "spec32", {}, W, H, 1024, 77).image;
  RenderResult zeroth = renderScene(scene, "fourier", {{"color", "zeroth"}}, W, H, 64, 3);
  RenderResult mese = renderScene(scene, "fourier", {{"color", "mese"}}, W, H, 64, 3);
  ASSERT_TRUE(allFinite(mese.image));
  const double dz = compareImages(zeroth.image, ref, CropRect{}).meanDeltaE;
  const double dm = compareImages(mese.image, ref, CropRect{}).meanDeltaE;
  std::printf("lines lamp %dx%d 64 spp vs spec32 1024 spp: mean dE76 zeroth %.3f, mese %.3f (%s)\n", W, H, dz, dm,
              mese.description.c_str());
  EXPECT_LE(dm, 1.5 * dz);
  const Vec3 mz = meanRGB(zeroth.image), mm = meanRGB(mese.image), mr = meanRGB(ref);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(mm[c] / mr[c], 1.0, 0.05) << "channel " << c;
    EXPECT_NEAR(mz[c] / mr[c], 1.0, 0.05) << "channel " << c;
  }
  // No black pixel where the zeroth image has light.
  int black = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      if (luminance(Vec3(zeroth.image.at(x, y)[0], zeroth.image.at(x, y)[1], zeroth.image.at(x, y)[2])) > 1e-3 &&
          luminance(Vec3(mese.image.at(x, y)[0], mese.image.at(x, y)[1], mese.image.at(x, y)[2])) <= 0)
        ++black;
  EXPECT_EQ(black, 0);
  // Per-sample MESE (framebuffer=rgb) is biased (a non-linear map of one-sample vectors): measured
  // here, documented in docs/integrators.md ("Per-sample MESE"), warned about when chosen.
  for (int spp : {16, 64}) {
    RenderResult ps = renderScene(scene, "fourier", {{"color", "mese"}, {"framebuffer", "rgb"}}, W, H, spp, 3);
    ASSERT_TRUE(allFinite(ps.image));
    const double ratio = luminance(meanRGB(ps.image)) / luminance(mr);
    std::printf("per-sample MESE %d spp: image mean Y / spec32 = %.4f, mean dE76 %.3f\n", spp, ratio,
                compareImages(ps.image, ref, CropRect{}).meanDeltaE);
    EXPECT_GT(ratio, 0.5);
  }
  auto perSample = makeIntegrator("fourier", {{"color", "mese"}, {"framebuffer", "rgb"}});
  ASSERT_EQ(perSample->warnings().size(), 1u);
  EXPECT_NE(perSample->warnings()[0].find("biased"), std::string::npos);
  EXPECT_TRUE(makeIntegrator("fourier", {{"color", "mese"}})->warnings().empty());
}

// The MESE counts of the summary: per pixel (coefficient framebuffer) they describe the conversion
// of the whole film whatever the passes, and `convert --color mese` of the coefficient EXR
// reproduces them; per sample (framebuffer=rgb) they add up over the passes to every sample.
TEST(FourierSceneColour, MeseCountsSurviveProgressivePassesAndConvert) {
  LoadOptions lo;
  auto scene = loadHydraScene(scenePath("scenes/fourier/lines_lamp.xml"), lo);
  RenderOptions opt;
  opt.width = 16;
  opt.height = 12;
  opt.spp = 8;
  opt.seed = 5;
  const unsigned long long P = 16 * 12;
  for (const char* fb : {"coefficients", "rgb"}) {
    auto one = makeIntegrator("fourier", {{"color", "mese"}, {"framebuffer", fb}});
    one->prepare(*scene, opt);
    one->render(*scene, opt);
    const Counts c1 = parseMese(one->summary());

    auto several = makeIntegrator("fourier", {{"color", "mese"}, {"framebuffer", fb}});
    several->prepare(*scene, opt);
    several->startFilm(opt);
    several->addSamples(*scene, opt, 0, 1);
    several->addSamples(*scene, opt, 1, 3);
    several->film().finish();  // a checkpoint: counts so far
    const Counts cMid = parseMese(several->summary());
    several->addSamples(*scene, opt, 3, 8);
    several->film().finish();
    const Counts c3 = parseMese(several->summary());

    if (std::string(fb) == "coefficients") {
      EXPECT_EQ(c1.what, "pixels");
      EXPECT_EQ(c1.total, P);
      EXPECT_EQ(cMid.total, P);
      EXPECT_GT(c1.shrunk, P / 2) << "the line lamp's moments need shrinkage";
    } else {
      EXPECT_EQ(c1.what, "samples");
      EXPECT_EQ(c1.total, P * 8);
      EXPECT_EQ(cMid.total, P * 3);
      EXPECT_GT(c1.shrunk, 0u);
    }
    EXPECT_EQ(c1.exact + c1.shrunk + c1.fallback + c1.empty, c1.total);
    EXPECT_TRUE(c1 == c3) << fb << ": one pass " << c1.total << "/" << c1.shrunk << "/" << c1.fallback << ", three "
                          << c3.total << "/" << c3.shrunk << "/" << c3.fallback;

    if (std::string(fb) == "coefficients") {
      // The coefficient EXR converted again: the same pixels, the same counts.
      auto dir = std::filesystem::temp_directory_path() / ("hf_mese_counts_" + std::to_string(::getpid()));
      std::filesystem::create_directories(dir);
      auto w = makeIntegrator("fourier", {{"color", "mese"}, {"write_coefficients", "true"}});
      w->prepare(*scene, opt);
      w->render(*scene, opt);
      const std::vector<std::string> paths = writeExtraOutputs(w->film(), (dir / "m.exr").string());
      ASSERT_FALSE(paths.empty());
      ParamSet none;
      FourierSetup setup(none);
      fourier::MeseCounts mc;
      Image img = setup.framebufferToRGB(readCoefficientImage((dir / "m.coeffs.exr").string()),
                                         fourier::ColorMethod::Mese, 1.0f, &mc);
      EXPECT_EQ(mc.total(), P);
      EXPECT_EQ(mc.shrunk, c1.shrunk);
      EXPECT_EQ(mc.fallback, c1.fallback);
      EXPECT_EQ(mc.empty, c1.empty);
      Image direct = w->film().image();
      ASSERT_EQ(img.data.size(), direct.data.size());
      EXPECT_EQ(img.data, direct.data) << "convert reproduces the render bit for bit";
      std::filesystem::remove_all(dir);
    }
  }
}

// CIE A lamp, ColorChecker walls (a smooth lamp, smooth reflectances): fourier's mean ΔE against a
// high-spp spec32 reference is no higher than spec32's own at the same spp (4 seeds each; the
// tolerance is two standard errors of the difference). Before Russian roulette followed the
// maximum of the throughput spectrum it was 15% higher (docs/integrators.md, "Russian roulette").
TEST(FourierSceneColour, SmoothLampNoLessAccurateThanSpec32) {
  const char* scene = "scenes/fourier/a_colorchecker.xml";
  const int W = 32, H = 32, spp = 16;
  Image ref = renderScene(scene, "spec32", {}, W, H, 2048, 987).image;
  std::vector<double> ef, es;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    ef.push_back(compareImages(renderScene(scene, "fourier", {}, W, H, spp, seed).image, ref, CropRect{}).meanDeltaE);
    es.push_back(compareImages(renderScene(scene, "spec32", {}, W, H, spp, seed).image, ref, CropRect{}).meanDeltaE);
  }
  const double mf = meanOf(ef), ms = meanOf(es);
  const double tol = 2 * std::sqrt(stdErr(ef) * stdErr(ef) + stdErr(es) * stdErr(es));
  std::printf("CIE A ColorChecker %dx%d %d spp, 4 seeds: mean dE76 fourier %.3f +- %.3f, spec32 %.3f +- %.3f\n", W, H,
              spp, mf, stdErr(ef), ms, stdErr(es));
  EXPECT_LE(mf, ms + tol + 0.01 * ms);
}

// A diffuse quad with a saturated 4x4 sRGB colour chart under a white sky: the automatic M must see
// the texture's texels (it chose M+1 = 8 from the sky and the texture's mean before, patch ΔE up to
// 8.6). Every patch within target_de = 1 (+ noise) of spec32, no channel more negative than spec32's.
TEST(FourierSceneColour, AutomaticMAccountsForTexturedReflectances) {
  const char* scene = "scenes/fourier/chart_texture.xml";
  const int W = 64, H = 64;
  Image ref = renderScene(scene, "spec32", {}, W, H, 256, 11).image;
  RenderResult autoM = renderScene(scene, "fourier", {}, W, H, 64, 12);
  RenderResult eight = renderScene(scene, "fourier", {{"coefficients", "8"}}, W, H, 64, 12);
  std::printf("chart texture: %s\n", autoM.description.c_str());
  EXPECT_EQ(autoM.description.find("M+1 = 8 "), std::string::npos) << autoM.description;
  double worstAuto = 0, worst8 = 0;
  float minChannel = 1, minRef = 1;
  for (int py = 0; py < 4; ++py)
    for (int px = 0; px < 4; ++px) {
      const int x0 = px * 16 + 3, y0 = py * 16 + 3, x1 = x0 + 10, y1 = y0 + 10;
      const Vec3 r = lab(meanRGB(ref, x0, y0, x1, y1));
      const Vec3 a = meanRGB(autoM.image, x0, y0, x1, y1);
      const Vec3 rr = meanRGB(ref, x0, y0, x1, y1);
      for (int c = 0; c < 3; ++c) minChannel = std::min(minChannel, a[c]), minRef = std::min(minRef, rr[c]);
      worstAuto = std::max(worstAuto, double(length(lab(a) - r)));
      worst8 = std::max(worst8, double(length(lab(meanRGB(eight.image, x0, y0, x1, y1)) - r)));
    }
  std::printf("chart texture: worst patch dE76 automatic %.3f, M+1 = 8 %.3f; smallest channel %.4f (spec32 %.4f)\n",
              worstAuto, worst8, minChannel, minRef);
  EXPECT_LE(worstAuto, 1.3);
  EXPECT_GT(worst8, 3.0) << "the scene no longer tests anything: M+1 = 8 is good enough on it";
  // Saturated primaries sit on the sRGB gamut's edge: spec32 itself gives channels of about -0.002.
  EXPECT_GE(minChannel, std::min(minRef, 0.0f) - 1e-3f);
}
