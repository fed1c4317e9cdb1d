// Coefficient (Fourier) forms of the materials against their wavelength-domain values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "hydra_fourier/coeffs.h"
#include "hydra_fourier/projection.h"
#include "hydra_core/shading/texture.h"
#include "materials/coefficient_material.h"
#include "tests/materials/bsdf_test_util.h"
#include "tests/materials/fake_input.h"

namespace hf {
namespace {

using test::FakeMaterialInput;

std::unique_ptr<Material> makeMat(const std::string& type, FakeMaterialInput& in) {
  return MaterialRegistry::instance().create("material", type, in.loc(), in);
}

// Mean over the 1 nm grid (trapezoid) of the wavelength-domain eval: what c[0] must equal.
double gridMean(const Material& m, const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s) {
  float lambdas[fourier::kGridCount], out[fourier::kGridCount];
  for (int i = 0; i < fourier::kGridCount; ++i) lambdas[i] = float(fourier::kLambdaMin + i);
  SpectralQuery q{SpectralQuery::Wavelengths, lambdas, fourier::kGridCount};
  m.eval(sc, wo, wi, s, q, out);
  double sum = 0;
  for (int i = 0; i < fourier::kGridCount; ++i) sum += fourier::gridWeight(i) * out[i];
  return sum / (fourier::kGridCount - 1);
}

TEST(MaterialCoefficients, AllThreeHaveACoefficientForm) {
  ShadingContext sc = test::makeContext();
  Vec3 wo = test::dirFrom(sc, 0.8f, 0.3f), wi = test::dirFrom(sc, 0.7f, 3.0f);
  auto eta = std::make_shared<TabulatedSpectrum>(std::vector<float>{400, 500, 600, 700},
                                                 std::vector<float>{1.2f, 0.9f, 0.3f, 0.2f});
  auto k = std::make_shared<TabulatedSpectrum>(std::vector<float>{400, 500, 600, 700},
                                               std::vector<float>{2.0f, 2.4f, 3.0f, 4.0f});
  std::vector<std::pair<std::string, std::function<void(FakeMaterialInput&)>>> cases = {
      {"diffuse", [](FakeMaterialInput& in) { in.set("reflectance", 0.6f); }},
      {"rough_conductor", [&](FakeMaterialInput& in) {
         in.set("alpha", 0.3f).setSpectral("eta", SpectralParam::spectrum(eta)).setSpectral("k", SpectralParam::spectrum(k));
       }},
      {"rough_conductor", [&](FakeMaterialInput& in) {
         in.set("alpha", 0.3f).set("eta", 0.2f).set("k", 3.0f).set("reflectance", 0.5f);
       }},
      {"hydra_material", [](FakeMaterialInput& in) {
         in.set("diffuse/color", 0.7f).set("reflectivity/color", 0.8f).set("reflectivity/glossiness", 0.6f);
       }},
      {"hydra_material", [](FakeMaterialInput& in) { in.set("diffuse/color", 0.4f); }},
  };
  for (auto& [type, setup] : cases) {
    FakeMaterialInput in;
    setup(in);
    auto m = makeMat(type, in);
    auto* cm = dynamic_cast<CoefficientMaterial*>(m.get());
    ASSERT_NE(cm, nullptr) << type;
    for (int n : {8, 12, 16}) {
      cm->prepareCoefficients(n);
      fourier::Coeffs c;
      ASSERT_TRUE(cm->evalCoefficients(sc, wo, wi, nullptr, c)) << type;
      EXPECT_EQ(c.n, n);
      double mean = gridMean(*m, sc, wo, wi, nullptr);
      EXPECT_NEAR(c[0], mean, 2e-3 * mean + 1e-6) << type << " n=" << n;
      EXPECT_FALSE(cm->spectralParams().empty()) << type;
      // Below the surface: black.
      EXPECT_FALSE(cm->evalCoefficients(sc, wo, -wi, nullptr, c)) << type;
    }
  }
}

TEST(MaterialCoefficients, DeltaLobes) {
  ShadingContext sc = test::makeContext();
  Vec3 wo = test::dirFrom(sc, 0.6f, 0.3f);
  for (int which = 0; which < 2; ++which) {
    FakeMaterialInput in;
    if (which == 0) in.set("alpha", 1e-4f).set("eta", 0.2f).set("k", 3.0f);
    else in.set("diffuse/color", 0.5f).set("reflectivity/color", 1.0f).set("reflectivity/glossiness", 1.0f);
    auto m = makeMat(which == 0 ? "rough_conductor" : "hydra_material", in);
    auto* cm = dynamic_cast<CoefficientMaterial*>(m.get());
    cm->prepareCoefficients(12);
    BSDFSample s;
    ASSERT_TRUE(m->sample(sc, wo, 0.01f, Vec2(0.5f, 0.5f), 550, s));
    ASSERT_TRUE(s.flags & kSpecular);
    fourier::Coeffs c;
    ASSERT_TRUE(cm->evalCoefficients(sc, wo, s.wi, &s, c));
    EXPECT_NEAR(c[0], gridMean(*m, sc, wo, s.wi, &s), 1e-3);
  }
}


// The constant-spectrum face (CoefficientMaterial::constantSpectrum, evalScaleOfConstantSpectrum) that
// the Fourier path multiplies through a prepared operand: an untextured diffuse gives, at every
// direction pair, exactly the spectrum and the scale of evalCoefficientsScaled; a textured one has none.
TEST(MaterialCoefficients, ConstantSpectrumIsWhatTheScaledEvaluationGives) {
  ShadingContext sc = test::makeContext();
  FakeMaterialInput in;
  in.set("reflectance", 0.37f);
  auto m = makeMat("diffuse", in);
  auto* cm = dynamic_cast<CoefficientMaterial*>(m.get());
  ASSERT_NE(cm, nullptr);
  cm->prepareCoefficients(21);
  const fourier::Coeffs* cs = cm->constantSpectrum();
  ASSERT_NE(cs, nullptr);
  ASSERT_EQ(cs->n, 21);
  int evaluated = 0;
  for (float a : {0.1f, 0.5f, 0.9f})
    for (float b : {0.2f, 1.7f, 3.0f})
      for (float sign : {1.0f, -1.0f}) {
        const Vec3 wo = test::dirFrom(sc, 0.8f, 0.3f), wi = sign * test::dirFrom(sc, a, b);
        fourier::Coeffs spectrum;
        float s1 = -1, s2 = -2;
        const bool ok1 = cm->evalCoefficientsScaled(sc, wo, wi, nullptr, spectrum, s1);
        const bool ok2 = cm->evalScaleOfConstantSpectrum(sc, wo, wi, nullptr, s2);
        ASSERT_EQ(ok1, ok2);
        if (!ok1) continue;
        ++evaluated;
        EXPECT_EQ(s1, s2);
        ASSERT_EQ(spectrum.n, cs->n);
        EXPECT_EQ(std::memcmp(spectrum.c, cs->c, sizeof(float) * cs->n), 0);
      }
  EXPECT_GE(evaluated, 9);  // the lower hemisphere is black, the upper one is not

  auto tex = std::make_shared<Texture>(2, 2, std::vector<Vec4>(4, Vec4{0.5f, 0.25f, 1.0f, 1.0f}), "flat");
  TextureRef ref;
  ref.texture = tex;
  SpectralParam p = SpectralParam::rgb(Vec3(1.0f, 1.0f, 1.0f), RGBUsage::Albedo);
  p.setTexture(ref);
  FakeMaterialInput tin;
  tin.setSpectral("reflectance", p);
  auto tm = makeMat("diffuse", tin);
  auto* tcm = dynamic_cast<CoefficientMaterial*>(tm.get());
  tcm->prepareCoefficients(21);
  EXPECT_EQ(tcm->constantSpectrum(), nullptr);
}

}  // namespace
}  // namespace hf
