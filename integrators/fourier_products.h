// Fewer truncated products per path for the coefficient representation (integrators/fourier_rep.h),
// all EXACT rearrangements of the same sums (the product is bilinear; docs/math.md (3.6); docs/fourier.md):
//
//  * Deferred emitters. With an untextured emitter of coefficients E, every contribution of a path
//    is (throughput-like vector t)·E·w. Their sum is (Σ w·t)·E: the path accumulates Σ w·t per
//    emitter (an addScaled each) and multiplies by E once, when it is splatted. With an RGB
//    framebuffer and a linear colour method the last product folds into the colour matrix:
//    XYZ = A·P(E)·T, with the 3×(M+1) matrix A·P(E) precomputed per emitter (no product at all).
//  * Shared throughput product. A material whose value is scale(wo, wi)·S with S independent of
//    the directions (Lambert) returns S and the scale separately (CoefficientMaterial::
//    evalCoefficientsScaled); the product β·S taken for next-event estimation is then the one the
//    BSDF sample needs too (a one-entry memo keyed on the operands' bits, so it can never be stale).
//  * Constant throughput. While β is a multiple of the constant spectrum (the camera ray), β·S is a
//    scaled copy of S.
// The coefficient framebuffer receives the same sums in another order of additions: the same image
// to rounding (tests/integrators/test_fourier_products.cpp).
#pragma once
#include <emmintrin.h>

#include <cstdint>
#include <cstring>

#include "hydra_fourier/coeffs.h"
#include "hydra_fourier/product_operand.h"

namespace hf {

// A coefficient spectrum as the path tracer's Spec in the Fourier representation. Its value is
// scale·c, or, when emitter >= 0, scale·(the untextured emission of that light), c not filled.
// `constant`: c is a multiple of (1, 0, ..., 0).
// `op`: when not null, the value is op's operand (a material's constant spectrum; c is then NOT
// filled), and products by it take the prepared operand (hydra_fourier/product_operand.h: the same
// bits).
// `stamp`: for the throughput, a name of c's current value within the path (ProductFolding gives a
// new one at every change; 0 = none), so that the product memo can recognise it without comparing.
struct FourierSpec {
  fourier::Coeffs c;
  float scale = 1.0f;
  int emitter = -1;
  bool constant = false;
  const fourier::ProductOperand* op = nullptr;
  uint32_t stamp = 0;
};

// The per-path state of the deferred emitters and the product memo.
struct ProductFolding {
  static constexpr int kSlots = 4;  // emitters deferred at once (more: the oldest is flushed)
  int used = 0;
  int emitter[kSlots];
  fourier::Coeffs weight[kSlots];  // Σ w·t of emitter[i]'s contributions
  bool memoValid = false;
  fourier::Coeffs memoA, memoB, memoP;  // memoP = product(memoA, memoB)
  // Or, when memoOp is not null: memoP = product(the throughput of stamp memoStamp, memoOp's operand).
  const fourier::ProductOperand* memoOp = nullptr;
  uint32_t memoStamp = 0;
  uint32_t stamps = 1;  // the last stamp given; 1 is the camera ray's throughput (setOne)

  void reset() {
    used = 0;
    memoValid = false;
    memoOp = nullptr;
    stamps = 1;
  }
  uint32_t newStamp() { return ++stamps; }
  // a·b for the throughput a and a BSDF value b: with a prepared operand and a stamped a, the memo is
  // keyed on (stamp, operand) — no copies, no comparisons; otherwise product() below.
  const fourier::Coeffs& product(const FourierSpec& a, const FourierSpec& b) {
    if (b.op && a.stamp != 0 && a.c.n == b.op->size()) {
      if (memoOp == b.op && memoStamp == a.stamp) return memoP;
      b.op->multiply(a.c, memoP);
      memoOp = b.op;
      memoStamp = a.stamp;
      memoValid = false;
      return memoP;
    }
    memoOp = nullptr;
    return product(a.c, b.op ? b.op->operand() : b.c, b.op);
  }
  // product(a, b), from the memo when the operands are bit for bit the last ones; bOp (if not
  // null) is b as a prepared operand.
  const fourier::Coeffs& product(const fourier::Coeffs& a, const fourier::Coeffs& b,
                                 const fourier::ProductOperand* bOp = nullptr) {
    const int np = fourier::paddedSize(a.n);
    if (memoValid && memoA.n == a.n && b.n == a.n && sameBits(memoA.c, a.c, np) && sameBits(memoB.c, b.c, np))
      return memoP;
    if (bOp) bOp->multiply(a, memoP);
    else fourier::productInto(a, b, memoP);
    copyGroups(memoA.c, a.c, np + 4);
    copyGroups(memoB.c, b.c, np + 4);
    memoA.n = a.n;
    memoB.n = b.n;
    memoValid = b.n == a.n;
    return memoP;
  }
  // The bitwise comparison and copy of whole groups of 4 floats (memcmp == 0 and memcpy), in line:
  // a library call costs more than these few vectors (several times per path sample).
  static bool sameBits(const float* a, const float* b, int count4) {
    for (int k = 0; k < count4; k += 4) {
      const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(a + k));
      const __m128i y = _mm_loadu_si128(reinterpret_cast<const __m128i*>(b + k));
      if (_mm_movemask_epi8(_mm_cmpeq_epi32(x, y)) != 0xFFFF) return false;
    }
    return true;
  }
  static void copyGroups(float* dst, const float* src, int count4) {
    for (int k = 0; k < count4; k += 4) {
      float* q = dst + k;
      asm("" : "+r"(q));  // (keeps it a loop: the compiler would make a memcpy call of it)
      _mm_storeu_ps(q, _mm_loadu_ps(src + k));
    }
  }
  // Index of the slot of emitter e, or -1.
  int find(int e) const {
    for (int i = 0; i < used; ++i)
      if (emitter[i] == e) return i;
    return -1;
  }
};

}  // namespace hf
