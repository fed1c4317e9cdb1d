// The coefficient EXR (docs/coefficient-exr.md) as an exchange format: a fourier render, its
// <out>.coeffs.exr and the colour converted back from that file agree bit for bit for every M+1 and
// every colour method; channels are read by name (OpenEXR stores them alphabetically: the older
// names c0, c1, c10, c11, ..., c2 read correctly too); a missing, duplicated or extra channel, a
// wrong header and a non-finite value are refused naming the channel; the <out>.spectral.exr reads
// back through the spectral texture loader band for band.
#include <gtest/gtest.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <limits>

#include "scene_io/hydra/hydra_loader.h"
#include "hydra_core/film/image.h"
#include "scene_io/image/image_files.h"
#include "hydra_core/render/integrator.h"
#include "hydra_core/shading/spectral_texture.h"
#include "integrators/fourier_common.h"
#include "scene_io/image/output_files.h"
#include "tests/integrators/render_util.h"
#include "scene_io/image/spectral_texture_files.h"

using namespace hf;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag) {
    path = fs::temp_directory_path() / ("hf_coeff_exr_" + tag + "_" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string operator/(const std::string& f) const { return (path / f).string(); }
};

// What the convert command does with a coefficient EXR.
Image convertFile(const std::string& path, const std::string& method) {
  ParamSet none;
  FourierSetup setup(none);
  return setup.framebufferToRGB(readCoefficientImage(path), parseColorMethod(method), 1.0f);
}

std::string errorOf(const std::string& path) {
  try {
    readCoefficientExr(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// A w x h coefficient image whose pixel p, coefficient k holds 0.01 (k + 1) + 0.001 p.
Image coefficientFixture(int n, int w = 3, int h = 2) {
  Image img(w, h, n);
  for (int k = 0; k < n; ++k) img.channelNames.push_back(coefficientChannelName(k));
  for (int p = 0; p < w * h; ++p)
    for (int k = 0; k < n; ++k) img.data[size_t(p) * n + k] = 0.01f * (k + 1) + 0.001f * p;
  img.attributes = {{kCoeffAttrConvention, kCoeffConventionP},
                    {kCoeffAttrRange, "360 830"},
                    {kCoeffAttrCount, std::to_string(n)}};
  return img;
}

// The fixture with channel `drop` removed and/or extra channels added (name, value).
Image withChannels(const Image& src, int drop, const std::vector<std::pair<std::string, float>>& extra) {
  const int n = src.channels - (drop >= 0 ? 1 : 0) + int(extra.size());
  Image img(src.width, src.height, n);
  img.attributes = src.attributes;
  for (int c = 0; c < src.channels; ++c)
    if (c != drop) img.channelNames.push_back(src.channelNames[c]);
  for (const auto& e : extra) img.channelNames.push_back(e.first);
  for (int p = 0; p < src.width * src.height; ++p) {
    int o = 0;
    for (int c = 0; c < src.channels; ++c)
      if (c != drop) img.data[size_t(p) * n + o++] = src.data[size_t(p) * src.channels + c];
    for (const auto& e : extra) img.data[size_t(p) * n + o++] = e.second;
  }
  return img;
}

}  // namespace

TEST(CoefficientExr, ChannelNamesSortAlphabeticallyAsNumerically) {
  std::vector<std::string> names;
  for (int k = 0; k < fourier::kMaxCoeffs; ++k) names.push_back(coefficientChannelName(k));
  EXPECT_EQ(names[0], "c00");
  EXPECT_EQ(names[7], "c07");
  EXPECT_EQ(names[63], "c63");
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  for (int k = 0; k < fourier::kMaxCoeffs; ++k) {
    EXPECT_EQ(parseCoefficientChannel(names[k]), k);
    EXPECT_EQ(parseCoefficientChannel("c" + std::to_string(k)), k);  // the older names
  }
  for (const char* bad : {"c", "R", "c-1", "c1a", "C01", "c0000", "S0.550nm"}) EXPECT_EQ(parseCoefficientChannel(bad), -1) << bad;
}

// The issue's case and every size: render -> <out>.coeffs.exr -> colour (what `convert` does) is
// the render's own image, bit for bit, for M+1 = 1..64 and every colour method; the file's channels
// are listed in numeric order; the coefficients read back are the ones written.
TEST(CoefficientExr, RenderWriteConvertRoundTripIsBitIdenticalForEveryMAndMethod) {
  TempDir dir("roundtrip");
  setTextureMemoryLog(nullptr);
  auto scene = test::loadScene("scenes/fourier/scene2_peaks.xml");
  const RenderOptions opt = test::renderOptions(5, 4, 2, 3);
  int checked = 0;
  for (int n = 1; n <= fourier::kMaxCoeffs; ++n)
    for (const char* method : {"zeroth", "series", "lut", "mese"}) {
      ParamSet ps;
      ps.set("coefficients", std::to_string(n), SourceLoc{"test", 0});
      ps.set("color", method, SourceLoc{"test", 0});
      ps.set("write_coefficients", "true", SourceLoc{"test", 0});
      auto integ = IntegratorRegistry::instance().create("integrator", "fourier", SourceLoc{"test", 0}, ps);
      integ->prepare(*scene, opt);
      integ->render(*scene, opt);
      Image rendered = integ->film().image();
      const std::string out = dir / "f.exr";
      std::vector<std::string> files = writeExtraOutputs(integ->film(), out);
      ASSERT_EQ(files.size(), 2u);
      const std::string coeffs = dir / "f.coeffs.exr";
      ASSERT_EQ(files[0], coeffs);
      Image raw = readImage(coeffs);
      ASSERT_EQ(raw.channels, n);
      for (int k = 0; k < n; ++k) ASSERT_EQ(raw.channelNames[k], coefficientChannelName(k)) << "M+1 = " << n;
      Image converted = convertFile(coeffs, method);
      ASSERT_EQ(converted.data.size(), rendered.data.size());
      size_t differ = 0;
      for (size_t i = 0; i < rendered.data.size(); ++i) differ += rendered.data[i] != converted.data[i];
      EXPECT_EQ(differ, 0u) << "M+1 = " << n << ", colour " << method << ": " << differ << " of "
                            << rendered.data.size() << " values differ";
      // The image has colour (the check would be empty on a black image).
      double sum = 0;
      for (float v : rendered.data) sum += std::abs(v);
      EXPECT_GT(sum, 0.0) << n << " " << method;
      ++checked;
    }
  EXPECT_EQ(checked, 4 * fourier::kMaxCoeffs);
}

TEST(CoefficientExr, OlderUnpaddedNamesReadInNumericOrder) {
  TempDir dir("oldnames");
  const int n = 21;
  Image img = coefficientFixture(n);
  for (int k = 0; k < n; ++k) img.channelNames[k] = "c" + std::to_string(k);  // c0 .. c20
  writeImage(dir / "old.exr", img);
  EXPECT_EQ(readImage(dir / "old.exr").channelNames[2], "c10");  // stored alphabetically
  auto fb = readCoefficientImage(dir / "old.exr");
  ASSERT_EQ(fb.size(), n);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      fourier::Coeffs c = fb.pixel(x, y);
      for (int k = 0; k < n; ++k) EXPECT_EQ(c.c[k], img.at(x, y)[k]) << "coefficient " << k;
    }
  // Without the header's M+1 the count comes from the channels.
  img.attributes.clear();
  writeImage(dir / "noheader.exr", img);
  EXPECT_EQ(readCoefficientImage(dir / "noheader.exr").size(), n);
}

TEST(CoefficientExr, MissingDuplicatedOrExtraChannelsAreRefusedByName) {
  TempDir dir("bad");
  const Image good = coefficientFixture(12);
  auto check = [&](const std::string& file, const Image& img, std::vector<std::string> mustName) {
    writeImage(dir / file, img);
    const std::string e = errorOf(dir / file);
    EXPECT_NE(e.find(file), std::string::npos) << e;  // the file is named
    for (const auto& s : mustName) EXPECT_NE(e.find(s), std::string::npos) << file << ": '" << s << "' in: " << e;
  };
  writeImage(dir / "good.exr", good);
  EXPECT_EQ(readCoefficientImage(dir / "good.exr").size(), 12);
  check("missing.exr", withChannels(good, 5, {}), {"'c05'", "missing"});
  check("missing_last.exr", withChannels(good, 11, {}), {"'c11'", "missing"});
  Image noHeader = withChannels(good, 3, {});
  noHeader.attributes.clear();
  check("missing_noheader.exr", noHeader, {"'c03'", "missing"});
  check("duplicate.exr", withChannels(good, -1, {{"c7", 0.5f}}), {"'c07'", "'c7'", "both"});
  check("extra_index.exr", withChannels(good, -1, {{"c12", 0.5f}}), {"'c12'", "M+1 = 12"});
  check("extra_other.exr", withChannels(good, -1, {{"A", 1.0f}}), {"'A'"});
  check("beyond.exr", withChannels(good, -1, {{"c64", 1.0f}}), {"'c64'"});
  Image conv = good;
  conv.attributes[0].second = "H: HydraCore3's convention";
  check("convention.exr", conv, {"convention P", "H: HydraCore3"});
  Image range = good;
  range.attributes[1].second = "380 780";
  check("range.exr", range, {"380 780"});
  Image count = good;
  count.attributes[2].second = "0";
  check("count.exr", count, {"'0'"});
  // A NaN (writeImage never writes one: the file is written through OIIO directly).
  {
    Image nan = good;
    nan.data[4 * 12 + 6] = std::numeric_limits<float>::quiet_NaN();  // pixel (1, 1), c06
    auto out = OIIO::ImageOutput::create("openexr");
    OIIO::ImageSpec spec(nan.width, nan.height, nan.channels, OIIO::TypeDesc::FLOAT);
    spec.channelnames = nan.channelNames;
    for (const auto& kv : nan.attributes) spec.attribute(kv.first, kv.second);
    ASSERT_TRUE(out->open(dir / "nan.exr", spec));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, nan.data.data()));
    out->close();
    const std::string e = errorOf(dir / "nan.exr");
    EXPECT_NE(e.find("'c06'"), std::string::npos) << e;
    EXPECT_NE(e.find("(1, 1)"), std::string::npos) << e;
  }
  // An RGB render is not a coefficient image.
  Image rgb(2, 2, 3);
  rgb.channelNames = {"R", "G", "B"};
  check("rgb.exr", rgb, {"'R'"});
}

// <out>.spectral.exr: its bands (S0.360nm .. S0.830nm) read back through the spectral texture
// loader in wavelength order and equal the series of the written coefficients.
TEST(CoefficientExr, SpectralExrReadsBackBandForBand) {
  TempDir dir("spectral");
  setTextureMemoryLog(nullptr);
  LoadOptions lo;
  auto scene = loadHydraScene(test::scenePath("scenes/fourier/scene2_peaks.xml"), lo);
  ParamSet ps;
  ps.set("coefficients", "21", SourceLoc{"test", 0});
  ps.set("write_coefficients", "true", SourceLoc{"test", 0});
  auto integ = IntegratorRegistry::instance().create("integrator", "fourier", SourceLoc{"test", 0}, ps);
  RenderOptions opt;
  opt.width = 4;
  opt.height = 3;
  opt.spp = 2;
  integ->prepare(*scene, opt);
  integ->render(*scene, opt);
  writeExtraOutputs(integ->film(), dir / "s.exr");
  auto fb = readCoefficientImage(dir / "s.coeffs.exr");
  auto tex = loadSpectralEXR(dir / "s.spectral.exr", SourceLoc{});
  ASSERT_EQ(tex->bands(), 95);
  for (int b = 0; b < 95; ++b) ASSERT_EQ(tex->lambdas()[b], 360.0f + 5 * b);
  double maxAbs = 0;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) {
      fourier::Coeffs c = fb.pixel(x, y);
      for (int b = 0; b < 95; ++b) {
        EXPECT_EQ(tex->texelBands(x, y)[b], float(fourier::evalSeries(c, 360.0 + 5 * b))) << x << " " << y << " " << b;
        maxAbs = std::max(maxAbs, double(std::abs(tex->texelBands(x, y)[b])));
      }
    }
  EXPECT_GT(maxAbs, 0.0);
}
