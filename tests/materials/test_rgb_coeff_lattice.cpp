// The shared RGB coefficient lattice (materials/rgb_coeff_lattice.h) and the textured parameters of
// the coefficient domain built on it (materials/spectral_coeffs.h): exact at the nodes and for
// greys, exactly homogeneous for unbounded texels, close to the projection everywhere (measured
// against the exact projection under a flat and a fluorescent light, as the first bounce sees
// it), and no memory per texel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "hydra_core/spectra/color.h"
#include "hydra_core/spectra/spectral_param.h"
#include "hydra_fourier/fourier.h"
#include "integrators/fourier_common.h"
#include "materials/rgb_coeff_lattice.h"
#include "materials/spectral_coeffs.h"
#include "scene_io/hydra/spectrum_files.h"

namespace hf {
namespace {

namespace fo = fourier;

fo::CoeffsD exactCoeffs(const Vec3& rgb, RGBUsage usage, int n) {
  const RGBSpectrum s = rgbToSpectrum(rgb, usage);
  double g[fo::kGridCount];
  for (int i = 0; i < fo::kGridCount; ++i) g[i] = s.eval(float(fo::kLambdaMin + i));
  return fo::projectGrid(g, n);
}

double maxAbsDiff(const fo::Coeffs& a, const fo::CoeffsD& b) {
  double e = 0;
  for (int k = 0; k < b.n; ++k) e = std::max(e, std::abs(double(a.c[k]) - b.c[k]));
  return e;
}

TEST(RgbCoeffLattice, ExactAtNodesAndForGreys) {
  const int n = 12;
  const RgbCoeffLattice lat(n, RGBUsage::Albedo);
  EXPECT_EQ(lat.nodeCount(), RgbCoeffLattice::nodeCountFor(RGBUsage::Albedo));
  EXPECT_EQ(lat.memoryBytes(), lat.nodeCount() * fo::paddedSize(n) * sizeof(float));
  // Largest component 1 (the last brightness node), ratios at √ = 0.5 and 0.75.
  for (const Vec3& rgb : {Vec3(1.0f, 0.25f, 0.5625f), Vec3(0.25f, 1.0f, 0.0f), Vec3(0.0f, 0.5625f, 1.0f)}) {
    fo::Coeffs got;
    lat.lookup(rgb, 1.0f, got);
    EXPECT_LT(maxAbsDiff(got, exactCoeffs(rgb, RGBUsage::Albedo, n)), 2e-6) << rgb.x << " " << rgb.y << " " << rgb.z;
    for (int k = n; k < fo::paddedSize(n) + 4; ++k) EXPECT_EQ(got.c[k], 0.0f);  // the padding invariant
  }
  // Greys are constant spectra, exactly; black is zero; out-of-range and non-finite input clamps.
  for (float v : {0.0f, 0.18f, 0.5f, 1.0f}) {
    fo::Coeffs got;
    lat.lookup(Vec3(v, v, v), 2.0f, got);
    EXPECT_EQ(got.c[0], 2.0f * v);
    for (int k = 1; k < n; ++k) EXPECT_EQ(got.c[k], 0.0f);
  }
  fo::Coeffs a, b;
  lat.lookup(Vec3(1.5f, NAN, -1.0f), 1.0f, a);
  lat.lookup(Vec3(1.0f, 0.0f, 0.0f), 1.0f, b);
  for (int k = 0; k < n; ++k) EXPECT_EQ(a.c[k], b.c[k]);
}

TEST(RgbCoeffLattice, UnboundedIsHomogeneousAndExactOnItsSheet) {
  const int n = 16;
  const RgbCoeffLattice lat(n, RGBUsage::Unbounded);
  EXPECT_EQ(lat.nodeCount(), size_t(3) * RgbCoeffLattice::kRatioNodes * RgbCoeffLattice::kRatioNodes);
  // (8, 2, 4.5): largest 8, ratios 0.25 and 0.5625 are nodes: the projection of 16·S(poly(rgb/16)).
  fo::Coeffs got;
  lat.lookup(Vec3(8.0f, 2.0f, 4.5f), 1.0f, got);
  EXPECT_LT(maxAbsDiff(got, exactCoeffs(Vec3(8.0f, 2.0f, 4.5f), RGBUsage::Unbounded, n)), 2e-5);
  // Homogeneous of degree 1 (rgbToSpectrum's Unbounded form): any colour, any scale.
  fo::Coeffs one, many;
  lat.lookup(Vec3(0.3f, 0.07f, 0.11f), 1.0f, one);
  lat.lookup(Vec3(300.0f, 70.0f, 110.0f), 1.0f, many);
  for (int k = 0; k < n; ++k) EXPECT_NEAR(many.c[k], 1000.0f * one.c[k], 1e-3f * std::abs(many.c[0])) << k;
  EXPECT_THROW(RgbCoeffLattice(n, RGBUsage::Illuminant), std::invalid_argument);
  EXPECT_EQ(latticeFor(n, RGBUsage::Unbounded), latticeFor(n, RGBUsage::Unbounded));  // shared
}

// The lookup against the exact projection of the upsampled spectrum, for 8-bit sRGB texels drawn
// uniformly, as the first bounce uses them: the truncated product with a light's coefficients, in
// CIELAB relative to the light's white. The lattice's own error must stay well below the
// truncation error of the exact projection (the error every Fourier render already has).
TEST(RgbCoeffLattice, CloseToTheProjectionUnderFlatAndFluorescentLight) {
  const auto& cm = cieMatcher();
  std::vector<std::pair<std::string, std::vector<double>>> lights;
  lights.push_back({"E", std::vector<double>(fo::kGridCount, 1.0)});
  {
    const TabulatedSpectrum fl11 = loadSpectrumFile(std::string(HF_SOURCE_DIR) + "/data/spectra/illuminants/cie_illum_FL_1nm.csv:FL11");
    std::vector<double> g(fo::kGridCount);
    for (int i = 0; i < fo::kGridCount; ++i) g[i] = fl11.eval(float(fo::kLambdaMin + i));
    lights.push_back({"FL11", g});
  }
  for (int n : {12, 24}) {
    const auto lat = latticeFor(n, RGBUsage::Albedo);
    for (const auto& [name, L] : lights) {
      const fo::CoeffsD Lc = fo::projectGrid(L.data(), n);
      const fo::XYZ white = cm.xyzOfGrid(L.data());
      std::mt19937 rng(7);
      std::uniform_int_distribution<int> u8(0, 255);
      std::vector<double> lattice, truncation;
      for (int s = 0; s < 3000; ++s) {
        Vec3 rgb;
        for (int a = 0; a < 3; ++a) rgb[a] = decodeGamma(float(u8(rng)) / 255.0f, kGammaSRGB);
        const fo::CoeffsD exact = exactCoeffs(rgb, RGBUsage::Albedo, n);
        fo::Coeffs got;
        lat->lookup(rgb, 1.0f, got);
        fo::CoeffsD gotD(n);
        for (int k = 0; k < n; ++k) gotD.c[k] = got.c[k];
        const RGBSpectrum sp = rgbToSpectrum(rgb, RGBUsage::Albedo);
        double prod[fo::kGridCount];
        for (int i = 0; i < fo::kGridCount; ++i) prod[i] = L[i] * sp.eval(float(fo::kLambdaMin + i));
        auto lab = [&](const fo::XYZ& x) { return fo::xyzToLab(x, white); };
        const auto exactLab = lab(cm.xyzZeroth(fo::product(Lc, exact)));
        lattice.push_back(fo::deltaE76(lab(cm.xyzZeroth(fo::product(Lc, gotD))), exactLab));
        truncation.push_back(fo::deltaE76(exactLab, lab(cm.xyzOfGrid(prod))));
      }
      auto mean = [](const std::vector<double>& v) {
        double s = 0;
        for (double x : v) s += x;
        return s / double(v.size());
      };
      std::sort(lattice.begin(), lattice.end());
      const double p99 = lattice[lattice.size() * 99 / 100];
      std::printf("M+1 = %d under %s: lattice vs projection dE76 mean %.3f, p99 %.3f, max %.3f; truncation of the "
                  "projection itself: mean %.3f\n",
                  n, name.c_str(), mean(lattice), p99, lattice.back(), mean(truncation));
      EXPECT_LT(mean(lattice), 0.1) << n << " " << name;
      EXPECT_LT(p99, 0.6) << n << " " << name;
    }
  }
}

// A textured parameter holds no coefficients per texel: its memory does not grow with the texture.
TEST(RgbCoeffLattice, TexturedParameterHasNoMemoryPerTexel) {
  for (int size : {4, 512}) {
    std::vector<Vec4> texels(size_t(size) * size);
    for (size_t i = 0; i < texels.size(); ++i) texels[i] = Vec4(float(i % 7) / 7.0f, float(i % 5) / 5.0f, 0.3f, 1.0f);
    TextureRef ref;
    ref.texture = std::make_shared<const Texture>(size, size, texels, "t");
    SpectralParam p = SpectralParam::constant(1.0f);
    p.setTexture(ref);
    setTextureMemoryLog(nullptr);
    CoeffParam cp(p, 12);
    EXPECT_TRUE(cp.textured());
    EXPECT_EQ(cp.memoryBytes(), 0u) << size;
    EXPECT_EQ(cp.latticeMemoryBytes(), latticeFor(12, RGBUsage::Albedo)->memoryBytes());
    // The lookup is the lattice at the texture's bilinear RGB (the wavelength domain's texel value).
    fo::Coeffs got, want;
    const Vec2 uv(0.37f, 0.61f);
    cp.eval(uv, got);
    const Vec4 t = ref.sample(uv);
    latticeFor(12, RGBUsage::Albedo)->lookup(Vec3(t.x, t.y, t.z), 1.0f, want);
    for (int k = 0; k < 12; ++k) EXPECT_EQ(got.c[k], want.c[k]);
  }
  setTextureMemoryLog([](const std::string& s) { std::fprintf(stderr, "%s\n", s.c_str()); });
}

}  // namespace
}  // namespace hf
