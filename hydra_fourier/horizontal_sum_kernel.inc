// Horizontal sums of float vectors, written ONCE for every level. Textually included by
// kernels_sse2.cpp (inside its SSE2 part), kernels_avx2.cpp and kernels_avx512.cpp INSIDE their
// anonymous namespace, so each level compiles its own copy with its own flags. It includes nothing
// and must not be included anywhere else.
//
//   fold(v)            a vector's lanes summed pairwise down to 4 lanes: lane i of the result is
//                      ((v_i + v_{i+8}) + (v_{i+4} + v_{i+12})) for __m512, v_i + v_{i+4} for
//                      __m256, v itself for __m128 (the 256-bit fold is compiled only where AVX is);
//   sum3(x, y, z, o)   o[0..2] = the horizontal sums of x, y and z: each folded to 4 lanes, then
//                      lanes (0 + 2) + (1 + 3).
// The order of the additions is fixed here, so every kernel that reduces this way gives the same
// bits at a given level (tests/fourier/test_fourier_simd.cpp compares the levels).
#ifndef HF_INLINE
#error "horizontal_sum_kernel.inc belongs inside a kernels_<level>.cpp (kernel_table.h)"
#endif

HF_INLINE __m128 fold(__m128 v) { return v; }
#if defined(__AVX__)
HF_INLINE __m128 fold(__m256 v) { return _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1)); }
#endif
#if defined(__AVX512F__) && defined(__AVX512DQ__)
HF_INLINE __m128 fold(__m512 v) {
  // (merge-masked extracts with all-ones masks: GCC 12's casts and plain extracts trip
  // -Wuninitialized, see permute in kernels_avx512.cpp)
  const __m256 z = _mm256_setzero_ps();
  return fold(_mm256_add_ps(_mm512_mask_extractf32x8_ps(z, __mmask8(0xFF), v, 0),
                            _mm512_mask_extractf32x8_ps(z, __mmask8(0xFF), v, 1)));
}
#endif

template <class R>
HF_INLINE void sum3(R x4, R y4, R z4, float* out) {
  const __m128 x = fold(x4), y = fold(y4), z = fold(z4);
  const __m128 s = _mm_add_ps(_mm_unpacklo_ps(x, y), _mm_unpackhi_ps(x, y));  // x02 y02 x13 y13
  const __m128 xy = _mm_add_ps(s, _mm_movehl_ps(s, s));                        // x y . .
  const __m128 z2 = _mm_add_ps(z, _mm_movehl_ps(z, z));
  const __m128 z1 = _mm_add_ss(z2, _mm_shuffle_ps(z2, z2, 1));
  out[0] = _mm_cvtss_f32(xy);
  out[1] = _mm_cvtss_f32(_mm_shuffle_ps(xy, xy, 1));
  out[2] = _mm_cvtss_f32(z1);
}
