// The dispatched kernels (hydra_fourier/simd.h) against scalar double references, on EVERY
// instruction-set level this CPU can run (a level the CPU lacks is skipped with a message), for
// every M+1 = 1..64.
//
// Tolerances (float kernels): |kernel − reference| ≤ 4·n·FLT_EPSILON·Σ|terms| per output, i.e. a
// few ulps per term of the sum whatever the order of additions and FMA contraction; double
// projection: 1e-13 relative to Σ|terms|. Storage beyond what a kernel may read holds NaN
// sentinels, so a kernel reading past the padding (or past an unpadded texture tap) poisons its
// result and fails, and storage it may not write is checked bit for bit.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "hydra_fourier/fourier.h"

using namespace hf::fourier;

namespace {

constexpr int kStorage = kMaxCoeffs + 4;  // BasicCoeffs storage

const char* kLevelNames[] = {"sse2", "avx2", "avx512"};

class SimdLevelTest : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override {
    level_ = SimdLevel(GetParam());
    table_ = kernelsFor(level_);
    if (!table_) GTEST_SKIP() << "this CPU cannot run " << simdLevelName(level_) << " (level skipped)";
    ASSERT_EQ(table_->level, level_);
  }
  SimdLevel level_ = SimdLevel::Sse2;
  const KernelTable* table_ = nullptr;
};

bool sameBits(float a, float b) {
  uint32_t x, y;
  std::memcpy(&x, &a, 4);
  std::memcpy(&y, &b, 4);
  return x == y;
}

// A vector of n values in storage of 68 floats: values in [0, n), zeros to paddedSize(n) + 4 (the
// padding invariant), NaN beyond (nothing may read there).
struct Padded {
  alignas(64) float v[kStorage + 16];
  Padded(int n, std::mt19937& rng, float scale = 1.0f) {
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int k = 0; k < kStorage + 16; ++k) v[k] = NAN;
    for (int k = 0; k < paddedSize(n) + 4; ++k) v[k] = 0.0f;
    for (int k = 0; k < n; ++k) v[k] = scale * u(rng) * (k % 3 == 0 ? 10.0f : 1.0f);
  }
};

float tolerance(int n, double absSum) { return float(4.0 * n * FLT_EPSILON * absSum + 1e-30); }

}  // namespace

TEST_P(SimdLevelTest, ProductEveryCoefficientCount) {
  std::mt19937 rng(1234 + GetParam());
  for (int n = 1; n <= kMaxCoeffs; ++n) {
    const int np = paddedSize(n);
    for (int trial = 0; trial < 4; ++trial) {
      Padded a(n, rng), b(n, rng, trial == 3 ? 1e-3f : 1.0f);
      // The kernel reads a[0..np) and b[0..np+4): NaN from np on in a (its padding [n, np) is zero).
      for (int k = np; k < kStorage + 16; ++k) a.v[k] = NAN;
      alignas(64) float p[kStorage + 16];
      for (float& x : p) x = -7.0f;  // sentinel: must survive past np
      table_->product[np >> 2](a.v, b.v, p);
      for (int k = 0; k < n; ++k) {
        // p_k = a₀ b_k + Σ_{j≥1} a_j (b_{|k−j|} + b_{k+j}), b_i = 0 for i ≥ n
        double ref = double(a.v[0]) * b.v[k], abs = std::fabs(double(a.v[0]) * b.v[k]);
        for (int j = 1; j < n; ++j) {
          const double lo = b.v[std::abs(k - j)], hi = k + j < n ? b.v[k + j] : 0.0;
          ref += double(a.v[j]) * (lo + hi);
          abs += std::fabs(double(a.v[j])) * (std::fabs(lo) + std::fabs(hi));
        }
        ASSERT_NEAR(p[k], ref, tolerance(n, abs)) << simdLevelName(level_) << " n=" << n << " k=" << k;
      }
      // (p[n..np) hold the padded-size product; product() re-zeroes them, tested below.)
      for (int k = np; k < kStorage + 16; ++k)
        ASSERT_TRUE(sameBits(p[k], -7.0f)) << simdLevelName(level_) << " wrote past the padded size, n=" << n;
    }
  }
}

TEST_P(SimdLevelTest, AddScaledAndScaled) {
  std::mt19937 rng(77 + GetParam());
  for (int n = 1; n <= kMaxCoeffs; ++n) {
    Padded acc(n, rng), a(n, rng);
    for (int k = n; k < kStorage + 16; ++k) acc.v[k] = NAN;  // "untouched" past n, bit for bit
    Padded before = acc;
    const float s = 0.37f;
    table_->addScaled(acc.v, a.v, s, n);
    for (int k = 0; k < n; ++k) {
      const double ref = double(before.v[k]) + double(s) * a.v[k];
      ASSERT_NEAR(acc.v[k], ref, tolerance(1, std::fabs(before.v[k]) + std::fabs(s * a.v[k])))
          << simdLevelName(level_) << " n=" << n;
    }
    for (int k = n; k < kStorage + 16; ++k)
      ASSERT_TRUE(sameBits(acc.v[k], before.v[k])) << simdLevelName(level_) << " addScaled touched k=" << k;

    const int np = paddedSize(n);
    alignas(64) float out[kStorage + 16];
    for (float& x : out) x = -7.0f;
    scaledPadded(out, a.v, -2.5f, np);  // (in line, the same at every level)
    for (int k = 0; k < n; ++k) ASSERT_EQ(out[k], -2.5f * a.v[k]);
    for (int k = n; k < np; ++k) ASSERT_EQ(out[k], 0.0f);
    for (int k = np; k < kStorage + 16; ++k) ASSERT_TRUE(sameBits(out[k], -7.0f));
    // In place (the library's scaleInPlace).
    Padded c = a;
    scaledPadded(c.v, c.v, 3.0f, np);
    for (int k = 0; k < n; ++k) ASSERT_EQ(c.v[k], 3.0f * a.v[k]);
  }
}

TEST_P(SimdLevelTest, Dot3EveryCoefficientCount) {
  std::mt19937 rng(5 + GetParam());
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  alignas(64) float w[3][64];
  for (auto& row : w)
    for (float& x : row) x = u(rng);
  for (int n = 1; n <= kMaxCoeffs; ++n) {
    Padded c(n, rng);
    float out[3];
    table_->dot3(w[0], w[1], w[2], c.v, n, out);
    for (int r = 0; r < 3; ++r) {
      double ref = 0, abs = 0;
      for (int k = 0; k < n; ++k) ref += double(w[r][k]) * c.v[k], abs += std::fabs(double(w[r][k]) * c.v[k]);
      ASSERT_NEAR(out[r], ref, tolerance(n, abs)) << simdLevelName(level_) << " n=" << n << " row " << r;
    }
  }
}

TEST_P(SimdLevelTest, Blend4ReadsExactlyNAndZeroesThePadding) {
  std::mt19937 rng(9 + GetParam());
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int n = 1; n <= kMaxCoeffs; ++n) {
    // Four unpadded taps packed back to back, each followed by NaN (a texel row ends anywhere).
    std::vector<float> store(4 * (n + 1) + 64, NAN);
    float* tap[4];
    for (int t = 0; t < 4; ++t) {
      tap[t] = store.data() + t * (n + 1);
      for (int k = 0; k < n; ++k) tap[t][k] = u(rng);
    }
    const float w[4] = {0.1f, 0.2f, 0.3f, 0.4f};
    alignas(64) float out[kStorage + 16];
    for (float& x : out) x = -7.0f;
    table_->blend4(tap[0], tap[1], tap[2], tap[3], w, n, out);
    for (int k = 0; k < n; ++k) {
      double ref = 0, abs = 0;
      for (int t = 0; t < 4; ++t) ref += double(w[t]) * tap[t][k], abs += std::fabs(double(w[t]) * tap[t][k]);
      ASSERT_NEAR(out[k], ref, tolerance(4, abs)) << simdLevelName(level_) << " n=" << n;
    }
    for (int k = n; k < paddedSize(n) + 4; ++k)
      ASSERT_EQ(out[k], 0.0f) << simdLevelName(level_) << " n=" << n << " padding k=" << k;
    // The library wrapper keeps the padding invariant of BasicCoeffs.
    if (level_ == kernels().level) {
      Coeffs c;
      blendTaps4(tap[0], tap[1], tap[2], tap[3], w, n, c);
      ASSERT_EQ(c.n, n);
      for (int k = 0; k < n; ++k) ASSERT_EQ(c.c[k], out[k]);
      for (int k = n; k < paddedSize(n) + 4; ++k) ASSERT_EQ(c.c[k], 0.0f);
    }
  }
}

TEST_P(SimdLevelTest, ProjectRowsEveryCoefficientCount) {
  std::mt19937 rng(11 + GetParam());
  std::uniform_real_distribution<double> u(-1.0, 2.0);
  std::vector<double> v(kGridCount);
  for (double& x : v) x = u(rng);
  const double* cosT = gridCosTable();
  for (int n = 1; n <= kMaxCoeffs; ++n) {
    alignas(64) double out[kMaxCoeffs + 8];
    table_->projectRows(v.data(), kGridCount, cosT, n, out);
    for (int k = 0; k < n; ++k) {
      long double ref = 0, abs = 0;
      for (int i = 0; i < kGridCount; ++i) {
        ref += (long double)v[i] * cosT[i * kMaxCoeffs + k];
        abs += std::fabs((long double)v[i] * cosT[i * kMaxCoeffs + k]);
      }
      ASSERT_NEAR(out[k], double(ref), 1e-13 * double(abs)) << simdLevelName(level_) << " n=" << n << " k=" << k;
    }
  }
}

// The wide levels agree with the baseline to rounding on the public entry points' use: a chain of
// 16 products (throughput × reflectance, as along a path) at M+1 = 21 and 32.
TEST_P(SimdLevelTest, ProductChainAgreesWithBaseline) {
  const KernelTable* base = kernelsFor(SimdLevel::Sse2);
  ASSERT_NE(base, nullptr);
  std::mt19937 rng(3);
  for (int n : {5, 12, 21, 32, 64}) {
    const int np = paddedSize(n);
    Padded r(n, rng, 0.1f);
    r.v[0] = 0.5f;
    alignas(64) float x[kStorage], y[kStorage], t[kStorage];
    for (int k = 0; k < kStorage; ++k) x[k] = y[k] = 0.0f;
    x[0] = y[0] = 1.0f;
    for (int i = 0; i < 16; ++i) {
      table_->product[np >> 2](x, r.v, t);
      std::memcpy(x, t, sizeof(float) * np);
      base->product[np >> 2](y, r.v, t);
      std::memcpy(y, t, sizeof(float) * np);
    }
    double scale = 0;
    for (int k = 0; k < n; ++k) scale = std::max(scale, std::fabs(double(y[k])));
    for (int k = 0; k < n; ++k)
      ASSERT_NEAR(x[k], y[k], 1e-5 * scale) << simdLevelName(level_) << " n=" << n << " k=" << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Levels, SimdLevelTest, ::testing::Values(0, 1, 2),
                         [](const ::testing::TestParamInfo<int>& i) { return std::string(kLevelNames[i.param]); });

// ------------------------------------------------------------------ selection
TEST(SimdDispatch, SelectionRules) {
  // No variable / "auto": the best level.
  EXPECT_EQ(chooseSimdLevel(nullptr, SimdLevel::Avx512).level, SimdLevel::Avx512);
  EXPECT_EQ(chooseSimdLevel("auto", SimdLevel::Avx2).level, SimdLevel::Avx2);
  // Forcing the baseline and each lower level.
  EXPECT_EQ(chooseSimdLevel("sse2", SimdLevel::Avx512).level, SimdLevel::Sse2);
  EXPECT_EQ(chooseSimdLevel("baseline", SimdLevel::Avx512).level, SimdLevel::Sse2);
  EXPECT_EQ(chooseSimdLevel("avx2", SimdLevel::Avx512).level, SimdLevel::Avx2);
  EXPECT_TRUE(chooseSimdLevel("avx2", SimdLevel::Avx512).note.empty());
  // A level the CPU lacks: the best it has, with a note; nonsense: the best, with a note.
  SimdSelection s = chooseSimdLevel("avx512", SimdLevel::Avx2);
  EXPECT_EQ(s.level, SimdLevel::Avx2);
  EXPECT_NE(s.note.find("cannot run"), std::string::npos);
  s = chooseSimdLevel("avx9000", SimdLevel::Sse2);
  EXPECT_EQ(s.level, SimdLevel::Sse2);
  EXPECT_NE(s.note.find("valid:"), std::string::npos);
}

TEST(SimdDispatch, ActiveTableIsTheSelection) {
  const SimdSelection& s = simdSelection();
  const char* env = std::getenv("HF_SIMD");
  const SimdSelection expect = chooseSimdLevel(env, bestSupportedLevel());
  EXPECT_EQ(s.level, expect.level);
  EXPECT_EQ(kernels().level, s.level);
  EXPECT_TRUE(cpuSupports(SimdLevel::Sse2));
  EXPECT_TRUE(cpuSupports(s.level));
  // The report names the level in use.
  EXPECT_NE(cpuFeatureReport().find(std::string("in use        ") + simdLevelName(s.level)), std::string::npos);
  for (int l = 0; l < kSimdLevelCount; ++l)
    if (!cpuSupports(SimdLevel(l)))
      std::printf("[ note     ] this CPU cannot run %s: its kernels were not tested here\n", simdLevelName(SimdLevel(l)));
  // The public entry points run the selected table.
  std::mt19937 rng(8);
  for (int n : {3, 21, 64}) {
    Padded a(n, rng), b(n, rng);
    Coeffs ca = Coeffs::fromArray(a.v, n), cb = Coeffs::fromArray(b.v, n);
    Coeffs p = product(ca, cb);
    alignas(64) float q[kStorage];
    kernels().product[paddedSize(n) >> 2](ca.c, cb.c, q);
    for (int k = 0; k < n; ++k) EXPECT_EQ(p.c[k], q[k]);
    for (int k = n; k < paddedSize(n) + 4; ++k) EXPECT_EQ(p.c[k], 0.0f);
  }
}
