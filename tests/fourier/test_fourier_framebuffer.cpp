// Coefficient framebuffer: planar layout, accumulate / merge, threads on disjoint pixels, XYZ.
#include <thread>

#include "fourier_test_util.h"

using namespace hft;

namespace {
Coeffs sampleFor(int x, int y, int n) {
  Coeffs c(n);
  c.c[0] = 0.5f + 0.01f * x;
  for (int k = 1; k < n; ++k) c.c[k] = 0.05f * std::sin(float(k + x * 3 + y * 7)) / k;
  return c;
}
}  // namespace

TEST(FourierFramebuffer, PlanarLayoutAccumulateMerge) {
  const int W = 5, H = 3, n = 12;
  CoeffFramebuffer a(W, H, n), b(W, H, n);
  EXPECT_EQ(a.pixelCount(), 15u);
  Coeffs s = sampleFor(2, 1, n);
  EXPECT_TRUE(a.accumulate(2, 1, s, 2.0f));
  EXPECT_TRUE(b.accumulate(2, 1, s * 3.0f, 1.0f));
  // Plane k holds coefficient k of every pixel; the last plane holds weights.
  EXPECT_FLOAT_EQ(a.plane(3)[1 * W + 2], 2.0f * s.c[3]);
  EXPECT_FLOAT_EQ(a.plane(n)[1 * W + 2], 2.0f);
  a.merge(b);
  Coeffs p = a.pixel(2, 1);  // (2s + 3s) / 3
  for (int k = 0; k < n; ++k) EXPECT_NEAR(p.c[k], 5.0f * s.c[k] / 3.0f, 1e-6);
  EXPECT_EQ(a.pixel(0, 0).c[0], 0.0f);  // weight 0 -> zero
  // NaN / Inf never enter.
  Coeffs bad = s;
  bad.c[4] = NAN;
  EXPECT_FALSE(a.accumulate(0, 0, bad));
  EXPECT_FALSE(a.accumulate(0, 0, s, INFINITY));
  EXPECT_FALSE(a.accumulate(0, 0, sampleFor(0, 0, 8)));  // wrong size
  EXPECT_EQ(a.plane(n)[0], 0.0f);
  CoeffFramebuffer other(W, H, 8);
  EXPECT_THROW(a.merge(other), FourierError);
}

TEST(FourierFramebuffer, ThreadsOwningDifferentRows) {
  const int W = 64, H = 32, n = 16, spp = 50;
  CoeffFramebuffer fb(W, H, n);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int y = t; y < H; y += 4)
        for (int x = 0; x < W; ++x)
          for (int s = 0; s < spp; ++s) fb.accumulate(x, y, sampleFor(x, y, n), 1.0f);
    });
  for (auto& th : threads) th.join();
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      ASSERT_FLOAT_EQ(fb.plane(n)[y * W + x], float(spp));
      Coeffs p = fb.pixel(x, y), ref = sampleFor(x, y, n);
      for (int k = 0; k < n; ++k) ASSERT_NEAR(p.c[k], ref.c[k], 1e-5);
    }
}

TEST(FourierFramebuffer, ToXYZAllMethodsAgree) {
  const int W = 4, H = 2, n = 12;
  CoeffFramebuffer fb(W, H, n);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      if (x != 3) fb.accumulate(x, y, sampleFor(x, y, n), 0.5f);
  const ColorMatcher& cm = cie();
  auto z = fb.toXYZ(cm, ColorMethod::Zeroth), s = fb.toXYZ(cm, ColorMethod::Series),
       l = fb.toXYZ(cm, ColorMethod::Lut), m = fb.toXYZ(cm, ColorMethod::Mese);
  ASSERT_EQ(z.size(), size_t(3 * W * H));
  for (size_t i = 0; i < z.size(); ++i) {
    EXPECT_NEAR(s[i], z[i], 1e-6);
    EXPECT_NEAR(l[i], z[i], 1e-6);
    EXPECT_TRUE(std::isfinite(m[i]) && m[i] >= 0);
    EXPECT_NEAR(m[i], z[i], 0.1);  // MESE of a smooth positive spectrum: close to the series
  }
  EXPECT_EQ(z[3 * 3 + 1], 0.0f);  // empty pixel is black
  // Per-sample conversion equals the per-pixel one (linearity).
  XYZf ps = sampleToXYZ(cm, sampleFor(1, 1, n));
  EXPECT_NEAR(ps.y, z[3 * (1 * W + 1) + 1], 1e-6);
  EXPECT_STREQ(methodName(ColorMethod::Lut), "lut");
}
