// Fresnel formulas against known values and each other; GGX normalisation and masking identities.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "materials/fresnel.h"
#include "materials/microfacet.h"
#include "tests/materials/bsdf_test_util.h"

namespace hf {
namespace {

TEST(Fresnel, DielectricKnownValues) {
  EXPECT_NEAR(fresnelDielectric(1.0f, 1.5f), 0.04f, 1e-6f);
  EXPECT_NEAR(fresnelDielectric(1.0f, 1.0f), 0.0f, 1e-7f);
  EXPECT_NEAR(fresnelDielectric(0.0f, 1.5f), 1.0f, 1e-6f);  // grazing
  // Brewster angle: r_par = 0, F = ((n^2-1)/(n^2+1))^2 / 2.
  float n = 1.5f, cosB = 1.0f / std::sqrt(1.0f + n * n);
  float rs = (n * n - 1) / (n * n + 1);
  EXPECT_NEAR(fresnelDielectric(cosB, n), 0.5f * rs * rs, 1e-5f);
  // From inside: the same as from outside with 1/eta; beyond the critical angle total reflection.
  EXPECT_NEAR(fresnelDielectric(-1.0f, 1.5f), 0.04f, 1e-6f);
  EXPECT_EQ(fresnelDielectric(-0.5f, 1.5f), 1.0f);
  EXPECT_NEAR(fresnelDielectric(-0.9f, 1.5f), fresnelDielectric(0.9f, 1.0f / 1.5f), 1e-6f);
  // Degenerate input does not produce NaN.
  EXPECT_EQ(fresnelDielectric(0.5f, 0.0f), 1.0f);
  EXPECT_EQ(fresnelDielectric(NAN, 1.5f), 1.0f);
}

TEST(Fresnel, ConductorNormalIncidence) {
  const float nk[][2] = {{0.2f, 3.0f}, {1.5f, 1.0f}, {0.05f, 4.2f}, {2.5f, 0.0f}, {1.0f, 0.0f}, {3.0f, 10.0f}};
  for (auto& v : nk) {
    float expected = ((v[0] - 1) * (v[0] - 1) + v[1] * v[1]) / ((v[0] + 1) * (v[0] + 1) + v[1] * v[1]);
    EXPECT_NEAR(fresnelConductor(1.0f, v[0], v[1]), expected, 1e-6f) << v[0] << " " << v[1];
    EXPECT_NEAR(fresnelConductorReal(1.0f, v[0], v[1]), expected, 1e-6f);
    EXPECT_NEAR(fresnelConductorNormal(v[0], v[1]), expected, 1e-6f);
    EXPECT_NEAR(fresnelConductor(0.0f, v[0], v[1]), v[0] == 1.0f && v[1] == 0.0f ? 1.0f : 1.0f, 1e-5f);
  }
}

TEST(Fresnel, ConductorComplexMatchesRealForm) {
  const float nk[][2] = {{0.2f, 3.0f}, {1.5f, 1.0f}, {0.05f, 4.2f}, {2.5f, 0.3f}, {0.9f, 0.01f}, {3.0f, 10.0f}};
  for (auto& v : nk)
    for (int i = 0; i <= 90; ++i) {
      float c = std::cos(float(i) * kPi / 180.0f);
      float a = fresnelConductor(c, v[0], v[1]), b = fresnelConductorReal(c, v[0], v[1]);
      EXPECT_NEAR(a, b, 2e-6f) << "n=" << v[0] << " k=" << v[1] << " theta=" << i;
      EXPECT_GE(a, 0.0f);
      EXPECT_LE(a, 1.0f);
    }
}

TEST(Fresnel, ConductorWithZeroKIsDielectric) {
  for (int i = 0; i <= 90; ++i) {
    float c = std::cos(float(i) * kPi / 180.0f);
    EXPECT_NEAR(fresnelConductor(c, 1.5f, 0.0f), fresnelDielectric(c, 1.5f), 2e-6f) << i;
  }
}

TEST(Fresnel, Schlick) {
  EXPECT_NEAR(fresnelSchlick(0.04f, 1.0f), 0.04f, 1e-7f);
  EXPECT_NEAR(fresnelSchlick(0.04f, 0.0f), 1.0f, 1e-7f);
  EXPECT_NEAR(fresnelSchlick(0.5f, 0.5f), 0.5f + 0.5f / 32.0f, 1e-6f);
  EXPECT_NEAR(dielectricF0(1.5f), 0.04f, 1e-7f);
  // Schlick tracks the exact dielectric curve within a few percent for glass.
  for (int i = 0; i <= 80; i += 10) {
    float c = std::cos(float(i) * kPi / 180.0f);
    EXPECT_NEAR(fresnelSchlick(0.04f, c), fresnelDielectric(c, 1.5f), 0.03f) << i;
  }
}

// ∫ D(m) cos θm dω = 1 and ∫ D_wo(m) dω = 1 (visible normals), numerically.
double integrateHemisphere(const std::function<double(const Vec3&)>& f) {
  const int nt = 1500, np = 300;
  double sum = 0;
  for (int i = 0; i < nt; ++i) {
    // θ = (π/2) v², concentrating samples near the pole where D peaks.
    double v = (i + 0.5) / nt, theta = 0.5 * kPi * v * v, dtheta = kPi * v / nt;
    for (int j = 0; j < np; ++j) {
      double phi = 2 * kPi * (j + 0.5) / np;
      Vec3 m(float(std::sin(theta) * std::cos(phi)), float(std::sin(theta) * std::sin(phi)), float(std::cos(theta)));
      sum += f(m) * std::sin(theta) * dtheta * (2 * kPi / np);
    }
  }
  return sum;
}

TEST(GGX, NormalDistributionIsNormalised) {
  const float alphas[][2] = {{0.2f, 0.2f}, {0.5f, 0.5f}, {1.0f, 1.0f}, {0.15f, 0.6f}};
  for (auto& a : alphas) {
    GGX g(a[0], a[1]);
    double v = integrateHemisphere([&](const Vec3& m) { return double(g.D(m)) * m.z; });
    EXPECT_NEAR(v, 1.0, 5e-3) << a[0] << " " << a[1];
  }
}

TEST(GGX, VisibleNormalsAreNormalised) {
  const float alphas[][2] = {{0.3f, 0.3f}, {0.8f, 0.8f}, {0.2f, 0.6f}};
  for (auto& a : alphas) {
    GGX g(a[0], a[1]);
    for (float c : {0.95f, 0.5f, 0.1f}) {
      Vec3 wo(std::sqrt(1 - c * c) * 0.6f, std::sqrt(1 - c * c) * 0.8f, c);
      double v = integrateHemisphere([&](const Vec3& m) { return double(g.visibleNormalPdf(wo, m)); });
      EXPECT_NEAR(v, 1.0, 5e-3) << a[0] << " " << a[1] << " cos=" << c;
    }
  }
}

TEST(GGX, MaskingIdentitiesAndGrazingSafety) {
  GGX g(0.3f, 0.7f);
  test::Rng rng(7);
  for (int k = 0; k < 2000; ++k) {
    Vec2 u = rng.uniform2(), v = rng.uniform2();
    auto dir = [](Vec2 s) {
      float z = s.x, r = safeSqrt(1 - z * z);
      return Vec3(r * std::cos(2 * kPi * s.y), r * std::sin(2 * kPi * s.y), z);
    };
    Vec3 wo = dir(u), wi = dir(v);
    float g1o = g.G1(wo), g1i = g.G1(wi), g2 = g.G2(wo, wi);
    EXPECT_GE(g2, 0.0f);
    EXPECT_LE(g2, std::min(g1o, g1i) + 1e-6f);
    EXPECT_NEAR(g1o, 1.0f / (1.0f + g.Lambda(wo)), 1e-5f);
    EXPECT_NEAR(g2, 1.0f / (1.0f + g.Lambda(wo) + g.Lambda(wi)), 1e-5f);
  }
  Vec3 graze(1.0f, 0.0f, 0.0f), up(0, 0, 1);
  EXPECT_EQ(g.G1(graze), 0.0f);
  EXPECT_EQ(g.reflectionTerm(graze, up), 0.0f);
  EXPECT_EQ(g.reflectionPdf(graze, up), 0.0f);
  Vec3 nearGraze = normalize(Vec3(1.0f, 0.0f, 1e-30f));
  EXPECT_TRUE(std::isfinite(g.reflectionTerm(nearGraze, up)));
  EXPECT_TRUE(std::isfinite(g.reflectionPdf(nearGraze, up)));
  Vec3 m = g.sampleVisibleNormal(nearGraze, Vec2(0.5f, 0.5f));
  EXPECT_TRUE(std::isfinite(m.x) && std::isfinite(m.y) && std::isfinite(m.z));
  EXPECT_GT(m.z, 0.0f);
}

TEST(GGX, SmallAlphaIsDelta) {
  EXPECT_TRUE(GGX(5e-4f, 5e-4f).effectivelySmooth());
  EXPECT_FALSE(GGX(5e-4f, 0.2f).effectivelySmooth());
  EXPECT_FALSE(GGX(1e-3f, 1e-3f).effectivelySmooth());
  EXPECT_GE(GGX(5e-4f, 0.2f).alphaX(), kMinAlpha);
}

}  // namespace
}  // namespace hf
