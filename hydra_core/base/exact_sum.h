// Exact, order-independent sums of float samples: every sample is converted to a 128-bit
// fixed-point integer (2^-64 resolution) and integers are added. Integer addition is associative,
// so a pixel's sum does not depend on the order its samples are added in: not on the thread count,
// the tile order, how the samples are cut into progressive passes, nor on whether samples 0..N-1 are
// rendered in one process or as ranges A..B-1 on several machines whose sums are added afterwards
// (`hydra-fourier merge`): a split render merges into the unsplit image bit for bit.
//
// Range: a sample is exact when |v| >= 2^-40 (its 24-bit mantissa fits above 2^-64); smaller values
// are truncated toward zero to the 2^-64 grid (an error below 5.4e-20 per sample). |v| is clamped to
// 2^38 (2.7e11), so that 2^24 samples (the spp limit) cannot overflow the 2^127 range (2^62 < 2^63).
// Memory: 16 bytes per channel per pixel (a float sum is 4, a double 8). docs/math.md §15.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>

namespace hf {

using FixedSum = __int128;

constexpr int kFixedFractionBits = 64;
constexpr int kFixedMaxExponent = 38;  // |sample| <= 2^38

// The fixed-point value of a finite float (exact, truncated or clamped as described above).
// Branch-free: v = m·2^s with m the 24-bit significand and s = max(e, 1) − 86 ∈ [−85, 168]; m is
// placed at bit 103 of an unsigned 128-bit word and shifted right by 103 − s (capped at 127, which
// gives 0 since m < 2^24): exact for s ≥ 0 and the truncation toward zero for s < 0 (bits below
// 2^-64 dropped). Clamped (|v| ≥ 2^38) and NaN/Inf cases are selects, the sign a conditional negation.
inline FixedSum toFixed(float v) {
  using U = unsigned __int128;
  uint32_t bits;
  std::memcpy(&bits, &v, 4);
  const int e = int((bits >> 23) & 0xFF);  // biased exponent
  const uint32_t m = (bits & 0x7FFFFFu) | (e != 0 ? 0x800000u : 0u);
  const int s = (e == 0 ? 1 : e) - 86;
  const int cnt = 103 - s < 127 ? 103 - s : 127;  // >= 103 - 78 = 25 when not clamped
  U f = (U(m) << 103) >> (cnt < 0 ? 0 : cnt);
  f = e >= 127 + kFixedMaxExponent ? U(1) << (kFixedMaxExponent + kFixedFractionBits) : f;
  f = e == 0xFF ? U(0) : f;  // NaN/Inf: callers reject those before
  const U neg = U(0) - U(bits >> 31);  // all ones for a negative float
  return FixedSum((f ^ neg) - neg);
}

// sums[c] += toFixed(v[c]) for c < n (exactly the scalar sums; exact_sum.cpp): an AVX-512 version
// eight channels at a time (AVX512F+VL) or an AVX2 one four at a time, chosen at run time from the
// CPU and HF_SIMD like hydra_fourier's kernels (sse2/baseline: scalar; avx2: at most avx2).
void addFixed(FixedSum* sums, const float* v, int n);
// Which addFixed runs: "avx512", "avx2" or "scalar".
const char* addFixedLevel();
// One addFixed version by name ("scalar", "avx2", "avx512"), or nullptr where this CPU cannot run
// it (tests, benchmarks).
using AddFixedFn = void (*)(FixedSum* sums, const float* v, int n);
AddFixedFn addFixedKernel(const char* level);

// The value of a fixed-point sum, rounded to the nearest double. double(s) is an integer (0 or
// |.| >= 1), so the scaling by 2^-64 is exact (no underflow): the same value as ldexp(double(s), -64).
inline double fixedToDouble(FixedSum s) { return double(s) * 0x1p-64; }
static_assert(kFixedFractionBits == 64, "fixedToDouble scales by 2^-64");

// A sum as 6 chunks of 24 bits (two's complement, least significant first), each an integer in
// [0, 2^24) that a 32-bit float holds exactly: how sums travel in EXR files (float channels).
constexpr int kFixedChunks = 6;
inline void fixedToChunks(FixedSum s, float* out) {
  unsigned __int128 u = (unsigned __int128)s;
  for (int i = 0; i < kFixedChunks; ++i) {
    out[i] = float(uint32_t(u & 0xFFFFFFu));
    u >>= 24;
  }
}
// False when a chunk is not an integer in [0, 2^24) (a damaged file).
inline bool chunksToFixed(const float* in, FixedSum& s) {
  unsigned __int128 u = 0;
  for (int i = kFixedChunks - 1; i >= 0; --i) {
    const float c = in[i];
    if (!(c >= 0.0f && c < 16777216.0f) || c != std::floor(c)) return false;
    if (i == kFixedChunks - 1 && c >= 256.0f) return false;  // 5*24 + 8 = 128 bits
    u = (u << 24) | (unsigned __int128)uint32_t(c);
  }
  s = (FixedSum)u;
  return true;
}

}  // namespace hf
