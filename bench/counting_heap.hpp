// bench/counting_heap.hpp — the allocation witness of the benchmarks and of the tests: the
// global operator new/delete (every form) and glibc's malloc family replaced by wrappers
// that count while `ftforce::heap::counting` is set. Eigen allocates through std::malloc,
// so malloc is counted too (glibc only, and not under a sanitizer, which owns malloc).
//
// The counters may be included anywhere. The replacements are defined only where
// FTFORCE_DEFINE_COUNTING_HEAP is defined before the include: in exactly one translation unit
// per executable (bench/bench_solve.cpp, tests/test_bvls.cpp).
#pragma once

#include <atomic>

namespace ftforce::heap {
inline std::atomic<bool> counting{false};  ///< count heap calls while set
inline std::atomic<long> calls{0};         ///< heap calls counted so far
inline void note() noexcept {
  if (counting.load(std::memory_order_relaxed)) calls.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace ftforce::heap

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer) || __has_feature(thread_sanitizer)
#define FTFORCE_SANITIZER_OWNS_MALLOC 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define FTFORCE_SANITIZER_OWNS_MALLOC 1
#endif
/// 1 where malloc & co. are counted as well as operator new.
#if defined(__GLIBC__) && !defined(FTFORCE_SANITIZER_OWNS_MALLOC)
#define FTFORCE_COUNTS_MALLOC 1
#else
#define FTFORCE_COUNTS_MALLOC 0
#endif

#ifdef FTFORCE_DEFINE_COUNTING_HEAP
#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__GNUC__) && !defined(__clang__)
// The replacements pair operator new with free(): both sides are these functions (left
// ignored for the including file, where GCC may inline them into a new/delete pair).
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

// Each heap call is counted once: operator new counts itself only where malloc, which it
// calls, is not counted.
namespace ftforce::heap::detail {
inline void note_new() noexcept {
  if (!FTFORCE_COUNTS_MALLOC) note();
}
inline void* aligned(std::size_t n, std::align_val_t al) noexcept {
  note_new();
  void* p = nullptr;
  const std::size_t a = std::max(static_cast<std::size_t>(al), sizeof(void*));
  if (posix_memalign(&p, a, n == 0 ? 1 : n) != 0) return nullptr;
  return p;
}
}  // namespace ftforce::heap::detail

void* operator new(std::size_t n) {
  ftforce::heap::detail::note_new();
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  ftforce::heap::detail::note_new();
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ftforce::heap::detail::note_new();
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  ftforce::heap::detail::note_new();
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new(std::size_t n, std::align_val_t al) {
  if (void* p = ftforce::heap::detail::aligned(n, al)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t al) {
  if (void* p = ftforce::heap::detail::aligned(n, al)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept {
  return ftforce::heap::detail::aligned(n, al);
}
void* operator new[](std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept {
  return ftforce::heap::detail::aligned(n, al);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

#if FTFORCE_COUNTS_MALLOC
extern "C" {
void* __libc_malloc(std::size_t) noexcept;
void* __libc_calloc(std::size_t, std::size_t) noexcept;
void* __libc_realloc(void*, std::size_t) noexcept;
void* __libc_memalign(std::size_t, std::size_t) noexcept;
void* malloc(std::size_t n) noexcept {
  ftforce::heap::note();
  return __libc_malloc(n);
}
void* calloc(std::size_t k, std::size_t n) noexcept {
  ftforce::heap::note();
  return __libc_calloc(k, n);
}
void* realloc(void* p, std::size_t n) noexcept {
  ftforce::heap::note();
  return __libc_realloc(p, n);
}
void* memalign(std::size_t a, std::size_t n) noexcept {
  ftforce::heap::note();
  return __libc_memalign(a, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) noexcept {
  ftforce::heap::note();
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) noexcept {
  ftforce::heap::note();
  void* p = __libc_memalign(a, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}
#endif

#endif  // FTFORCE_DEFINE_COUNTING_HEAP
