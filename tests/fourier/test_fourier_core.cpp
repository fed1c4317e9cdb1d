// Identities of the coefficient library: conventions, projection, product, colour (docs/math.md §1-§4).
#include <random>

#include "fourier_test_util.h"

using namespace hft;

namespace {
CoeffsD randomSmooth(int n, unsigned seed, double decay = 0.8) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  CoeffsD c(n);
  c.c[0] = 0.5 + 0.25 * u(rng);
  for (int k = 1; k < n; ++k) c.c[k] = 0.2 * u(rng) * std::pow(decay, k);
  return c;
}
}  // namespace

TEST(FourierConventions, RoundTripHAndC) {
  CoeffsD p = randomSmooth(12, 1);
  auto h = toH(p), c = toC(p);
  EXPECT_EQ(h[0], p.c[0]);
  EXPECT_EQ(c[0], 2 * p.c[0]);
  EXPECT_EQ(h[5], 2 * p.c[5]);
  CoeffsD p2 = fromH(h.data(), 12), p3 = fromC(c.data(), 12);
  for (int k = 0; k < 12; ++k) {
    EXPECT_DOUBLE_EQ(p2.c[k], p.c[k]);
    EXPECT_DOUBLE_EQ(p3.c[k], p.c[k]);
  }
  // Reconstructions agree: P: c0 + 2Σc_k cos, H: Σ A_k cos, C: a0/2 + Σ a_k cos.
  for (double l : {360.0, 400.5, 555.0, 830.0}) {
    const double phi = phaseOf(l);
    double fh = 0, fc = c[0] / 2;
    for (int k = 0; k < 12; ++k) fh += h[k] * std::cos(k * phi);
    for (int k = 1; k < 12; ++k) fc += c[k] * std::cos(k * phi);
    EXPECT_NEAR(evalSeries(p, l), fh, 1e-14);
    EXPECT_NEAR(evalSeries(p, l), fc, 1e-14);
  }
}

TEST(FourierConventions, PhaseMap) {
  EXPECT_DOUBLE_EQ(phaseOf(360), -kPi);
  EXPECT_DOUBLE_EQ(phaseOf(830), 0);
  EXPECT_NEAR(lambdaOf(phaseOf(512.3)), 512.3, 1e-12);
  EXPECT_NEAR(cosPhase(500), std::cos(phaseOf(500)), 1e-15);
}

TEST(FourierProjection, ConstantAndMean) {
  const double l[] = {300, 900}, v[] = {0.7, 0.7};
  CoeffsD c = projectTabulated(l, v, 2, 16);
  EXPECT_NEAR(c.c[0], 0.7, 1e-15);
  for (int k = 1; k < 16; ++k) EXPECT_NEAR(c.c[k], 0, 1e-15);
  const double one[] = {0.25};
  CoeffsD c1 = projectTabulated(one, one, 1, 4);  // single sample = constant
  EXPECT_NEAR(c1.c[0], 0.25, 1e-15);
  CoeffsD g = projectFunction([](double) { return 3.0; }, 8);
  EXPECT_NEAR(g.c[0], 3.0, 1e-14);
  for (int k = 1; k < 8; ++k) EXPECT_NEAR(g.c[k], 0, 1e-14);
}

// Exact piecewise-linear projection vs dense numerical integration (Gauss-Legendre per piece).
TEST(FourierProjection, ExactPiecewiseLinearVsDenseQuadrature) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  // Irregular steps, starting below and ending above the visible range... and one inside it.
  for (int trial = 0; trial < 3; ++trial) {
    std::vector<double> l, v;
    double x = trial == 2 ? 401.3 : 300.0 + 50 * u(rng);
    const double end = trial == 2 ? 777.7 : 880.0;
    while (x < end) {
      l.push_back(x);
      v.push_back(u(rng) * 2 - 0.3);
      x += 0.3 + 12 * u(rng);
    }
    const int n = 64;
    CoeffsD c = projectTabulated(l.data(), v.data(), int(l.size()), n);
    // Reference: nodes = 360, data inside, 830; 5-point Gauss-Legendre on sub-pieces ≤ 0.01 rad.
    std::vector<double> nodes = {360.0};
    for (double li : l)
      if (li > 360 && li < 830) nodes.push_back(li);
    nodes.push_back(830.0);
    const double gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                          0.9061798459386640};
    const double gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                          0.4786286704993665, 0.2369268850561891};
    std::vector<double> ref(n, 0.0);
    for (size_t s = 0; s + 1 < nodes.size(); ++s) {
      const double a = phaseOf(nodes[s]), b = phaseOf(nodes[s + 1]);
      const int pieces = std::max(1, int(std::ceil((b - a) / 0.01)));
      for (int p = 0; p < pieces; ++p) {
        const double pa = a + (b - a) * p / pieces, pb = a + (b - a) * (p + 1) / pieces;
        for (int q = 0; q < 5; ++q) {
          const double phi = 0.5 * (pa + pb) + 0.5 * (pb - pa) * gx[q];
          const double f = evalTabulated(l.data(), v.data(), int(l.size()), lambdaOf(phi));
          for (int k = 0; k < n; ++k) ref[k] += 0.5 * (pb - pa) * gw[q] * f * std::cos(k * phi) / kPi;
        }
      }
    }
    for (int k = 0; k < n; ++k) EXPECT_NEAR(c.c[k], ref[k], 1e-12) << "trial " << trial << " k " << k;
    // Hold outside the tabulated range: the mean over 360..830 counts the held values.
    if (trial == 2) {
      double mean = 0;
      for (int i = 0; i <= 47000; ++i)
        mean += (i == 0 || i == 47000 ? 0.5 : 1.0) *
                evalTabulated(l.data(), v.data(), int(l.size()), 360 + i * 0.01);
      EXPECT_NEAR(c.c[0], mean / 47000, 1e-7);
    }
  }
}

TEST(FourierProjection, FloatInputMatchesDouble) {
  const float lf[] = {380, 500, 620, 780}, vf[] = {0.1f, 0.8f, 0.3f, 0.6f};
  const double ld[] = {380, 500, 620, 780}, vd[] = {0.1f, 0.8f, 0.3f, 0.6f};
  CoeffsD a = projectTabulated(lf, vf, 4, 12), b = projectTabulated(ld, vd, 4, 12);
  for (int k = 0; k < 12; ++k) EXPECT_EQ(a.c[k], b.c[k]);
}

TEST(FourierProjection, InvalidInputThrows) {
  const double l[] = {400, 500, 500, 600}, v[] = {1, 2, 3, 4};
  try {
    projectTabulated(l, v, 4, 8);
    FAIL();
  } catch (const FourierError& e) {
    EXPECT_EQ(e.index(), 2);
    EXPECT_NE(std::string(e.what()).find("duplicate"), std::string::npos);
  }
  const double lu[] = {400, 500, 450}, vu[] = {1, 2, 3};
  try {
    projectTabulated(lu, vu, 3, 8);
    FAIL();
  } catch (const FourierError& e) {
    EXPECT_EQ(e.index(), 2);
    EXPECT_NE(std::string(e.what()).find("ascending"), std::string::npos);
  }
  const double ln[] = {400, 500}, vn[] = {1, std::nan("")};
  try {
    projectTabulated(ln, vn, 2, 8);
    FAIL();
  } catch (const FourierError& e) {
    EXPECT_EQ(e.index(), 1);
  }
  const double vi[] = {1, INFINITY};
  EXPECT_THROW(projectTabulated(ln, vi, 2, 8), FourierError);
  const double lnan[] = {std::nan(""), 500};
  EXPECT_THROW(projectTabulated(lnan, v, 2, 8), FourierError);
  EXPECT_THROW(projectTabulated(l, v, 0, 8), FourierError);
  EXPECT_THROW(projectTabulated((const double*)nullptr, (const double*)nullptr, 0, 8), FourierError);
  EXPECT_THROW(projectTabulated(ln, v, 2, 0), FourierError);
  EXPECT_THROW(projectTabulated(ln, v, 2, 65), FourierError);
  std::vector<double> grid(kGridCount, 1.0);
  grid[100] = NAN;
  try {
    projectGrid(grid.data(), 8);
    FAIL();
  } catch (const FourierError& e) {
    EXPECT_EQ(e.index(), 100);
  }
  EXPECT_THROW(projectFunction([](double l) { return l > 700 ? INFINITY : 1.0; }, 8), FourierError);
}

// Every size 1..64 (all fixed-size kernels and the padding) against the naive double convolution.
TEST(FourierProduct, AllSizesMatchNaiveConvolution) {
  for (int n = 1; n <= kMaxCoeffs; ++n) {
    CoeffsD a = randomSmooth(n, 10 + n), b = randomSmooth(n, 100 + n);
    CoeffsD p = product(a, b), ref = naiveProduct(a, b);
    ASSERT_EQ(p.n, n);
    for (int k = 0; k < n; ++k) EXPECT_NEAR(p.c[k], ref.c[k], 1e-15) << n << " " << k;
    for (int k = n; k < paddedSize(n) + 4; ++k) EXPECT_EQ(p.c[k], 0.0);  // padding invariant
    Coeffs pf = product(a.cast<float>(), b.cast<float>());
    for (int k = 0; k < n; ++k) EXPECT_NEAR(pf.c[k], ref.c[k], 2e-6) << n << " " << k;
    CoeffsD q = product(b, a);  // commutative
    for (int k = 0; k < n; ++k) EXPECT_NEAR(q.c[k], p.c[k], 1e-15);
  }
}

// The truncated product equals P_M(f_M g_M), computed numerically at high resolution (the 1 nm
// trapezoid is exact for trig polynomials of this degree, so this is a 1e-13 identity).
TEST(FourierProduct, EqualsProjectionOfPointwiseProduct) {
  for (int n : {4, 12, 16, 32}) {
    CoeffsD a = randomSmooth(n, 3 * n), b = randomSmooth(n, 5 * n);
    CoeffsD p = product(a, b);
    CoeffsD ref = projectFunction([&](double l) { return evalSeries(a, l) * evalSeries(b, l); }, 64);
    for (int k = 0; k < n; ++k) EXPECT_NEAR(p.c[k], ref.c[k], 1e-13) << n << " " << k;
    // Residual beyond M is what truncation drops; the mean is exact: p₀ = productMean.
    EXPECT_NEAR(productMean(a, b), p.c[0], 1e-15);
    // Different operand sizes: zero-extension.
    CoeffsD s = randomSmooth(n / 2, 99);
    CoeffsD ps = product(a, s), ref2 = projectFunction(
        [&](double l) { return evalSeries(a, l) * evalSeries(s, l); }, 64);
    ASSERT_EQ(ps.n, n);
    for (int k = 0; k < n; ++k) EXPECT_NEAR(ps.c[k], ref2.c[k], 1e-13);
  }
}

TEST(FourierProduct, ConstantIsIdentity) {
  CoeffsD a = randomSmooth(24, 4);
  CoeffsD one = CoeffsD::constant(24, 1.0);
  CoeffsD p = product(a, one);
  for (int k = 0; k < 24; ++k) EXPECT_NEAR(p.c[k], a.c[k], 1e-16);
  CoeffsD two = product(a, CoeffsD::constant(24, 2.0)), s = a * 2.0;
  for (int k = 0; k < 24; ++k) EXPECT_NEAR(two.c[k], s.c[k], 1e-16);
}

TEST(FourierLinear, SumScaleBlend) {
  CoeffsD a = randomSmooth(10, 1), b = randomSmooth(10, 2), c = randomSmooth(6, 3);
  CoeffsD s = a + b, d = a - b, t = a + c;
  EXPECT_EQ(t.n, 10);
  for (int k = 0; k < 10; ++k) {
    EXPECT_DOUBLE_EQ(s.c[k], a.c[k] + b.c[k]);
    EXPECT_DOUBLE_EQ(d.c[k], a.c[k] - b.c[k]);
    EXPECT_DOUBLE_EQ(t.c[k], a.c[k] + (k < 6 ? c.c[k] : 0.0));
  }
  CoeffsD acc = a;
  addScaled(acc, b, 0.5);
  for (int k = 0; k < 10; ++k) EXPECT_DOUBLE_EQ(acc.c[k], a.c[k] + 0.5 * b.c[k]);
  CoeffsD f = blendConstant(a, 0.25, 1.0);
  for (double l : {380.0, 600.0})
    EXPECT_NEAR(evalSeries(f, l), 0.75 * evalSeries(a, l) + 0.25, 1e-15);
}

TEST(FourierEval, ClenshawMatchesDirectSum) {
  for (int n : {1, 2, 12, 64}) {
    CoeffsD a = randomSmooth(n, n);
    for (double l = 360; l <= 830; l += 13.7) {
      double direct = a.c[0];
      for (int k = 1; k < n; ++k) direct += 2 * a.c[k] * std::cos(k * phaseOf(l));
      EXPECT_NEAR(evalSeries(a, l), direct, 1e-13);
      EXPECT_NEAR(evalSeries(a.cast<float>(), l), direct, 1e-5);
    }
  }
}

TEST(FourierWindows, PositiveKernelsAndBounds) {
  for (int n : {8, 12, 16, 33}) {
    for (Window w : {Window::Fejer, Window::Jackson}) {
      EXPECT_DOUBLE_EQ(windowFactor(w, 0, n), 1.0);
      // Kernel K(φ) = σ₀ + 2 Σ σ_k cos kφ ≥ 0.
      CoeffsD kern(n);
      for (int k = 0; k < n; ++k) kern.c[k] = windowFactor(w, k, n);
      for (double l = 360; l <= 830; l += 0.5) EXPECT_GE(evalSeries(kern, l), -1e-12);
    }
  }
  // Box reflectance: the raw series overshoots [0.05, 0.9], windowed ones do not.
  const double l[] = {499.999, 500, 600, 600.001}, v[] = {0.05, 0.9, 0.9, 0.05};
  CoeffsD c = projectTabulated(l, v, 4, 12);
  double rawMin = 1, fejMin = 1, jacMin = 1, jacMax = 0;
  for (double x = 360; x <= 830; x += 0.5) {
    rawMin = std::min(rawMin, evalSeries(c, x));
    fejMin = std::min(fejMin, evalWindowed(c, x, Window::Fejer));
    jacMin = std::min(jacMin, evalWindowed(c, x, Window::Jackson));
    jacMax = std::max(jacMax, evalWindowed(c, x, Window::Jackson));
    EXPECT_NEAR(evalWindowed(c, x, Window::Jackson), evalSeries(windowed(c, Window::Jackson), x), 1e-14);
  }
  EXPECT_LT(rawMin, 0.0);
  EXPECT_GE(fejMin, 0.05 - 1e-12);
  EXPECT_GE(jacMin, 0.05 - 1e-12);
  EXPECT_LE(jacMax, 0.9 + 1e-12);
}

// ---------------------------------------------------------------------------- colour
TEST(FourierColor, WhiteIsY1AndParsevalAgainstTrueCmfs) {
  const ColorMatcher& cm = cie();
  XYZ w = cm.xyzZeroth(CoeffsD::constant(12, 1.0));
  EXPECT_NEAR(w.y, 1.0, 1e-14);
  EXPECT_NEAR(cm.yNormalisation(), 106.856895, 1e-4);  // 106.856915 from this CSV (trapezoid)
  for (int n : {1, 2, 4, 12, 32, 64}) {
    CoeffsD a = randomSmooth(n, 77 + n, 0.95);
    XYZ z = cm.xyzZeroth(a), s = cm.xyzSeries(a);
    // Zeroth coefficient == ∫ (reconstructed f_M)(true CMF) dλ, same trapezoid rule.
    EXPECT_LT(relErr(z, s), 1e-13) << n;
    CosineLut lut(cm, n);
    EXPECT_LT(relErr(lut.xyz(a), z), 1e-13) << n;
    // Float hot paths.
    Coeffs af = a.cast<float>();
    XYZf zf = cm.xyzZeroth(af), sf = cm.xyzSeries(af), lf = lut.xyz(af);
    for (const XYZf& f : {zf, sf, lf}) {
      EXPECT_NEAR(f.x, z.x, 2e-5 * std::max(1.0, std::abs(z.x)));
      EXPECT_NEAR(f.y, z.y, 2e-5 * std::max(1.0, std::abs(z.y)));
      EXPECT_NEAR(f.z, z.z, 2e-5 * std::max(1.0, std::abs(z.z)));
    }
  }
}

TEST(FourierColor, TruncationOnlyNeedsMCoefficientsOfTheCmf) {
  // <P_M f, x̄> computed with 64 CMF coefficients equals the one with M+1 (orthogonality).
  const ColorMatcher& cm = cie();
  CoeffsD a = randomSmooth(8, 5);
  CoeffsD a64(64);
  for (int k = 0; k < 8; ++k) a64.c[k] = a.c[k];
  EXPECT_LT(relErr(cm.xyzZeroth(a), cm.xyzZeroth(a64)), 1e-15);
}

TEST(FourierColor, LabAndDeltaE) {
  auto lab = xyzToLab({0.95047, 1.0, 1.08883});
  EXPECT_NEAR(lab[0], 100, 1e-12);
  EXPECT_NEAR(lab[1], 0, 1e-12);
  EXPECT_NEAR(lab[2], 0, 1e-12);
  EXPECT_NEAR(deltaE76({1, 2, 3}, {1, 2, 5}), 2, 1e-15);
  // Linear branch continuous at the knot.
  const double t = std::pow(6.0 / 29.0, 3);
  EXPECT_NEAR(xyzToLab({0, t * (1 + 1e-12), 0})[0], xyzToLab({0, t * (1 - 1e-12), 0})[0], 1e-8);
}

// What one truncation loses (docs/math.md (3.5)), against a high-M product: with "true" spectra a, b of
// degree 31, the 64-coefficient product is exact (degree 62), and
//   P_M(a·b) − product(P_M a, P_M b) = P_M(t_a·b + P_M a·t_b),   t = tail above M.
TEST(FourierProduct, TruncationErrorMatchesHighMProduct) {
  CoeffsD a(64), b(64);
  CoeffsD a31 = randomSmooth(32, 11, 0.9), b31 = randomSmooth(32, 12, 0.9);
  for (int k = 0; k < 32; ++k) a.c[k] = a31.c[k], b.c[k] = b31.c[k];
  const CoeffsD exact = product(a, b);  // all 64 coefficients exact
  for (int n : {4, 8, 12, 16}) {
    CoeffsD am(n), bm(n), ta(64), tb(64), amx(64);
    for (int k = 0; k < 64; ++k) {
      if (k < n) am.c[k] = a.c[k], bm.c[k] = b.c[k], amx.c[k] = a.c[k];
      else ta.c[k] = a.c[k], tb.c[k] = b.c[k];
    }
    const CoeffsD trunc = product(am, bm);
    const CoeffsD err = product(ta, b) + product(amx, tb);
    double lost = 0;
    for (int k = 0; k < n; ++k) {
      EXPECT_NEAR(exact.c[k] - trunc.c[k], err.c[k], 1e-14) << n << " " << k;
      lost = std::max(lost, std::abs(exact.c[k] - trunc.c[k]));
    }
    // p₀ misses exactly Σ_{j>M} 2 a_j b_j.
    double tail = 0;
    for (int j = n; j < 64; ++j) tail += 2 * a.c[j] * b.c[j];
    EXPECT_NEAR(exact.c[0] - trunc.c[0], tail, 1e-15);
    EXPECT_GT(lost, 0.0);
  }
}
