// ProductOperand (hydra_fourier/product_operand.h): the product with a prepared right operand gives
// the bits of the level's truncated-product kernel, at every level this CPU runs and every
// M+1 = 1..64 (a level the CPU lacks is skipped with a message), writes only what its contract says,
// and leaves the padding invariant.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>

#include "hydra_fourier/fourier.h"
#include "fourier_test_util.h"

using namespace hf::fourier;

namespace {

Coeffs randomCoeffs(int n, std::mt19937& rng, float scale) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Coeffs c(n);
  for (int k = 0; k < n; ++k) c.c[k] = scale * u(rng) * (k % 3 == 0 ? 10.0f : 1.0f);
  return c;
}

class ProductOperandLevel : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override {
    table_ = kernelsFor(SimdLevel(GetParam()));
    if (!table_) GTEST_SKIP() << "this CPU cannot run " << simdLevelName(SimdLevel(GetParam())) << " (level skipped)";
  }
  const KernelTable* table_ = nullptr;
};

// Bit for bit against the level's product kernel, n = 1..64, several magnitudes; the kernel writes
// zeros from n to its vector width and nothing beyond.
TEST_P(ProductOperandLevel, EqualsTheLevelsProductKernelBitForBit) {
  std::mt19937 rng(20261217u + GetParam());
  const int lanes = table_->level == SimdLevel::Avx512 ? 16 : table_->level == SimdLevel::Avx2 ? 8 : 4;
  for (int n = 1; n <= kMaxCoeffs; ++n) {
    const int q = paddedSize(n) >> 2;
    for (float scale : {1.0f, 1e-20f, 3e15f}) {
      const Coeffs a = randomCoeffs(n, rng, scale), b = randomCoeffs(n, rng, 1.0f / scale);
      const ProductOperand op(b);
      ASSERT_EQ(op.size(), n);
      alignas(64) float ref[kMaxCoeffs + 16], got[kMaxCoeffs + 16];
      for (int k = 0; k < kMaxCoeffs + 16; ++k) ref[k] = got[k] = NAN;
      table_->product[q](a.c, b.c, ref);
      table_->productColumns[q](a.c, op.columns(), op.stride(), n, got);
      for (int k = 0; k < n; ++k)
        ASSERT_EQ(hft::floatBits(got[k]), hft::floatBits(ref[k])) << table_->name << " n=" << n << " k=" << k << " scale " << scale
                                                  << ": " << got[k] << " vs " << ref[k];
      const int written = (4 * q + lanes - 1) / lanes * lanes;
      for (int k = n; k < written; ++k) ASSERT_EQ(hft::floatBits(got[k]), 0u) << table_->name << " n=" << n << " k=" << k;
      for (int k = written; k < kMaxCoeffs + 16; ++k) ASSERT_TRUE(std::isnan(got[k])) << "wrote p[" << k << "], n=" << n;
    }
  }
}

// Signed zeros and exact zeros in both operands: equal as numbers (only the sign of a zero result
// may differ, as the product-operand header says).
TEST_P(ProductOperandLevel, ZerosAndSignedZerosEqualAsNumbers) {
  std::mt19937 rng(7u + GetParam());
  for (int n = 1; n <= kMaxCoeffs; ++n) {
    Coeffs a = randomCoeffs(n, rng, 1.0f), b = randomCoeffs(n, rng, 1.0f);
    for (int k = 0; k < n; k += 2) b.c[k] = (k % 4 == 0) ? -0.0f : 0.0f;
    for (int k = 1; k < n; k += 3) a.c[k] = -0.0f;
    const ProductOperand op(b);
    const int q = paddedSize(n) >> 2;
    alignas(64) float ref[kMaxCoeffs + 16], got[kMaxCoeffs + 16];
    table_->product[q](a.c, b.c, ref);
    table_->productColumns[q](a.c, op.columns(), op.stride(), n, got);
    for (int k = 0; k < n; ++k) ASSERT_EQ(got[k], ref[k]) << table_->name << " n=" << n << " k=" << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Levels, ProductOperandLevel, ::testing::Values(0, 1, 2),
                         [](const ::testing::TestParamInfo<int>& i) { return std::string(simdLevelName(SimdLevel(i.param))); });

// multiply() (the selected level) equals productInto bit for bit, in place too, keeps the padding
// invariant, and takes the general product for an operand of another size.
TEST(ProductOperand, MultiplyEqualsProductIntoAndKeepsThePadding) {
  std::mt19937 rng(42);
  for (int n = 1; n <= kMaxCoeffs; ++n) {
    const Coeffs a = randomCoeffs(n, rng, 1.0f), b = randomCoeffs(n, rng, 1.0f);
    const ProductOperand op(b);
    Coeffs ref, got;
    productInto(a, b, ref);
    for (float& x : got.c) x = NAN;
    op.multiply(a, got);
    ASSERT_EQ(got.n, n);
    for (int k = 0; k < n; ++k) ASSERT_EQ(hft::floatBits(got.c[k]), hft::floatBits(ref.c[k])) << "n=" << n << " k=" << k;
    for (int k = n; k < paddedSize(n) + 4; ++k) ASSERT_EQ(hft::floatBits(got.c[k]), 0u) << "padding, n=" << n << " k=" << k;
    Coeffs inPlace = a;
    op.multiply(inPlace, inPlace);
    for (int k = 0; k < n; ++k) ASSERT_EQ(hft::floatBits(inPlace.c[k]), hft::floatBits(ref.c[k])) << "in place, n=" << n;
    if (n > 1) {
      const Coeffs shorter = randomCoeffs(n - 1, rng, 1.0f);
      Coeffs r1, r2;
      op.multiply(shorter, r1);
      productInto(shorter, b, r2);
      ASSERT_EQ(r1.n, r2.n);
      for (int k = 0; k < r1.n; ++k) ASSERT_EQ(hft::floatBits(r1.c[k]), hft::floatBits(r2.c[k])) << "other size, n=" << n;
    }
  }
}

// A copy shares the columns and gives the same product; the operand is kept.
TEST(ProductOperand, CopiesShareTheColumns) {
  std::mt19937 rng(3);
  const Coeffs b = randomCoeffs(21, rng, 1.0f), a = randomCoeffs(21, rng, 1.0f);
  const ProductOperand op(b);
  const ProductOperand copy = op;
  EXPECT_EQ(copy.columns(), op.columns());
  EXPECT_EQ(copy.memoryBytes(), size_t(28) * 32 * sizeof(float));
  for (int k = 0; k < 21; ++k) EXPECT_EQ(hft::floatBits(copy.operand().c[k]), hft::floatBits(b.c[k]));
  Coeffs x, y;
  op.multiply(a, x);
  copy.multiply(a, y);
  for (int k = 0; k < 21; ++k) EXPECT_EQ(hft::floatBits(x.c[k]), hft::floatBits(y.c[k]));
  EXPECT_TRUE(ProductOperand().empty());
}

}  // namespace
