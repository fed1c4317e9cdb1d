// Colour science: CIE tables, sRGB/XYZ/Lab, and the sigmoid-polynomial upsampling table.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "hydra_core/spectra/color.h"
#include "scene_io/hydra/spectrum_files.h"

using namespace hf;

namespace {
// Colour of a reflectance f under D65 (1 nm), normalised so that f = 1 gives Y = 1.
Vec3 reflectanceXYZ(const std::function<float(float)>& f) {
  double dy = 0;
  for (int i = 0; i < kCieCount; ++i) dy += ((i == 0 || i == kCieCount - 1) ? 0.5 : 1.0) * cieD65()[i] * cieY()[i];
  Vec3 xyz = spectrumToXYZ([&](float l) { return f(l) * d65(l); });
  return xyz * float(kCieYIntegral / dy);
}
}  // namespace

TEST(Color, CmfIntegrals) {
  double sy = 0, sx = 0, sz = 0;
  for (int i = 0; i < kCieCount; ++i) {
    double w = (i == 0 || i == kCieCount - 1) ? 0.5 : 1.0;
    sx += w * cieX()[i];
    sy += w * cieY()[i];
    sz += w * cieZ()[i];
  }
  EXPECT_NEAR(sy, 106.856895, 1e-4);
  // The CIE 1931 functions are normalised to equal areas (equal-energy white has x = y = 1/3).
  EXPECT_NEAR(sx / sy, 1.0, 1e-3);
  EXPECT_NEAR(sz / sy, 1.0, 1e-3);
  EXPECT_FLOAT_EQ(cieD65()[560 - 360], 100.0f);
  Vec3 eq = spectrumToXYZ([](float) { return 1.0f; });
  EXPECT_NEAR(eq.y, 1.0, 1e-5);
}

TEST(Color, TableLookupInterpolates) {
  EXPECT_FLOAT_EQ(cieXYZ(555.0f).y, cieY()[195]);
  EXPECT_NEAR(cieXYZ(555.5f).y, 0.5f * (cieY()[195] + cieY()[196]), 1e-7);
  EXPECT_EQ(cieXYZ(300.0f).y, 0.0f);
  EXPECT_EQ(cieXYZ(900.0f).x, 0.0f);
  EXPECT_EQ(d65(359.0f), 0.0f);
  EXPECT_FLOAT_EQ(d65(560.0f), 100.0f);
  EXPECT_FLOAT_EQ(d65(830.0f), cieD65()[470]);
}

TEST(Color, D65WhiteIsSRGBWhite) {
  Vec3 xyz = reflectanceXYZ([](float) { return 1.0f; });
  EXPECT_NEAR(xyz.x, 0.95047, 2e-5);
  EXPECT_NEAR(xyz.y, 1.0, 1e-6);
  EXPECT_NEAR(xyz.z, 1.08883, 2e-5);
  Vec3 rgb = xyzToLinearSRGB(xyz);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(rgb[c], 1.0, 1e-4);
  Vec3 lab = xyzToLab(xyz);
  EXPECT_NEAR(lab.x, 100.0, 1e-3);
  EXPECT_NEAR(lab.y, 0.0, 1e-2);
  EXPECT_NEAR(lab.z, 0.0, 1e-2);
}

TEST(Color, LabWhiteAndKnot) {
  Vec3 lab = xyzToLab(Vec3(0.95047f, 1.0f, 1.08883f));
  EXPECT_NEAR(lab.x, 100.0f, 1e-4);
  EXPECT_NEAR(lab.y, 0.0f, 1e-4);
  EXPECT_NEAR(lab.z, 0.0f, 1e-4);
  Vec3 black = xyzToLab(Vec3(0.0f));
  EXPECT_NEAR(black.x, 0.0f, 1e-5);
  // Continuity at the knot (6/29)^3.
  float k = std::pow(6.0f / 29.0f, 3.0f);
  EXPECT_NEAR(xyzToLab(Vec3(0, k * 0.999999f, 0)).x, xyzToLab(Vec3(0, k * 1.000001f, 0)).x, 1e-3);
  // L* of 18 % grey (Y = 0.18) is about 49.5.
  EXPECT_NEAR(xyzToLab(Vec3(0.95047f, 1.0f, 1.08883f) * 0.18f).x, 49.496, 1e-2);
  EXPECT_FLOAT_EQ(deltaE76(Vec3(1, 2, 3), Vec3(1, 5, 7)), 5.0f);
}

TEST(Color, SRGBRoundTrips) {
  for (float v = 0.0f; v <= 1.0f; v += 0.01f) {
    EXPECT_NEAR(srgbDecode(srgbEncode(v)), v, 2e-6) << v;
    EXPECT_NEAR(srgbEncode(srgbDecode(v)), v, 2e-6) << v;
  }
  EXPECT_EQ(srgbEncode(0.0f), 0.0f);
  EXPECT_NEAR(srgbEncode(1.0f), 1.0f, 1e-6);
  EXPECT_NEAR(srgbDecode(0.5f), 0.214041f, 1e-5);
  EXPECT_EQ(srgbEncode(-1.0f), 0.0f);
  EXPECT_EQ(srgbEncode(NAN), 0.0f);
  Vec3 rgb(0.2f, 0.5f, 0.9f);
  Vec3 back = xyzToLinearSRGB(linearSRGBToXYZ(rgb));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(back[c], rgb[c], 1e-5);
  Vec3 y = linearSRGBToXYZ(Vec3(1.0f));
  EXPECT_NEAR(y.y, 1.0f, 1e-6);
}

TEST(Color, SigmoidEval) {
  SigmoidPoly p;
  EXPECT_FLOAT_EQ(p.eval(500.0f), 0.5f);
  p.c2 = INFINITY;
  EXPECT_EQ(p.eval(500.0f), 1.0f);
  p.c2 = -INFINITY;
  EXPECT_EQ(p.eval(500.0f), 0.0f);
  p = {1e-3f, -1.0f, 250.0f};
  float x = (1e-3f * 600.0f - 1.0f) * 600.0f + 250.0f;
  EXPECT_NEAR(p.eval(600.0f), 0.5f + x / (2 * std::sqrt(1 + x * x)), 1e-6);
}

TEST(Color, GreysAreExact) {
  for (float v : {0.0f, 0.001f, 0.18f, 0.5f, 0.73f, 0.999f, 1.0f}) {
    SigmoidPoly p = rgbToSigmoid(Vec3(v));
    EXPECT_EQ(p.c0, 0.0f);
    EXPECT_EQ(p.c1, 0.0f);
    for (float l : {360.0f, 550.0f, 830.0f}) EXPECT_NEAR(p.eval(l), v, 2e-6) << v;
  }
  EXPECT_EQ(rgbToSigmoid(Vec3(1.0f)).eval(500.0f), 1.0f);
  EXPECT_EQ(rgbToSigmoid(Vec3(0.0f)).eval(500.0f), 0.0f);
  EXPECT_EQ(rgbToSpectrum(Vec3(0.0f), RGBUsage::Albedo).eval(600.0f), 0.0f);
  EXPECT_EQ(rgbToSpectrum(Vec3(0.0f), RGBUsage::Unbounded).eval(600.0f), 0.0f);
  EXPECT_EQ(rgbToSpectrum(Vec3(0.0f), RGBUsage::Illuminant).eval(600.0f), 0.0f);
  EXPECT_NEAR(rgbToSpectrum(Vec3(3.0f), RGBUsage::Unbounded).eval(700.0f), 3.0f, 1e-5);
  // Out-of-range albedo is clamped.
  EXPECT_EQ(rgbToSpectrum(Vec3(2.0f), RGBUsage::Albedo).eval(700.0f), 1.0f);
}

// The table: the upsampled reflectance's colour under D65 (1 nm integration, float evaluation as
// at render time) matches the target within ΔE76 < 0.5 over a grid of sRGB colours.
TEST(Color, SigmoidTableReproducesColours) {
  double maxE = 0, sum = 0;
  int n = 0;
  const int N = 12;
  for (int r = 0; r <= N; ++r)
    for (int g = 0; g <= N; ++g)
      for (int b = 0; b <= N; ++b) {
        Vec3 rgb(r / float(N), g / float(N), b / float(N));
        if (maxComponent(rgb) < 0.01f) continue;
        SigmoidPoly p = rgbToSigmoid(rgb);
        Vec3 lab = xyzToLab(reflectanceXYZ([&](float l) { return p.eval(l); }));
        float e = deltaE76(lab, xyzToLab(linearSRGBToXYZ(rgb)));
        maxE = std::max(maxE, double(e));
        sum += e;
        ++n;
        EXPECT_LT(e, 0.5f) << rgb.x << " " << rgb.y << " " << rgb.z;
      }
  // Off-grid colours (interpolated between table nodes).
  for (Vec3 rgb : {Vec3(0.8f, 0.3f, 0.2f), Vec3(0.1f, 0.6f, 0.2f), Vec3(0.2f, 0.3f, 0.9f), Vec3(0.33f, 0.01f, 0.77f),
                   Vec3(0.95f, 0.94f, 0.05f), Vec3(0.02f, 0.03f, 0.021f)}) {
    SigmoidPoly p = rgbToSigmoid(rgb);
    Vec3 lab = xyzToLab(reflectanceXYZ([&](float l) { return p.eval(l); }));
    EXPECT_LT(deltaE76(lab, xyzToLab(linearSRGBToXYZ(rgb))), 0.5f) << rgb.x << " " << rgb.y << " " << rgb.z;
  }
  RecordProperty("max_dE76", std::to_string(maxE));
  std::printf("sigmoid table over %d colours: max dE76 %.3f mean %.4f\n", n, maxE, sum / n);
}

TEST(Color, UnboundedAndIlluminant) {
  Vec3 rgb(2.0f, 0.5f, 0.25f);
  RGBSpectrum s = rgbToSpectrum(rgb, RGBUsage::Unbounded);
  EXPECT_FLOAT_EQ(s.scale, 4.0f);
  // Colour of the unbounded spectrum as a reflectance (linear in f): rgb.
  Vec3 out = xyzToLinearSRGB(reflectanceXYZ([&](float l) { return s.eval(l); }));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(out[c], rgb[c], 0.02f * rgb[c] + 0.005f);
  // Illuminant white (1,1,1): Y = 1 with XYZ = ∫ L cmf / ∫ ȳ, and sRGB (1,1,1).
  RGBSpectrum w = rgbToSpectrum(Vec3(1.0f), RGBUsage::Illuminant);
  Vec3 xyz = spectrumToXYZ([&](float l) { return w.eval(l); });
  EXPECT_NEAR(xyz.y, 1.0f, 1e-4);
  Vec3 wr = xyzToLinearSRGB(xyz);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(wr[c], 1.0f, 1e-3);
  RGBSpectrum e = rgbToSpectrum(Vec3(10.0f, 5.0f, 1.0f), RGBUsage::Illuminant);
  Vec3 er = xyzToLinearSRGB(spectrumToXYZ([&](float l) { return e.eval(l); }));
  EXPECT_NEAR(er.x, 10.0f, 0.2f);
  EXPECT_NEAR(er.y, 5.0f, 0.1f);
  EXPECT_NEAR(er.z, 1.0f, 0.05f);
  // Negative inputs are clamped to 0 (no negative spectra).
  RGBSpectrum neg = rgbToSpectrum(Vec3(-1.0f, 0.5f, 0.5f), RGBUsage::Unbounded);
  for (float l = 360; l <= 830; l += 10) EXPECT_GE(neg.eval(l), 0.0f);
}

// The embedded arrays equal the CSV data they were generated from (scripts/gen_cie_data.py).
TEST(Color, EmbeddedTablesMatchData) {
  const std::string cmf = std::string(HF_SOURCE_DIR) + "/data/spectra/cmf/cie1931_2deg_xyz_1nm.csv";
  TabulatedSpectrum x = loadCsvSpectrum(cmf, "xbar"), y = loadCsvSpectrum(cmf, "ybar"), z = loadCsvSpectrum(cmf, "zbar");
  TabulatedSpectrum d =
      loadCsvSpectrum(std::string(HF_SOURCE_DIR) + "/data/spectra/illuminants/cie_std_illum_D65_1nm.csv", "D65");
  for (int i = 0; i < kCieCount; ++i) {
    float l = kLambdaMin + float(i);
    EXPECT_EQ(cieX()[i], x.eval(l)) << l;
    EXPECT_EQ(cieY()[i], y.eval(l)) << l;
    EXPECT_EQ(cieZ()[i], z.eval(l)) << l;
    EXPECT_EQ(cieD65()[i], d.eval(l)) << l;
  }
}

// Every table node (every 3rd x/y node, all z nodes, all three slices) through the float run-time
// look-up, measured with the 1 nm sum: ΔE76 < 0.5.
TEST(Color, SigmoidTableNodesAt1nm) {
  const int res = 64;
  auto ss = [](double t) { return t * t * (3 - 2 * t); };
  double maxE = 0, sum = 0;
  int n = 0;
  for (int l = 0; l < 3; ++l)
    for (int k = 1; k < res; ++k)
      for (int j = 0; j < res; j += 3)
        for (int i = 0; i < res; i += 3) {
          float zv = float(ss(ss(double(k) / (res - 1))));
          Vec3 rgb;
          rgb[l] = zv;
          rgb[(l + 1) % 3] = zv * float(i) / (res - 1);
          rgb[(l + 2) % 3] = zv * float(j) / (res - 1);
          SigmoidPoly p = rgbToSigmoid(rgb);
          Vec3 lab = xyzToLab(reflectanceXYZ([&](float w) { return p.eval(w); }));
          float e = deltaE76(lab, xyzToLab(linearSRGBToXYZ(rgb)));
          maxE = std::max(maxE, double(e));
          sum += e;
          ++n;
        }
  std::printf("table nodes: %d colours, max dE76 %.3f mean %.4f\n", n, maxE, sum / n);
  EXPECT_LT(maxE, 0.5);
  EXPECT_LT(sum / n, 0.1);
}

TEST(Color, SigmoidTableView) {
  SigmoidTableView t = sigmoidTable();
  ASSERT_EQ(t.res, 64);
  EXPECT_EQ(t.scale[0], 0.0f);
  EXPECT_EQ(t.scale[63], 1.0f);
  // A node colour returns the node's coefficients: l = 1 (green largest), k = 40, j = 10, i = 50.
  const int l = 1, k = 40, j = 10, i = 50;
  float z = t.scale[k];
  Vec3 rgb;
  rgb[l] = z;
  rgb[(l + 1) % 3] = z * 50.0f / 63.0f;
  rgb[(l + 2) % 3] = z * 10.0f / 63.0f;
  SigmoidPoly p = rgbToSigmoid(rgb);
  const float* c = t.coeffs + ((((size_t(l) * 64 + k) * 64 + j) * 64 + i) * 3);
  for (float lam : {400.0f, 550.0f, 700.0f}) {
    SigmoidPoly q{c[0], c[1], c[2]};
    EXPECT_NEAR(p.eval(lam), q.eval(lam), 1e-4) << lam;
  }
}
