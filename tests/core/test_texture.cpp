// Textures (.image4ub, OIIO, bilinear/addressing) and SpectralParam evaluation.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "hydra_core/film/image.h"
#include "scene_io/image/image_files.h"
#include "hydra_core/spectra/spectral_param.h"
#include "hydra_core/shading/texture.h"
#include "tests/core/temp_dir.h"
#include "scene_io/image/texture_files.h"

using namespace hf;
namespace fs = std::filesystem;

namespace {
fs::path tmpDir() {
  static const fs::path d = test::processTempDir("hf_test_texture");
  return d;
}
std::string writeBytes(const std::string& name, const std::vector<unsigned char>& b) {
  fs::path p = tmpDir() / name;
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
  return p.string();
}
std::vector<unsigned char> image4ub(int32_t w, int32_t h, const std::vector<unsigned char>& rgba) {
  std::vector<unsigned char> b(8 + rgba.size());
  std::memcpy(b.data(), &w, 4);
  std::memcpy(b.data() + 4, &h, 4);
  for (size_t i = 0; i < rgba.size(); ++i) b[8 + i] = rgba[i];
  return b;
}
template <class F>
void expectError(F f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no error; expected '" << needle << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(Texture, HydraWhiteTex) {
  auto t = loadImage4ub(std::string(HF_SOURCE_DIR) + "/scenes/hydracore3/data/white_tex.image4ub", 2.2f, {});
  ASSERT_EQ(t->width(), 2);
  ASSERT_EQ(t->height(), 2);
  for (const Vec4& v : t->texels()) {
    EXPECT_EQ(v.x, 1.0f);
    EXPECT_EQ(v.w, 1.0f);
  }
  Vec4 s = t->sample({0.3f, 0.9f});
  EXPECT_FLOAT_EQ(s.y, 1.0f);
}

TEST(Texture, Image4ubDecodeAndErrors) {
  // 2x1: (255,0,128,255), (0,255,0,0)
  std::string p = writeBytes("a.image4ub", image4ub(2, 1, {255, 0, 128, 255, 0, 255, 0, 0}));
  auto lin = loadImage4ub(p, 1.0f, {});
  EXPECT_NEAR(lin->texel(0, 0).z, 128 / 255.0f, 1e-6);
  auto g = loadImage4ub(p, 2.2f, {});
  EXPECT_NEAR(g->texel(0, 0).z, std::pow(128 / 255.0f, 2.2f), 1e-6);
  EXPECT_EQ(g->texel(1, 0).w, 0.0f);  // alpha is linear
  expectError([&] { loadImage4ub(writeBytes("b.image4ub", {1, 0, 0}), 1, SourceLoc{"s.xml", 4}); }, "s.xml:4:");
  expectError([&] { loadImage4ub(writeBytes("c.image4ub", image4ub(2, 2, {1, 2, 3, 4})), 1, {}); }, "needs 24 bytes");
  expectError([&] { loadImage4ub(writeBytes("d.image4ub", image4ub(0, 2, {})), 1, {}); }, "invalid size");
  expectError([&] { loadImage4ub(writeBytes("e.image4ub", image4ub(-3, 2, {})), 1, {}); }, "invalid size");
  expectError([&] { loadImage4ub((tmpDir() / "nope.image4ub").string(), 1, {}); }, "cannot open");
}

TEST(Texture, BilinearAndAddressing) {
  // 2x2: texel (x,y) red = x, green = y
  std::vector<Vec4> tx = {{0, 0, 0, 1}, {1, 0, 0, 1}, {0, 1, 0, 1}, {1, 1, 0, 1}};
  Texture t(2, 2, tx, "t");
  // Texel centres at (i + 1/2)/w.
  EXPECT_FLOAT_EQ(t.sample({0.25f, 0.25f}).x, 0.0f);
  EXPECT_FLOAT_EQ(t.sample({0.75f, 0.25f}).x, 1.0f);
  EXPECT_FLOAT_EQ(t.sample({0.5f, 0.25f}).x, 0.5f);
  EXPECT_FLOAT_EQ(t.sample({0.5f, 0.5f}).y, 0.5f);
  // Wrap: u = 1.0 is halfway between the last and the first texel.
  EXPECT_FLOAT_EQ(t.sample({1.0f, 0.25f}, AddressMode::Wrap, AddressMode::Wrap).x, 0.5f);
  EXPECT_FLOAT_EQ(t.sample({1.25f, 0.25f}).x, 0.0f);
  // Clamp: beyond the edge holds the edge texel.
  EXPECT_FLOAT_EQ(t.sample({1.0f, 0.25f}, AddressMode::Clamp, AddressMode::Clamp).x, 1.0f);
  EXPECT_FLOAT_EQ(t.sample({-3.0f, 0.25f}, AddressMode::Clamp, AddressMode::Clamp).x, 0.0f);
  // Mirror: u in [1,2] reflects.
  EXPECT_FLOAT_EQ(t.sample({1.25f, 0.25f}, AddressMode::Mirror, AddressMode::Mirror).x, 1.0f);
  EXPECT_FLOAT_EQ(t.sample({1.75f, 0.25f}, AddressMode::Mirror, AddressMode::Mirror).x, 0.0f);
  // NaN uv does not produce NaN.
  EXPECT_TRUE(std::isfinite(t.sample({NAN, INFINITY}).x));
  expectError([] { Texture(2, 2, std::vector<Vec4>(3), "bad"); }, "bad: texture has 3 texels");
}

TEST(Texture, LoadViaOIIO) {
  Image img(3, 2, 3);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) {
      float* p = img.at(x, y);
      p[0] = x / 2.0f;
      p[1] = y;
      p[2] = 0.25f;
    }
  std::string exr = (tmpDir() / "t.exr").string();
  writeImage(exr, img);
  auto t = loadImageOIIO(exr, 2.2f, {});  // float data stays linear
  EXPECT_EQ(t->width(), 3);
  EXPECT_FLOAT_EQ(t->texel(2, 1).x, 1.0f);
  EXPECT_FLOAT_EQ(t->texel(0, 0).z, 0.25f);
  EXPECT_FLOAT_EQ(t->texel(0, 0).w, 1.0f);
  std::string png = (tmpDir() / "t.png").string();
  writeImage(png, img, 2.2f);  // encoded with 1/2.2
  auto tp = loadImageOIIO(png, 2.2f, {});
  EXPECT_NEAR(tp->texel(1, 0).x, 0.5f, 0.01f);
  EXPECT_NEAR(tp->texel(0, 0).z, 0.25f, 0.005f);
  expectError([&] { loadImageOIIO((tmpDir() / "none.png").string(), 2.2f, SourceLoc{"a.xml", 9}); }, "a.xml:9:");
}

TEST(SpectralParam, ConstantAndRGB) {
  float lam[4] = {400, 500, 600, 700};
  SpectralQuery wq{SpectralQuery::Wavelengths, lam, 4}, rq{SpectralQuery::RGB, nullptr, 3};
  float out[4];
  SpectralParam c = SpectralParam::constant(0.3f);
  c.eval(Vec2{}, wq, out);
  for (float v : out) EXPECT_FLOAT_EQ(v, 0.3f);
  c.eval(Vec2{}, rq, out);
  for (int i = 0; i < 3; ++i) EXPECT_FLOAT_EQ(out[i], 0.3f);
  EXPECT_FALSE(c.isBlack());
  EXPECT_TRUE(SpectralParam().isBlack());
  EXPECT_FLOAT_EQ(c.average(), 0.3f);
  c.setScale(2.0f);
  EXPECT_FLOAT_EQ(c.baseRGB().x, 0.6f);

  SpectralParam a = SpectralParam::rgb({1.5f, 0.2f, -0.1f}, RGBUsage::Albedo);
  a.eval(Vec2{}, rq, out);
  EXPECT_FLOAT_EQ(out[0], 1.0f);
  EXPECT_FLOAT_EQ(out[1], 0.2f);
  EXPECT_FLOAT_EQ(out[2], 0.0f);
  a.eval(Vec2{}, wq, out);
  for (int i = 0; i < 4; ++i) {
    EXPECT_FLOAT_EQ(out[i], a.rgbSpectrum().eval(lam[i]));
    EXPECT_GE(out[i], 0.0f);
    EXPECT_LE(out[i], 1.0f);
  }
  EXPECT_GT(out[3], out[0]);  // reddish
  SpectralParam e = SpectralParam::rgb({4, 4, 4}, RGBUsage::Illuminant);
  e.eval(Vec2{}, rq, out);
  EXPECT_FLOAT_EQ(out[1], 4.0f);
  EXPECT_TRUE(SpectralParam::rgb({0, 0, 0}, RGBUsage::Albedo).isBlack());
}

TEST(SpectralParam, SpectrumBaseRGB) {
  auto one = std::make_shared<TabulatedSpectrum>(TabulatedSpectrum::constant(1.0f));
  SpectralParam r = SpectralParam::spectrum(one);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(r.baseRGB()[c], 1.0f, 1e-3);
  SpectralParam half = SpectralParam::spectrum(one, 0.5f);
  EXPECT_NEAR(half.baseRGB().y, 0.5f, 1e-3);
  float l = 550, out;
  half.eval(Vec2{}, SpectralQuery{SpectralQuery::Wavelengths, &l, 1}, &out);
  EXPECT_FLOAT_EQ(out, 0.5f);
  // Illuminant: a D65-shaped emission normalised to Y = 1 is sRGB white.
  std::vector<float> lam, val;
  double dy = 0;
  for (int i = 0; i < kCieCount; ++i) dy += ((i == 0 || i == kCieCount - 1) ? 0.5 : 1.0) * cieD65()[i] * cieY()[i];
  for (int i = 0; i < kCieCount; ++i) {
    lam.push_back(360.0f + i);
    val.push_back(float(cieD65()[i] * kCieYIntegral / dy));
  }
  auto d = std::make_shared<TabulatedSpectrum>(lam, val);
  SpectralParam em = SpectralParam::spectrum(d, 3.0f, RGBUsage::Illuminant);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(em.baseRGB()[c], 3.0f, 3e-3);
  em.setScale(1.0f);
  EXPECT_NEAR(em.baseRGB().x, 1.0f, 1e-3);
  auto zero = std::make_shared<TabulatedSpectrum>(TabulatedSpectrum::constant(0.0f));
  EXPECT_TRUE(SpectralParam::spectrum(zero).isBlack());
}

TEST(SpectralParam, Textured) {
  auto tex = std::make_shared<Texture>(1, 1, std::vector<Vec4>{{0.5f, 0.5f, 0.5f, 1.0f}}, "grey");
  TextureRef ref;
  ref.texture = tex;
  SpectralParam p = SpectralParam::rgb({0.8f, 0.4f, 0.2f}, RGBUsage::Albedo);
  p.setTexture(ref);
  float out[3];
  p.eval({0.3f, 0.3f}, SpectralQuery{SpectralQuery::RGB, nullptr, 3}, out);
  EXPECT_FLOAT_EQ(out[0], 0.4f);
  EXPECT_FLOAT_EQ(out[2], 0.1f);
  float lam[2] = {450, 650};
  p.eval({0.3f, 0.3f}, SpectralQuery{SpectralQuery::Wavelengths, lam, 2}, out);
  EXPECT_NEAR(out[0], 0.5f * p.rgbSpectrum().eval(450), 1e-6);  // grey texel: exactly 0.5
  EXPECT_NEAR(out[1], 0.5f * p.rgbSpectrum().eval(650), 1e-6);
  EXPECT_NEAR(p.average(), 0.5f * (0.8f + 0.4f + 0.2f) / 3.0f, 1e-6);
}
