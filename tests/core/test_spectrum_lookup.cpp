// TabulatedSpectrum::eval uses a 1 nm bucket index instead of a binary search; it must return
// exactly what the plain piecewise-linear definition returns, for irregular and very dense data.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "hydra_core/spectra/spectrum.h"

using namespace hf;

TEST(SpectrumLookup, BucketIndexEqualsBinarySearch) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> U(0, 1);
  for (int t = 0; t < 100; ++t) {
    int n = 2 + int(rng() % 60);
    std::vector<float> l(n), v(n);
    float x = 300 + U(rng) * 100;
    for (int i = 0; i < n; ++i) {
      x += (t % 3 == 0 ? 0.01f : 0.001f) + U(rng) * (t % 2 ? 0.3f : 20.f);  // dense and sparse
      l[i] = x;
      v[i] = U(rng);
    }
    TabulatedSpectrum s(l, v);
    for (int k = 0; k < 5000; ++k) {
      float q = 250 + U(rng) * 900;
      float ref;
      if (!(q > l.front())) ref = v.front();
      else if (q >= l.back()) ref = v.back();
      else {
        size_t i = std::upper_bound(l.begin(), l.end(), q) - l.begin();
        ref = v[i - 1] + (q - l[i - 1]) / (l[i] - l[i - 1]) * (v[i] - v[i - 1]);
      }
      ASSERT_NEAR(s.eval(q), ref, 2e-6f) << "at " << q << " nm, spectrum " << t;  // slope form: ulps apart
    }
    // exactly at the knots
    for (int i = 0; i < n; ++i) ASSERT_FLOAT_EQ(s.eval(l[i]), v[i]);
  }
}

TEST(SpectrumLookup, EvalManyEqualsEvalForUniformAndIrregularData) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> U(0, 1);
  for (float step : {1.0f, 4.0f, 5.0f, 0.5f}) {
    std::vector<float> l, v;
    for (int i = 0; i < 100; ++i) l.push_back(380 + step * i), v.push_back(U(rng));
    TabulatedSpectrum s(l, v);
    std::vector<float> q(1000), a(1000);
    for (float& x : q) x = 300 + U(rng) * 600;
    q[0] = l.front(), q[1] = l.back(), q[2] = l[17];
    s.evalMany(q.data(), int(q.size()), a.data());
    for (size_t i = 0; i < q.size(); ++i) ASSERT_NEAR(a[i], s.eval(q[i]), 1e-5f) << q[i] << " step " << step;
  }
  // irregular spacing goes through the bucket path of evalMany
  {
    std::vector<float> l, v;
    for (int i = 0; i < 300; ++i) l.push_back(350 + 1.7f * i + 0.9f * U(rng)), v.push_back(U(rng));
    TabulatedSpectrum s(l, v);
    std::vector<float> q(2000), a(2000);
    for (float& x : q) x = 300 + U(rng) * 700;
    s.evalMany(q.data(), int(q.size()), a.data());
    for (size_t i = 0; i < q.size(); ++i) ASSERT_EQ(a[i], s.eval(q[i])) << q[i];
  }
  TabulatedSpectrum irregular({400, 401.5f, 430, 431}, {0.1f, 0.9f, 0.3f, 0.7f});
  float q[4] = {399, 401, 430.5f, 500}, a[4];
  irregular.evalMany(q, 4, a);
  for (int i = 0; i < 4; ++i) EXPECT_FLOAT_EQ(a[i], irregular.eval(q[i]));
}

TEST(SpectrumLookup, WholeNanometreKnotsUseTheDenseTableExactly) {
  // Knots on whole nanometres but unevenly spaced (like HydraCore3's Cornell .spd extended to
  // 360 nm): resampling at 1 nm keeps the same piecewise-linear function.
  TabulatedSpectrum s({360, 400, 404, 408, 500, 830}, {0.04f, 0.04f, 0.046f, 0.048f, 0.3f, 0.9f});
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> U(300, 900);
  std::vector<float> q(3000), a(3000);
  for (float& x : q) x = U(rng);
  s.evalMany(q.data(), int(q.size()), a.data());
  for (size_t i = 0; i < q.size(); ++i) ASSERT_NEAR(a[i], s.eval(q[i]), 1e-6f) << q[i];
}

TEST(SpectrumLookup, GridCellsOfTheQueryGiveTheSameValues) {
  // Whole-nanometre knots -> the 360..830 grid path of SpectralQuery (gridIndex/gridFrac).
  TabulatedSpectrum s({380, 400, 404, 555, 780}, {0.1f, 0.2f, 0.9f, 0.4f, 0.3f});
  ASSERT_TRUE(s.hasGrid());
  EXPECT_FALSE(TabulatedSpectrum({380, 400.5f, 780}, {0, 1, 0}).hasGrid());
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> U(360, 830);
  const int n = 500;
  std::vector<float> l(n), f(n), a(n);
  std::vector<int> c(n);
  for (int j = 0; j < n; ++j) {
    l[j] = j == 0 ? 360.0f : (j == 1 ? 830.0f : U(rng));
    float x = std::min(std::max(l[j] - 360.0f, 0.0f), 470.0f);
    c[j] = std::min(int(x), 469);
    f[j] = x - float(c[j]);
  }
  s.evalGrid(c.data(), f.data(), n, a.data());
  for (int j = 0; j < n; ++j) ASSERT_NEAR(a[j], s.eval(l[j]), 1e-6f) << l[j];
}
