// Dielectric, plastic, blend, gltf and thin_film materials: dielectric, plastic, blend, gltf, thin_film (+ the Airy stack). Sampling
// against pdf (χ²), energy (furnace), reciprocity, Fresnel conservation, coefficient forms against
// the projected wavelength-domain values, thin-film tables against the projected Airy formula,
// parameter validation (FakeMaterialInput and the real loader).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "hydra_fourier/coeffs.h"
#include "hydra_fourier/projection.h"
#include "materials/airy.h"
#include "materials/coefficient_material.h"
#include "materials/fresnel.h"
#include "tests/core/test_loader_util.h"
#include "tests/materials/bsdf_test_util.h"
#include "tests/materials/fake_input.h"

namespace hf {
namespace {

using test::FakeMaterialInput;
using Setup = std::function<void(FakeMaterialInput&)>;

std::unique_ptr<Material> make(const std::string& type, FakeMaterialInput& in) {
  return MaterialRegistry::instance().create("material", type, in.loc(), in);
}
std::unique_ptr<Material> make(const std::string& type, const Setup& s) {
  FakeMaterialInput in;
  s(in);
  auto m = make(type, in);
  EXPECT_TRUE(in.unused().empty()) << type << ": unused parameter " << (in.unused().empty() ? "" : in.unused()[0]);
  return m;
}
// The mean over N samples (seeded rng) of value / pdf at 550 nm, transmitted ones times η² (the
// radiance scaling undone): 1 for a lossless material.
double meanWeightEtaUndone(const Material& m, const ShadingContext& sc, const Vec3& wo, uint64_t seed, int N) {
  test::Rng rng(seed);
  double sum = 0;
  for (int i = 0; i < N; ++i) {
    BSDFSample s;
    if (!m.sample(sc, wo, rng.uniform(), rng.uniform2(), 550.0f, s)) continue;
    float v, l = 550;
    m.eval(sc, wo, s.wi, &s, SpectralQuery{SpectralQuery::Wavelengths, &l, 1}, &v);
    double w = v / s.pdf;
    if (s.flags & kTransmission) w *= double(s.eta) * s.eta;
    sum += w;
  }
  return sum / N;
}
std::string errorOf(const std::string& type, const Setup& s) {
  try {
    make(type, s);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

SpectralQuery gridQuery(std::vector<float>& lambdas) {
  lambdas.resize(fourier::kGridCount);
  for (int i = 0; i < fourier::kGridCount; ++i) lambdas[i] = float(fourier::kLambdaMin + i);
  return SpectralQuery{SpectralQuery::Wavelengths, lambdas.data(), fourier::kGridCount};
}
// The projection of the wavelength-domain eval on the 1 nm grid.
fourier::CoeffsD projectedEval(const Material& m, const ShadingContext& sc, const Vec3& wo, const Vec3& wi,
                               const BSDFSample* s, int n) {
  std::vector<float> l;
  SpectralQuery q = gridQuery(l);
  std::vector<float> out(fourier::kGridCount);
  m.eval(sc, wo, wi, s, q, out.data());
  return fourier::projectGrid(out.data(), n);
}
double maxDiff(const fourier::Coeffs& a, const fourier::CoeffsD& b) {
  double d = 0;
  for (int k = 0; k < b.n; ++k) d = std::max(d, std::abs(double(a[k]) - b[k]));
  return d;
}

std::shared_ptr<TabulatedSpectrum> tab(std::vector<float> l, std::vector<float> v) {
  return std::make_shared<TabulatedSpectrum>(std::move(l), std::move(v));
}
// Cauchy-like glass dispersion n(λ) = 1.5 + 4200/λ² (BK7-ish).
SpectralParam glassIor() {
  std::vector<float> l, v;
  for (float x = 350; x <= 840; x += 10) {
    l.push_back(x);
    v.push_back(1.5f + 4200.0f / (x * x));
  }
  return SpectralParam::spectrum(tab(l, v), 1.0f, RGBUsage::Unbounded);
}

// ------------------------------------------------------------------ non-delta configurations
struct Case {
  const char* type;
  Setup setup;
};
std::vector<Case> roughCases() {
  return {
      {"plastic", [](FakeMaterialInput& in) { in.set("reflectance", Vec3(0.8f, 0.4f, 0.1f)).set("alpha", 0.2f); }},
      {"plastic", [](FakeMaterialInput& in) {
         in.set("reflectance", 0.9f).set("alpha", 0.6f).set("nonlinear", 1.0f).set("int_ior", 1.7f);
         in.setAttr("fresnel", "type", "schlick");
       }},
      {"plastic", [](FakeMaterialInput& in) {
         in.set("reflectance", Vec3(0.3f, 0.6f, 0.9f)).set("alpha", 0.3f).setAttr("fresnel", "type", "belcour");
       }},
      {"gltf", [](FakeMaterialInput& in) { in.set("color", Vec3(0.7f, 0.5f, 0.2f)).set("roughness", 0.4f); }},
      {"gltf", [](FakeMaterialInput& in) {
         in.set("color", Vec3(0.9f, 0.6f, 0.3f)).set("metalness", 0.7f).set("coat", 0.5f).set("glossiness", 0.7f);
       }},
      {"thin_film", [](FakeMaterialInput& in) {
         in.set("alpha", 0.3f).set("eta", 0.2f).set("k", 3.0f);
         in.set("layers/layer[0]/thickness", 300.0f).set("layers/layer[0]/eta", 1.4f);
       }},
  };
}

TEST(TransportSampling, Chi2NonDelta) {
  ShadingContext sc = test::makeContext();
  uint64_t seed = 11;
  for (const auto& c : roughCases()) {
    auto m = make(c.type, c.setup);
    for (float cosO : {0.9f, 0.4f, 0.1f}) {
      Vec3 wo = test::dirFrom(sc, cosO, 1.1f);
      auto r = test::chi2Test(*m, sc, wo, 300000, seed++);
      EXPECT_GT(r.pValue, 1e-4) << c.type << " cos " << cosO << ": " << r.message;
      EXPECT_EQ(r.pdfMismatch, 0) << c.type;
      EXPECT_EQ(r.badSamples, 0) << c.type;
      EXPECT_FALSE(r.outsideSupport) << c.type;
      EXPECT_NEAR(r.pdfIntegral, double(r.accepted) / 300000.0, 0.02) << c.type;
    }
  }
}

TEST(TransportSampling, Chi2Blend) {
  auto a = make("plastic", [](FakeMaterialInput& in) { in.set("reflectance", 0.5f).set("alpha", 0.3f); });
  auto b = make("gltf", [](FakeMaterialInput& in) { in.set("color", 0.8f).set("metalness", 1.0f).set("roughness", 0.3f); });
  auto bl = make("blend", [&](FakeMaterialInput& in) {
    in.set("weight", 0.3f).setMaterial("bsdf_1", a.get()).setMaterial("bsdf_2", b.get());
  });
  ShadingContext sc = test::makeContext();
  auto r = test::chi2Test(*bl, sc, test::dirFrom(sc, 0.6f, 0.2f), 300000, 99);
  EXPECT_GT(r.pValue, 1e-4) << r.message;
  EXPECT_EQ(r.pdfMismatch, 0);
}

TEST(TransportEnergy, FurnaceAtMostOne) {
  ShadingContext sc = test::makeContext();
  std::vector<Case> cases = roughCases();
  cases.push_back({"plastic", [](FakeMaterialInput& in) { in.set("reflectance", 1.0f).set("alpha", 0.05f); }});
  cases.push_back({"plastic", [](FakeMaterialInput& in) { in.set("reflectance", 1.0f).set("alpha", 1e-4f); }});
  cases.push_back({"gltf", [](FakeMaterialInput& in) { in.set("color", 1.0f).set("roughness", 0.9f).set("coat", 1.0f); }});
  cases.push_back({"gltf", [](FakeMaterialInput& in) { in.set("color", 1.0f).set("metalness", 1.0f).set("roughness", 0.1f); }});
  cases.push_back({"thin_film", [](FakeMaterialInput& in) {
    in.set("alpha", 1e-4f).set("eta", 1.5f).set("layers/layer[0]/thickness", 500.0f).set("layers/layer[0]/eta", 2.0f);
  }});
  cases.push_back({"dielectric", [](FakeMaterialInput& in) { in.set("int_ior", 1.5f); }});
  for (const auto& c : cases) {
    auto m = make(c.type, c.setup);
    for (float cosO : {1.0f, 0.5f, 0.05f}) {
      Vec3 wo = test::dirFrom(sc, cosO, 0.4f);
      SpectralQuery rgb{SpectralQuery::RGB, nullptr, 3};
      auto f = test::furnace(*m, sc, wo, 100000, 5, rgb);
      EXPECT_FALSE(f.nonFinite) << c.type;
      for (int ch = 0; ch < 3; ++ch) {
        // Transmission through glass (radiance convention) may exceed 1 (×η²); the
        // energy check for the dielectric is done with the η² factor undone below.
        if (std::string(c.type) == "dielectric") continue;
        EXPECT_LE(f.mean[ch], 1.0 + 4 * f.stderr_[ch] + 2e-3) << c.type << " cos " << cosO << " ch " << ch;
      }
    }
  }
}

TEST(TransportEnergy, Reciprocity) {
  ShadingContext sc = test::makeContext();
  test::Rng rng(7);
  std::vector<Case> cases = roughCases();
  auto a = make("plastic", [](FakeMaterialInput& in) { in.set("reflectance", 0.5f).set("alpha", 0.3f); });
  auto b = make("gltf", [](FakeMaterialInput& in) { in.set("color", 0.8f).set("metalness", 0.5f); });
  std::vector<std::unique_ptr<Material>> mats;
  for (const auto& c : cases) mats.push_back(make(c.type, c.setup));
  mats.push_back(make("blend", [&](FakeMaterialInput& in) {
    in.set("weight", 0.6f).setMaterial("bsdf_1", a.get()).setMaterial("bsdf_2", b.get());
  }));
  std::vector<float> l = {450.0f, 550.0f, 650.0f};
  SpectralQuery q{SpectralQuery::Wavelengths, l.data(), 3};
  for (const auto& m : mats) {
    for (int t = 0; t < 200; ++t) {
      float c1 = 0.05f + 0.95f * rng.uniform(), c2 = 0.05f + 0.95f * rng.uniform();
      Vec3 wo = test::dirFrom(sc, c1, 6.28f * rng.uniform()), wi = test::dirFrom(sc, c2, 6.28f * rng.uniform());
      float f1[3], f2[3];
      m->eval(sc, wo, wi, nullptr, q, f1);
      m->eval(sc, wi, wo, nullptr, q, f2);
      for (int i = 0; i < 3; ++i) {
        double a1 = f1[i] / c2, a2 = f2[i] / c1;  // f = eval / cos θi
        EXPECT_NEAR(a1, a2, 1e-4 + 1e-3 * std::max(a1, a2)) << m->typeName();
      }
    }
  }
}

// ------------------------------------------------------------------ dielectric
TEST(TransportDielectric, FresnelConservationAndSnell) {
  for (float ior : {1.33f, 1.5f, 2.4f}) {
    auto m = make("dielectric", [&](FakeMaterialInput& in) { in.set("int_ior", ior).set("ext_ior", 1.0f); });
    ShadingContext sc = test::makeContext();
    for (float cosO : {0.95f, 0.6f, 0.2f, -0.95f, -0.8f, -0.5f, -0.2f}) {
      Vec3 wo = test::dirFrom(sc, cosO, 0.7f);
      SpectralQuery rgb{SpectralQuery::RGB, nullptr, 3};
      double pr = 0, pt = 0, vr = 0, vt = 0;
      float etaRel = 0;
      for (float uc : {0.0f, 0.999999f}) {
        BSDFSample s;
        if (!m->sample(sc, wo, uc, Vec2(0.5f, 0.5f), 550.0f, s)) continue;
        float v[3];
        m->eval(sc, wo, s.wi, &s, rgb, v);
        EXPECT_NEAR(v[0], v[2], 1e-7);
        if (s.flags & kReflection) {
          pr = s.pdf;
          vr = v[0];
          EXPECT_NEAR(dot(s.wi, sc.frame.n), cosO, 1e-5);
        } else {
          pt = s.pdf;
          vt = v[0];
          etaRel = s.eta;
          float cosT = dot(s.wi, sc.frame.n);
          EXPECT_LT(cosT * cosO, 0.0f);
          // Snell: η_o sin θo = η_i sin θi
          EXPECT_NEAR(std::sqrt(1 - cosO * cosO), etaRel * std::sqrt(std::max(0.0f, 1 - cosT * cosT)), 1e-4);
          EXPECT_FALSE(s.wavelengthDependentDirection);
        }
      }
      EXPECT_NEAR(pr + pt, 1.0, 1e-6) << ior << " " << cosO;
      EXPECT_NEAR(vr, pr, 1e-6);
      if (pt > 0) {
        EXPECT_NEAR(vt * etaRel * etaRel, pt, 1e-5);  // radiance convention (η_o/η_i)²
        EXPECT_NEAR(vr + vt * etaRel * etaRel, 1.0, 1e-5);
      }
      EXPECT_NEAR(pr, fresnelDielectric(cosO, ior), 1e-6);
    }
  }
}

TEST(TransportDielectric, EnergyWithEtaUndone) {
  auto m = make("dielectric", [](FakeMaterialInput& in) { in.set("int_ior", 1.5f); });
  ShadingContext sc = test::makeContext();
  for (float cosO : {0.9f, 0.3f, -0.9f, -0.3f}) {
    Vec3 wo = test::dirFrom(sc, cosO, 0.1f);
    EXPECT_NEAR(meanWeightEtaUndone(*m, sc, wo, 3, 20000), 1.0, 1e-5) << cosO;
  }
}

TEST(TransportDielectric, DispersionUsesTheHero) {
  auto m = make("dielectric", [](FakeMaterialInput& in) { in.setSpectral("int_ior", glassIor()); });
  ShadingContext sc = test::makeContext();
  Vec3 wo = test::dirFrom(sc, 0.5f, 0.3f);
  BSDFSample s1, s2, sr;
  ASSERT_TRUE(m->sample(sc, wo, 0.99f, Vec2(0.5f, 0.5f), 400.0f, s1));
  ASSERT_TRUE(m->sample(sc, wo, 0.99f, Vec2(0.5f, 0.5f), 700.0f, s2));
  EXPECT_TRUE(s1.flags & kTransmission);
  EXPECT_TRUE(s1.wavelengthDependentDirection);
  EXPECT_GT(length(s1.wi - s2.wi), 1e-3f);  // blue bends more
  EXPECT_GT(s1.eta, s2.eta);
  ASSERT_TRUE(m->sample(sc, wo, 0.0f, Vec2(0.5f, 0.5f), 400.0f, sr));
  EXPECT_TRUE(sr.flags & kReflection);
  EXPECT_FALSE(sr.wavelengthDependentDirection);
  // RGB domain (hero 0): no dispersion flag
  BSDFSample s0;
  ASSERT_TRUE(m->sample(sc, wo, 0.99f, Vec2(0.5f, 0.5f), 0.0f, s0));
  EXPECT_FALSE(s0.wavelengthDependentDirection);
  // A constant IOR never sets the flag
  auto c = make("dielectric", [](FakeMaterialInput& in) { in.set("int_ior", 1.5f); });
  BSDFSample sc1;
  ASSERT_TRUE(c->sample(sc, wo, 0.99f, Vec2(0.5f, 0.5f), 400.0f, sc1));
  EXPECT_FALSE(sc1.wavelengthDependentDirection);
}

// ------------------------------------------------------------------ coefficient forms
TEST(TransportCoefficients, EqualProjectedWavelengthForms) {
  ShadingContext sc = test::makeContext();
  Vec3 wo = test::dirFrom(sc, 0.8f, 0.3f), wi = test::dirFrom(sc, 0.55f, 3.3f);
  std::vector<Case> cases = roughCases();
  cases.push_back({"plastic", [](FakeMaterialInput& in) {
    in.setSpectral("reflectance", SpectralParam::rgb(Vec3(0.1f, 0.7f, 0.3f), RGBUsage::Albedo)).set("nonlinear", 1.0f);
  }});
  cases.push_back({"gltf", [](FakeMaterialInput& in) {
    in.set("color", Vec3(0.2f, 0.3f, 0.9f)).set("metalness", 0.4f).set("coat", 0.8f).set("roughness", 0.2f);
  }});
  for (const auto& c : cases) {
    if (std::string(c.type) == "thin_film") continue;  // checked at its table nodes below
    auto m = make(c.type, c.setup);
    auto* cm = dynamic_cast<CoefficientMaterial*>(m.get());
    ASSERT_NE(cm, nullptr);
    for (int n : {8, 16}) {
      cm->prepareCoefficients(n);
      fourier::Coeffs got;
      ASSERT_TRUE(cm->evalCoefficients(sc, wo, wi, nullptr, got)) << c.type;
      fourier::CoeffsD want = projectedEval(*m, sc, wo, wi, nullptr, n);
      EXPECT_LT(maxDiff(got, want), 1e-5 * std::max(1.0, std::abs(want[0]))) << c.type << " n " << n;
    }
  }
}

TEST(TransportCoefficients, BlendIsTheWeightedSum) {
  auto a = make("plastic", [](FakeMaterialInput& in) { in.set("reflectance", Vec3(0.9f, 0.2f, 0.2f)); });
  auto b = make("gltf", [](FakeMaterialInput& in) { in.set("color", Vec3(0.1f, 0.8f, 0.2f)); });
  auto inner = make("blend", [&](FakeMaterialInput& in) {
    in.set("weight", 0.25f).setMaterial("bsdf_1", a.get()).setMaterial("bsdf_2", b.get());
  });
  auto outer = make("blend", [&](FakeMaterialInput& in) {
    in.set("weight", 0.5f).setMaterial("bsdf_1", inner.get()).setMaterial("bsdf_2", a.get());
  });
  ShadingContext sc = test::makeContext();
  Vec3 wo = test::dirFrom(sc, 0.7f, 0.3f), wi = test::dirFrom(sc, 0.6f, 2.0f);
  auto* cm = dynamic_cast<CoefficientMaterial*>(outer.get());
  cm->prepareCoefficients(12);
  fourier::Coeffs got;
  ASSERT_TRUE(cm->evalCoefficients(sc, wo, wi, nullptr, got));
  EXPECT_LT(maxDiff(got, projectedEval(*outer, sc, wo, wi, nullptr, 12)), 1e-5);
  // eval = weighted sum of the children (wavelength domain)
  float l = 500, va, vb, vo;
  SpectralQuery q{SpectralQuery::Wavelengths, &l, 1};
  a->eval(sc, wo, wi, nullptr, q, &va);
  b->eval(sc, wo, wi, nullptr, q, &vb);
  outer->eval(sc, wo, wi, nullptr, q, &vo);
  EXPECT_NEAR(vo, 0.5f * (0.75f * va + 0.25f * vb) + 0.5f * va, 1e-6);
  EXPECT_NEAR(outer->pdf(sc, wo, wi), 0.5f * (0.75f * a->pdf(sc, wo, wi) + 0.25f * b->pdf(sc, wo, wi)) +
                                          0.5f * a->pdf(sc, wo, wi), 1e-6);
}

TEST(TransportCoefficients, DielectricBothIorKinds) {
  ShadingContext sc = test::makeContext();
  for (bool spectral : {false, true}) {
    auto m = make("dielectric", [&](FakeMaterialInput& in) {
      if (spectral) in.setSpectral("int_ior", glassIor());
      else in.set("int_ior", 1.6f);
    });
    auto* cm = dynamic_cast<CoefficientMaterial*>(m.get());
    cm->prepareCoefficients(12);
    for (int j : {0, 40, 100, 150}) {
      for (float side : {1.0f, -1.0f}) {
        float c = side * float(AngleThicknessTable::nodeCos(j));
        Vec3 wo = test::dirFrom(test::makeContext(), c, 0.5f);
        for (int lobe : {0, 1}) {
          BSDFSample s;
          s.flags = (lobe ? kTransmission : kReflection) | kSpecular;
          s.lobe = lobe;
          fourier::Coeffs got;
          if (!cm->evalCoefficients(sc, wo, wo, &s, got)) continue;
          fourier::CoeffsD want = projectedEval(*m, sc, wo, wo, &s, 12);
          // the table interpolates in θ; at its nodes it is the projection (float direction round-off)
          EXPECT_LT(maxDiff(got, want), spectral ? 2e-5 : 1e-6) << spectral << " j " << j << " side " << side << " lobe " << lobe;
        }
      }
    }
  }
}

TEST(TransportCoefficients, BlendWithDeltaChild) {
  // A delta lobe of a child keeps value/pdf of the child; eval/evalCoefficients agree.
  auto glass = make("dielectric", [](FakeMaterialInput& in) { in.set("int_ior", 1.5f); });
  auto pl = make("plastic", [](FakeMaterialInput& in) { in.set("reflectance", 0.5f); });
  auto bl = make("blend", [&](FakeMaterialInput& in) {
    in.set("weight", 0.4f).setMaterial("bsdf_1", pl.get()).setMaterial("bsdf_2", glass.get());
  });
  EXPECT_EQ(bl->flags(), glass->flags() | pl->flags());
  auto* cm = dynamic_cast<CoefficientMaterial*>(bl.get());
  cm->prepareCoefficients(8);
  ShadingContext sc = test::makeContext();
  Vec3 wo = test::dirFrom(sc, 0.7f, 0.3f);
  test::Rng rng(1);
  int deltas = 0, glossy = 0;
  for (int i = 0; i < 2000; ++i) {
    BSDFSample s;
    if (!bl->sample(sc, wo, rng.uniform(), rng.uniform2(), 550.0f, s)) continue;
    float l = 550, v;
    bl->eval(sc, wo, s.wi, &s, SpectralQuery{SpectralQuery::Wavelengths, &l, 1}, &v);
    fourier::Coeffs c;
    ASSERT_TRUE(cm->evalCoefficients(sc, wo, s.wi, &s, c));
    EXPECT_NEAR(c[0], v, 1e-5);
    if (s.flags & kSpecular) {
      ++deltas;
      BSDFSample cs = s;
      cs.lobe = s.lobe >> 1;
      float vc;
      glass->eval(sc, wo, s.wi, &cs, SpectralQuery{SpectralQuery::Wavelengths, &l, 1}, &vc);
      EXPECT_NEAR(v / s.pdf, vc / (s.pdf / 0.4f), 1e-5);
    } else {
      ++glossy;
      EXPECT_NEAR(s.pdf, bl->pdf(sc, wo, s.wi), 1e-4f * s.pdf);
    }
  }
  EXPECT_NEAR(deltas / 2000.0, 0.4, 0.05);
  EXPECT_GT(glossy, 0);
}

// ------------------------------------------------------------------ Airy
TEST(TransportAiry, NoLayerIsFresnel) {
  for (double c : {1.0, 0.7, 0.3, 0.05}) {
    Complex m[2] = {Complex(1.0), Complex(1.5)};
    double t[2] = {0, 0};
    AiryResult r = airyStack(550, c, m, t, 2);
    EXPECT_NEAR(r.R, fresnelDielectric(float(c), 1.5f), 1e-6);
    EXPECT_NEAR(r.R + r.T, 1.0, 1e-12);
    Complex mc[2] = {Complex(1.0), Complex(0.2, 3.0)};
    EXPECT_NEAR(airyStack(550, c, mc, t, 2).R, fresnelConductor(float(c), 0.2f, 3.0f), 1e-6);
  }
}

TEST(TransportAiry, QuarterWaveAndLosslessStacks) {
  // Normal incidence quarter-wave layer: R = ((n1 n3 − n2²)/(n1 n3 + n2²))².
  const double n1 = 1, n2 = 1.38, n3 = 1.52, lambda = 550, d = lambda / (4 * n2);
  Complex m[3] = {Complex(n1), Complex(n2), Complex(n3)};
  double t[3] = {0, d, 0};
  double want = std::pow((n1 * n3 - n2 * n2) / (n1 * n3 + n2 * n2), 2);
  EXPECT_NEAR(airyStack(lambda, 1.0, m, t, 3).R, want, 1e-12);
  // Zero thickness = no layer.
  double t0[3] = {0, 0, 0};
  Complex m2[2] = {Complex(n1), Complex(n3)};
  double tt[2] = {0, 0};
  EXPECT_NEAR(airyStack(480, 0.6, m, t0, 3).R, airyStack(480, 0.6, m2, tt, 2).R, 1e-12);
  // Lossless multilayer: R + T = 1, for both directions.
  Complex ml[5] = {Complex(1.0), Complex(2.3), Complex(1.38), Complex(2.0), Complex(1.5)};
  double tl[5] = {0, 120, 250, 80, 0};
  Complex mr[5] = {Complex(1.5), Complex(2.0), Complex(1.38), Complex(2.3), Complex(1.0)};
  double tr[5] = {0, 80, 250, 120, 0};
  for (double lam : {400.0, 550.0, 700.0})
    for (double c : {1.0, 0.6, 0.2}) {
      AiryResult a = airyStack(lam, c, ml, tl, 5);
      EXPECT_NEAR(a.R + a.T, 1.0, 1e-10);
      AiryResult b = airyStack(lam, c, mr, tr, 5);
      EXPECT_NEAR(b.R + b.T, 1.0, 1e-10);
    }
  // Reciprocity of the transmittance for a lossless stack: T(outside→in, θ) = T(inside→out, θ').
  double c1 = 0.7, s1 = std::sqrt(1 - c1 * c1), c3 = std::sqrt(1 - s1 * s1 / (1.5 * 1.5));
  EXPECT_NEAR(airyStack(500, c1, ml, tl, 5).T, airyStack(500, c3, mr, tr, 5).T, 1e-10);
  // Absorbing layer: R + T < 1.
  Complex ma[3] = {Complex(1.0), Complex(2.0, 0.3), Complex(1.5)};
  double ta[3] = {0, 100, 0};
  AiryResult aa = airyStack(500, 0.8, ma, ta, 3);
  EXPECT_LT(aa.R + aa.T, 0.99);
}

// ------------------------------------------------------------------ thin film
TEST(TransportThinFilm, TableEqualsProjectedAiryAtNodes) {
  ShadingContext sc = test::makeContext();
  for (bool map : {false, true}) {
    auto m = make("thin_film", [&](FakeMaterialInput& in) {
      in.set("alpha", 1e-4f).set("eta", 0.3f).set("k", 2.5f);
      in.set("layers/layer[0]/thickness", 350.0f).set("layers/layer[0]/eta", 1.33f);
      in.set("layers/layer[1]/thickness", 100.0f).set("layers/layer[1]/eta", 2.0f).set("layers/layer[1]/k", 0.05f);
      if (map) {
        in.setAttr("thickness_map", "min", "100").setAttr("thickness_map", "max", "140");
        in.set("thickness_map", 0.5f);  // the stand-in for a texture: t = 0.5 -> 120 nm
      }
    });
    auto* cm = dynamic_cast<CoefficientMaterial*>(m.get());
    const int n = 16;
    cm->prepareCoefficients(n);
    EXPECT_GT(cm->coefficientMemoryBytes(), 0u);
    EXPECT_EQ(cm->coefficientMemoryBytes(), size_t(180) * (map ? 9 : 1) * n * sizeof(float)) << cm->coefficientDescription();
    for (int j : {0, 30, 90, 170}) {
      float c = float(AngleThicknessTable::nodeCos(j));
      Vec3 wo = test::dirFrom(sc, c, 0.5f);
      BSDFSample s;
      s.flags = kReflection | kSpecular;
      s.lobe = 0;
      fourier::Coeffs got;
      ASSERT_TRUE(cm->evalCoefficients(sc, wo, wo, &s, got));
      fourier::CoeffsD want = projectedEval(*m, sc, wo, wo, &s, n);
      EXPECT_LT(maxDiff(got, want), 1e-5) << "map " << map << " j " << j;
    }
  }
}

TEST(TransportThinFilm, ThicknessInterpolationBetweenNodes) {
  // Between thickness samples (every 5 nm) the bilinear table stays close to the projection.
  ShadingContext sc = test::makeContext();
  auto m = make("thin_film", [&](FakeMaterialInput& in) {
    in.set("alpha", 1e-4f).set("eta", 1.5f).set("layers/layer[0]/thickness", 0.0f).set("layers/layer[0]/eta", 1.33f);
    in.setAttr("thickness_map", "min", "200").setAttr("thickness_map", "max", "400").set("thickness_map", 0.3131f);
  });
  auto* cm = dynamic_cast<CoefficientMaterial*>(m.get());
  cm->prepareCoefficients(12);
  EXPECT_EQ(cm->coefficientMemoryBytes(), size_t(180) * 41 * 12 * sizeof(float)) << cm->coefficientDescription();
  Vec3 wo = test::dirFrom(sc, 0.77f, 0.5f);
  BSDFSample s;
  s.flags = kReflection | kSpecular;
  fourier::Coeffs got;
  ASSERT_TRUE(cm->evalCoefficients(sc, wo, wo, &s, got));
  EXPECT_LT(maxDiff(got, projectedEval(*m, sc, wo, wo, &s, 12)), 5e-3);
}

TEST(TransportThinFilm, TransparentConservesEnergy) {
  auto m = make("thin_film", [](FakeMaterialInput& in) {
    in.set("alpha", 1e-4f).set("eta", 1.5f).set("transparent", 1.0f);
    in.set("layers/layer[0]/thickness", 400.0f).set("layers/layer[0]/eta", 1.33f);
  });
  ShadingContext sc = test::makeContext();
  for (float cosO : {0.9f, 0.4f, -0.9f, -0.5f}) {
    Vec3 wo = test::dirFrom(sc, cosO, 0.2f);
    EXPECT_NEAR(meanWeightEtaUndone(*m, sc, wo, 4, 20000), 1.0, 1e-4) << cosO;  // lossless film: R + T = 1
  }
  auto* cm = dynamic_cast<CoefficientMaterial*>(m.get());
  cm->prepareCoefficients(12);
  EXPECT_EQ(cm->coefficientMemoryBytes(), size_t(4) * 180 * 12 * sizeof(float));
  // transmitted lobe at a node, from the substrate side
  Vec3 wo = test::dirFrom(sc, -float(AngleThicknessTable::nodeCos(20)), 0.2f);
  BSDFSample s;
  s.flags = kTransmission | kSpecular;
  s.lobe = 1;
  fourier::Coeffs got;
  ASSERT_TRUE(cm->evalCoefficients(sc, wo, wo, &s, got));
  EXPECT_LT(maxDiff(got, projectedEval(*m, sc, wo, wo, &s, 12)), 1e-5);
}

TEST(TransportThinFilm, AlphaZeroIsASmoothFilm) {
  // HydraCore3 documents <alpha val="0.0"/>: a smooth film, identical to a tiny alpha.
  auto film = [](float a) {
    return make("thin_film", [a](FakeMaterialInput& in) {
      in.set("alpha", a).set("eta", 1.5f).set("layers/layer[0]/thickness", 300.0f).set("layers/layer[0]/eta", 1.33f);
    });
  };
  auto zero = film(0.0f), tiny = film(1e-4f), rough = film(0.2f);
  EXPECT_TRUE(zero->flags() & kSpecular);
  EXPECT_FALSE(rough->flags() & kSpecular);
  ShadingContext sc = test::makeContext();
  Vec3 wo = test::dirFrom(sc, 0.7f, 0.4f);
  BSDFSample s0, s1;
  ASSERT_TRUE(zero->sample(sc, wo, 0.3f, {0.2f, 0.6f}, 550.0f, s0));
  ASSERT_TRUE(tiny->sample(sc, wo, 0.3f, {0.2f, 0.6f}, 550.0f, s1));
  EXPECT_TRUE(s0.flags & kSpecular);
  // mirror direction: wi = reflect(wo) about the normal
  EXPECT_NEAR(dot(s0.wi, sc.ns), dot(wo, sc.ns), 1e-5f);
  EXPECT_NEAR(length(s0.wi - s1.wi), 0.0f, 1e-6f);
  std::vector<float> l;
  SpectralQuery q = gridQuery(l);
  std::vector<float> a(q.n), b(q.n);
  zero->eval(sc, wo, s0.wi, &s0, q, a.data());
  tiny->eval(sc, wo, s1.wi, &s1, q, b.data());
  for (int i = 0; i < q.n; i += 7) EXPECT_FLOAT_EQ(a[i], b[i]) << l[i];
  // the film's interference makes the reflectance vary with λ
  EXPECT_GT(*std::max_element(a.begin(), a.end()) - *std::min_element(a.begin(), a.end()), 0.02f);
}

TEST(TransportThinFilm, RoughTableAtNodes) {
  // A rough film: evalCoefficients = table(wo·h) × geometry; at a half-vector angle that is a node
  // the result equals the projection.
  auto m = make("thin_film", [](FakeMaterialInput& in) {
    in.set("alpha", 0.3f).set("eta", 1.5f).set("layers/layer[0]/thickness", 250.0f).set("layers/layer[0]/eta", 1.9f);
  });
  auto* cm = dynamic_cast<CoefficientMaterial*>(m.get());
  cm->prepareCoefficients(12);
  ShadingContext sc = test::makeContext();
  Vec3 wo = test::dirFrom(sc, 0.8f, 0.3f), wi = test::dirFrom(sc, 0.5f, 2.6f);
  fourier::Coeffs got;
  ASSERT_TRUE(cm->evalCoefficients(sc, wo, wi, nullptr, got));
  // not at a node: interpolation error only (smooth in θ)
  EXPECT_LT(maxDiff(got, projectedEval(*m, sc, wo, wi, nullptr, 12)), 2e-4);
}

// ------------------------------------------------------------------ validation
TEST(TransportValidation, BadParameters) {
  EXPECT_NE(errorOf("plastic", [](FakeMaterialInput& in) { in.set("alpha", 0.0f); }).find("alpha"), std::string::npos);
  EXPECT_NE(errorOf("plastic", [](FakeMaterialInput& in) { in.set("alpha", 1.5f); }).find("outside (0, 1]"), std::string::npos);
  EXPECT_NE(errorOf("plastic", [](FakeMaterialInput& in) { in.set("int_ior", -1.0f); }).find("int_ior must be > 0"), std::string::npos);
  EXPECT_NE(errorOf("plastic", [](FakeMaterialInput& in) { in.setAttr("fresnel", "type", "fancy"); }).find("valid choices"), std::string::npos);
  EXPECT_NE(errorOf("dielectric", [](FakeMaterialInput& in) { in.set("int_ior", 0.0f); }).find("fake.xml:int_ior"), std::string::npos);
  EXPECT_NE(errorOf("dielectric", [](FakeMaterialInput& in) { in.set("ext_ior", -2.0f); }).find("ext_ior must be > 0"), std::string::npos);
  EXPECT_NE(errorOf("gltf", [](FakeMaterialInput& in) { in.set("fresnel_ior", 0.0f); }).find("fresnel_ior"), std::string::npos);
  EXPECT_NE(errorOf("gltf", [](FakeMaterialInput& in) { in.set("metalness", 2.0f); }).find("metalness"), std::string::npos);
  EXPECT_NE(errorOf("gltf", [](FakeMaterialInput& in) { in.set("roughness", 0.2f).set("glossiness", 0.3f); }).find("not both"), std::string::npos);
  EXPECT_NE(errorOf("thin_film", [](FakeMaterialInput& in) {
              in.set("layers/layer[0]/thickness", -5.0f);
            }).find("negative"), std::string::npos);
  EXPECT_NE(errorOf("thin_film", [](FakeMaterialInput& in) { in.set("alpha", -0.1f); }).find("alpha"), std::string::npos);
  EXPECT_NE(errorOf("thin_film", [](FakeMaterialInput& in) { in.set("alpha", 1.5f); }).find("outside [0, 1]"), std::string::npos);
  EXPECT_NE(errorOf("thin_film", [](FakeMaterialInput& in) { in.set("ext_ior", 0.0f); }).find("ext_ior"), std::string::npos);
  EXPECT_NE(errorOf("thin_film", [](FakeMaterialInput& in) {
              in.set("layers/layer[0]/thickness", 5.0f).set("layers/layer[0]/eta", -1.33f);
            }).find("must be > 0"), std::string::npos);
  EXPECT_NE(errorOf("thin_film", [](FakeMaterialInput& in) {
              in.set("layers/layer[0]/thickness", 5.0f).setAttr("thickness_map", "min", "-3").setAttr("thickness_map", "max", "10");
            }).find("negative"), std::string::npos);
  EXPECT_NE(errorOf("thin_film", [](FakeMaterialInput& in) { in.set("transparent", 1.0f).set("alpha", 0.3f); }).find("not supported"),
            std::string::npos);
  EXPECT_NE(errorOf("thin_film", [](FakeMaterialInput& in) { in.set("transparent", 1.0f).set("alpha", 1e-4f).set("k", 1.0f); }).find("k = 0"),
            std::string::npos);
  EXPECT_NE(errorOf("blend", [](FakeMaterialInput& in) { in.set("weight", 0.5f); }).find("bsdf_1"), std::string::npos);
  EXPECT_NE(errorOf("blend", [](FakeMaterialInput& in) { in.set("weight", 1.5f); }).find("weight"), std::string::npos);
}

// The real loader: repeated <layer> elements, blends with forward references, cycles, missing ids.
// `extra` goes into the <scene> (more instances, remap lists: only used materials are built).
std::string sceneWith(const std::string& materials, const std::string& extra = "") {
  return std::string("<?xml version=\"1.0\"?>\n") +
         R"(<spectra_lib><spectrum id="0" name="flat" value="400 1.5 700 1.5"/></spectra_lib>)" "\n" + materials + "\n" +
         R"(<geometry_lib><mesh id="0" name="quad" type="vsgf" loc="quad.vsgf"/></geometry_lib>
<lights_lib><light id="0" name="l" type="point" shape="point" distribution="uniform"><intensity><color val="1 1 1"/><multiplier val="2"/></intensity></light></lights_lib>
<cam_lib><camera id="0" name="c" type="uvn"><fov>40</fov><nearClipPlane>0.01</nearClipPlane><farClipPlane>100</farClipPlane><position>0 1 5</position><look_at>0 0 0</look_at><up>0 1 0</up></camera></cam_lib>
<render_lib><render_settings type="HydraModern" id="0"><width>8</width><height>8</height><trace_depth>5</trace_depth><diff_trace_depth>3</diff_trace_depth><maxRaysPerPixel>1</maxRaysPerPixel></render_settings></render_lib>
<scenes><scene id="0" name="s"><instance id="0" mesh_id="0" rmap_id="-1" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/><instance_light id="0" light_id="0" matrix="1 0 0 0 0 1 0 3 0 0 1 0 0 0 0 1"/>)" +
         extra + "</scene></scenes>\n";
}

struct TransportLoader : ::testing::Test {
  test::Vfs vfs;
  void SetUp() override { vfs.files["vfs/quad.vsgf"] = writeVsgf(test::quadMesh()); }
};

TEST_F(TransportLoader, AllFiveTypesLoad) {
  auto scene = vfs.load(sceneWith(R"(<materials_lib>
  <material id="0" name="b" type="blend"><weight val="0.3"/><bsdf_1 id="1"/><bsdf_2 id="2"/></material>
  <material id="1" name="glass" type="dielectric"><int_ior val="1.5"><spectrum id="0" type="ref"/></int_ior><ext_ior val="1"/></material>
  <material id="2" name="pl" type="plastic"><reflectance val="0.2 0.4 0.6"/><int_ior val="1.5"/><ext_ior val="1"/><alpha val="0.2"/><nonlinear val="0"/><fresnel type="schlick"/></material>
  <material id="3" name="g" type="gltf"><color val="0.5 0.5 0.5"/><metalness val="0.2"/><coat val="0.1"/><glossiness val="0.6"/><fresnel_ior val="1.5"/></material>
  <material id="4" name="tf" type="thin_film"><bsdf type="ggx"/><alpha val="0.0001"/><eta val="0.2"/><k val="3"/><ext_ior val="1"/><transparent val="0"/>
    <layers><layer><thickness val="300"/><eta val="1.33"/><k val="0"/></layer><layer><thickness val="80"/><eta val="2.1"/></layer></layers></material>
  </materials_lib>)", R"(<remap_lists><remap_list id="0" size="2" val="0 3"/><remap_list id="1" size="2" val="0 4"/></remap_lists>
  <instance id="1" mesh_id="0" rmap_id="0" matrix="1 0 0 0 0 1 0 1 0 0 1 0 0 0 0 1"/>
  <instance id="2" mesh_id="0" rmap_id="1" matrix="1 0 0 0 0 1 0 2 0 0 1 0 0 0 0 1"/>)"));
  const char* types[] = {"blend", "dielectric", "plastic", "gltf", "thin_film"};
  for (int id = 0; id < 5; ++id) EXPECT_EQ(scene->materials[scene->materialIndexById.at(id)]->typeName(), types[id]);
  auto* tf = dynamic_cast<CoefficientMaterial*>(scene->materials[scene->materialIndexById.at(4)].get());
  tf->prepareCoefficients(8);
  EXPECT_NE(tf->coefficientDescription().find("2 layer"), std::string::npos) << tf->coefficientDescription();
}

TEST_F(TransportLoader, BlendErrors) {
  std::string cyc = sceneWith(R"(<materials_lib>
  <material id="0" name="a" type="blend"><weight val="0.3"/><bsdf_1 id="1"/><bsdf_2 id="1"/></material>
  <material id="1" name="b" type="blend"><weight val="0.3"/><bsdf_1 id="0"/><bsdf_2 id="0"/></material>
  </materials_lib>)");
  std::string e = vfs.error(cyc);
  EXPECT_NE(e.find("cycle"), std::string::npos) << e;
  EXPECT_NE(e.find("scene.xml:"), std::string::npos) << e;
  std::string self = vfs.error(sceneWith(R"(<materials_lib>
  <material id="0" name="a" type="blend"><bsdf_1 id="0"/><bsdf_2 id="0"/></material></materials_lib>)"));
  EXPECT_NE(self.find("cycle"), std::string::npos) << self;
  std::string missing = vfs.error(sceneWith(R"(<materials_lib>
  <material id="0" name="a" type="blend"><bsdf_1 id="7"/><bsdf_2 id="0"/></material></materials_lib>)"));
  EXPECT_NE(missing.find("material id 7 is not in materials_lib"), std::string::npos) << missing;
  std::string noChild = vfs.error(sceneWith(R"(<materials_lib>
  <material id="0" name="a" type="blend"><bsdf_1 id="1"/></material>
  <material id="1" name="d" type="diffuse"><reflectance val="0.5"/></material></materials_lib>)"));
  EXPECT_NE(noChild.find("bsdf_2"), std::string::npos) << noChild;
  std::string spec = vfs.error(sceneWith(R"(<materials_lib>
  <material id="0" name="g" type="dielectric"><int_ior val="1.5"><spectrum id="9" type="ref"/></int_ior></material></materials_lib>)"));
  EXPECT_NE(spec.find("scene.xml:"), std::string::npos) << spec;
  EXPECT_NE(spec.find("9"), std::string::npos) << spec;
  std::string layer = vfs.error(sceneWith(R"(<materials_lib>
  <material id="0" name="t" type="thin_film"><layers><layer><thickness val="10"/></layer><layer><thickness val="-1"/></layer></layers></material></materials_lib>)"));
  EXPECT_NE(layer.find("layer 1 thickness"), std::string::npos) << layer;
  EXPECT_NE(layer.find("scene.xml:"), std::string::npos) << layer;
}

}  // namespace
}  // namespace hf
