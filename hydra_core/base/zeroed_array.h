// ZeroedArray<T>: a fixed-size array of trivially copyable T that starts as all zero bytes WITHOUT
// the allocator writing them. Large arrays (>= kZeroedMapBytes) are anonymous private mappings: the
// kernel hands out zero pages on first touch, so a film is "cleared" in O(1) and its pages are faulted
// in by the render threads that write them, in parallel, instead of one thread's memset. Small arrays
// come from calloc. The mappings ask for 2 MiB pages. Used by SampleFilm (film.h): a 256x256 film
// of 21 exact sums is 22 MB.
//
// reset(n) always gives n zeros again (a used array's mapping is replaced by a fresh one); copies are
// deep (a fresh array, then memcpy); moves steal. Allocation failure throws std::bad_alloc, as a
// std::vector would (the CLI reports it as "out of memory"); where mmap is refused the array falls
// back to calloc before giving up.
#pragma once
#include <cstddef>
#include <cstring>
#include <new>
#include <type_traits>
#include <utility>

namespace hf {

namespace zeroed_detail {
// From 4 MiB on: a mapping of 2 MiB pages (zeroed_array.cpp); below, calloc (which reuses the
// process's freed, already faulted memory: measured faster there than fresh 4 KiB pages).
constexpr size_t kZeroedMapBytes = size_t(4) << 20;
// A zeroed block of `bytes` (> 0); *mapped tells which release it needs. Throws std::bad_alloc.
void* allocate(size_t bytes, bool* mapped);
void release(void* p, size_t bytes, bool mapped);
}  // namespace zeroed_detail

template <class T>
class ZeroedArray {
  static_assert(std::is_trivially_copyable<T>::value, "ZeroedArray holds trivially copyable values");

 public:
  ZeroedArray() = default;
  explicit ZeroedArray(size_t n) { reset(n); }
  ZeroedArray(const ZeroedArray& o) {
    reset(o.n_);
    if (n_) std::memcpy(static_cast<void*>(p_), o.p_, n_ * sizeof(T));
  }
  ZeroedArray(ZeroedArray&& o) noexcept { swap(o); }
  ZeroedArray& operator=(const ZeroedArray& o) {
    if (this != &o) {
      ZeroedArray t(o);
      swap(t);
    }
    return *this;
  }
  ZeroedArray& operator=(ZeroedArray&& o) noexcept {
    ZeroedArray t(std::move(o));
    swap(t);
    return *this;
  }
  ~ZeroedArray() { free(); }

  // n zero values (the old contents are dropped, whatever the old size).
  void reset(size_t n) {
    free();
    if (n == 0) return;
    if (n > size_t(-1) / sizeof(T)) throw std::bad_alloc();
    p_ = static_cast<T*>(zeroed_detail::allocate(n * sizeof(T), &mapped_));
    n_ = n;
  }
  void swap(ZeroedArray& o) noexcept {
    std::swap(p_, o.p_);
    std::swap(n_, o.n_);
    std::swap(mapped_, o.mapped_);
  }

  size_t size() const { return n_; }
  bool empty() const { return n_ == 0; }
  bool mapped() const { return mapped_; }  // an anonymous mapping (tests)
  T* data() { return p_; }
  const T* data() const { return p_; }
  T& operator[](size_t i) { return p_[i]; }
  const T& operator[](size_t i) const { return p_[i]; }
  T* begin() { return p_; }
  T* end() { return p_ + n_; }
  const T* begin() const { return p_; }
  const T* end() const { return p_ + n_; }

 private:
  void free() {
    if (p_) zeroed_detail::release(p_, n_ * sizeof(T), mapped_);
    p_ = nullptr;
    n_ = 0;
    mapped_ = false;
  }
  T* p_ = nullptr;
  size_t n_ = 0;
  bool mapped_ = false;
};

}  // namespace hf
