// Exact film sums (hydra_core/base/exact_sum.h, film.h): the fixed-point conversion is exact over the
// documented range, sums do not depend on the order or the grouping of the samples (while double
// sums do), the 24-bit chunk form round-trips, films merge exactly, and the EXR sum layer reads back
// what was written and refuses damage naming the channel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "hydra_core/base/error.h"
#include "hydra_core/base/exact_sum.h"
#include "hydra_core/film/film.h"

using namespace hf;

namespace {
// Floats over 70 binades (2^-40 .. 2^30), both signs.
std::vector<float> wideSamples(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> mant(1.0f, 2.0f);
  std::uniform_int_distribution<int> ex(-40, 29);
  std::vector<float> v(n);
  for (auto& x : v) x = std::ldexp(mant(rng), ex(rng)) * ((rng() & 1) ? -1.0f : 1.0f);
  return v;
}
}  // namespace

TEST(ExactSum, ConversionIsExactOverTheRange) {
  for (float v : wideSamples(20000, 1)) ASSERT_EQ(fixedToDouble(toFixed(v)), double(v)) << v;
  EXPECT_EQ(toFixed(0.0f), FixedSum(0));
  EXPECT_EQ(toFixed(-0.0f), FixedSum(0));
  EXPECT_EQ(toFixed(1.0f), FixedSum(1) << 64);
  EXPECT_EQ(toFixed(-0.5f), -(FixedSum(1) << 63));
  EXPECT_EQ(fixedToDouble(toFixed(std::ldexp(1.0f, -64))), std::ldexp(1.0, -64));
  EXPECT_EQ(toFixed(std::ldexp(1.0f, -70)), FixedSum(0));                        // below the grid: truncated
  EXPECT_EQ(toFixed(std::numeric_limits<float>::denorm_min()), FixedSum(0));
  EXPECT_EQ(fixedToDouble(toFixed(3e20f)), std::ldexp(1.0, kFixedMaxExponent));  // clamped
  EXPECT_EQ(fixedToDouble(toFixed(-3e20f)), -std::ldexp(1.0, kFixedMaxExponent));
  EXPECT_EQ(fixedToDouble(toFixed(std::ldexp(1.5f, 37))), std::ldexp(1.5, 37));  // just inside
}

TEST(ExactSum, SumsDoNotDependOnOrderOrGroupingWhileDoubleSumsDo) {
  const std::vector<float> v = wideSamples(4096, 2);
  FixedSum forward = 0, backward = 0;
  double dForward = 0, dBackward = 0;
  for (size_t i = 0; i < v.size(); ++i) forward += toFixed(v[i]), dForward += v[i];
  for (size_t i = v.size(); i-- > 0;) backward += toFixed(v[i]), dBackward += v[i];
  EXPECT_TRUE(forward == backward);
  // Grouped like a render split into ranges and merged.
  for (size_t cut : {size_t(1), size_t(100), size_t(2047), size_t(4000)}) {
    FixedSum a = 0, b = 0;
    for (size_t i = 0; i < cut; ++i) a += toFixed(v[i]);
    for (size_t i = cut; i < v.size(); ++i) b += toFixed(v[i]);
    EXPECT_TRUE(a + b == forward) << cut;
  }
  std::vector<float> shuffled = v;
  std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(3));
  FixedSum s = 0;
  for (float x : shuffled) s += toFixed(x);
  EXPECT_TRUE(s == forward);
  // The reason for all this: double sums of the same samples depend on the order.
  EXPECT_NE(dForward, dBackward);
}

TEST(ExactSum, ChunksRoundTripAndRejectDamage) {
  std::mt19937_64 rng(4);
  for (int i = 0; i < 2000; ++i) {
    FixedSum s = (FixedSum(int64_t(rng())) << 64) | FixedSum(uint64_t(rng()));
    if (i % 3 == 0) s >>= (i % 120);
    float c[kFixedChunks];
    fixedToChunks(s, c);
    FixedSum back = 0;
    ASSERT_TRUE(chunksToFixed(c, back));
    ASSERT_TRUE(back == s) << i;
  }
  float c[kFixedChunks];
  fixedToChunks(FixedSum(12345), c);
  FixedSum out;
  float bad[kFixedChunks];
  std::copy(c, c + kFixedChunks, bad);
  bad[1] = 0.5f;
  EXPECT_FALSE(chunksToFixed(bad, out));
  bad[1] = 16777216.0f;
  EXPECT_FALSE(chunksToFixed(bad, out));
  bad[1] = -1.0f;
  EXPECT_FALSE(chunksToFixed(bad, out));
  std::copy(c, c + kFixedChunks, bad);
  bad[kFixedChunks - 1] = 256.0f;  // beyond 128 bits
  EXPECT_FALSE(chunksToFixed(bad, out));
}

TEST(SampleFilm, MergeOfSplitFilmsEqualsOneFilm) {
  const int w = 5, h = 3, C = 4;
  const std::vector<float> v = wideSamples(size_t(w) * h * C * 40, 5);
  SampleFilm whole(w, h, C), a(w, h, C), b(w, h, C);
  for (int s = 0; s < 40; ++s)
    for (size_t p = 0; p < size_t(w) * h; ++p) {
      const float* x = &v[(size_t(s) * w * h + p) * C];
      whole.add(p, x);
      (s < 13 ? a : b).add(p, x);
    }
  b.addRejected(2);
  whole.addRejected(2);
  ASSERT_TRUE(b.merge(a));
  for (size_t p = 0; p < whole.pixelCount(); ++p) {
    EXPECT_EQ(b.count(p), whole.count(p));
    for (int c = 0; c < C; ++c) EXPECT_TRUE(b.sums(p)[c] == whole.sums(p)[c]);
  }
  EXPECT_EQ(b.image(0.7f).data, whole.image(0.7f).data);
  uint32_t lo, hi;
  whole.countRange(lo, hi);
  EXPECT_EQ(lo, 40u);
  EXPECT_EQ(hi, 41u);
  EXPECT_FALSE(b.merge(SampleFilm(w, h, 3)));
}

TEST(SampleFilm, SumLayerRoundTripsAndRefusesDamageByName) {
  const int w = 4, h = 3;
  RGBFilm film;
  film.resize(w, h);
  const std::vector<float> v = wideSamples(size_t(w) * h * 3 * 7, 6);
  for (int s = 0; s < 7; ++s)
    for (size_t p = 0; p < size_t(w) * h; ++p) film.add(p, v[(s * w * h + p) * 3], v[(s * w * h + p) * 3 + 1], v[(s * w * h + p) * 3 + 2]);
  Image img = film.image();
  appendSumLayer(img, film, {"R", "G", "B"});
  EXPECT_EQ(img.channels, 3 + 3 * kFixedChunks + 1);
  EXPECT_EQ(img.channelNames.back(), "hf_sum.count");
  SampleFilm back;
  ASSERT_TRUE(readSumLayer(img, {"R", "G", "B"}, "x.exr", back));
  for (size_t p = 0; p < film.pixelCount(); ++p) {
    EXPECT_EQ(back.count(p), 7u);
    for (int c = 0; c < 3; ++c) EXPECT_TRUE(back.sums(p)[c] == film.sums(p)[c]);
  }
  // No layer: false. A damaged chunk / a missing chunk: an error naming the channel.
  Image plain = film.image();
  EXPECT_FALSE(readSumLayer(plain, {"R", "G", "B"}, "x.exr", back));
  Image damaged = img;
  damaged.data[3 + 2] = 0.25f;  // pixel 0, hf_sum.R.2
  try {
    readSumLayer(damaged, {"R", "G", "B"}, "x.exr", back);
    ADD_FAILURE() << "damage not detected";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("hf_sum.R"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(0, 0)"), std::string::npos) << e.what();
  }
  Image missing = img;
  missing.channelNames[3 + kFixedChunks + 4] = "other";  // hf_sum.G.4 renamed away
  try {
    readSumLayer(missing, {"R", "G", "B"}, "x.exr", back);
    ADD_FAILURE() << "missing channel not detected";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'hf_sum.G.4'"), std::string::npos) << e.what();
  }
}

namespace {
// The conversion as first written (branches per case): the reference the branch-free toFixed and
// the vector addFixed must reproduce bit for bit.
FixedSum toFixedReference(float v) {
  uint32_t bits;
  std::memcpy(&bits, &v, 4);
  const int e = int((bits >> 23) & 0xFF);
  if (e == 0xFF) return 0;
  uint32_t m = bits & 0x7FFFFFu;
  if (e != 0) m |= 0x800000u;
  const int shift = (e == 0 ? 1 : e) - 86;
  FixedSum f;
  if (e >= 127 + kFixedMaxExponent) f = FixedSum(1) << (kFixedMaxExponent + kFixedFractionBits);
  else if (shift >= 0) f = FixedSum(m) << shift;
  else f = -shift >= 32 ? FixedSum(0) : FixedSum(m >> -shift);
  return (bits >> 31) ? -f : f;
}
// Random bit patterns (every exponent, NaN/Inf and denormals included) and the edge values.
std::vector<float> anyFloats(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<float> v;
  for (float x : {0.0f, -0.0f, 1.0f, -1.0f, std::ldexp(1.0f, -64), -std::ldexp(1.0f, -64), std::ldexp(1.0f, -41),
                  std::ldexp(1.0f, -40), std::ldexp(1.0f, 37), std::ldexp(1.99f, 37), std::ldexp(1.0f, 38),
                  -std::ldexp(1.0f, 38), std::ldexp(1.0f, 40), std::numeric_limits<float>::denorm_min(),
                  std::numeric_limits<float>::min(), -std::numeric_limits<float>::max(),
                  std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN()})
    v.push_back(x);
  while (v.size() < n) {
    uint32_t b = rng();
    float x;
    std::memcpy(&x, &b, 4);
    v.push_back(x);
  }
  return v;
}
}  // namespace

TEST(ExactSum, BranchFreeConversionEqualsTheReferenceForEveryKindOfFloat) {
  for (float v : anyFloats(200000, 5)) ASSERT_TRUE(toFixed(v) == toFixedReference(v)) << v;
  // Every exponent with a few significands and both signs.
  for (uint32_t e = 0; e < 256; ++e)
    for (uint32_t m : {0u, 1u, 0x400000u, 0x7FFFFFu, 0x123457u})
      for (uint32_t sgn : {0u, 1u}) {
        const uint32_t b = (sgn << 31) | (e << 23) | m;
        float x;
        std::memcpy(&x, &b, 4);
        ASSERT_TRUE(toFixed(x) == toFixedReference(x)) << std::hex << b;
      }
}

TEST(ExactSum, VectorAccumulationEqualsTheScalarSumsOnEveryLevel) {
  const std::vector<float> v = anyFloats(64 * 400, 6);
  std::mt19937_64 rng(7);
  int levels = 0;
  for (const char* level : {"scalar", "avx2", "avx512"}) {
    const AddFixedFn fn = addFixedKernel(level);
    if (!fn) continue;  // this CPU cannot run it
    ++levels;
    for (int trial = 0; trial < 400; ++trial) {
      const int n = 1 + trial % 64;
      const float* x = &v[size_t(trial) * 64];
      std::vector<FixedSum> got(static_cast<size_t>(n)), want(static_cast<size_t>(n));
      for (int c = 0; c < n; ++c) {  // start sums that carry and borrow across the 64-bit halves
        FixedSum s = (FixedSum(int64_t(rng())) << 64) | FixedSum(uint64_t(rng()));
        if (trial % 4 == 1) s = FixedSum(uint64_t(~0ull - (rng() & 0xFFFF)));  // just below a carry
        if (trial % 4 == 2) s = FixedSum(rng() & 0xFFFF);                        // just above a borrow
        if (trial % 4 == 0) s >>= int(rng() % 32);
        got[size_t(c)] = want[size_t(c)] = s;
      }
      fn(got.data(), x, n);
      for (int c = 0; c < n; ++c) want[size_t(c)] += toFixedReference(x[c]);
      for (int c = 0; c < n; ++c) ASSERT_TRUE(got[size_t(c)] == want[size_t(c)]) << level << " n " << n << " c " << c << " v " << x[c];
    }
  }
  EXPECT_GE(levels, 1);
  EXPECT_TRUE(addFixedKernel("no-such-level") == nullptr);
  const std::string used = addFixedLevel();
  EXPECT_TRUE(used == "scalar" || used == "avx2" || used == "avx512") << used;
}

TEST(ExactSum, VectorAccumulationEqualsTheScalarSumsForEveryExponentAndLength) {
  // Every biased exponent (subnormals, the 2^-64 grid edge, the clamp at 2^38, Inf/NaN) with both
  // signs and edge significands, laid out in vectors of every length 1..64 at every offset within a
  // block of 8, starting from sums just below a carry and just above a borrow.
  std::vector<float> v;
  for (uint32_t e = 0; e < 256; ++e)
    for (uint32_t m : {0u, 1u, 0x400000u, 0x7FFFFFu, 0x2AAAABu})
      for (uint32_t sgn : {0u, 1u}) {
        const uint32_t b = (sgn << 31) | (e << 23) | m;
        float x;
        std::memcpy(&x, &b, 4);
        v.push_back(x);
      }
  int levels = 0;
  for (const char* level : {"scalar", "avx2", "avx512"}) {
    const AddFixedFn fn = addFixedKernel(level);
    if (!fn) continue;
    ++levels;
    for (int n = 1; n <= 64; ++n)
      for (size_t at = 0; at + size_t(n) <= v.size(); at += size_t(n) + 3) {
        std::vector<FixedSum> got(size_t(n) + 1), want(size_t(n) + 1);
        for (int c = 0; c <= n; ++c) {
          const FixedSum s = (c % 3 == 0) ? FixedSum(uint64_t(~0ull - uint64_t(c)))
                             : (c % 3 == 1) ? -(FixedSum(c) << 64) : FixedSum(c);
          got[size_t(c)] = want[size_t(c)] = s;
        }
        fn(got.data(), &v[at], n);
        for (int c = 0; c < n; ++c) want[size_t(c)] += toFixedReference(v[at + size_t(c)]);
        for (int c = 0; c <= n; ++c)  // the entry after the last is not touched
          ASSERT_TRUE(got[size_t(c)] == want[size_t(c)]) << level << " n " << n << " at " << at << " c " << c;
      }
  }
  EXPECT_GE(levels, 1);
}

TEST(ExactSum, ToDoubleIsTheExactScalingOfTheRoundedInteger) {
  std::mt19937_64 rng(11);
  for (int i = 0; i < 100000; ++i) {
    FixedSum s = (FixedSum(int64_t(rng())) << 64) | FixedSum(uint64_t(rng()));
    s >>= int(rng() % 127);
    ASSERT_EQ(fixedToDouble(s), std::ldexp(double(s), -64)) << i;
  }
  for (int b = 0; b <= 126; ++b)  // powers of two and their neighbours at every width, both signs
    for (int sgn : {1, -1})
      for (FixedSum s : {FixedSum(1) << b, (FixedSum(1) << b) - 1, (FixedSum(1) << b) + 1})
        ASSERT_EQ(fixedToDouble(sgn * s), std::ldexp(double(sgn * s), -64)) << b;
  EXPECT_EQ(fixedToDouble(FixedSum(1)), std::ldexp(1.0, -64));
  EXPECT_EQ(fixedToDouble(-FixedSum(1)), -std::ldexp(1.0, -64));
  EXPECT_EQ(fixedToDouble(FixedSum(0)), 0.0);
}
