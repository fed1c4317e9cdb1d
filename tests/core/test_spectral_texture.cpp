// Spectral textures (docs/textures.md): the EXR (S0.<λ>nm) and band-image loaders, band
// interpolation and bilinear lookup, the sRGB image, SpectralParam in both domains, the coefficient
// form (CoeffParam = projectTabulated of the texel's bands), and a fourier vs spec32 render of
// scenes/textures/spectral_chart.xml.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <unistd.h>

#include "scene_io/hydra/hydra_loader.h"
#include "hydra_core/film/image_metrics.h"
#include "hydra_core/spectra/spectral_param.h"
#include "hydra_core/shading/spectral_texture.h"
#include "hydra_fourier/fourier.h"
#include "materials/spectral_coeffs.h"
#include "tests/core/test_loader_util.h"
#include "tests/integrators/render_util.h"
#include "scene_io/image/spectral_texture_files.h"

namespace hf {
namespace {

namespace fs = std::filesystem;
namespace fo = hf::fourier;

const char* kChart = "scenes/textures/colorchecker_5nm.exr";

struct QuietLog {
  QuietLog() { setTextureMemoryLog(nullptr); }
  ~QuietLog() { setTextureMemoryLog([](const std::string& s) { std::cerr << s << "\n"; }); }
};

// A reference to the spectral texture t (its RGB image for the RGB domains).
TextureRef spectralRef(const std::shared_ptr<const SpectralTexture>& t) {
  TextureRef ref;
  ref.texture = t->rgbImage();
  ref.spectral = t;
  return ref;
}
// The constant v times the texture of ref.
SpectralParam texturedConstant(float v, const TextureRef& ref) {
  SpectralParam p = SpectralParam::constant(v);
  p.setTexture(ref);
  return p;
}

void writeExr(const std::string& path, int w, int h, const std::vector<std::string>& names, const std::vector<float>& px) {
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out);
  OIIO::ImageSpec spec(w, h, int(names.size()), OIIO::TypeDesc::FLOAT);
  spec.channelnames = names;
  spec.alpha_channel = -1;
  ASSERT_TRUE(out->open(path, spec));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
  out->close();
}

// A 2x2 texture, bands 400, 500.5, 600 nm; texel p has band b = 0.1 (p+1) + 0.05 b (non-linear in b
// for p = 3: 0.9 at 500.5). Written as an EXR with an extra "R" channel (ignored), as band images in a
// folder and (for the explicit list) in another folder.
struct Fixture {
  fs::path dir;
  std::vector<float> lam = {400.0f, 500.5f, 600.0f};
  float value(int p, int b) const { return (p == 3 && b == 1) ? 0.9f : 0.1f * (p + 1) + 0.05f * b; }
  Fixture() {
    dir = fs::temp_directory_path() / ("hf-spectex-" + std::to_string(::getpid()));
    fs::create_directories(dir / "bands");
    // channels deliberately not in wavelength order
    std::vector<std::string> names = {"R", "S0.600nm", "S0.400nm", "S0.500,5nm"};
    const int order[4] = {-1, 2, 0, 1};
    std::vector<float> px(4 * 4);
    for (int p = 0; p < 4; ++p)
      for (int c = 0; c < 4; ++c) px[p * 4 + c] = order[c] < 0 ? 7.0f : value(p, order[c]);
    writeExr((dir / "tex.exr").string(), 2, 2, names, px);
    const char* files[3] = {"band_400nm.exr", "band_500,5nm.exr", "band_600nm.exr"};
    for (int b = 0; b < 3; ++b) {
      std::vector<float> one(4);
      for (int p = 0; p < 4; ++p) one[p] = value(p, b);
      writeExr((dir / "bands" / files[b]).string(), 2, 2, {"Y"}, one);
      writeExr((dir / ("explicit_" + std::to_string(b) + ".exr")).string(), 2, 2, {"Y"}, one);
    }
  }
  ~Fixture() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

void expectFixture(const Fixture& f, const SpectralTexture& t) {
  ASSERT_EQ(t.width(), 2);
  ASSERT_EQ(t.height(), 2);
  ASSERT_EQ(t.bands(), 3);
  for (int b = 0; b < 3; ++b) EXPECT_FLOAT_EQ(t.lambdas()[b], f.lam[b]);
  for (int p = 0; p < 4; ++p)
    for (int b = 0; b < 3; ++b) EXPECT_FLOAT_EQ(t.texelBands(p % 2, p / 2)[b], f.value(p, b)) << p << " " << b;
}

TEST(SpectralTexture, ChannelNames) {
  float l = 0;
  EXPECT_TRUE(parseSpectralChannel("S0.550nm", l));
  EXPECT_FLOAT_EQ(l, 550.0f);
  EXPECT_TRUE(parseSpectralChannel("S0.550,5nm", l));
  EXPECT_FLOAT_EQ(l, 550.5f);
  EXPECT_TRUE(parseSpectralChannel("S0.412.25nm", l));
  EXPECT_FLOAT_EQ(l, 412.25f);
  EXPECT_FALSE(parseSpectralChannel("S1.550nm", l));
  EXPECT_FALSE(parseSpectralChannel("R", l));
  EXPECT_FALSE(parseSpectralChannel("S0.550", l));
}

TEST(SpectralTexture, ExrAndBandFolderAndListLoad) {
  Fixture f;
  auto a = loadSpectralEXR((f.dir / "tex.exr").string(), {});
  expectFixture(f, *a);
  auto b = loadSpectralBands(listSpectralBandFolder((f.dir / "bands").string(), {}), 1.0f, "bands", {});
  expectFixture(f, *b);
  // Through the loader: all three textures_lib forms.
  test::Vfs vfs;
  vfs.files["vfs/quad.vsgf"] = writeVsgf(test::quadMesh(0, 1));
  std::string xml = R"(<textures_lib>
  <texture id="0" loc=")" + (f.dir / "tex.exr").string() + R"(" />
  <texture id="1" type="spectral_bands" loc=")" + (f.dir / "bands").string() + R"(/" />
  <texture id="2" type="spectral_bands" loc=")" + f.dir.string() + R"(">
    <band lambda="400" loc="explicit_0.exr" /> <band lambda="600" loc="explicit_2.exr" />
    <band lambda="500.5" loc="explicit_1.exr" />
  </texture>
</textures_lib>
<materials_lib>
  <material id="0" name="m" type="diffuse"><bsdf type="lambert" />
    <reflectance val="1"><texture id="2" type="texref" /></reflectance></material>
  <material id="1" name="m1" type="diffuse"><bsdf type="lambert" />
    <reflectance val="1"><texture id="1" type="texref" /></reflectance></material>
  <material id="2" name="m2" type="diffuse"><bsdf type="lambert" />
    <reflectance val="1"><texture id="0" type="texref" /></reflectance></material>
</materials_lib>
<geometry_lib><mesh id="0" name="q" type="vsgf" loc="quad.vsgf" /></geometry_lib>
<scenes><scene id="0" name="s"><remap_lists><remap_list id="0" size="2" val="0 2" /></remap_lists>
  <instance id="0" mesh_id="0" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1" />
  <instance id="1" mesh_id="0" rmap_id="0" matrix="1 0 0 0 0 1 0 2 0 0 1 0 0 0 0 1" /></scene></scenes>)";
  QuietLog quiet;
  auto scene = vfs.load(xml);
  ASSERT_EQ(scene->textures.size(), 3u);  // the three sRGB images
  for (const auto& t : scene->textures) {
    EXPECT_EQ(t->width(), 2);
    // texel 0 of the fixture is a spectrum near 0.1..0.2: a dim, non-negative colour
    EXPECT_GE(t->texel(0, 0).x, 0.0f);
    EXPECT_LT(t->texel(0, 0).y, 0.3f);
  }
  // Errors name the problem.
  std::string bad = xml;
  bad.replace(bad.find("explicit_1.exr"), 14, "missing_1.exr");
  EXPECT_NE(vfs.error(bad).find("not found"), std::string::npos) << vfs.error(bad);
  std::ofstream((f.dir / "bands" / "noname.exr").string()) << "x";
  EXPECT_NE(vfs.error(xml).find("carries no wavelength"), std::string::npos) << vfs.error(xml);
}

TEST(SpectralTexture, BandInterpolationAndBilinearLookup) {
  Fixture f;
  auto t = loadSpectralEXR((f.dir / "tex.exr").string(), {});
  // Linear in λ between bands, ends held.
  EXPECT_FLOAT_EQ(t->texelValue(1, 1, 450.25f), 0.4f + 0.5f * (0.9f - 0.4f));
  EXPECT_FLOAT_EQ(t->texelValue(1, 1, 300.0f), 0.4f);
  EXPECT_FLOAT_EQ(t->texelValue(1, 1, 800.0f), 0.5f);
  EXPECT_NEAR(t->texelValue(0, 0, 550.25f), 0.1f + 0.075f, 1e-6f);
  // Bilinear in space: texel centre gives the texel, the centre of the 2x2 the mean of four.
  const float lam[3] = {450.25f, 380.0f, 700.0f};
  float out[3];
  t->sample({0.75f, 0.75f}, AddressMode::Clamp, AddressMode::Clamp, lam, 3, out);
  EXPECT_NEAR(out[0], t->texelValue(1, 1, lam[0]), 1e-6f);
  t->sample({0.5f, 0.5f}, AddressMode::Clamp, AddressMode::Clamp, lam, 3, out);
  for (int k = 0; k < 3; ++k) {
    float m = 0;
    for (int p = 0; p < 4; ++p) m += 0.25f * t->texelValue(p % 2, p / 2, lam[k]);
    EXPECT_NEAR(out[k], m, 1e-6f) << k;
  }
  // SpectralParam: wavelength domain = base × texel spectrum; RGB domain = base × sRGB image.
  TextureRef ref = spectralRef(t);
  ref.modeU = ref.modeV = AddressMode::Clamp;
  SpectralParam p = texturedConstant(0.5f, ref);
  SpectralQuery q;
  q.domain = SpectralQuery::Wavelengths;
  q.lambda = lam;
  q.n = 3;
  p.eval({0.25f, 0.75f}, q, out);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(out[k], 0.5f * t->texelValue(0, 1, lam[k]), 1e-6f);
  SpectralQuery qr;
  qr.domain = SpectralQuery::RGB;
  qr.n = 3;
  p.eval({0.25f, 0.75f}, qr, out);
  const Vec4 c = t->rgbImage()->texel(0, 1);
  EXPECT_NEAR(out[0], 0.5f * c.x, 1e-6f);
  EXPECT_NEAR(out[2], 0.5f * c.z, 1e-6f);
}

// The committed chart: texels are the ColorChecker spectra; the sRGB image of a patch equals the
// reflectance colour of that CSV column as a plain tabulated spectrum.
std::vector<std::vector<float>> readChartCsv(std::vector<float>& lam) {
  std::ifstream in(test::scenePath("data/spectra/reflectances/colorchecker_classic_ohta1997_5nm.csv"));
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<float>> cols(24);
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::getline(ss, cell, ',');
    const float l = std::stof(cell);
    if (l < 380 || l > 780) continue;
    lam.push_back(l);
    for (int i = 0; i < 24 && std::getline(ss, cell, ','); ++i) cols[i].push_back(std::stof(cell));
  }
  return cols;
}

TEST(SpectralTexture, ChartTexelsAndPatchColour) {
  auto t = loadSpectralEXR(test::scenePath(kChart), {});
  ASSERT_EQ(t->width(), 256);
  ASSERT_EQ(t->height(), 192);
  std::vector<float> lam;
  auto cols = readChartCsv(lam);
  ASSERT_EQ(t->bands(), int(lam.size()));
  ASSERT_EQ(t->bands(), 81);
  // Patch (col, row) covers x in [col*256/6, ...), y in [row*48, ...): sample its centre texel.
  for (int patch : {0, 14, 18}) {  // dark skin, red, white 9.5
    const int x = int((patch % 6 + 0.5) * 256 / 6), y = (patch / 6) * 48 + 24;
    for (int b = 0; b < t->bands(); ++b) EXPECT_FLOAT_EQ(t->texelBands(x, y)[b], cols[patch][b]);
    // between bands: the linear interpolation of the CSV values
    EXPECT_NEAR(t->texelValue(x, y, 552.5f), 0.5f * (cols[patch][34] + cols[patch][35]), 1e-6f);
    auto s = std::make_shared<TabulatedSpectrum>(lam, cols[patch]);
    const Vec3 want = SpectralParam::spectrum(s).baseRGB();
    const Vec4 got = t->rgbImage()->texel(x, y);
    EXPECT_NEAR(got.x, want.x, 2e-4f) << patch;
    EXPECT_NEAR(got.y, want.y, 2e-4f) << patch;
    EXPECT_NEAR(got.z, want.z, 2e-4f) << patch;
  }
  // "red" is red, "white 9.5" is near-white grey.
  const Vec4 red = t->rgbImage()->texel(int(2.5 * 256 / 6), 2 * 48 + 24);
  EXPECT_GT(red.x, 3 * red.y);
  EXPECT_GT(red.x, 3 * red.z);
  const Vec4 white = t->rgbImage()->texel(int(0.5 * 256 / 6), 3 * 48 + 24);
  EXPECT_NEAR(white.y, 0.9f, 0.06f);
  EXPECT_NEAR(white.x / white.z, 1.0f, 0.1f);
}

TEST(SpectralTexture, CoefficientFormIsProjectTabulatedOfBands) {
  QuietLog quiet;
  auto t = loadSpectralEXR(test::scenePath(kChart), {});
  const TextureRef ref = spectralRef(t);
  SpectralParam p = texturedConstant(1.0f, ref);
  std::vector<double> lam(t->lambdas().begin(), t->lambdas().end());
  for (int n : {8, 16, 32}) {
    CoeffParam cp(p, n);
    ASSERT_TRUE(cp.textured());
    // Coefficients at lookup: a band matrix of bands × padded n floats, nothing per texel.
    EXPECT_EQ(cp.memoryBytes(), size_t(t->bands()) * fo::paddedSize(n) * sizeof(float));
    for (auto [x, y] : {std::pair{5, 5}, std::pair{200, 100}, std::pair{100, 170}}) {
      fo::Coeffs c;
      cp.eval({(x + 0.5f) / 256.0f, (y + 0.5f) / 192.0f}, c);
      std::vector<double> v(t->texelBands(x, y), t->texelBands(x, y) + t->bands());
      const fo::CoeffsD want = fo::projectTabulated(lam.data(), v.data(), t->bands(), n);
      for (int k = 0; k < n; ++k) EXPECT_NEAR(c[k], want[k], 1e-5) << n << " " << x << " " << y << " k=" << k;
    }
    // Between texels: the lerp of coefficient vectors (coefficients of the lerped spectrum).
    fo::Coeffs c, a, b;
    cp.eval({43.0f / 256.0f, 10.5f / 192.0f}, c);  // halfway between x = 42 (patch 0) and 43 (patch 1)
    cp.eval({42.5f / 256.0f, 10.5f / 192.0f}, a);
    cp.eval({43.5f / 256.0f, 10.5f / 192.0f}, b);
    for (int k = 0; k < n; ++k) EXPECT_NEAR(c[k], 0.5f * (a[k] + b[k]), 1e-6);
  }
  // A spectral base: the texel product projected on the 1 nm grid (the function the wavelength
  // domain evaluates).
  std::vector<float> bl = {360, 830}, bv = {0.5f, 1.5f};
  SpectralParam ps = SpectralParam::spectrum(std::make_shared<TabulatedSpectrum>(bl, bv));
  ps.setTexture(ref);
  CoeffParam cps(ps, 16);
  fo::Coeffs c;
  cps.eval({(200 + 0.5f) / 256.0f, (100 + 0.5f) / 192.0f}, c);
  double g[fo::kGridCount];
  for (int i = 0; i < fo::kGridCount; ++i) g[i] = ps.evalBase(float(360 + i)) * t->texelValue(200, 100, float(360 + i));
  const fo::CoeffsD want = fo::projectGrid(g, 16);
  for (int k = 0; k < 16; ++k) EXPECT_NEAR(c[k], want[k], 1e-5) << k;
}

TEST(SpectralTexture, MemoryLineIsReported) {
  std::vector<std::string> lines;
  setTextureMemoryLog([&](const std::string& s) { lines.push_back(s); });
  auto t = loadSpectralEXR(test::scenePath(kChart), {});
  const TextureRef ref = spectralRef(t);
  SpectralParam p = texturedConstant(1.0f, ref);
  CoeffParam a(p, 16), b(p, 16);  // once per texture and count
  setTextureMemoryLog(nullptr);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("81 bands: 15.188 MiB as loaded"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("16 coefficients at lookup (band matrix 0.005 MiB)"), std::string::npos) << lines[0];
  setTextureMemoryLog([](const std::string& s) { std::cerr << s << "\n"; });
}

// fourier (M+1 = 16) against spec32 on the chart scene: mean per-pixel CIE76 ΔE (the compare
// metric). Measured (32x24): spec32 1024 spp vs another seed 0.41 (the noise floor), fourier(16)
// 256 spp 0.81, fourier(32) 0.65, spectral 1024 spp 1.62 (hero-wavelength colour noise).
TEST(SpectralTexture, ChartRenderFourierAgreesWithSpec32) {
  QuietLog quiet;
  const int w = 32, h = 24;
  const char* scene = "scenes/textures/spectral_chart.xml";
  Image ref = test::renderScene(scene, "spec32", {}, w, h, 1024, 3).image;
  Image spectral = test::renderScene(scene, "spectral", {}, w, h, 1024, 4).image;
  Image f16 = test::renderScene(scene, "fourier", {{"coefficients", "16"}}, w, h, 256, 5).image;
  Image f32 = test::renderScene(scene, "fourier", {{"coefficients", "32"}}, w, h, 256, 6).image;
  ASSERT_TRUE(test::allFinite(ref));
  ASSERT_TRUE(test::allFinite(spectral));
  ASSERT_TRUE(test::allFinite(f16));
  ASSERT_TRUE(test::allFinite(f32));
  const double d16 = compareImages(f16, ref, CropRect{}).meanDeltaE;
  const double d32 = compareImages(f32, ref, CropRect{}).meanDeltaE;
  const double dS = compareImages(spectral, ref, CropRect{}).meanDeltaE;
  std::cout << "chart: mean dE76 vs spec32: fourier(16) " << d16 << ", fourier(32) " << d32 << ", spectral " << dS
            << "; mean Y " << test::luminance(test::meanRGB(ref)) << "\n";
  EXPECT_GT(test::luminance(test::meanRGB(ref)), 0.05f);
  EXPECT_LT(d16, 1.3);
  EXPECT_LT(d16, d32 + 0.5);  // truncation at 16 coefficients adds little to the noise
  EXPECT_LT(dS, 2.5);
}

// Bands are found by name and sorted by wavelength, whatever order the file lists them in: OpenEXR
// stores channels alphabetically, so S0.1000nm, S0.400,5nm, S0.400nm, S0.95nm come in that order.
TEST(SpectralTexture, ExrBandsStoredOutOfOrderReadInWavelengthOrder) {
  const fs::path dir = fs::temp_directory_path() / ("hf-spectex-order-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::vector<std::string> names = {"S0.400nm", "S0.1000nm", "S0.95nm", "S0.400,5nm"};
  const std::vector<float> lam = {400.0f, 1000.0f, 95.0f, 400.5f};
  std::vector<float> px(2 * 1 * 4);
  for (int p = 0; p < 2; ++p)
    for (int c = 0; c < 4; ++c) px[p * 4 + c] = lam[c] / 1000.0f + p;  // band value encodes its wavelength
  writeExr((dir / "order.exr").string(), 2, 1, names, px);
  auto t = loadSpectralEXR((dir / "order.exr").string(), {});
  ASSERT_EQ(t->bands(), 4);
  const std::vector<float> sorted = {95.0f, 400.0f, 400.5f, 1000.0f};
  for (int b = 0; b < 4; ++b) {
    EXPECT_EQ(t->lambdas()[b], sorted[b]);
    for (int p = 0; p < 2; ++p) EXPECT_FLOAT_EQ(t->texelBands(p, 0)[b], sorted[b] / 1000.0f + p) << b;
  }
  // A malformed band name and a wavelength given twice are refused naming the channels.
  auto errorOf = [&](const std::vector<std::string>& n) {
    writeExr((dir / "bad.exr").string(), 2, 1, n, px);
    try {
      loadSpectralEXR((dir / "bad.exr").string(), {});
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  std::string e = errorOf({"S0.400nm", "S0.5x0nm", "S0.600nm", "S0.700nm"});
  EXPECT_NE(e.find("'S0.5x0nm'"), std::string::npos) << e;
  e = errorOf({"S0.400nm", "S0.550nm", "S0.550,0nm", "S0.700nm"});
  EXPECT_NE(e.find("'S0.550nm'"), std::string::npos) << e;
  EXPECT_NE(e.find("'S0.550,0nm'"), std::string::npos) << e;
  fs::remove_all(dir);
}

// The names the project writes sort alphabetically in wavelength order.
TEST(SpectralTexture, WrittenBandNamesSortAsWavelengths) {
  std::vector<double> lam = {95, 400, 400.5, 550.25, 1000};
  std::vector<std::string> n = spectralChannelNames(lam);
  EXPECT_EQ(n[0], "S0.0095,00nm");
  EXPECT_EQ(n[2], "S0.0400,50nm");
  EXPECT_TRUE(std::is_sorted(n.begin(), n.end()));
  for (size_t i = 0; i < lam.size(); ++i) {
    float l = 0;
    ASSERT_TRUE(parseSpectralChannel(n[i], l)) << n[i];
    EXPECT_FLOAT_EQ(l, float(lam[i]));
  }
  std::vector<std::string> whole = spectralChannelNames({360, 365, 830});
  EXPECT_EQ(whole, (std::vector<std::string>{"S0.360nm", "S0.365nm", "S0.830nm"}));
}

}  // namespace
}  // namespace hf
