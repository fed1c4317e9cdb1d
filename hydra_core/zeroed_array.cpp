// ZeroedArray's allocation (zeroed_array.h): anonymous mappings for large arrays, calloc for small.
#include "zeroed_array.h"

#include <cstdlib>
#include <new>

#if defined(__unix__) || defined(__APPLE__)
#include <sys/mman.h>
#define HF_ZEROED_MMAP 1
#endif

namespace hf::zeroed_detail {

#ifdef HF_ZEROED_MMAP
namespace {
bool hugePages() {
  static const bool on = [] {
    const char* e = std::getenv("HF_FILM_THP");
    return e && e[0] == '1';
  }();
  return on;
}
}  // namespace
#endif

void* allocate(size_t bytes, bool* mapped) {
  *mapped = false;
#ifdef HF_ZEROED_MMAP
  if (bytes >= kZeroedMapBytes) {
    void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p != MAP_FAILED) {
      if (hugePages()) madvise(p, bytes, MADV_HUGEPAGE);
      *mapped = true;
      return p;
    }
    // Refused (e.g. a mapping-count limit): the portable path below.
  }
#endif
  void* p = std::calloc(1, bytes);
  if (!p) throw std::bad_alloc();
  return p;
}

void release(void* p, size_t bytes, bool mapped) {
#ifdef HF_ZEROED_MMAP
  if (mapped) {
    munmap(p, bytes);
    return;
  }
#endif
  (void)bytes;
  (void)mapped;
  std::free(p);
}

}  // namespace hf::zeroed_detail
