// Fewer truncated products per path for the coefficient representation (integrators/fourier_rep.h),
// all EXACT rearrangements of the same sums (the product is bilinear; docs/FOURIER_PROFILE.md):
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
#include <cstring>

#include "hydra_fourier/coeffs.h"

namespace hf {

// A coefficient spectrum as the path tracer's Spec in the Fourier representation. Its value is
// scale·c, or, when emitter >= 0, scale·(the untextured emission of that light), c not filled.
// `constant`: c is a multiple of (1, 0, ..., 0).
struct FourierSpec {
  fourier::Coeffs c;
  float scale = 1.0f;
  int emitter = -1;
  bool constant = false;
};

// The per-path state of the deferred emitters and the product memo.
struct ProductFolding {
  static constexpr int kSlots = 4;  // emitters deferred at once (more: the oldest is flushed)
  int used = 0;
  int emitter[kSlots];
  fourier::Coeffs weight[kSlots];  // Σ w·t of emitter[i]'s contributions
  bool memoValid = false;
  fourier::Coeffs memoA, memoB, memoP;  // memoP = product(memoA, memoB)

  void reset() {
    used = 0;
    memoValid = false;
  }
  // product(a, b), from the memo when the operands are bit for bit the last ones.
  const fourier::Coeffs& product(const fourier::Coeffs& a, const fourier::Coeffs& b) {
    const int np = fourier::paddedSize(a.n);
    const size_t bytes = sizeof(float) * size_t(np);
    if (memoValid && memoA.n == a.n && b.n == a.n && std::memcmp(memoA.c, a.c, bytes) == 0 &&
        std::memcmp(memoB.c, b.c, bytes) == 0)
      return memoP;
    fourier::productInto(a, b, memoP);
    const size_t copy = sizeof(float) * size_t(np + 4);
    std::memcpy(memoA.c, a.c, copy);
    std::memcpy(memoB.c, b.c, copy);
    memoA.n = a.n;
    memoB.n = b.n;
    memoValid = b.n == a.n;
    return memoP;
  }
  // Index of the slot of emitter e, or -1.
  int find(int e) const {
    for (int i = 0; i < used; ++i)
      if (emitter[i] == e) return i;
    return -1;
  }
};

}  // namespace hf
