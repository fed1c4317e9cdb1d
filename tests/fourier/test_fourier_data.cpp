// Measured spectra (data/spectra): XYZ convergence in M, extremes, and the min-M table.
#include <cstdio>
#include <map>

#include "fourier_test_util.h"

using namespace hft;

namespace {
struct Named {
  std::string name;
  std::vector<double> l, v;
};

std::vector<Named> columns(const std::string& file, const std::string& prefix = "") {
  Csv c = readCsv(file);
  std::vector<Named> r;
  for (size_t j = 0; j < c.names.size(); ++j) r.push_back({prefix + c.names[j], c.lambda, c.cols[j]});
  return r;
}

XYZ reference(const Named& s) { return cie().xyzOfGrid(onGrid(s.l, s.v).data()); }
XYZ fourier(const Named& s, int n) {
  return cie().xyzZeroth(projectTabulated(s.l.data(), s.v.data(), int(s.l.size()), n));
}

const std::vector<int> kSizes = {4, 8, 12, 16, 24, 32, 48, 64};

// Max over a family of the XYZ error relative to max(X, Y, Z) for each size in kSizes.
std::vector<double> familyErrors(const std::vector<Named>& fam) {
  std::vector<double> e(kSizes.size(), 0.0);
  for (const Named& s : fam) {
    const XYZ ref = reference(s);
    for (size_t i = 0; i < kSizes.size(); ++i) e[i] = std::max(e[i], relErr(fourier(s, kSizes[i]), ref));
  }
  return e;
}

void checkFamily(const char* name, const std::vector<Named>& fam, const std::vector<double>& bound) {
  auto e = familyErrors(fam);
  std::printf("%-22s", name);
  for (size_t i = 0; i < e.size(); ++i) std::printf(" n=%d:%.2e", kSizes[i], e[i]);
  std::printf("\n");
  for (size_t i = 0; i < e.size(); ++i) EXPECT_LE(e[i], bound[i]) << name << " n=" << kSizes[i];
}
}  // namespace

TEST(FourierData, ConvergenceIlluminants) {
  // Bounds ≈ 2× the measured maxima (docs/fourier.md). The floor near 1e-5 at n ≥ 48 is
  // the difference between the exact piecewise-linear moments of the data and the 1 nm trapezoid
  // used for the CMF coefficients and for the reference (both are "the" integral to O(h²)).
  //                                          n = 4      8       12      16      24      32      48      64
  checkFamily("A 1nm", columns("illuminants/cie_std_illum_A_1nm.csv"),
              {1.3e-2, 3e-3, 4e-4, 8e-5, 4e-5, 4e-6, 5e-6, 5e-6});
  checkFamily("D65 1nm", columns("illuminants/cie_std_illum_D65_1nm.csv"),
              {0.25, 1.2e-2, 1e-2, 5e-3, 1e-3, 2.2e-4, 2e-5, 2e-5});
  checkFamily("FL1-FL3.15 1nm", columns("illuminants/cie_illum_FL_1nm.csv"),
              {0.55, 0.16, 6e-2, 4e-2, 2.5e-2, 1.2e-2, 2.5e-3, 4.5e-4});
  checkFamily("LED 1nm", columns("illuminants/cie_illum_LED_1nm.csv"),
              {0.74, 0.28, 6.5e-2, 4e-2, 1.2e-2, 1.6e-3, 1.7e-4, 1.6e-4});
  checkFamily("ColorChecker (E)", columns("reflectances/colorchecker_classic_ohta1997_5nm.csv"),
              {0.7, 8e-2, 1.5e-2, 7e-3, 7.5e-4, 1.4e-4, 9e-5, 9e-5});
}

// ---------------------------------------------------------------------------- extremes
TEST(FourierExtremes, SizesOneTwoSixtyFour) {
  Named cc = columns("reflectances/colorchecker_classic_ohta1997_5nm.csv")[11];  // orange yellow
  const XYZ ref = reference(cc);
  for (int n : {1, 2, 64}) {
    CoeffsD c = projectTabulated(cc.l.data(), cc.v.data(), int(cc.l.size()), n);
    ASSERT_TRUE(c.allFinite());
    XYZ z = cie().xyzZeroth(c), s = cie().xyzSeries(c);
    EXPECT_LT(relErr(z, s), 1e-13);
    EXPECT_TRUE(std::isfinite(z.x) && std::isfinite(z.y) && std::isfinite(z.z));
    CoeffsD p = product(c, c);
    EXPECT_TRUE(p.allFinite());
    EXPECT_GT(Mese(c).eval(600), 0.0);
    const double b = BoundedMese(c).eval(600);
    EXPECT_TRUE(b >= 0 && b <= 1);
    if (n == 1) {
      EXPECT_NEAR(z.y, ref.y, 0.6 * ref.y);  // the mean only: a grey of the same mean
    }
    if (n == 64) {
      EXPECT_LT(relErr(z, ref), 1e-4);
    }
  }
}

TEST(FourierExtremes, ZeroAndConstant) {
  for (int n : {1, 12, 64}) {
    const double l[] = {400, 700}, z[] = {0, 0}, k[] = {0.42, 0.42};
    CoeffsD c0 = projectTabulated(l, z, 2, n), ck = projectTabulated(l, k, 2, n);
    for (int i = 0; i < n; ++i) {
      EXPECT_EQ(c0.c[i], 0.0);
      EXPECT_NEAR(ck.c[i], i == 0 ? 0.42 : 0.0, 1e-15);
    }
    XYZ x0 = cie().xyzZeroth(c0), xk = cie().xyzZeroth(ck);
    EXPECT_EQ(x0.y, 0.0);
    EXPECT_NEAR(xk.y, 0.42, 1e-14);
    EXPECT_EQ(Mese(c0).eval(500), 0.0);
    EXPECT_NEAR(Mese(ck).eval(500), 0.42, 1e-12);
    EXPECT_NEAR(BoundedMese(ck).eval(500), 0.42, 1e-12);
  }
}

// A 1 nm wide (FWHM) triangular line at the range ends and at the sodium line.
TEST(FourierExtremes, NarrowLines) {
  for (double at : {360.0, 589.0, 830.0}) {
    const double l[] = {at - 1, at, at + 1}, v[] = {0, 1, 0};
    const double inside = (at == 589.0) ? 1.0 : 0.5;  // area (nm) inside 360..830
    for (int n : {1, 12, 32, 64}) {
      CoeffsD c = projectTabulated(l, v, 3, n);
      ASSERT_TRUE(c.allFinite());
      EXPECT_NEAR(c.c[0], inside / 470.0, 1e-15);
      // A line is flat in k for small k: |c_k| ≤ c₀.
      for (int k = 0; k < n; ++k) EXPECT_LE(std::abs(c.c[k]), c.c[0] * (1 + 1e-12));
      XYZ z = cie().xyzZeroth(c);
      EXPECT_TRUE(std::isfinite(z.x) && std::isfinite(z.y) && std::isfinite(z.z));
      Mese m(c);
      for (double x = 360; x <= 830; x += 1) {
        const double e = m.eval(x);
        ASSERT_TRUE(std::isfinite(e) && e >= 0);
      }
    }
    // At n = 64 the Y of the line is within 2 % of the largest Y a line of this area can have
    // (area · max ȳ / Y_n; a line is narrower than the 7 nm resolution of 64 coefficients).
    const XYZ ref = cie().xyzOfGrid(onGrid({at - 1, at, at + 1}, {0, 1, 0}).data());
    const XYZ z = cie().xyzZeroth(projectTabulated(l, v, 3, 64));
    std::printf("line at %.0f nm: Y = %.4e, reference %.4e\n", at, z.y, ref.y);
    EXPECT_NEAR(z.y, ref.y, 0.02 * inside * 1.0 / cie().yNormalisation()) << at;
  }
}

TEST(FourierExtremes, HugeAndTinyValues) {
  Named cc = columns("reflectances/colorchecker_classic_ohta1997_5nm.csv")[6];  // orange
  for (double s : {1e-30, 1e30}) {
    std::vector<double> v = cc.v;
    for (double& x : v) x *= s;
    CoeffsD c = projectTabulated(cc.l.data(), v.data(), int(v.size()), 12);
    CoeffsD c1 = projectTabulated(cc.l.data(), cc.v.data(), int(v.size()), 12);
    for (int k = 0; k < 12; ++k) EXPECT_NEAR(c.c[k] / s, c1.c[k], 1e-14);
    // Float transport: 1e30 fits (max 3.4e38); a product with a reflectance stays finite.
    Coeffs f = c.cast<float>();
    ASSERT_TRUE(f.allFinite());
    Coeffs p = product(f, c1.cast<float>());
    EXPECT_TRUE(p.allFinite());
    XYZf xf = cie().xyzZeroth(p);
    EXPECT_TRUE(std::isfinite(xf.y));
    EXPECT_NEAR(xf.y / s, cie().xyzZeroth(product(c1, c1)).y, 1e-5);
    // 1e30 · 1e30 overflows float (documented): the framebuffer rejects it, double does not.
    if (s > 1) {
      Coeffs q = product(f, f);
      EXPECT_FALSE(q.allFinite());
      CoeffFramebuffer fb(1, 1, 12);
      EXPECT_FALSE(fb.accumulate(0, 0, q));
      EXPECT_TRUE(product(c, c).allFinite());
    }
    EXPECT_GT(Mese(c).eval(600), 0.0);
    XYZ m = cie().xyzMese(c);
    EXPECT_TRUE(std::isfinite(m.y) && m.y > 0);
  }
}

TEST(FourierExtremes, RepeatedProductsOfSaturatedBlue) {
  Named blue = columns("reflectances/colorchecker_classic_ohta1997_5nm.csv")[12];
  ASSERT_EQ(blue.name, "blue");
  for (int n : {4, 12, 32}) {
    CoeffsD r = projectTabulated(blue.l.data(), blue.v.data(), int(blue.l.size()), n);
    Coeffs rf = r.cast<float>();
    CoeffsD p = CoeffsD::constant(n, 1.0);
    Coeffs pf = Coeffs::constant(n, 1.0f);
    std::vector<double> dense = onGrid(blue.l, blue.v), pw(kGridCount, 1.0);
    for (int b = 1; b <= 64; ++b) {
      p = product(p, r);
      pf = product(pf, rf);
      for (int i = 0; i < kGridCount; ++i) pw[i] *= dense[i];
      ASSERT_TRUE(p.allFinite() && pf.allFinite()) << n << " " << b;
      const XYZ x = cie().xyzZeroth(p);
      ASSERT_TRUE(std::isfinite(x.y));
      const double b1 = BoundedMese(p).eval(450), m1 = Mese(p).eval(450);
      ASSERT_TRUE(b1 >= 0 && b1 <= 1 && m1 >= 0 && std::isfinite(m1));
      if (b == 1 || b == 4) {
        const XYZ ref = cie().xyzOfGrid(pw.data());
        std::printf("blue^%d n=%d: Y=%.4e ref %.4e\n", b, n, x.y, ref.y);
      }
    }
    // After 64 bounces the true Y is < 1e-40: the Fourier value is small too (and may be negative).
    EXPECT_LT(std::abs(cie().xyzZeroth(p).y), 1e-3);
  }
}

TEST(FourierExtremes, ReflectanceExactlyZeroAndOne) {
  for (int n : {1, 2, 12, 64}) {
    CoeffsD one = CoeffsD::constant(n, 1.0), zero(n);
    EXPECT_EQ(BoundedMese(one).eval(360), 1.0);
    EXPECT_EQ(BoundedMese(zero).eval(830), 0.0);
    EXPECT_NEAR(cie().xyzZeroth(one).y, 1.0, 1e-14);
    // A step 0 -> 1 (values exactly 0 and 1): bounded MESE in [0, 1].
    const double l[] = {550, 551}, v[] = {0, 1};
    CoeffsD s = projectTabulated(l, v, 2, n);
    BoundedMese b(s);
    for (double x = 360; x <= 830; x += 1) {
      const double e = b.eval(x);
      ASSERT_TRUE(e >= 0 && e <= 1);
    }
  }
}

// ---------------------------------------------------------------------------- the min-M table
namespace {
std::array<double, 3> labOf(const XYZ& x, double yScale) {
  return xyzToLab({x.x / yScale, x.y / yScale, x.z / yScale});
}
struct MinM {
  int minM = -1;       // smallest M with ΔE76 < 1 for every M' ≥ M (up to 63); -1: none
  double de[4] = {};   // ΔE76 at M = 3, 7, 11, 15
};
// xyzAt(n) = Fourier XYZ with n coefficients; ref = reference XYZ; yScale normalises Y.
template <class F>
MinM minM(const F& xyzAt, const XYZ& ref, double yScale) {
  MinM r;
  const auto labRef = labOf(ref, yScale);
  int last = -1;
  for (int n = kMaxCoeffs; n >= 1; --n) {
    const double de = deltaE76(labOf(xyzAt(n), yScale), labRef);
    if (n == 4) r.de[0] = de;
    if (n == 8) r.de[1] = de;
    if (n == 12) r.de[2] = de;
    if (n == 16) r.de[3] = de;
    if (de < 1 && (n == kMaxCoeffs || last == n + 1)) last = n;
  }
  r.minM = last > 0 ? last - 1 : -1;
  return r;
}
void printRow(const std::string& name, const MinM& m) {
  std::printf("| %s | %s | %.2f | %.2f | %.2f | %.2f |\n", name.c_str(),
              m.minM >= 0 ? std::to_string(m.minM).c_str() : "> 63", m.de[0], m.de[1], m.de[2], m.de[3]);
}
}  // namespace

TEST(FourierData, MinMTable) {
  std::printf("\n| spectrum | min M (ΔE76 < 1) | ΔE M=3 | ΔE M=7 | ΔE M=11 | ΔE M=15 |\n");
  std::printf("|---|---|---|---|---|---|\n");
  const char* emitters[] = {"illuminants/cie_illum_A_5nm.csv", "illuminants/cie_std_illum_A_1nm.csv",
                            "illuminants/cie_illum_B_5nm.csv", "illuminants/cie_illum_C_5nm.csv",
                            "illuminants/cie_illum_D50_D55_D65_D75_5nm.csv",
                            "illuminants/cie_std_illum_D65_1nm.csv", "illuminants/cie_illum_E_5nm.csv",
                            "illuminants/cie_illum_ID50_ID65_5nm.csv", "illuminants/cie_illum_FL_5nm.csv",
                            "illuminants/cie_illum_FL_1nm.csv", "illuminants/cie_illum_HP_5nm.csv",
                            "illuminants/cie_illum_LED_5nm.csv", "illuminants/cie_illum_LED_1nm.csv",
                            "lamps/kinoton_75p_xenon_projector_2nm.csv", "lamps/nist_cqs74_led_5nm.csv",
                            "lamps/nist_cqs74_philips_5nm.csv", "lamps/nist_cqs74_traditional_5nm.csv"};
  int count = 0, worst = 0;
  for (const char* file : emitters) {
    std::string tag = file;
    tag = tag.substr(tag.find('/') + 1);
    tag = tag.substr(0, tag.size() - 4);
    for (const Named& s : columns(file)) {
      const XYZ ref = reference(s);
      if (!(ref.y > 0)) continue;
      MinM m = minM([&](int n) { return fourier(s, n); }, ref, ref.y);
      printRow(tag + ": " + s.name, m);
      ++count;
      worst = std::max(worst, m.minM < 0 ? 64 : m.minM);
    }
  }
  // ColorChecker under D65 (the colour of R·D65, Y of D65 = 1); Fourier = truncated product of
  // the two coefficient vectors, as a renderer computes it.
  Named d65 = columns("illuminants/cie_std_illum_D65_1nm.csv")[0];
  const XYZ refW = reference(d65);
  std::vector<double> dGrid = onGrid(d65.l, d65.v);
  int ccWorst = 0;
  for (const Named& s : columns("reflectances/colorchecker_classic_ohta1997_5nm.csv")) {
    std::vector<double> g = onGrid(s.l, s.v);
    for (int i = 0; i < kGridCount; ++i) g[i] *= dGrid[i];
    const XYZ ref = cie().xyzOfGrid(g.data());
    MinM m = minM(
        [&](int n) {
          CoeffsD r = projectTabulated(s.l.data(), s.v.data(), int(s.l.size()), n);
          CoeffsD e = projectTabulated(d65.l.data(), d65.v.data(), int(d65.l.size()), n);
          return cie().xyzZeroth(product(r, e));
        },
        ref, refW.y);
    printRow("ColorChecker under D65: " + s.name, m);
    ccWorst = std::max(ccWorst, m.minM < 0 ? 64 : m.minM);
  }
  EXPECT_GT(count, 80);
  EXPECT_LE(ccWorst, 24);  // measured (see docs); a regression guard
}
