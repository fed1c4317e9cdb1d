// Image writing (atomic), reading, and the compare metrics.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hydra_core/spectra/color.h"
#include "hydra_core/film/image.h"
#include "scene_io/image/image_files.h"
#include "scene_io/image/output_files.h"
#include "hydra_core/film/image_metrics.h"
#include "tests/core/temp_dir.h"

using namespace hf;
namespace fs = std::filesystem;

namespace {
fs::path tmpDir() {
  static const fs::path d = test::processTempDir("hf_test_image");
  return d;
}
std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
Image ramp(int w, int h, int c) {
  Image img(w, h, c);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < c; ++k) img.at(x, y)[k] = 0.1f * k + 0.01f * x + 0.02f * y;
  return img;
}
size_t countTempFiles(const fs::path& dir) {
  size_t n = 0;
  for (auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) ++n;
  return n;
}
}  // namespace

TEST(Image, ExrRoundTripWithNamesAndAttributes) {
  Image img = ramp(5, 3, 4);
  img.channelNames = {"c0", "c1", "c2", "c3"};
  img.attributes = {{"hf:representation", "fourier"}, {"hf:lambda", "360-830"}};
  img.at(1, 1)[0] = NAN;  // never written as NaN
  std::string p = (tmpDir() / "a.exr").string();
  writeImage(p, img);
  Image r = readImage(p);
  ASSERT_EQ(r.width, 5);
  ASSERT_EQ(r.height, 3);
  ASSERT_EQ(r.channels, 4);
  EXPECT_EQ(r.channelNames, img.channelNames);
  EXPECT_FLOAT_EQ(r.at(4, 2)[3], img.at(4, 2)[3]);
  EXPECT_FLOAT_EQ(r.at(2, 1)[1], img.at(2, 1)[1]);
  EXPECT_EQ(r.at(1, 1)[0], 0.0f);
  int found = 0;
  for (auto& kv : r.attributes)
    if ((kv.first == "hf:representation" && kv.second == "fourier") || (kv.first == "hf:lambda" && kv.second == "360-830"))
      ++found;
  EXPECT_EQ(found, 2);
  EXPECT_EQ(countTempFiles(tmpDir()), 0u);
}

TEST(Image, PngIsSRGBEncodedAndClamped) {
  Image img(2, 1, 3);
  img.at(0, 0)[0] = 0.214041f;  // sRGB 0.5
  img.at(0, 0)[1] = 5.0f;       // clamped to 1
  img.at(0, 0)[2] = -1.0f;      // clamped to 0
  img.at(1, 0)[0] = INFINITY;   // not finite -> 0
  std::string p = (tmpDir() / "b.png").string();
  writeImage(p, img);
  Image r = readImage(p);  // decoded back to linear
  ASSERT_EQ(r.channels, 3);
  EXPECT_NEAR(r.at(0, 0)[0], 0.214041f, 0.003f);
  EXPECT_FLOAT_EQ(r.at(0, 0)[1], 1.0f);
  EXPECT_FLOAT_EQ(r.at(0, 0)[2], 0.0f);
  EXPECT_FLOAT_EQ(r.at(1, 0)[0], 0.0f);
  writeImage((tmpDir() / "b.jpg").string(), img);
  writeImage((tmpDir() / "b.bmp").string(), img);
  EXPECT_TRUE(fs::exists(tmpDir() / "b.jpg"));
  EXPECT_TRUE(fs::exists(tmpDir() / "b.bmp"));
}

TEST(Image, FailedWriteLeavesExistingFileUntouched) {
  std::string p = (tmpDir() / "keep.png").string();
  writeImage(p, ramp(4, 4, 3));
  const std::string before = slurp(p);
  ASSERT_FALSE(before.empty());
  // 1. Invalid image: rejected before anything is written.
  Image bad(4, 4, 3);
  bad.data.resize(5);
  EXPECT_THROW(writeImage(p, bad), Error);
  // 2. An image the writer rejects (no channels).
  try {
    writeImage(p, Image(8, 8, 0));
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
  EXPECT_EQ(slurp(p), before);
  EXPECT_EQ(countTempFiles(tmpDir()), 0u);
  // 3. The final rename fails (the target is a non-empty directory): the temp file is removed.
  fs::path dirTarget = tmpDir() / "dir.exr";
  fs::create_directories(dirTarget / "child");
  EXPECT_THROW(writeImage(dirTarget.string(), ramp(2, 2, 3)), Error);
  EXPECT_TRUE(fs::is_directory(dirTarget));
  EXPECT_EQ(countTempFiles(tmpDir()), 0u);
  // 4. Unknown format and missing folder.
  EXPECT_THROW(writeImage((tmpDir() / "x.tiffy").string(), ramp(2, 2, 3)), Error);
  EXPECT_THROW(writeImage((tmpDir() / "no/such/dir/x.exr").string(), ramp(2, 2, 3)), Error);
  EXPECT_EQ(slurp(p), before);
  // A successful write replaces it.
  writeImage(p, ramp(8, 8, 3));
  EXPECT_NE(slurp(p), before);
  EXPECT_EQ(readImage(p).width, 8);
}

TEST(Image, ReadErrors) {
  EXPECT_THROW(readImage((tmpDir() / "missing.exr").string()), Error);
  std::ofstream((tmpDir() / "junk.exr").string()) << "not an image";
  EXPECT_THROW(readImage((tmpDir() / "junk.exr").string()), Error);
}

TEST(Compare, Metrics) {
  Image a(4, 2, 3), b(4, 2, 3);
  for (float& v : a.data) v = 0.5f;
  b = a;
  CompareResult same = compareImages(a, b, CropRect{});
  EXPECT_EQ(same.meanDeltaE, 0.0);
  EXPECT_EQ(same.maxDeltaE, 0.0);
  EXPECT_EQ(same.rmse, 0.0);
  EXPECT_TRUE(std::isinf(same.psnr));
  // One channel of one pixel off by 0.1: MSE = 0.01 / (8 * 3).
  b.at(1, 1)[0] = 0.6f;
  CompareResult r = compareImages(a, b, CropRect{});
  double mse = 0.01 / 24.0;
  EXPECT_NEAR(r.rmse, std::sqrt(mse), 1e-6);
  EXPECT_NEAR(r.psnr, 10 * std::log10(1.0 / mse), 1e-3);
  float e = deltaE76(xyzToLab(linearSRGBToXYZ(Vec3(0.5f))), xyzToLab(linearSRGBToXYZ(Vec3(0.6f, 0.5f, 0.5f))));
  EXPECT_NEAR(r.maxDeltaE, e, 1e-4);
  EXPECT_NEAR(r.meanDeltaE, e / 8.0, 1e-4);
  EXPECT_EQ(r.maxX, 1);
  EXPECT_EQ(r.maxY, 1);
  // Values are clamped to [0,1] before comparing.
  Image c = a, d = a;
  c.at(0, 0)[1] = 3.0f;
  d.at(0, 0)[1] = 1.0f;
  EXPECT_EQ(compareImages(c, d, CropRect{}).rmse, 0.0);
  // Crop excludes the differing pixel.
  CompareResult cr = compareImages(a, b, CropRect{true, 2, 0, 4, 2});
  EXPECT_EQ(cr.maxDeltaE, 0.0);
  EXPECT_EQ(cr.pixels, 4u);
  // Errors: size mismatch, bad crop, too few channels.
  Image s(3, 2, 3);
  EXPECT_THROW(compareImages(a, s, CropRect{}), Error);
  EXPECT_THROW(compareImages(a, b, CropRect{true, 3, 0, 2, 2}), Error);
  EXPECT_THROW(compareImages(a, b, CropRect{true, 0, 0, 5, 2}), Error);
  Image g(4, 2, 1);
  EXPECT_THROW(compareImages(a, g, CropRect{}), Error);
}

TEST(Compare, HeatmapRamp) {
  Image dE(4, 1, 1);
  dE.data = {0.0f, 5.0f, 10.0f, NAN};
  Image h = deltaEHeatmap(dE, 10.0f);
  ASSERT_EQ(h.channels, 3);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(h.at(0, 0)[c], 0.0f);  // 0: black
  EXPECT_NEAR(h.at(1, 0)[1], 1.0f, 1e-6);                          // middle: green
  EXPECT_NEAR(h.at(1, 0)[2], srgbDecode(0.5f), 1e-6);              // half-way from cyan to green
  EXPECT_EQ(h.at(1, 0)[0], 0.0f);
  EXPECT_NEAR(h.at(2, 0)[0], 1.0f, 1e-6);                          // max: red
  EXPECT_NEAR(h.at(2, 0)[1], 0.0f, 1e-6);
  EXPECT_NEAR(h.at(3, 0)[0], 1.0f, 1e-6);  // not finite: red
  // Written as PNG, the ramp colours come back (sRGB round trip).
  std::string p = (tmpDir() / "heat.png").string();
  writeImage(p, h);
  Image r = readImage(p);
  EXPECT_NEAR(srgbEncode(r.at(1, 0)[2]), 0.5f, 0.003f);
}

// Several outputs together (scene_io/image/output_files.h): one that cannot be written (a directory of
// that name, an unknown format, a failing writer) leaves every existing target byte-identical and
// no temporary file behind; otherwise all are replaced.
TEST(OutputFiles, AllOrNothing) {
  const fs::path d = tmpDir() / "outset";
  fs::remove_all(d);
  fs::create_directories(d);
  const std::string a = (d / "a.exr").string(), b = (d / "b.png").string(), c = (d / "c.bin").string();
  writeImage(a, ramp(4, 4, 3));
  writeImage(b, ramp(4, 4, 3));
  const std::string beforeA = slurp(a), beforeB = slurp(b);
  auto unchanged = [&] {
    EXPECT_EQ(slurp(a), beforeA);
    EXPECT_EQ(slurp(b), beforeB);
    EXPECT_FALSE(fs::exists(c));
    EXPECT_EQ(countTempFiles(d), 0u);
  };
  // A directory where the last output should go.
  fs::create_directories(d / "blocked.exr");
  {
    OutputFiles o;
    o.addImage(a, ramp(8, 8, 3));
    o.addBytes(c, "xyz");
    EXPECT_THROW(o.addImage((d / "blocked.exr").string(), ramp(8, 8, 3)), Error);
  }
  unchanged();
  // A writer that fails after others were written.
  {
    OutputFiles o;
    o.addImage(a, ramp(8, 8, 3));
    o.addBytes(c, "xyz");
    EXPECT_THROW(o.addWith(b, [](const std::string&) { fail("the plotter failed"); }), Error);
    EXPECT_THROW(o.commit(), Error) << "a set with a failed output cannot be committed";
  }
  unchanged();
  // Destroyed without commit: discarded.
  {
    OutputFiles o;
    o.addImage(a, ramp(8, 8, 3));
  }
  unchanged();
  // The commit itself fails at the second rename (the target became a directory after the add):
  // the first target is restored.
  {
    OutputFiles o;
    o.addImage(a, ramp(8, 8, 3));
    o.addImage((d / "late.exr").string(), ramp(8, 8, 3));
    fs::create_directories(d / "late.exr" / "child");
    // The message names the target that could not be replaced (a folder now: its backup link or
    // copy fails first); it is made before the set is discarded (a use after free before, found by
    // the sanitizer build).
    try {
      o.commit();
      ADD_FAILURE() << "the commit must fail";
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind((d / "late.exr").string() + ": cannot ", 0), 0u) << m;
    }
  }
  unchanged();
  // Success replaces all.
  {
    OutputFiles o;
    o.addImage(a, ramp(8, 8, 3));
    o.addImage(b, ramp(8, 8, 3));
    o.addBytes(c, "xyz");
    EXPECT_EQ(o.commit().size(), 3u);
  }
  EXPECT_NE(slurp(a), beforeA);
  EXPECT_NE(slurp(b), beforeB);
  EXPECT_EQ(slurp(c), "xyz");
  EXPECT_EQ(readImage(a).width, 8);
  EXPECT_EQ(countTempFiles(d), 0u);
}
