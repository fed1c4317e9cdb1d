// rough_conductor <fresnel type="exact|schlick|belcour"/> (docs/materials.md):
//  * the schlick and belcour coefficient forms are the projections of their own wavelength forms
//    (1 nm grid, fourier::projectGrid) to 1e-6;
//  * the exact form's per-angle table: interpolation error at off-node angles below a bound;
//  * belcour (the project's own basis fit) against the exact Fresnel for gold, copper, silver,
//    aluminium and dielectrics, below stated bounds (and better than Schlick);
//  * χ² sampling and white furnace for each choice; unknown type is an error naming the choices.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "hydra_core/base/error.h"
#include "hydra_core/spectra/spectrum.h"
#include "hydra_fourier/coeffs.h"
#include "hydra_fourier/projection.h"
#include "materials/belcour.h"
#include "materials/coefficient_material.h"
#include "materials/fresnel.h"
#include "materials/fresnel_coeffs.h"
#include "tests/materials/bsdf_test_util.h"
#include "tests/materials/fake_input.h"
#include "scene_io/hydra/spectrum_files.h"

namespace hf {
namespace {

using test::FakeMaterialInput;

std::unique_ptr<Material> makeMat(FakeMaterialInput& in) {
  auto m = MaterialRegistry::instance().create("material", "rough_conductor", in.loc(), in);
  EXPECT_TRUE(in.unused().empty()) << "parameter not read: " << in.unused()[0];
  return m;
}

struct Metal {
  const char* name;
  SpectralParam eta, k;
};
Metal loadMetal(const char* label, const char* file) {
  std::string path = std::string(HF_SOURCE_DIR) + "/data/spectra/ior/" + file;
  return {label, SpectralParam::spectrum(std::make_shared<TabulatedSpectrum>(loadCsvSpectrum(path, "eta"))),
          SpectralParam::spectrum(std::make_shared<TabulatedSpectrum>(loadCsvSpectrum(path, "k")))};
}
const std::vector<Metal>& metals() {
  static std::vector<Metal> m = {loadMetal("Au", "metal_Au_eta_k.csv"), loadMetal("Cu", "metal_Cu_eta_k.csv"),
                                 loadMetal("Ag", "metal_Ag_eta_k.csv"), loadMetal("Al", "metal_Al_eta_k.csv")};
  return m;
}

// Wavelength-domain eval on the 1 nm grid, projected with the library's trapezoid rule.
fourier::CoeffsD projectedEval(const Material& m, const ShadingContext& sc, const Vec3& wo, const Vec3& wi,
                               const BSDFSample* s, int n) {
  float lambdas[fourier::kGridCount], out[fourier::kGridCount];
  for (int i = 0; i < fourier::kGridCount; ++i) lambdas[i] = float(fourier::kLambdaMin + i);
  SpectralQuery q{SpectralQuery::Wavelengths, lambdas, fourier::kGridCount};
  m.eval(sc, wo, wi, s, q, out);
  return fourier::projectGrid(out, n);
}

TEST(FresnelChoice, ApproximateCoefficientFormsAreProjectionsOfTheirWavelengthForms) {
  ShadingContext sc = test::makeContext();
  const int n = 16;
  for (const char* type : {"schlick", "belcour"}) {
    for (int variant = 0; variant < 3; ++variant) {
      FakeMaterialInput in;
      const Metal& mt = metals()[variant == 2 ? 3 : variant];
      in.setAttr("fresnel", "type", type).setSpectral("eta", mt.eta).setSpectral("k", mt.k);
      in.set("alpha", variant == 2 ? 1e-4f : 0.3f);       // variant 2: delta lobe (geometry factor 1)
      if (variant == 1) in.set("reflectance", Vec3(0.9f, 0.6f, 0.3f));  // tint baked into the vectors
      auto m = makeMat(in);
      auto* cm = dynamic_cast<CoefficientMaterial*>(m.get());
      ASSERT_NE(cm, nullptr);
      cm->prepareCoefficients(n);
      int checked = 0;
      double worst = 0;
      for (float co : {0.95f, 0.7f, 0.4f, 0.15f, 0.03f}) {
        Vec3 wo = test::dirFrom(sc, co, 0.3f);
        for (float ci : {0.9f, 0.5f, 0.2f}) {
          Vec3 wi = test::dirFrom(sc, ci, 3.0f);
          BSDFSample s, *sp = nullptr;
          if (variant == 2) {  // the mirror direction (the only one with a value)
            ASSERT_TRUE(m->sample(sc, wo, 0.5f, Vec2(0.5f, 0.5f), 550, s));
            wi = s.wi;
            sp = &s;
          }
          fourier::CoeffsD ref = projectedEval(*m, sc, wo, wi, sp, n);
          fourier::Coeffs c;
          bool ok = cm->evalCoefficients(sc, wo, wi, sp, c);
          if (!ok) {
            EXPECT_EQ(ref[0], 0.0) << type;
            continue;
          }
          double scale = std::max(1.0, std::abs(ref[0]));
          for (int q = 0; q < n; ++q) {
            worst = std::max(worst, std::abs(c[q] - ref[q]) / scale);
            EXPECT_NEAR(c[q], ref[q], 1e-6 * scale) << type << " variant " << variant << " q=" << q << " cos=" << co;
          }
          ++checked;
        }
      }
      EXPECT_GT(checked, 5) << type;
      std::printf("[fresnel] %s variant %d: max |coef - proj(wavelength form)| / max(1, c0) = %.2e\n", type,
                  variant, worst);
    }
  }
}

// Function-space L2 (RMS over the phase, i.e. over wavelength) of a convention-P coefficient vector.
double coeffL2(const fourier::CoeffsD& d) {
  double s = d[0] * d[0];
  for (int q = 1; q < d.n; ++q) s += 2 * d[q] * d[q];
  return std::sqrt(s);
}

TEST(FresnelChoice, ExactTableInterpolationErrorIsBounded) {
  const int n = 16;
  // Bound: 2x the measured maximum over the four metals (docs/materials.md).
  const double kBoundL2 = 8e-4;  // measured max: 3.8e-4 (Al, 88.7 deg)
  double worstAll = 0;
  for (const Metal& mt : metals()) {
    ConductorFresnelTable table;
    table.build(mt.eta, mt.k, nullptr, n);
    double etaG[fourier::kGridCount], kG[fourier::kGridCount], v[fourier::kGridCount];
    for (int i = 0; i < fourier::kGridCount; ++i) {
      etaG[i] = mt.eta.evalBase(float(fourier::kLambdaMin + i));
      kG[i] = mt.k.evalBase(float(fourier::kLambdaMin + i));
    }
    double worst = 0, worstTheta = 0, worstNode = 0;
    const int K = ConductorFresnelTable::kAngles;
    // Nodes (should be exact to float rounding) and 3 off-node angles per interval.
    for (int j = 0; j < K - 1; ++j) {
      for (double f : {0.0, 0.25, 0.5, 0.75}) {
        double theta = 0.5 * kPi * (j + f) / (K - 1);
        float c = float(std::max(1e-6, std::cos(theta)));
        for (int i = 0; i < fourier::kGridCount; ++i) v[i] = fresnelConductor(c, float(etaG[i]), float(kG[i]));
        fourier::CoeffsD ref = fourier::projectGrid(v, n);
        fourier::Coeffs got;
        table.eval(c, got);
        fourier::CoeffsD d = ref;
        for (int q = 0; q < n; ++q) d[q] = double(got[q]) - ref[q];
        double e = coeffL2(d);
        if (f == 0.0) worstNode = std::max(worstNode, e);
        if (e > worst) { worst = e; worstTheta = theta * 180 / kPi; }
      }
    }
    std::printf("[fresnel] exact table %s: max coefficient-L2 error %.3e at %.2f deg (nodes %.1e)\n", mt.name, worst,
                worstTheta, worstNode);
    EXPECT_LT(worstNode, 1e-5) << mt.name;
    EXPECT_LT(worst, kBoundL2) << mt.name;
    worstAll = std::max(worstAll, worst);
  }
  EXPECT_GT(worstAll, 0.0);
}

// max over λ (1 nm) and μ (1001 points) of |F_model − F_exact| for a metal.
void modelErrors(const SpectralParam& eta, const SpectralParam& k, double& belcourErr, double& schlickErr) {
  belcourErr = schlickErr = 0;
  for (int i = 0; i < fourier::kGridCount; ++i) {
    float l = float(fourier::kLambdaMin + i), n = eta.evalBase(l), kk = k.evalBase(l);
    double c[4];
    belcour::conductorCoeffs(n, kk, c);
    float f0 = fresnelConductorNormal(n, kk);
    for (int j = 0; j <= 1000; ++j) {
      float mu = j / 1000.0f;
      double ex = fresnelConductor(mu, n, kk);
      belcourErr = std::max(belcourErr, std::abs(belcour::evalModel(mu, c) - ex));
      schlickErr = std::max(schlickErr, std::abs(fresnelSchlick(f0, mu) - ex));
    }
  }
}

TEST(FresnelChoice, BelcourBasisIsAccurate) {
  // Basis sanity: b1(0) = 1, b(1) = 0, the fitting nodes reproduce F exactly.
  float b[4];
  belcour::basis(1.0f, b);
  for (int q = 1; q < 4; ++q) EXPECT_NEAR(b[q], 0.0f, 1e-6f);
  belcour::basis(0.0f, b);
  EXPECT_NEAR(b[1], 1.0f, 1e-6f);
  for (float n : {0.2f, 1.5f}) {
    double c[4];
    belcour::conductorCoeffs(n, 3.0f, c);
    for (int i = 0; i < 2; ++i)
      EXPECT_NEAR(belcour::evalModel(belcour::peakMu(i), c), fresnelConductor(belcour::peakMu(i), n, 3.0f), 1e-6);
    EXPECT_NEAR(belcour::evalModel(1.0f, c), fresnelConductorNormal(n, 3.0f), 1e-6);
    EXPECT_NEAR(belcour::evalModel(0.0f, c), 1.0, 1e-6);
  }
  // Max |F_belcour − F_exact| per metal: bounds ≈ 1.3x the measured values (docs/materials.md).
  const double bound[] = {0.011, 0.012, 0.010, 0.024};  // Au, Cu, Ag, Al
  for (size_t m = 0; m < metals().size(); ++m) {
    double eb, es;
    modelErrors(metals()[m].eta, metals()[m].k, eb, es);
    std::printf("[fresnel] %s: max |F - F_exact| belcour %.3e, schlick %.3e\n", metals()[m].name, eb, es);
    EXPECT_LT(eb, bound[m]) << metals()[m].name;
    EXPECT_LT(eb, 0.5 * es) << metals()[m].name;  // clearly better than Schlick
  }
  // Dielectrics seen from outside (k = 0): η in [1.2, 3] (low η is the basis' weak spot; documented).
  double worst = 0, worstSchlick = 0;
  for (int e = 0; e <= 90; ++e) {
    SpectralParam eta = SpectralParam::constant(1.2f + 0.02f * e), k = SpectralParam::constant(0.0f);
    double eb, es;
    modelErrors(eta, k, eb, es);
    worst = std::max(worst, eb);
    worstSchlick = std::max(worstSchlick, es);
  }
  std::printf("[fresnel] dielectric 1.2-3: max |F - F_exact| belcour %.3e, schlick %.3e\n", worst, worstSchlick);
  EXPECT_LT(worst, 0.01);
}

TEST(FresnelChoice, SamplingAndFurnaceForEachChoice) {
  ShadingContext sc = test::makeContext();
  SpectralQuery rgb{SpectralQuery::RGB, nullptr, 3};
  const Metal& au = metals()[0];
  float lambdas[4] = {420, 500, 580, 680};
  SpectralQuery wl{SpectralQuery::Wavelengths, lambdas, 4};
  const char* types[] = {"exact", "schlick", "belcour"};
  double alpha = 1.0 - std::pow(0.99, 1.0 / (3 * 2));  // Šidák, 1 % overall
  uint64_t seed = 7;
  for (const char* type : types) {
    FakeMaterialInput in;
    in.setAttr("fresnel", "type", type).set("alpha", 0.3f).setSpectral("eta", au.eta).setSpectral("k", au.k);
    auto m = makeMat(in);
    for (float wc : {0.8f, 0.2f}) {
      auto r = test::chi2Test(*m, sc, test::dirFrom(sc, wc, 1.1f), 200000, seed++);
      SCOPED_TRACE(std::string(type) + ": " + r.message);
      EXPECT_GT(r.pValue, alpha);
      EXPECT_EQ(r.badSamples, 0);
      EXPECT_EQ(r.pdfMismatch, 0);
    }
    for (float wc : {1.0f, 0.5f, 0.1f}) {
      for (const SpectralQuery& q : {rgb, wl}) {
        auto r = test::furnace(*m, sc, test::dirFrom(sc, wc, 0.4f), 50000, 11, q);
        EXPECT_FALSE(r.nonFinite) << type;
        for (size_t ch = 0; ch < r.mean.size(); ++ch)
          EXPECT_LE(r.mean[ch], 1.0 + std::max(4 * r.stderr_[ch], 1e-3)) << type << " cos=" << wc;
      }
    }
    // Near-mirror: E[weight] ≈ the model's F(cos θo) at each wavelength.
    FakeMaterialInput in2;
    in2.setAttr("fresnel", "type", type).set("alpha", 0.01f).setSpectral("eta", au.eta).setSpectral("k", au.k);
    auto mirror = makeMat(in2);
    for (float wc : {1.0f, 0.5f}) {
      auto r = test::furnace(*mirror, sc, test::dirFrom(sc, wc, 0.2f), 50000, 3, wl);
      for (int i = 0; i < 4; ++i) {
        float n = au.eta.evalBase(lambdas[i]), k = au.k.evalBase(lambdas[i]);
        double c[4];
        belcour::conductorCoeffs(n, k, c);
        float F = type == std::string("exact")     ? fresnelConductor(wc, n, k)
                  : type == std::string("schlick") ? fresnelSchlick(fresnelConductorNormal(n, k), wc)
                                                   : belcour::evalModel(wc, c);
        EXPECT_NEAR(r.mean[i], F, 0.01) << type << " λ=" << lambdas[i] << " cos=" << wc;
      }
    }
  }
}

TEST(FresnelChoice, DefaultIsExactAndDescriptionsAndMemory) {
  const Metal& cu = metals()[1];
  size_t mem[3];
  const char* types[] = {"", "schlick", "belcour"};
  for (int t = 0; t < 3; ++t) {
    FakeMaterialInput in;
    if (*types[t]) in.setAttr("fresnel", "type", types[t]);
    in.set("alpha", 0.2f).setSpectral("eta", cu.eta).setSpectral("k", cu.k);
    auto m = makeMat(in);
    auto* cm = dynamic_cast<CoefficientMaterial*>(m.get());
    cm->prepareCoefficients(16);
    mem[t] = cm->coefficientMemoryBytes();
    std::string d = cm->coefficientDescription();
    const char* expect[] = {"exact", "Schlick", "Belcour"};
    EXPECT_NE(d.find(expect[t]), std::string::npos) << d;
  }
  EXPECT_EQ(mem[0], size_t(ConductorFresnelTable::kAngles) * 16 * sizeof(float));
  EXPECT_EQ(mem[1], 16 * sizeof(float));
  EXPECT_EQ(mem[2], 4 * 16 * sizeof(float));
  // Default: wavelength eval is the exact Fresnel.
  FakeMaterialInput in;
  in.set("alpha", 1e-4f).set("eta", 0.2f).set("k", 3.0f);
  auto m = makeMat(in);
  ShadingContext sc = test::makeContext();
  Vec3 wo = test::dirFrom(sc, 0.3f, 0.2f);
  BSDFSample s;
  ASSERT_TRUE(m->sample(sc, wo, 0.5f, Vec2(0.5f, 0.5f), 550, s));
  float lam = 550, out;
  m->eval(sc, wo, s.wi, &s, SpectralQuery{SpectralQuery::Wavelengths, &lam, 1}, &out);
  EXPECT_NEAR(out, fresnelConductor(0.3f, 0.2f, 3.0f), 1e-5f);
}

TEST(FresnelChoice, UnknownTypeIsAnErrorNamingTheChoices) {
  FakeMaterialInput in;
  in.setAttr("fresnel", "type", "fast").set("eta", 0.2f).set("k", 3.0f);
  try {
    MaterialRegistry::instance().create("material", "rough_conductor", in.loc(), in);
    FAIL() << "no error";
  } catch (const Error& e) {
    std::string w = e.what();
    EXPECT_NE(w.find("'fast'"), std::string::npos) << w;
    EXPECT_NE(w.find("exact, schlick, belcour"), std::string::npos) << w;
    EXPECT_NE(w.find("fake.xml"), std::string::npos) << w;
  }
}

}  // namespace
}  // namespace hf
