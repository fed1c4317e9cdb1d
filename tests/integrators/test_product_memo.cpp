// ProductFolding's one-entry product memo (integrators/fourier_products.h): with prepared operands
// it is keyed on (throughput stamp, operand), with plain vectors on the operands' bits. Either way a
// returned product must be the product of the CURRENT operands.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "integrators/fourier_products.h"

namespace hf {
namespace {

fourier::Coeffs randomCoeffs(int n, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  fourier::Coeffs c(n);
  for (int k = 0; k < n; ++k) c.c[k] = u(rng);
  return c;
}
bool sameBits(const fourier::Coeffs& x, const fourier::Coeffs& y) {
  return x.n == y.n && std::memcmp(x.c, y.c, sizeof(float) * x.n) == 0;
}
fourier::Coeffs direct(const fourier::Coeffs& a, const fourier::Coeffs& b) {
  fourier::Coeffs r;
  fourier::productInto(a, b, r);
  return r;
}

TEST(ProductMemo, StampedOperandsAreRecomputedWhenEitherChanges) {
  std::mt19937 rng(11);
  const int n = 21;
  const fourier::ProductOperand opR(randomCoeffs(n, rng)), opG(randomCoeffs(n, rng));
  ProductFolding f;
  f.reset();
  FourierSpec beta, bsdf;
  beta.c = randomCoeffs(n, rng);
  beta.stamp = 1;
  bsdf.c = opR.operand();
  bsdf.op = &opR;
  const fourier::Coeffs p1 = f.product(beta, bsdf);
  EXPECT_TRUE(sameBits(p1, direct(beta.c, opR.operand())));
  EXPECT_EQ(&f.product(beta, bsdf), &f.memoP);  // the same operands: the memo
  EXPECT_TRUE(sameBits(f.product(beta, bsdf), p1));
  // Another operand, the same throughput.
  bsdf.c = opG.operand();
  bsdf.op = &opG;
  EXPECT_TRUE(sameBits(f.product(beta, bsdf), direct(beta.c, opG.operand())));
  // A new throughput value with a new stamp.
  beta.c = randomCoeffs(n, rng);
  beta.stamp = f.newStamp();
  EXPECT_TRUE(sameBits(f.product(beta, bsdf), direct(beta.c, opG.operand())));
  // An unstamped throughput takes the bit-compared memo and is right too.
  beta.c = randomCoeffs(n, rng);
  beta.stamp = 0;
  EXPECT_TRUE(sameBits(f.product(beta, bsdf), direct(beta.c, opG.operand())));
  // A reset path starts over: stamp 1 again must not return the previous path's product.
  f.reset();
  FourierSpec beta2;
  beta2.c = randomCoeffs(n, rng);
  beta2.stamp = 1;
  EXPECT_TRUE(sameBits(f.product(beta2, bsdf), direct(beta2.c, opG.operand())));
}

TEST(ProductMemo, PlainOperandsAreComparedByBits) {
  std::mt19937 rng(12);
  const int n = 13;
  ProductFolding f;
  f.reset();
  fourier::Coeffs a = randomCoeffs(n, rng), b = randomCoeffs(n, rng);
  EXPECT_TRUE(sameBits(f.product(a, b), direct(a, b)));
  a.c[n - 1] = std::nextafter(a.c[n - 1], 2.0f);  // the last bit of the last entry
  EXPECT_TRUE(sameBits(f.product(a, b), direct(a, b)));
  b.c[0] = -b.c[0];
  EXPECT_TRUE(sameBits(f.product(a, b), direct(a, b)));
}

}  // namespace
}  // namespace hf
