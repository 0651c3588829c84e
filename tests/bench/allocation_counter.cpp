// Counts heap allocations in a benchmark binary, to show that a steady-state cycle allocates
// nothing. The C allocation functions themselves are replaced (forwarding to glibc's
// __libc_* entry points), not only operator new: Eigen allocates its dynamic matrices with
// malloc/posix_memalign, which a new-only counter would miss. In its own translation unit so
// the compiler does not pair inlined malloc/free with new/delete in user code.
#include "allocation_counter.hpp"

#include <atomic>
#include <cerrno>
#include <cstddef>

// Under AddressSanitizer (GCC's __SANITIZE_ADDRESS__, clang's __has_feature) the sanitizer owns
// malloc: replacing it too crashes at start-up. The counter is then off (AllocationsCounted()).
#if defined(__SANITIZE_ADDRESS__)
#define CF_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CF_ASAN 1
#endif
#endif


#ifndef CF_ASAN
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
}

namespace {
std::atomic<std::uint64_t> g_allocations{0};
void Count() { g_allocations.fetch_add(1, std::memory_order_relaxed); }
}  // namespace

extern "C" {
void* malloc(std::size_t n) {
  Count();
  return __libc_malloc(n);
}
void* calloc(std::size_t k, std::size_t n) {
  Count();
  return __libc_calloc(k, n);
}
void* realloc(void* p, std::size_t n) {
  Count();
  return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) {
  Count();
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  Count();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  Count();
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}  // extern "C"
#else
namespace {
std::atomic<std::uint64_t> g_allocations{0};
}  // namespace
#endif  // CF_ASAN

namespace contactfusion::bench {
std::uint64_t AllocationCount() { return g_allocations.load(std::memory_order_relaxed); }
#ifdef CF_ASAN
bool AllocationsCounted() { return false; }
#else
bool AllocationsCounted() { return true; }
#endif
}  // namespace contactfusion::bench
