// Film storage (hydra_core/base/zeroed_array.h, film.h): an array starts as zeros without a memset
// (large ones are anonymous mappings, small ones calloc), resizing a used film gives zeros again
// (same and different size), copies are deep and equal, moves keep the contents.
#include <gtest/gtest.h>

#include <cstring>
#include <new>
#include <utility>
#include <vector>

#include "hydra_core/base/exact_sum.h"
#include "hydra_core/film/film.h"
#include "hydra_core/base/zeroed_array.h"

using namespace hf;

namespace {
template <class T>
bool allZero(const ZeroedArray<T>& a) {
  const unsigned char* b = reinterpret_cast<const unsigned char*>(a.data());
  for (size_t i = 0; i < a.size() * sizeof(T); ++i)
    if (b[i]) return false;
  return true;
}
bool filmIsZero(const SampleFilm& f) {
  for (size_t p = 0; p < f.pixelCount(); ++p) {
    if (f.count(p) != 0) return false;
    for (int c = 0; c < f.channels(); ++c)
      if (f.sums(p)[c] != 0) return false;
  }
  return true;
}
void fill(SampleFilm& f, float base) {
  std::vector<float> v(size_t(f.channels()));
  for (size_t p = 0; p < f.pixelCount(); p += 7) {
    for (int c = 0; c < f.channels(); ++c) v[size_t(c)] = base + float(p % 13) - float(c);
    f.add(p, v.data());
  }
}
bool sameFilm(const SampleFilm& a, const SampleFilm& b) {
  if (a.width() != b.width() || a.height() != b.height() || a.channels() != b.channels()) return false;
  for (size_t p = 0; p < a.pixelCount(); ++p) {
    if (a.count(p) != b.count(p)) return false;
    for (int c = 0; c < a.channels(); ++c)
      if (a.sums(p)[c] != b.sums(p)[c]) return false;
  }
  return true;
}
}  // namespace

TEST(FilmStorage, ArraysStartAsZeroLargeAndSmall) {
  for (size_t n : {size_t(1), size_t(100), size_t(65535), size_t(65536), size_t(1) << 18}) {
    ZeroedArray<FixedSum> a(n);
    ASSERT_EQ(a.size(), n);
    EXPECT_TRUE(allZero(a)) << n;
    EXPECT_EQ(a.mapped(), n * sizeof(FixedSum) >= zeroed_detail::kZeroedMapBytes) << n;
    std::memset(static_cast<void*>(a.data()), 0x5A, n * sizeof(FixedSum));
    a.reset(n);  // used, same size: zeros again
    EXPECT_TRUE(allZero(a)) << n;
    std::memset(static_cast<void*>(a.data()), 0xA5, n * sizeof(FixedSum));
    a.reset(n / 2 + 1);  // used, other size
    EXPECT_TRUE(allZero(a)) << n;
  }
  ZeroedArray<uint32_t> none(0);
  EXPECT_TRUE(none.empty());
  EXPECT_EQ(none.data(), nullptr);
}

TEST(FilmStorage, CopiesAreDeepAndMovesKeepTheContents) {
  for (size_t n : {size_t(5), size_t(200000)}) {  // calloc and mapped
    ZeroedArray<uint32_t> a(n);
    for (size_t i = 0; i < n; ++i) a[i] = uint32_t(i * 2654435761u);
    ZeroedArray<uint32_t> b(a);
    ASSERT_EQ(b.size(), n);
    EXPECT_NE(b.data(), a.data());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), n * 4), 0);
    b[n - 1] ^= 1;
    EXPECT_NE(a[n - 1], b[n - 1]);  // deep
    ZeroedArray<uint32_t> c;
    c = a;
    EXPECT_EQ(std::memcmp(a.data(), c.data(), n * 4), 0);
    const uint32_t* at = c.data();
    ZeroedArray<uint32_t> d(std::move(c));
    EXPECT_EQ(d.data(), at);
    EXPECT_TRUE(c.empty());
    ZeroedArray<uint32_t> e(3);
    e = std::move(d);
    EXPECT_EQ(e.data(), at);
    EXPECT_EQ(std::memcmp(a.data(), e.data(), n * 4), 0);
    e = e;  // self-assignment keeps it
    EXPECT_EQ(std::memcmp(a.data(), e.data(), n * 4), 0);
  }
}

TEST(FilmStorage, SampleFilmIsZeroAfterResizeAndCopiesEqual) {
  for (int w : {3, 256}) {  // small (calloc) and large (a 256x256x21 film: 22 MB, mapped)
    const int h = w == 3 ? 2 : 256, C = 21;
    SampleFilm f(w, h, C);
    EXPECT_TRUE(filmIsZero(f));
    fill(f, 1.5f);
    EXPECT_FALSE(filmIsZero(f));
    SampleFilm copy(f);
    EXPECT_TRUE(sameFilm(copy, f));
    SampleFilm assigned;
    assigned = f;
    EXPECT_TRUE(sameFilm(assigned, f));
    SampleFilm moved(std::move(copy));
    EXPECT_TRUE(sameFilm(moved, f));
    // A merge of a copy doubles every sum exactly.
    SampleFilm twice(f);
    ASSERT_TRUE(twice.merge(f));
    for (size_t p = 0; p < f.pixelCount(); ++p) {
      ASSERT_EQ(twice.count(p), 2 * f.count(p));
      for (int c = 0; c < C; ++c) ASSERT_TRUE(twice.sums(p)[c] == 2 * f.sums(p)[c]);
    }
    f.resize(w, h, C);  // a used film, same size
    EXPECT_TRUE(filmIsZero(f));
    fill(f, -2.0f);
    f.resize(w + 1, h, 3);  // a used film, other size
    EXPECT_EQ(f.pixelCount(), size_t(w + 1) * h);
    EXPECT_TRUE(filmIsZero(f));
    EXPECT_FALSE(sameFilm(assigned, f));
    EXPECT_EQ(SampleFilm::bytesFor(256, 256, 21), uint64_t(256) * 256 * (21 * 16 + 4));
  }
  RGBFilm rgb;
  rgb.resize(4, 4);
  rgb.add(5, 1.0f, 2.0f, 3.0f);
  RGBFilm rgbCopy(rgb);
  EXPECT_EQ(rgbCopy.mean(5, 2), 3.0);
  rgb.resize(4, 4);
  EXPECT_EQ(rgb.mean(5, 2), 0.0);
  EXPECT_EQ(rgbCopy.mean(5, 2), 3.0);
}

TEST(FilmStorage, AnImpossibleSizeThrowsBadAllocAsAVectorWould) {
  // 2^60 bytes: the mapping is refused, the calloc fallback too -> std::bad_alloc (the CLI's "out
  // of memory" message); a size whose byte count overflows is refused before any allocation.
  // (AddressSanitizer's calloc aborts on such a request instead of returning null — its policy,
  // allocator_may_return_null=0 in scripts/test_sanitizers.sh — so the sanitizer build checks only
  // the overflow cases, which never reach the allocator.)
#if !defined(__SANITIZE_ADDRESS__)
  EXPECT_THROW(ZeroedArray<FixedSum>(size_t(1) << 56), std::bad_alloc);
#endif
  EXPECT_THROW(ZeroedArray<FixedSum>(~size_t(0) / 8), std::bad_alloc);
  ZeroedArray<uint32_t> a(10);
  a[3] = 7;
  EXPECT_THROW(a.reset(~size_t(0)), std::bad_alloc);
  EXPECT_TRUE(a.empty());  // the old contents were dropped before the failed allocation
}
