// diffuse, rough_conductor and hydra_material: sampling vs pdf (chi-square), pdf normalisation,
// energy (white furnace), reciprocity, RGB vs sampled-wavelength consistency, numerical safety at
// grazing / back-facing / degenerate inputs, and parameter errors.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "hydra_core/shading/material.h"
#include "materials/fresnel.h"
#include "tests/materials/bsdf_test_util.h"
#include "tests/materials/fake_input.h"

namespace hf {
namespace {

using test::FakeMaterialInput;

std::unique_ptr<Material> make(const std::string& type, FakeMaterialInput& in) {
  auto m = MaterialRegistry::instance().create("material", type, in.loc(), in);
  EXPECT_TRUE(in.unused().empty()) << type << ": parameter not read: " << in.unused()[0];
  return m;
}

// Configurations every generic test runs over.
struct Config {
  std::string label, type;
  std::function<void(FakeMaterialInput&)> setup;
  bool hasDelta = false;
  // hydra_material's lobe weights depend on wo only (HydraCore2's Fresnel blend): not reciprocal.
  // Its lobes are tested for reciprocity one by one (test_legacy_lobes.cpp).
  bool reciprocal = true;
};

std::vector<Config> configs() {
  return {
      {"diffuse", "diffuse", [](FakeMaterialInput& in) {
         in.setAttr("bsdf", "type", "lambert").set("reflectance", 0.8f);
       }},
      {"conductor_a0.3", "rough_conductor", [](FakeMaterialInput& in) {
         in.setAttr("bsdf", "type", "ggx").set("alpha", 0.3f).set("eta", 0.2f).set("k", 3.0f);
       }},
      {"conductor_a1", "rough_conductor", [](FakeMaterialInput& in) {
         in.set("alpha", 1.0f).set("eta", 1.5f).set("k", 1.0f);
       }},
      {"conductor_aniso", "rough_conductor", [](FakeMaterialInput& in) {
         in.set("alpha_u", 0.1f).set("alpha_v", 0.45f).set("eta", 0.5f).set("k", 2.0f)
             .set("reflectance", 0.9f);
       }},
      {"hydra_diffuse", "hydra_material", [](FakeMaterialInput& in) {
         in.setAttr("diffuse", "brdf_type", "lambert").set("diffuse/color", 0.6f);
       }},
      {"hydra_coat", "hydra_material", [](FakeMaterialInput& in) {
         in.set("diffuse/color", 0.7f).set("reflectivity/color", 0.8f).set("reflectivity/glossiness", 0.5f)
             .set("reflectivity/fresnel", 1.0f).set("reflectivity/fresnel_ior", 1.5f);
       }, false, false},
      {"hydra_mirror_coat", "hydra_material", [](FakeMaterialInput& in) {
         in.set("diffuse/color", 0.5f).set("reflectivity/color", 1.0f).set("reflectivity/glossiness", 1.0f)
             .set("reflectivity/fresnel", 1.0f).set("reflectivity/fresnel_ior", 2.0f);
       }, true, false},
      {"hydra_simple", "hydra_material", [](FakeMaterialInput& in) {
         in.setAttr("bsdf", "type", "lambert").set("reflectance", 0.5f);
       }},
  };
}

std::unique_ptr<Material> build(const Config& c) {
  FakeMaterialInput in(c.label);
  c.setup(in);
  return make(c.type, in);
}

const float kWoCos[] = {0.97f, 0.6f, 0.15f};

TEST(Materials, ChiSquareSampleMatchesPdf) {
  auto cs = configs();
  int tests = int(cs.size()) * 4;
  // Šidák-corrected significance: 1 % overall false-alarm probability with a fixed seed.
  double alpha = 1.0 - std::pow(0.99, 1.0 / tests);
  ShadingContext sc = test::makeContext();
  uint64_t seed = 1;
  for (const auto& c : cs) {
    auto m = build(c);
    std::vector<Vec3> wos;
    for (float wc : kWoCos) wos.push_back(test::dirFrom(sc, wc, 1.1f));
    wos.push_back(test::dirFrom(sc, -0.5f, 2.0f));  // from the back side: two-sided shading
    for (const Vec3& wo : wos) {
      auto r = test::chi2Test(*m, sc, wo, 400000, seed++);
      SCOPED_TRACE(c.label + " wo.n=" + std::to_string(dot(wo, sc.frame.n)) + ": " + r.message);
      EXPECT_GT(r.pValue, alpha);
      EXPECT_FALSE(r.outsideSupport);
      EXPECT_EQ(r.badSamples, 0);
      EXPECT_EQ(r.pdfMismatch, 0);
      EXPECT_LE(r.pdfIntegral, 1.0 + 2e-3);
      if (!c.hasDelta) {
        EXPECT_EQ(r.deltaSamples, 0);
      }
      // Every sample that was accepted must appear in the pdf: accepted ≈ N ∫pdf.
      double expectedAccepted = r.pdfIntegral * 400000;
      EXPECT_NEAR(double(r.accepted), expectedAccepted, 6 * std::sqrt(expectedAccepted) + 0.002 * expectedAccepted);
    }
  }
}

TEST(Materials, PdfIntegratesToOneWhereNoSampleIsLost) {
  // Lambert loses no sample: ∫ pdf = 1.
  ShadingContext sc = test::makeContext();
  FakeMaterialInput in;
  in.set("reflectance", 0.5f);
  auto m = make("diffuse", in);
  auto r = test::chi2Test(*m, sc, test::dirFrom(sc, 0.5f, 0.3f), 1000, 3);
  EXPECT_NEAR(r.pdfIntegral, 1.0, 1e-3);
}

TEST(Materials, WhiteFurnaceEnergy) {
  ShadingContext sc = test::makeContext();
  SpectralQuery rgb{SpectralQuery::RGB, nullptr, 3};
  for (const auto& c : configs()) {
    auto m = build(c);
    for (float wc : {1.0f, 0.7f, 0.3f, 0.05f}) {
      auto r = test::furnace(*m, sc, test::dirFrom(sc, wc, 0.4f), 200000, 11, rgb);
      EXPECT_FALSE(r.nonFinite) << c.label;
      for (int ch = 0; ch < 3; ++ch)
        EXPECT_LE(r.mean[ch], 1.0 + std::max(4 * r.stderr_[ch], 1e-3)) << c.label << " cos=" << wc;
    }
  }
}

TEST(Materials, WhiteLambertReflectsEverything) {
  ShadingContext sc = test::makeContext();
  FakeMaterialInput in;
  in.set("reflectance", 1.0f);
  auto m = make("diffuse", in);
  SpectralQuery rgb{SpectralQuery::RGB, nullptr, 3};
  for (float wc : {1.0f, 0.5f, 0.01f, -0.6f}) {
    auto r = test::furnace(*m, sc, test::dirFrom(sc, wc, 0.4f), 50000, 5, rgb);
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(r.mean[ch], 1.0, 1e-4) << wc;
  }
}

TEST(Materials, ConductorEnergyMatchesFresnel) {
  ShadingContext sc = test::makeContext();
  SpectralQuery rgb{SpectralQuery::RGB, nullptr, 3};
  {  // k large: F ≈ 1, smooth-ish GGX loses almost nothing.
    FakeMaterialInput in;
    in.set("alpha", 0.05f).set("eta", 1.0f).set("k", 1000.0f);
    auto m = make("rough_conductor", in);
    for (float wc : {1.0f, 0.6f, 0.3f}) {
      auto r = test::furnace(*m, sc, test::dirFrom(sc, wc, 0.2f), 100000, 2, rgb);
      EXPECT_LE(r.mean[0], 1.0 + 1e-3);
      EXPECT_GT(r.mean[0], 0.97) << wc;
    }
  }
  {  // near-mirror: E[weight] ≈ F(cos θo).
    FakeMaterialInput in;
    in.set("alpha", 0.01f).set("eta", 0.2f).set("k", 3.0f);
    auto m = make("rough_conductor", in);
    for (float wc : {1.0f, 0.6f, 0.3f}) {
      auto r = test::furnace(*m, sc, test::dirFrom(sc, wc, 0.2f), 100000, 3, rgb);
      EXPECT_NEAR(r.mean[1], fresnelConductor(wc, 0.2f, 3.0f), 0.01) << wc;
    }
  }
  {  // delta lobe: value / pdf = F exactly, in the mirror direction; no value elsewhere.
    FakeMaterialInput in;
    in.set("alpha", 1e-4f).set("eta", 0.2f).set("k", 3.0f).set("reflectance", Vec3(0.5f, 1.0f, 1.0f));
    auto m = make("rough_conductor", in);
    EXPECT_TRUE(m->flags() & kSpecular);
    Vec3 wo = test::dirFrom(sc, 0.6f, 0.2f);
    BSDFSample s;
    ASSERT_TRUE(m->sample(sc, wo, 0.5f, Vec2(0.3f, 0.3f), 0, s));
    EXPECT_TRUE(s.flags & kSpecular);
    EXPECT_NEAR(dot(s.wi, sc.frame.n), 0.6f, 1e-5f);
    EXPECT_NEAR(length(s.wi + wo - sc.frame.n * (2 * dot(wo, sc.frame.n))), 0.0f, 1e-5f);
    float out[3];
    m->eval(sc, wo, s.wi, &s, rgb, out);
    float F = fresnelConductor(0.6f, 0.2f, 3.0f);
    EXPECT_NEAR(out[0] / s.pdf, 0.5f * F, 1e-5f);
    EXPECT_NEAR(out[1] / s.pdf, F, 1e-5f);
    m->eval(sc, wo, s.wi, nullptr, rgb, out);
    EXPECT_EQ(out[1], 0.0f);
    EXPECT_EQ(m->pdf(sc, wo, s.wi), 0.0f);
  }
}

TEST(Materials, Reciprocity) {
  ShadingContext sc = test::makeContext();
  SpectralQuery rgb{SpectralQuery::RGB, nullptr, 3};
  test::Rng rng(99);
  for (const auto& c : configs()) {
    if (!c.reciprocal) continue;
    auto m = build(c);
    int checked = 0;
    for (int k = 0; k < 2000; ++k) {
      float co = std::max(1e-3f, rng.uniform()), ci = std::max(1e-3f, rng.uniform());
      Vec3 wo = test::dirFrom(sc, co, 2 * kPi * rng.uniform());
      Vec3 wi = test::dirFrom(sc, ci, 2 * kPi * rng.uniform());
      float a[3], b[3];
      m->eval(sc, wo, wi, nullptr, rgb, a);
      m->eval(sc, wi, wo, nullptr, rgb, b);
      for (int ch = 0; ch < 3; ++ch) {
        float fa = a[ch] / dot(wi, sc.frame.n), fb = b[ch] / dot(wo, sc.frame.n);
        EXPECT_NEAR(fa, fb, 2e-4f * std::max(fa, fb) + 1e-7f) << c.label;
        if (fa > 0) ++checked;
      }
    }
    EXPECT_GT(checked, 1000) << c.label;
  }
}

TEST(Materials, RGBAndWavelengthDomainsAgreeForConstantSpectra) {
  ShadingContext sc = test::makeContext();
  SpectralQuery rgb{SpectralQuery::RGB, nullptr, 3};
  const float lambdas[] = {400.0f, 480.0f, 560.0f, 700.0f, 810.0f};
  SpectralQuery wl{SpectralQuery::Wavelengths, lambdas, 5};
  test::Rng rng(5);
  for (const auto& c : configs()) {
    auto m = build(c);
    for (int k = 0; k < 200; ++k) {
      Vec3 wo = test::dirFrom(sc, std::max(0.01f, rng.uniform()), 6 * rng.uniform());
      BSDFSample s;
      if (!m->sample(sc, wo, rng.uniform(), rng.uniform2(), 550.0f, s)) continue;
      float a[3], b[5];
      m->eval(sc, wo, s.wi, &s, rgb, a);
      m->eval(sc, wo, s.wi, &s, wl, b);
      for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(a[ch], a[0], 1e-6f * std::max(1.0f, a[0])) << c.label;
      for (int i = 0; i < 5; ++i) EXPECT_NEAR(b[i], a[0], 1e-5f * std::max(1.0f, a[0])) << c.label;
    }
  }
}

TEST(Materials, NumericallySafeAtDegenerateInputs) {
  SpectralQuery rgb{SpectralQuery::RGB, nullptr, 3};
  ShadingContext good = test::makeContext();
  ShadingContext degenerate = good;
  degenerate.ns = Vec3(0.0f);
  degenerate.frame = Frame{};
  ShadingContext nanNormal = good;
  nanNormal.ns = nanNormal.ng = Vec3(NAN, 0.0f, 1.0f);
  nanNormal.frame.n = nanNormal.ns;
  Vec3 n = good.frame.n;
  Vec3 t = good.frame.s;
  std::vector<Vec3> dirs = {n, -n, t, normalize(t + n * 1e-7f), normalize(t - n * 1e-7f), Vec3(NAN, 0, 0),
                            Vec3(0.0f), normalize(n + t * 1e3f)};
  for (const auto& c : configs()) {
    auto m = build(c);
    for (const ShadingContext* sc : {&good, &degenerate, &nanNormal})
      for (const Vec3& wo : dirs) {
        for (const Vec3& wi : dirs) {
          float out[3] = {-1, -1, -1};
          m->eval(*sc, wo, wi, nullptr, rgb, out);
          for (float v : out) EXPECT_TRUE(std::isfinite(v) && v >= 0) << c.label;
          float p = m->pdf(*sc, wo, wi);
          EXPECT_TRUE(std::isfinite(p) && p >= 0) << c.label;
        }
        for (float u : {0.0f, 0.5f, 0.99999994f}) {
          BSDFSample s;
          if (m->sample(*sc, wo, u, Vec2(u, 1 - u), 550, s)) {
            EXPECT_TRUE(std::isfinite(s.pdf) && s.pdf > 0) << c.label;
            EXPECT_TRUE(std::isfinite(s.wi.x) && std::isfinite(s.wi.y) && std::isfinite(s.wi.z)) << c.label;
            float out[3];
            m->eval(*sc, wo, s.wi, &s, rgb, out);
            for (float v : out) EXPECT_TRUE(std::isfinite(v) && v >= 0) << c.label;
          }
        }
      }
    // The degenerate shading normal falls back to the geometric one.
    Vec3 wo = test::dirFrom(good, 0.5f, 0.1f);
    BSDFSample s;
    EXPECT_TRUE(m->sample(degenerate, wo, 0.9f, Vec2(0.3f, 0.6f), 550, s)) << c.label;
  }
}

TEST(Materials, TwoSidedShading) {
  // The same material seen from the back behaves like the mirror image from the front.
  ShadingContext front = test::makeContext();
  ShadingContext back = front;
  back.ns = back.ng = -front.ns;
  back.frame = Frame::fromNormal(back.ns);
  SpectralQuery rgb{SpectralQuery::RGB, nullptr, 3};
  for (const auto& c : configs()) {
    if (c.label == "conductor_aniso") continue;  // the flipped frame has a different tangent
    auto m = build(c);
    Vec3 wo = test::dirFrom(front, 0.7f, 0.3f), wi = test::dirFrom(front, 0.4f, 2.5f);
    float a[3], b[3];
    m->eval(front, wo, wi, nullptr, rgb, a);
    m->eval(back, wo, wi, nullptr, rgb, b);
    EXPECT_NEAR(a[0], b[0], 1e-5f * std::max(1.0f, a[0])) << c.label;
    EXPECT_GT(a[0], 0.0f) << c.label;
    EXPECT_NEAR(m->pdf(front, wo, wi), m->pdf(back, wo, wi), 1e-4f) << c.label;
  }
}

template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Materials, BadParametersAreErrors) {
  for (float a : {0.0f, -0.3f, 1.5f, float(NAN)}) {
    std::string e = errorOf([&] {
      FakeMaterialInput in;
      in.set("alpha", a);
      make("rough_conductor", in);
    });
    EXPECT_NE(e.find("(0, 1]"), std::string::npos) << a << ": " << e;
    EXPECT_NE(e.find("fake.xml"), std::string::npos) << e;
  }
  EXPECT_NE(errorOf([] {
              FakeMaterialInput in;
              in.set("alpha_u", 0.2f).set("alpha_v", 2.0f);
              make("rough_conductor", in);
            }).find("alpha_v"),
            std::string::npos);
  EXPECT_NE(errorOf([] {
              FakeMaterialInput in;
              in.set("alpha_u", 0.2f).set("alpha", 0.2f);
              make("rough_conductor", in);
            }).find("not both"),
            std::string::npos);
  std::string e = errorOf([] {
    FakeMaterialInput in;
    in.setAttr("bsdf", "type", "beckmann");
    make("rough_conductor", in);
  });
  EXPECT_NE(e.find("ggx"), std::string::npos) << e;
  e = errorOf([] {
    FakeMaterialInput in;
    in.setAttr("bsdf", "type", "oren_nayar");
    make("diffuse", in);
  });
  EXPECT_NE(e.find("lambert"), std::string::npos) << e;
  EXPECT_NE(e.find("oren_nayar"), std::string::npos) << e;
  e = errorOf([] {
    FakeMaterialInput in;
    in.setAttr("diffuse", "brdf_type", "minnaert").set("diffuse/color", 0.5f);
    make("hydra_material", in);
  });
  EXPECT_NE(e.find("orennayar"), std::string::npos) << e;
  e = errorOf([] {
    FakeMaterialInput in;
    in.set("reflectivity/color", 0.5f).set("reflectivity/glossiness", -0.5f);
    make("hydra_material", in);
  });
  EXPECT_NE(e.find("glossiness"), std::string::npos) << e;
  e = errorOf([] {
    FakeMaterialInput in;
    in.set("reflectivity/color", 0.5f).setAttr("reflectivity", "brdf_type", "cook_torrance");
    make("hydra_material", in);
  });
  EXPECT_NE(e.find("torranse_sparrow"), std::string::npos) << e;
  EXPECT_NE(e.find("trggx"), std::string::npos) << e;
  e = errorOf([] {
    FakeMaterialInput in;
    in.set("transparency/color", 1.0f).set("transparency/ior", -1.0f);
    make("hydra_material", in);
  });
  EXPECT_NE(e.find("ior"), std::string::npos) << e;
  e = errorOf([] {
    FakeMaterialInput in;
    in.set("reflectivity/color", 1.0f).setAttr("reflectivity/extrusion", "val", "brightest");
    make("hydra_material", in);
  });
  EXPECT_NE(e.find("luminance"), std::string::npos) << e;
  e = errorOf([] {
    FakeMaterialInput in;
    make("no_such_material", in);
  });
  EXPECT_NE(e.find("diffuse"), std::string::npos) << e;
  EXPECT_NE(e.find("rough_conductor"), std::string::npos) << e;
}

TEST(Materials, HydraMaterialForms) {
  SpectralQuery rgb{SpectralQuery::RGB, nullptr, 3};
  ShadingContext sc = test::makeContext();
  Vec3 wo = test::dirFrom(sc, 0.8f, 0.0f), wi = test::dirFrom(sc, 0.5f, 3.0f);
  {  // black transparency is accepted (3ds Max exports always write it)
    FakeMaterialInput in;
    in.set("diffuse/color", 0.5f).set("transparency/color", 0.0f).set("transparency/ior", 1.5f)
        .set("transparency/glossiness", 1.0f);
    auto m = make("hydra_material", in);
    EXPECT_EQ(m->emission(), nullptr);
  }
  {  // emissive: black surface exposing its emission
    FakeMaterialInput in;
    in.set("emission/color", Vec3(25.0f, 25.0f, 25.0f));
    auto m = make("hydra_material", in);
    ASSERT_NE(m->emission(), nullptr);
    float out[3];
    m->eval(sc, wo, wi, nullptr, rgb, out);
    EXPECT_EQ(out[0], 0.0f);
    BSDFSample s;
    EXPECT_FALSE(m->sample(sc, wo, 0.5f, Vec2(0.5f, 0.5f), 550, s));
  }
  {  // black emission (test_035 environment_material): no emission
    FakeMaterialInput in;
    in.set("emission/color", Vec3(0.0f));
    auto m = make("hydra_material", in);
    EXPECT_EQ(m->emission(), nullptr);
  }
  {  // simple form equals the legacy diffuse form
    FakeMaterialInput a, b;
    a.setAttr("bsdf", "type", "lambert").set("reflectance", 0.5f);
    b.setAttr("diffuse", "brdf_type", "lambert").set("diffuse/color", 0.5f);
    auto ma = make("hydra_material", a), mb = make("hydra_material", b);
    float oa[3], ob[3];
    ma->eval(sc, wo, wi, nullptr, rgb, oa);
    mb->eval(sc, wo, wi, nullptr, rgb, ob);
    EXPECT_NEAR(oa[0], 0.5f * dot(wi, sc.frame.n) / kPi, 1e-6f);
    EXPECT_EQ(oa[0], ob[0]);
  }
  {  // fresnel off: the coat has weight 1, the diffuse weight 1 - max(rho_s) (HydraCore2)
    FakeMaterialInput in;
    in.set("diffuse/color", 1.0f).set("reflectivity/color", 0.25f).set("reflectivity/glossiness", 0.3f)
        .set("reflectivity/fresnel", 0.0f);
    auto m = make("hydra_material", in);
    EXPECT_TRUE(m->flags() & kGlossy);
    auto r = test::furnace(*m, sc, wo, 100000, 4, rgb);
    EXPECT_LE(r.mean[0], 1.0 + 4 * r.stderr_[0]);
    EXPECT_GT(r.mean[0], 0.6);
  }
}

}  // namespace
}  // namespace hf

namespace hf {
namespace {

// Negative control: the chi-square test must reject a sampler that does not match its pdf
// (uniform hemisphere samples reported with the cosine pdf of the wrapped Lambert material).
class WrongSampler final : public Material {
 public:
  explicit WrongSampler(std::unique_ptr<Material> m) : m_(std::move(m)) {}
  std::string typeName() const override { return "wrong"; }
  uint32_t flags() const override { return m_->flags(); }
  bool sample(const ShadingContext& sc, const Vec3& wo, float uc, Vec2 u, float, BSDFSample& s) const override {
    float z = u.x, r = safeSqrt(1 - z * z), phi = 2 * kPi * u.y;
    Vec3 l(r * std::cos(phi), r * std::sin(phi), z);
    if (dot(wo, sc.frame.n) < 0) l.z = -l.z;
    s.wi = sc.frame.toWorld(l);
    s.flags = kReflection | kDiffuse;
    s.pdf = m_->pdf(sc, wo, s.wi);
    return s.pdf > 0;
  }
  float pdf(const ShadingContext& sc, const Vec3& wo, const Vec3& wi) const override { return m_->pdf(sc, wo, wi); }
  void eval(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s, const SpectralQuery& q,
            float* out) const override {
    m_->eval(sc, wo, wi, s, q, out);
  }

 private:
  std::unique_ptr<Material> m_;
};

TEST(Materials, ChiSquareRejectsAWrongSampler) {
  FakeMaterialInput in;
  in.set("reflectance", 0.5f);
  WrongSampler w(make("diffuse", in));
  ShadingContext sc = test::makeContext();
  auto r = test::chi2Test(w, sc, test::dirFrom(sc, 0.8f, 0.5f), 100000, 42);
  EXPECT_LT(r.pValue, 1e-6) << r.message;
}

}  // namespace
}  // namespace hf

namespace hf {
namespace {

// Non-constant spectra: per-wavelength Fresnel from tabulated eta/k, RGB albedo, textures.
TEST(MaterialsSpectral, ConductorUsesTabulatedEtaKPerWavelength) {
  auto eta = std::make_shared<TabulatedSpectrum>(std::vector<float>{400, 500, 600, 700},
                                                 std::vector<float>{1.2f, 0.9f, 0.3f, 0.2f});
  auto k = std::make_shared<TabulatedSpectrum>(std::vector<float>{400, 500, 600, 700},
                                               std::vector<float>{2.0f, 2.4f, 3.0f, 4.0f});
  FakeMaterialInput in;
  in.set("alpha", 1e-4f).setSpectral("eta", SpectralParam::spectrum(eta)).setSpectral("k", SpectralParam::spectrum(k));
  auto m = make("rough_conductor", in);
  ShadingContext sc = test::makeContext();
  Vec3 wo = test::dirFrom(sc, 0.5f, 0.7f);
  BSDFSample s;
  ASSERT_TRUE(m->sample(sc, wo, 0.5f, Vec2(0.5f, 0.5f), 550, s));
  const float lambdas[] = {400, 450, 600, 700};
  SpectralQuery q{SpectralQuery::Wavelengths, lambdas, 4};
  float out[4];
  m->eval(sc, wo, s.wi, &s, q, out);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(out[i] / s.pdf, fresnelConductor(0.5f, eta->eval(lambdas[i]), k->eval(lambdas[i])), 1e-5f) << i;
}

TEST(MaterialsSpectral, DiffuseRGBAlbedo) {
  FakeMaterialInput in;
  in.set("reflectance", Vec3(0.8f, 0.4f, 0.1f));
  auto m = make("diffuse", in);
  ShadingContext sc = test::makeContext();
  Vec3 wo = test::dirFrom(sc, 0.9f, 0.0f), wi = test::dirFrom(sc, 0.6f, 1.0f);
  SpectralQuery rgb{SpectralQuery::RGB, nullptr, 3};
  float out[3];
  m->eval(sc, wo, wi, nullptr, rgb, out);
  EXPECT_NEAR(out[0], 0.8f * 0.6f / kPi, 1e-3f);
  EXPECT_NEAR(out[1], 0.4f * 0.6f / kPi, 1e-3f);
  EXPECT_NEAR(out[2], 0.1f * 0.6f / kPi, 1e-3f);
  // RGB query with n left at 0: still 3 channels.
  SpectralQuery rgb0{SpectralQuery::RGB, nullptr, 0};
  float out0[3] = {-1, -1, -1};
  m->eval(sc, wo, wi, nullptr, rgb0, out0);
  EXPECT_NEAR(out0[1], out[1], 1e-7f);
  // Upsampled spectrum: a reflectance in [0, 1] at every wavelength, reddish.
  const float lambdas[] = {450, 550, 650};
  SpectralQuery wl{SpectralQuery::Wavelengths, lambdas, 3};
  float s[3];
  m->eval(sc, wo, wi, nullptr, wl, s);
  for (float v : s) {
    EXPECT_GE(v, 0.0f);
    EXPECT_LE(v, 0.6f / kPi + 1e-6f);
  }
  EXPECT_GT(s[2], s[0]);
}

TEST(MaterialsSpectral, TexturedHydraDiffuse) {
  auto tex = std::make_shared<Texture>(2, 2, std::vector<Vec4>(4, Vec4{0.5f, 0.25f, 1.0f, 1.0f}), "flat");
  TextureRef ref;
  ref.texture = tex;
  SpectralParam p = SpectralParam::rgb(Vec3(1.0f, 1.0f, 1.0f), RGBUsage::Albedo);
  p.setTexture(ref);
  FakeMaterialInput in;
  in.setAttr("diffuse", "brdf_type", "lambert").setSpectral("diffuse/color", p);
  auto m = make("hydra_material", in);
  ShadingContext sc = test::makeContext();
  Vec3 wo = test::dirFrom(sc, 0.9f, 0.0f), wi = test::dirFrom(sc, 1.0f, 0.0f);
  SpectralQuery rgb{SpectralQuery::RGB, nullptr, 3};
  float out[3];
  m->eval(sc, wo, wi, nullptr, rgb, out);
  EXPECT_NEAR(out[0] * kPi, 0.5f, 2e-3f);
  EXPECT_NEAR(out[1] * kPi, 0.25f, 2e-3f);
  EXPECT_NEAR(out[2] * kPi, 1.0f, 2e-3f);
}

}  // namespace
}  // namespace hf
