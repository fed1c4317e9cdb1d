// The linear colour methods as 3×(M+1) matrices (color.h linearColor), which per-sample colour
// and the framebuffer conversion apply instead of a 471-point reconstruction, and the matrix of
// c ↦ A·product(c, e) (composeWithProduct) that folds an emitter's product into the colour.
#include <random>

#include "fourier_test_util.h"

using namespace hft;

namespace {
CoeffsD randomCoeffs(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  CoeffsD c(n);
  c.c[0] = 0.5 + 0.5 * std::abs(u(rng));
  for (int k = 1; k < n; ++k) c.c[k] = u(rng) / (1.0 + 0.2 * k);
  return c;
}
}  // namespace

// Every n = 1..64: the matrix of each linear method equals the method itself (double, 1e-12 of
// the colour's size), its float form agrees to 1e-5, and zeroth's matrix IS the W matrix.
TEST(FourierLinearColor, MatricesEqualTheirMethods) {
  for (int n = 1; n <= kMaxCoeffs; ++n) {
    CosineLut lut(cie(), n);
    const LinearColor s = linearColor(cie(), ColorMethod::Series, n);
    const LinearColor l = linearColor(cie(), ColorMethod::Lut, n, &lut);
    const LinearColor z = linearColor(cie(), ColorMethod::Zeroth, n);
    ASSERT_EQ(s.n, n);
    for (unsigned t = 0; t < 3; ++t) {
      const CoeffsD c = randomCoeffs(n, 100 * n + t);
      EXPECT_LT(relErr(s.apply(c), cie().xyzSeries(c)), 1e-12) << n;
      EXPECT_LT(relErr(l.apply(c), lut.xyz(c)), 1e-12) << n;
      const XYZ zc = z.apply(c), zr = cie().xyzZeroth(c);
      EXPECT_EQ(zc.x, zr.x);
      EXPECT_EQ(zc.y, zr.y);
      EXPECT_EQ(zc.z, zr.z);
      // Float (the per-sample path, dispatched dot products).
      const Coeffs cf = c.cast<float>();
      for (const LinearColor* m : {&s, &l, &z}) {
        const XYZf f = m->apply(cf);
        const XYZ d = m->apply(cf.cast<double>());
        EXPECT_LT(relErr({f.x, f.y, f.z}, d), 1e-5) << n << " " << methodName(m->method);
      }
      const XYZf zf = z.apply(cf), zk = cie().xyzZeroth(cf);
      EXPECT_EQ(zf.x, zk.x);
      EXPECT_EQ(zf.y, zk.y);
      EXPECT_EQ(zf.z, zk.z);
    }
    // The three methods agree to rounding (the library's one quadrature rule).
    for (int ch = 0; ch < 3; ++ch)
      for (int k = 0; k < n; ++k) {
        EXPECT_NEAR(s.rows[ch][k], z.rows[ch][k], 1e-12);
        EXPECT_NEAR(l.rows[ch][k], z.rows[ch][k], 1e-12);
      }
  }
  EXPECT_THROW(linearColor(cie(), ColorMethod::Mese, 8), FourierError);
  EXPECT_THROW(linearColor(cie(), ColorMethod::Zeroth, 0), FourierError);
}

// A·P(e)·c = A·product(c, e) for every n (double), and in float to 1e-5.
TEST(FourierLinearColor, ComposeWithProductEqualsColourOfTheProduct) {
  for (int n = 1; n <= kMaxCoeffs; ++n) {
    const LinearColor a = linearColor(cie(), ColorMethod::Zeroth, n);
    const CoeffsD e = randomCoeffs(n, 7 * n + 1);
    const LinearColor f = composeWithProduct(a, e);
    for (unsigned t = 0; t < 2; ++t) {
      const CoeffsD c = randomCoeffs(n, 13 * n + t);
      EXPECT_LT(relErr(f.apply(c), a.apply(product(c, e))), 1e-12) << n;
      const XYZf ff = f.apply(c.cast<float>());
      const XYZ ref = a.apply(product(c, e));
      EXPECT_LT(relErr({ff.x, ff.y, ff.z}, ref), 2e-5) << n;
    }
  }
  EXPECT_THROW(composeWithProduct(linearColor(cie(), ColorMethod::Zeroth, 8), randomCoeffs(9, 1)), FourierError);
}

// The framebuffer's conversion by matrices equals the per-pixel methods.
TEST(FourierLinearColor, FramebufferConversionUsesTheMatrices) {
  const int n = 13;
  CoeffFramebuffer fb(3, 2, n);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) fb.accumulate(x, y, randomCoeffs(n, 10 * y + x).cast<float>(), 1.0f);
  for (ColorMethod m : {ColorMethod::Series, ColorMethod::Lut, ColorMethod::Zeroth}) {
    const std::vector<float> viaMatrix = fb.toXYZ(cie(), m);
    CosineLut lut(cie(), n);
    std::vector<float> perPixel(viaMatrix.size());
    fb.toXYZRows(cie(), m, &lut, 0, 2, perPixel.data());  // no matrix: the method itself
    for (size_t i = 0; i < viaMatrix.size(); ++i)
      EXPECT_NEAR(viaMatrix[i], perPixel[i], 1e-6 * std::max(1.0f, std::abs(perPixel[i]))) << methodName(m);
  }
  const LinearColor wrong = linearColor(cie(), ColorMethod::Series, n + 1);
  std::vector<float> out(18);
  EXPECT_THROW(fb.toXYZRows(cie(), ColorMethod::Series, nullptr, 0, 2, out.data(), nullptr, &wrong), FourierError);
}
