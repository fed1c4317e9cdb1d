// MESE and bounded MESE (docs/math.md §5): moment reproduction, Levinson, guards for invalid moments.
#include <random>

#include "fourier_test_util.h"

using namespace hft;

namespace {
// Moments of a point-evaluable function by the periodic trapezoid rule on many points (exact to
// rounding for the smooth, periodic mirrored signals here).
template <class F>
CoeffsD momentsOf(const F& g, int n, int samples = 20000) {
  CoeffsD c(n);
  for (int i = 0; i <= samples; ++i) {
    const double phi = -kPi + kPi * i / samples, w = (i == 0 || i == samples) ? 0.5 : 1.0;
    const double v = g(cos(phi));
    for (int k = 0; k < n; ++k) c.c[k] += w * v * std::cos(k * phi);
  }
  for (int k = 0; k < n; ++k) c.c[k] /= samples;
  return c;
}

CoeffsD emission3Lines(int n) {
  // Three narrow Gaussian lines on a weak base (positive).
  return projectFunction(
      [](double l) {
        return 0.05 + std::exp(-0.5 * std::pow((l - 450) / 6, 2)) + 2 * std::exp(-0.5 * std::pow((l - 545) / 4, 2)) +
               0.7 * std::exp(-0.5 * std::pow((l - 610) / 8, 2));
      },
      n);
}

CoeffsD reflectanceBlue(int n) {  // ColorChecker "blue" patch
  Csv cc = readCsv("reflectances/colorchecker_classic_ohta1997_5nm.csv");
  const auto& v = cc.col("blue");
  return projectTabulated(cc.lambda.data(), v.data(), int(v.size()), n);
}
}  // namespace

TEST(FourierLevinson, MatchesDenseSolve) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int n : {2, 5, 12, 24}) {
    // A valid (positive-definite) sequence: moments of a positive function.
    CoeffsD c = emission3Lines(n);
    double t[kMaxCoeffs], q[kMaxCoeffs];
    for (int k = 0; k < n; ++k) t[k] = c.c[k];
    EXPECT_FALSE(levinsonBiased(t, q, n));
    // T q = e0
    for (int j = 0; j < n; ++j) {
      double s = 0;
      for (int k = 0; k < n; ++k) s += t[std::abs(j - k)] * q[k];
      EXPECT_NEAR(s, j == 0 ? 1.0 : 0.0, 1e-9) << n << " " << j;
    }
  }
}

TEST(FourierMese, UnboundedReproducesMoments) {
  for (int n : {4, 9, 17, 33}) {
    CoeffsD c = emission3Lines(n);
    Mese m(c);
    EXPECT_FALSE(m.biased());
    CoeffsD back = momentsOf([&](double x) { return m.evalAtCos(x); }, n, 60000);
    for (int k = 0; k < n; ++k) EXPECT_NEAR(back.c[k], c.c[k], 1e-10 * c.c[0]) << n << " " << k;
    for (double l = 360; l <= 830; l += 1) EXPECT_GT(m.eval(l), 0.0);
  }
}

TEST(FourierMese, BoundedReproducesMomentsAndStaysInUnitRange) {
  for (int n : {3, 6, 12, 24}) {
    CoeffsD c = reflectanceBlue(n);
    BoundedMese b(c);
    EXPECT_FALSE(b.biased());
    CoeffsD back = momentsOf([&](double x) { return b.evalAtCos(x); }, n, 60000);
    for (int k = 0; k < n; ++k) EXPECT_NEAR(back.c[k], c.c[k], 1e-10) << n << " " << k;
    for (double l = 360; l <= 830; l += 0.5) {
      EXPECT_GE(b.eval(l), 0.0);
      EXPECT_LE(b.eval(l), 1.0);
    }
  }
}

TEST(FourierMese, ZeroAndConstantsAndInvalid) {
  for (int n : {1, 2, 12, 64}) {
    CoeffsD z(n);
    Mese m(z);
    BoundedMese b(z);
    EXPECT_EQ(m.eval(500), 0.0);
    EXPECT_EQ(b.eval(500), 0.0);
    CoeffsD one = CoeffsD::constant(n, 1.0);
    EXPECT_EQ(BoundedMese(one).eval(400), 1.0);
    EXPECT_NEAR(Mese(one).eval(400), 1.0, 1e-12);  // constant reproduced
    CoeffsD half = CoeffsD::constant(n, 0.5);
    EXPECT_NEAR(BoundedMese(half).eval(700), 0.5, 1e-12);
    CoeffsD neg = CoeffsD::constant(n, -0.3);
    EXPECT_EQ(Mese(neg).eval(400), 0.0);
    EXPECT_EQ(BoundedMese(neg).eval(400), 0.0);
    CoeffsD nan = CoeffsD::constant(n, 0.5);
    nan.c[n - 1] = NAN;
    EXPECT_EQ(Mese(nan).eval(600), 0.0);
    EXPECT_EQ(BoundedMese(nan).eval(600), 0.0);
  }
  // Grossly invalid moments (|c_k| > c₀): biased, finite, non-negative.
  CoeffsD bad(8);
  bad.c[0] = 0.4;
  for (int k = 1; k < 8; ++k) bad.c[k] = (k % 2 ? 0.9 : -0.7);
  Mese m(bad);
  BoundedMese b(bad);
  EXPECT_TRUE(m.biased());
  for (double l = 360; l <= 830; l += 0.25) {
    const double v = m.eval(l), w = b.eval(l);
    EXPECT_TRUE(std::isfinite(v) && v >= 0) << l;
    EXPECT_TRUE(std::isfinite(w) && w >= 0 && w <= 1) << l;
  }
}

TEST(FourierMese, ScaleInvariance1e30And1em30) {
  CoeffsD c = emission3Lines(12);
  Mese m(c), mb(c * 1e30), ms(c * 1e-30);
  for (double l = 360; l <= 830; l += 7) {
    EXPECT_NEAR(mb.eval(l) / 1e30, m.eval(l), 1e-12 * m.eval(l));
    EXPECT_NEAR(ms.eval(l) / 1e-30, m.eval(l), 1e-12 * m.eval(l));
  }
}

// Moments produced by truncated products (invalid in general) fed to both estimators.
TEST(FourierMese, TruncatedProductMomentsAreSafe) {
  for (int n : {4, 8, 12, 16, 32}) {
    CoeffsD r = reflectanceBlue(n);
    CoeffsD p = r;
    int biasedCount = 0;
    for (int bounce = 1; bounce <= 64; ++bounce) {
      p = product(p, r);
      // Normalise the light so that c₀ is not astronomically small (bounded MESE is for [0,1]).
      Mese m(p);
      BoundedMese b(p);
      biasedCount += m.biased() || b.biased();
      for (double l = 360; l <= 830; l += 2) {
        const double v = m.eval(l), w = b.eval(l);
        ASSERT_TRUE(std::isfinite(v) && v >= 0) << n << " " << bounce << " " << l;
        ASSERT_TRUE(std::isfinite(w) && w >= 0 && w <= 1) << n << " " << bounce << " " << l;
      }
      // The estimate integrates to something finite; MESE XYZ of the product is finite and ≥ 0.
      XYZ x = cie().xyzMese(p);
      ASSERT_TRUE(std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z));
      ASSERT_GE(x.y, 0.0);
    }
    // The truncated series of these products dips below 0 (why MESE needs the guards).
    double minSeries = 1;
    for (double l = 360; l <= 830; l += 1) minSeries = std::min(minSeries, evalSeries(p, l));
    RecordProperty("min_series_n" + std::to_string(n), std::to_string(minSeries));
  }
}
