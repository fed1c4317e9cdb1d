// The Russian-roulette probe's kernel (KernelTable::seriesMax32) in 256-bit vectors, included by
// kernels_avx2.cpp and kernels_avx512.cpp inside their anonymous namespace. The same operations in
// the same order as SeriesMaxProbe::max's SSE2 code (series_max.h): per point i the sum
// Σ_k c[k]·table[32k + i] for k = 0, 1, ..., n−1, each product rounded before its addition (the
// empty asm keeps the compiler from fusing them into an FMA under -mfma), then the same maximum
// tree. Four accumulators of 8 points instead of eight of 4: half the instructions, the same bits.
float seriesMax32K(const float* table, const float* c, int n) {
  __m256 y0 = _mm256_setzero_ps(), y1 = y0, y2 = y0, y3 = y0;
  const float* row = table;
  for (int k = 0; k < n; ++k, row += 32) {
    const __m256 w = _mm256_set1_ps(c[k]);
    __m256 p0 = _mm256_mul_ps(w, _mm256_loadu_ps(row + 0));
    __m256 p1 = _mm256_mul_ps(w, _mm256_loadu_ps(row + 8));
    __m256 p2 = _mm256_mul_ps(w, _mm256_loadu_ps(row + 16));
    __m256 p3 = _mm256_mul_ps(w, _mm256_loadu_ps(row + 24));
    asm("" : "+x"(p0), "+x"(p1), "+x"(p2), "+x"(p3));
    y0 = _mm256_add_ps(y0, p0);
    y1 = _mm256_add_ps(y1, p1);
    y2 = _mm256_add_ps(y2, p2);
    y3 = _mm256_add_ps(y3, p3);
  }
  const __m256 m0 = _mm256_set1_ps(c[0]);
  // max(a_{2j}, m0) and max(a_{2j+1}, m0) lane by lane, then the SSE2 tree on their halves.
  auto pair = [&](__m256 y) {
    const __m256 b = _mm256_max_ps(y, m0);
    return _mm_max_ps(_mm256_castps256_ps128(b), _mm256_extractf128_ps(b, 1));
  };
  __m128 m = _mm_max_ps(pair(y0), pair(y1));
  m = _mm_max_ps(m, _mm_max_ps(pair(y2), pair(y3)));
  alignas(16) float v[4];
  _mm_store_ps(v, m);
  float r = c[0];
  for (float x : v) r = x > r ? x : r;
  return r;
}
