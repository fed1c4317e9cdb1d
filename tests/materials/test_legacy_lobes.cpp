// The lobes of the legacy Hydra material, each on its own (wrapped as a Material in the shading
// frame of the test context): chi-square of sample() against pdf(), furnace energy <= 1,
// reciprocity, and the identities Oren-Nayar(sigma = 0) = Lambert, rough transmission -> smooth.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>

#include "materials/beckmann.h"
#include "materials/ggx_albedo.h"
#include "materials/glossy_lobe.h"
#include "materials/legacy_glossiness.h"
#include "materials/oren_nayar.h"
#include "materials/power_cosine.h"
#include "materials/rough_transmission.h"
#include "materials/translucency.h"
#include "tests/materials/bsdf_test_util.h"

namespace hf {
namespace {

// A lobe in the local frame of sc.frame (not flipped): f cos, pdf, sample.
struct LocalLobe {
  std::string label;
  std::function<float(const Vec3&, const Vec3&)> f;
  std::function<float(const Vec3&, const Vec3&)> pdf;
  std::function<bool(const Vec3&, Vec2, Vec3&, float&)> sample;  // wi, weight (value/pdf)
  bool transmits = false;
};

class LobeMaterial final : public Material {
 public:
  explicit LobeMaterial(LocalLobe l) : l_(std::move(l)) {}
  std::string typeName() const override { return l_.label; }
  uint32_t flags() const override { return kReflection | kGlossy | (l_.transmits ? kTransmission : 0u); }
  bool sample(const ShadingContext& sc, const Vec3& wo, float, Vec2 u, float, BSDFSample& s) const override {
    Vec3 li;
    float w;
    if (!l_.sample(sc.frame.toLocal(wo), u, li, w)) return false;
    s.wi = normalize(sc.frame.toWorld(li));
    s.pdf = l_.pdf(sc.frame.toLocal(wo), sc.frame.toLocal(s.wi));
    s.flags = kGlossy;
    return s.pdf > 0;
  }
  float pdf(const ShadingContext& sc, const Vec3& wo, const Vec3& wi) const override {
    return l_.pdf(sc.frame.toLocal(wo), sc.frame.toLocal(wi));
  }
  void eval(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample*, const SpectralQuery& q,
            float* out) const override {
    float v = l_.f(sc.frame.toLocal(wo), sc.frame.toLocal(wi));
    for (int i = 0; i < (q.domain == SpectralQuery::RGB ? 3 : q.n); ++i) out[i] = v;
  }
  const LocalLobe& lobe() const { return l_; }

 private:
  LocalLobe l_;
};

LocalLobe glossy(const std::string& type, float gloss, float aniso = 0, bool fix = false) {
  std::shared_ptr<GlossyLobe> g(GlossyLobeRegistry::instance().create("lobe", type, SourceLoc{}).release());
  GlossyParams p;
  p.glossiness = gloss;
  p.anisotropy = aniso;
  p.energyFix = fix;
  LocalLobe l;
  l.label = type + " g=" + std::to_string(gloss) + " a=" + std::to_string(aniso) + (fix ? " fix" : "");
  l.f = [g, p](const Vec3& o, const Vec3& i) { return g->eval(p, o, i); };
  l.pdf = [g, p](const Vec3& o, const Vec3& i) { return g->pdf(p, o, i); };
  l.sample = [g, p](const Vec3& o, Vec2 u, Vec3& i, float& w) {
    if (!g->sample(p, o, u, i)) return false;
    float pd = g->pdf(p, o, i);
    w = pd > 0 ? g->eval(p, o, i) / pd : 0.0f;
    return pd > 0;
  };
  return l;
}

LocalLobe orenNayar(float roughness) {
  float A, B;
  legacy::orenNayarAB(roughness, A, B);
  OrenNayar on{A, B};
  LocalLobe l;
  l.label = "orennayar r=" + std::to_string(roughness);
  l.f = [on](const Vec3& o, const Vec3& i) { return on.eval(o, i); };
  l.pdf = [](const Vec3& o, const Vec3& i) { return (o.z > 0 && i.z > 0) ? i.z * kInvPi : 0.0f; };
  l.sample = [on](const Vec3& o, Vec2 u, Vec3& i, float& w) {
    if (!(o.z > 0)) return false;
    i = sampleCosineHemisphere(u);
    if (!(i.z > 0)) return false;
    w = on.eval(o, i) / (i.z * kInvPi);
    return true;
  };
  return l;
}

LocalLobe translucent() {
  LocalLobe l;
  l.label = "translucency";
  l.transmits = true;
  l.f = [](const Vec3& o, const Vec3& i) { return DiffuseTransmission::eval(o, i); };
  l.pdf = [](const Vec3& o, const Vec3& i) { return DiffuseTransmission::pdf(o, i); };
  l.sample = [](const Vec3& o, Vec2 u, Vec3& i, float& w) {
    if (!DiffuseTransmission::sample(o, u, i)) return false;
    w = 1.0f;
    return true;
  };
  return l;
}

// eta = inside/outside; the weight returned is value/pdf × etap² (importance: <= 1).
LocalLobe transmission(float eta, float alpha) {
  auto rt = std::make_shared<RoughTransmission>(eta, alpha);
  LocalLobe l;
  l.label = "rough transmission eta=" + std::to_string(eta) + " alpha=" + std::to_string(alpha);
  l.transmits = true;
  l.f = [rt](const Vec3& o, const Vec3& i) { return rt->eval(o, i); };
  l.pdf = [rt](const Vec3& o, const Vec3& i) { return rt->pdf(o, i); };
  l.sample = [rt](const Vec3& o, Vec2 u, Vec3& i, float& w) {
    RoughTransmission::Sample s;
    if (!rt->sample(o, u, s)) return false;
    i = s.wi;
    w = s.weight * s.etap * s.etap;
    return true;
  };
  return l;
}

std::vector<LocalLobe> lobes() {
  return {orenNayar(0.5f),         orenNayar(1.0f),          glossy("phong", 0.35f),
          glossy("phong", 0.6f, 0, true), glossy("torranse_sparrow", 0.3f), glossy("torranse_sparrow", 0.65f),
          glossy("beckmann", 0.2f), glossy("beckmann", 0.4f, 0.5f), glossy("ggx", 0.4f),
          glossy("ggx", 0.7f, 0, true), glossy("trggx", 0.3f, 0.6f), glossy("trggx", 0.1f),
          translucent(),           transmission(1.5f, 0.3f), transmission(1.33f, 0.15f)};
}

const float kWoCos[] = {0.95f, 0.55f, 0.12f};

TEST(LegacyLobes, ChiSquareSampleMatchesPdf) {
  auto ls = lobes();
  const int tests = int(ls.size()) * 4;
  const double alpha = 1.0 - std::pow(0.99, 1.0 / tests);
  ShadingContext sc = test::makeContext();
  uint64_t seed = 100;
  for (const auto& l : ls) {
    LobeMaterial m(l);
    std::vector<Vec3> wos;
    for (float c : kWoCos) wos.push_back(test::dirFrom(sc, c, 0.7f));
    wos.push_back(test::dirFrom(sc, -0.6f, 2.0f));  // from below: transmission from inside, else nothing
    for (const Vec3& wo : wos) {
      auto r = test::chi2Test(m, sc, wo, 300000, seed++, 20, 40, 32);
      if (dot(wo, sc.frame.n) < 0 && !l.transmits) {  // one-sided lobes: no sample from below
        EXPECT_EQ(r.accepted, 0) << l.label;
        continue;
      }
      SCOPED_TRACE(l.label + " cos_o=" + std::to_string(dot(wo, sc.frame.n)) + ": " + r.message);
      EXPECT_GT(r.pValue, alpha);
      EXPECT_FALSE(r.outsideSupport);
      EXPECT_EQ(r.badSamples, 0);
      EXPECT_EQ(r.pdfMismatch, 0);
      EXPECT_LE(r.pdfIntegral, 1.0 + 3e-3);
      const double expected = r.pdfIntegral * 300000;
      EXPECT_NEAR(double(r.accepted), expected, 6 * std::sqrt(expected) + 0.003 * expected);
    }
  }
}

TEST(LegacyLobes, FurnaceEnergyAtMostOne) {
  ShadingContext sc = test::makeContext();
  for (const auto& l : lobes()) {
    for (float c : {1.0f, 0.7f, 0.3f, 0.05f, -0.5f}) {
      if (c < 0 && !l.transmits) continue;  // one-sided (the material flips the frame to wo)
      const Vec3 wo = sc.frame.toLocal(test::dirFrom(sc, c, 0.4f));
      test::Rng rng(17);
      double sum = 0, sum2 = 0;
      const int n = 100000;
      for (int k = 0; k < n; ++k) {
        Vec3 wi;
        float w = 0;
        if (!l.sample(wo, rng.uniform2(), wi, w)) continue;
        ASSERT_TRUE(std::isfinite(w)) << l.label;
        sum += w;
        sum2 += double(w) * w;
      }
      const double mean = sum / n, se = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n);
      EXPECT_LE(mean, 1.0 + std::max(4 * se, 1e-3)) << l.label << " cos=" << c;
      EXPECT_GT(mean, 0.0) << l.label << " cos=" << c;
    }
  }
}

TEST(LegacyLobes, Reciprocity) {
  test::Rng rng(5);
  for (const auto& l : lobes()) {
    if (l.label.find("fix") != std::string::npos) continue;  // the energy fixes depend on wo only
    int checked = 0;
    const bool glass = l.label.rfind("rough transmission", 0) == 0;
    const float eta = glass ? std::stof(l.label.substr(l.label.find("eta=") + 4)) : 1.0f;
    for (int k = 0; k < 4000; ++k) {
      float co = std::max(1e-2f, rng.uniform()), ci = std::max(1e-2f, rng.uniform());
      if (l.transmits && rng.uniform() < 0.5f) ci = -ci;
      const float po = 2 * kPi * rng.uniform(), pi = 2 * kPi * rng.uniform();
      const float so = safeSqrt(1 - co * co), si = safeSqrt(1 - ci * ci);
      Vec3 wo(so * std::cos(po), so * std::sin(po), co), wi(si * std::cos(pi), si * std::sin(pi), ci);
      // f(o, i) / η(o side)² is symmetric (radiance scaling of the transmission lobe)
      const float no = glass ? (wo.z > 0 ? 1.0f : eta) : 1.0f, ni = glass ? (wi.z > 0 ? 1.0f : eta) : 1.0f;
      const float a = l.f(wo, wi) / std::abs(wi.z) / (no * no), b = l.f(wi, wo) / std::abs(wo.z) / (ni * ni);
      EXPECT_NEAR(a, b, 3e-4f * std::max(a, b) + 1e-6f) << l.label;
      if (a > 1e-4f) ++checked;
    }
    EXPECT_GT(checked, 200) << l.label;
  }
}

TEST(LegacyLobes, OrenNayarAtRoughnessZeroIsLambert) {
  float A, B;
  legacy::orenNayarAB(0.0f, A, B);
  EXPECT_EQ(A, 1.0f);
  EXPECT_EQ(B, 0.0f);
  OrenNayar on{A, B};
  test::Rng rng(3);
  for (int k = 0; k < 1000; ++k) {
    Vec3 o = sampleCosineHemisphere(rng.uniform2()), i = sampleCosineHemisphere(rng.uniform2());
    EXPECT_FLOAT_EQ(on.eval(o, i), i.z * kInvPi);
  }
  // and a rough one differs (retro-reflection brighter than Lambert at grazing light)
  legacy::orenNayarAB(1.0f, A, B);
  OrenNayar rough{A, B};
  Vec3 o = normalize(Vec3(0.8f, 0, 0.2f));
  EXPECT_GT(rough.eval(o, o), o.z * kInvPi);
}

TEST(LegacyLobes, RoughTransmissionTendsToSmooth) {
  for (float eta : {1.5f, 1.0f / 1.5f}) {
    for (float c : {0.9f, 0.5f}) {
      const Vec3 wo(safeSqrt(1 - c * c), 0, c);
      RoughTransmission::Sample smooth;
      ASSERT_TRUE(RoughTransmission::smoothSample(wo, eta, smooth));
      RoughTransmission rt(eta, 2e-3f);
      EXPECT_FALSE(rt.smooth());
      test::Rng rng(11);
      double wsum = 0;
      int n = 0, far = 0;
      for (int k = 0; k < 20000; ++k) {
        RoughTransmission::Sample s;
        if (!rt.sample(wo, rng.uniform2(), s)) continue;
        ++n;
        wsum += s.weight;
        if (std::acos(std::min(1.0f, dot(s.wi, smooth.wi))) > 0.05f) ++far;  // GGX has long tails
        EXPECT_EQ(s.refracted, smooth.refracted);
      }
      ASSERT_GT(n, 19000);
      EXPECT_LT(far, n / 100) << "eta " << eta << " cos " << c;
      EXPECT_NEAR(wsum / n, smooth.weight, 0.01 * smooth.weight) << "eta " << eta << " cos " << c;
    }
  }
  // Total internal reflection from inside at grazing angles: the smooth lobe reflects.
  RoughTransmission::Sample s;
  ASSERT_TRUE(RoughTransmission::smoothSample(Vec3(0.9f, 0, -safeSqrt(1 - 0.81f)), 1.5f, s));
  EXPECT_FALSE(s.refracted);
  EXPECT_EQ(s.weight, 1.0f);
  // Snell's law for the smooth lobe.
  ASSERT_TRUE(RoughTransmission::smoothSample(normalize(Vec3(0.5f, 0, 0.8f)), 1.5f, s));
  const Vec3 o = normalize(Vec3(0.5f, 0, 0.8f));
  EXPECT_NEAR(safeSqrt(1 - o.z * o.z), 1.5f * safeSqrt(1 - s.wi.z * s.wi.z), 1e-5f);
  EXPECT_NEAR(s.weight, 1.0f / (1.5f * 1.5f), 1e-6f);
}

// The rough transmission lobe in a white furnace (importance units: the refracted part times
// etap²): its single-scattering albedo E(μo) = ∫ f |cos θi| dωi is at most 1 everywhere and at
// least 0.97 at low roughness (alpha <= 0.04) on both sides; the tabulated E matches a fresh
// estimate of the integral of eval() (importance-sampled with pdf()), and the compensated lobe
// f / E(μo) that hydra_material uses passes exactly 1 (within the table's interpolation, 1 %).
TEST(LegacyLobes, RoughTransmissionAlbedoBoundsAndCompensation) {
  for (float eta : {1.5f, 1.33f}) {
    const RoughTransmissionAlbedo& tab = RoughTransmissionAlbedo::forEta(eta);
    EXPECT_EQ(&tab, &RoughTransmissionAlbedo::forEta(eta));  // one shared table per eta
    for (float r : {0.05f, 0.2f, 0.45f, 0.75f, 1.0f}) {
      RoughTransmission rt(eta, r * r);
      for (float c : {1.0f, 0.7f, 0.3f, 0.05f, -0.2f, -0.6f, -0.95f}) {
        const float sn = safeSqrt(1 - c * c);
        const Vec3 wo(sn * std::cos(0.3f), sn * std::sin(0.3f), c);
        test::Rng rng(23);
        const int n = 40000;
        double sum = 0, sum2 = 0;
        for (int k = 0; k < n; ++k) {
          RoughTransmission::Sample s;
          if (!rt.sample(wo, rng.uniform2(), s)) continue;
          const float pd = rt.pdf(wo, s.wi);
          ASSERT_GT(pd, 0.0f);
          const double v = double(rt.eval(wo, s.wi)) / pd * s.etap * s.etap;
          sum += v;
          sum2 += v * v;
        }
        const double mean = sum / n, se = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n);
        SCOPED_TRACE("eta " + std::to_string(eta) + " r " + std::to_string(r) + " cos " + std::to_string(c) +
                     ": E " + std::to_string(mean) + " table " + std::to_string(tab.albedo(c, r)));
        EXPECT_LE(mean, 1.0 + 4 * se + 1e-4);
        if (r * r <= 0.04f) EXPECT_GE(mean, 0.97);
        EXPECT_NEAR(tab.albedo(c, r), mean, 4 * se + 0.01);
        EXPECT_NEAR(mean * tab.compensation(c, r), 1.0, 4 * se + 0.01);
      }
    }
    // the smooth end of the table passes everything
    EXPECT_EQ(tab.albedo(0.5f, 0.0f), 1.0f);
    EXPECT_EQ(tab.albedo(-0.5f, 0.0f), 1.0f);
  }
  // Thin-walled glossy glass: the part of the power-cosine lobe around −wo that crosses the surface.
  for (float g : {0.0f, 0.4f, 0.8f, 0.95f})
    for (float c : {1.0f, 0.6f, 0.2f, -0.4f}) {
      const float n = legacy::cosPowerFromGlossiness(g);
      const float sn = safeSqrt(1 - c * c);
      const Vec3 wo(sn, 0, c);
      test::Rng rng(29);
      int pass = 0;
      const int m = 40000;
      for (int k = 0; k < m; ++k)
        if (samplePowerCosine(-wo, n, rng.uniform2()).z * wo.z < 0) ++pass;
      const double p = double(pass) / m;
      EXPECT_NEAR(thinTransmissionPass(c, g), p, 4 * std::sqrt(p * (1 - p) / m) + 0.01) << "g " << g << " cos " << c;
      EXPECT_LE(thinTransmissionPass(c, g), 1.0f);
    }
  EXPECT_EQ(thinTransmissionPass(0.3f, 0.995f), 1.0f);
}

TEST(LegacyLobes, GGXEnergyFixRestoresWhiteFurnace) {
  for (float g : {0.1f, 0.5f, 0.8f}) {
    for (float c : {0.9f, 0.4f}) {
      const float E = ggxAlbedo(c, 1 - g);
      // reference: direct estimate of the single-scattering albedo
      LocalLobe l = glossy("ggx", g);
      const Vec3 wo(safeSqrt(1 - c * c), 0, c);
      test::Rng rng(2);
      double sum = 0;
      const int n = 200000;
      for (int k = 0; k < n; ++k) {
        Vec3 wi;
        float w;
        if (l.sample(wo, rng.uniform2(), wi, w)) sum += w;
      }
      EXPECT_NEAR(E, sum / n, 0.01) << g << " " << c;
      // energy_fix: white lobe × (1 + (1 − E)/E) reflects 1
      auto lobe = GlossyLobeRegistry::instance().create("lobe", "ggx", SourceLoc{});
      GlossyParams p;
      p.glossiness = g;
      p.energyFix = true;
      const float k = lobe->multiScatter(p, wo);
      EXPECT_NEAR((sum / n) * (1 + k), 1.0, 0.012) << g << " " << c;
    }
  }
}

TEST(LegacyLobes, GlossinessMappings) {
  EXPECT_NEAR(legacy::cosPowerFromGlossiness(0.0f), 1.0f, 1e-5f);
  EXPECT_NEAR(legacy::cosPowerFromGlossiness(0.3f), 5.0f, 1e-3f);
  EXPECT_NEAR(legacy::cosPowerFromGlossiness(0.6f), 32.0f, 1e-2f);
  EXPECT_NEAR(legacy::cosPowerFromGlossiness(0.9f), 2700.0f, 1.0f);
  EXPECT_EQ(legacy::cosPowerFromGlossiness(0.995f), legacy::kMaxCosPower);
  // monotone
  float prev = 0;
  for (int i = 0; i <= 98; ++i) {
    float n = legacy::cosPowerFromGlossiness(i / 100.0f);
    EXPECT_GE(n, prev * 0.999f) << i;
    prev = n;
  }
  EXPECT_FLOAT_EQ(legacy::ggxAlpha(0.5f), 0.25f);
  float ax, ay;
  legacy::beckmannAlphas(0.5f, 0.0f, ax, ay);
  EXPECT_EQ(ax, ay);
  legacy::beckmannAlphas(0.5f, 0.9f, ax, ay);
  EXPECT_GT(ax, 5 * ay);
}

TEST(LegacyLobes, BeckmannDistributionNormalised) {
  // ∫ D(m) cos θm dω = 1 and the Smith identity ∫ D_wo(m) dm = 1 (visible normals), by quadrature.
  for (auto [ax, ay] : {std::pair{0.3f, 0.3f}, std::pair{0.15f, 0.6f}}) {
    Beckmann b(ax, ay);
    const int N = 400;
    double s1 = 0, s2 = 0;
    const Vec3 wo = normalize(Vec3(0.6f, 0.2f, 0.5f));
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < 2 * N; ++j) {
        const double ct = (i + 0.5) / N, ph = 2 * kPi * (j + 0.5) / (2 * N);
        const double st = std::sqrt(1 - ct * ct);
        const Vec3 m(float(st * std::cos(ph)), float(st * std::sin(ph)), float(ct));
        const double dw = (1.0 / N) * (2 * kPi / (2 * N));
        s1 += b.D(m) * ct * dw;
        s2 += b.G1(wo) * std::max(0.0f, dot(wo, m)) * b.D(m) / wo.z * dw;
      }
    EXPECT_NEAR(s1, 1.0, 2e-3) << ax << " " << ay;
    EXPECT_NEAR(s2, 1.0, 1e-2) << ax << " " << ay;
  }
}

}  // namespace
}  // namespace hf
