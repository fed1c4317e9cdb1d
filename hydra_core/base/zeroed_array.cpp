// ZeroedArray's allocation (zeroed_array.h): anonymous mappings for large arrays, calloc for small.
// Arrays of kZeroedMapBytes or more are mapped on a 2 MiB boundary, their length rounded up to
// 2 MiB, and advised MADV_HUGEPAGE (Linux's transparent huge pages, in "madvise" mode on many
// systems): one fault (and one kernel-side 2 MiB clear) per 2 MiB instead of 512 faults, which
// measured faster than 4 KiB pages (docs/benchmarks.md, "Film and framebuffer").
#include "hydra_core/base/zeroed_array.h"

#include <cstdint>
#include <cstdlib>
#include <new>

#if defined(__unix__) || defined(__APPLE__)
#include <sys/mman.h>
#define HF_ZEROED_MMAP 1
#endif

namespace hf::zeroed_detail {

#ifdef HF_ZEROED_MMAP
namespace {
constexpr size_t kHuge = size_t(2) << 20;  // the x86-64 huge page
// The length actually mapped for `bytes` (allocate and release agree on it).
size_t mappedLength(size_t bytes) { return (bytes + kHuge - 1) / kHuge * kHuge; }
void* mapZeroed(size_t bytes) {
  const size_t len = mappedLength(bytes);
  // Over-map by one huge page and trim both ends to a 2 MiB-aligned range of len bytes.
  void* raw = mmap(nullptr, len + kHuge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) return nullptr;
  const uintptr_t r = uintptr_t(raw), a = (r + kHuge - 1) & ~uintptr_t(kHuge - 1);
  if (a > r) munmap(raw, a - r);
  if (r + len + kHuge > a + len) munmap(reinterpret_cast<void*>(a + len), r + len + kHuge - (a + len));
#ifdef MADV_HUGEPAGE
  madvise(reinterpret_cast<void*>(a), len, MADV_HUGEPAGE);  // advice only: ignored where THP is off
#endif
  return reinterpret_cast<void*>(a);
}
}  // namespace
#endif

void* allocate(size_t bytes, bool* mapped) {
  *mapped = false;
#ifdef HF_ZEROED_MMAP
  if (bytes >= kZeroedMapBytes && bytes <= SIZE_MAX - 2 * (size_t(2) << 20)) {
    if (void* p = mapZeroed(bytes)) {
      *mapped = true;
      return p;
    }
    // Refused (e.g. a limit on mappings): the portable path below.
  }
#endif
  void* p = std::calloc(1, bytes);
  if (!p) throw std::bad_alloc();
  return p;
}

void release(void* p, size_t bytes, bool mapped) {
#ifdef HF_ZEROED_MMAP
  if (mapped) {
    munmap(p, mappedLength(bytes));
    return;
  }
#endif
  (void)bytes;
  (void)mapped;
  std::free(p);
}

}  // namespace hf::zeroed_detail
