// Coefficient framebuffer: per pixel n = M+1 floats (convention P) plus a sample weight, PLANAR
// (plane k holds coefficient k of every pixel; the last plane holds the weights). Colour is computed
// once at the end (toXYZ), by any of the methods of color.h.
//
// Threading: accumulate() touches only the pixel's own entries, so threads that own different
// pixels (tiles, rows) may accumulate concurrently without locks. merge() is single-threaded.
// NaN/Inf never enter the buffer: accumulate() rejects non-finite samples (returns false; the
// caller counts them).
#pragma once
#include <algorithm>
#include <cstdint>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#include "coeffs.h"
#include "color.h"
#include "mese.h"

namespace hf::fourier {

// How the MESE conversion went, per pixel (or per sample): counts of each MeseOutcome and the
// largest shrinkage β used (below 1). Pixels with weight 0 are not counted; pixels whose
// coefficients are all zero (no energy: black either way) are counted as `empty`.
struct MeseCounts {
  uint64_t exact = 0, shrunk = 0, fallback = 0, empty = 0;
  double maxShrink = 0;
  void add(MeseOutcome o, double beta) {
    if (o == MeseOutcome::Exact) ++exact;
    else if (o == MeseOutcome::Shrunk) ++shrunk, maxShrink = std::max(maxShrink, beta);
    else ++fallback;
  }
  void merge(const MeseCounts& o) {
    exact += o.exact, shrunk += o.shrunk, fallback += o.fallback, empty += o.empty;
    maxShrink = std::max(maxShrink, o.maxShrink);
  }
  uint64_t total() const { return exact + shrunk + fallback + empty; }
};

// A std::allocator whose value-initialisation of a float leaves it unset: lets a framebuffer that is
// about to be overwritten skip the zeroing (CoeffFramebuffer's Uninitialized constructor).
template <class T>
struct DefaultInitAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  DefaultInitAllocator() = default;
  template <class U>
  DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible<U>::value) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... A>
  void construct(U* p, A&&... a) {
    ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
  }
};

class CoeffFramebuffer {
 public:
  CoeffFramebuffer() = default;
  CoeffFramebuffer(int width, int height, int n);  // all zero
  // Every value unset: for a caller that writes every plane, the weight plane included, before
  // reading (saves zeroing (n+1)·4 bytes per pixel).
  struct Uninitialized {};
  CoeffFramebuffer(int width, int height, int n, Uninitialized);

  int width() const { return w_; }
  int height() const { return h_; }
  int size() const { return n_; }  // coefficients per pixel
  size_t pixelCount() const { return size_t(w_) * h_; }

  // Adds weight·c to pixel (x, y) and weight to its weight. Returns false (and adds nothing) if
  // c.n != size() or any value is NaN/Inf.
  bool accumulate(int x, int y, const Coeffs& c, float weight = 1.0f) {
    if (c.n != n_ || !c.allFinite() || !std::isfinite(weight)) return false;
    const size_t p = size_t(y) * w_ + x, stride = pixelCount();
    float* d = data_.data() + p;
    for (int k = 0; k < n_; ++k) d[k * stride] += weight * c.c[k];
    d[n_ * stride] += weight;
    return true;
  }
  // Adds all of `other` (same dimensions) into this buffer.
  void merge(const CoeffFramebuffer& other);
  void clear();

  // Plane k (k = size() is the weight plane), pixelCount() floats.
  float* plane(int k) { return data_.data() + size_t(k) * pixelCount(); }
  const float* plane(int k) const { return data_.data() + size_t(k) * pixelCount(); }
  // The weight-normalised coefficients of one pixel (zero where the weight is 0).
  Coeffs pixel(int x, int y) const;
  CoeffsD pixelD(int x, int y) const;

  // XYZ per pixel (3 floats per pixel, interleaved, row-major), coefficients divided by the
  // weight; pixels with weight 0 are black. Series / Lut / Zeroth apply the method's 3×n matrix
  // (linearColor, in double); Mese = ColorMatcher::xyzMese (closed-form colour of the
  // unbounded MESE density; shrunk or linear-fallback pixels counted in *mese if given).
  // Results are finite (non-finite conversions are written as 0).
  std::vector<float> toXYZ(const ColorMatcher& cm, ColorMethod method, MeseCounts* mese = nullptr) const;
  // The same for rows [y0, y1) into out (3 floats per pixel of the whole image); lets a caller
  // convert rows in parallel. lut is required for ColorMethod::Lut (size() coefficients) unless
  // `linear` is given: the matrix of the linear method (linearColor, size() coefficients), which
  // then converts Series / Lut / Zeroth pixels at the cost of zeroth (equal to rounding).
  void toXYZRows(const ColorMatcher& cm, ColorMethod method, const CosineLut* lut, int y0, int y1, float* out,
                 MeseCounts* mese = nullptr, const LinearColor* linear = nullptr) const;

 private:
  int w_ = 0, h_ = 0, n_ = 0;
  std::vector<float, DefaultInitAllocator<float>> data_;
};

// Per-sample colour (when colour is computed per sample instead of at the end): XYZ of one
// coefficient vector, zeroth-coefficient method (3(M+1) multiply-adds).
inline XYZf sampleToXYZ(const ColorMatcher& cm, const Coeffs& c) { return cm.xyzZeroth(c); }

}  // namespace hf::fourier
