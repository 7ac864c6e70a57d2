// Counts heap allocations by interposing the C allocation functions (glibc): operator new and Eigen's
// aligned_malloc both end in malloc, so one counter sees both. Include in exactly one translation unit per
// test executable; tests read tse3gnc_test::allocations() before and after the code under test.
// Under AddressSanitizer (which owns malloc, so interposing clashes with it) the same counter is fed by
// ASan's public allocation hook instead, which sees every malloc/new/aligned allocation.
#pragma once

#if defined(__SANITIZE_ADDRESS__)
#define TSE3GNC_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TSE3GNC_TEST_ASAN 1
#endif
#endif

// x86 only: <mm_malloc.h> (reached from Eigen's SSE/AVX headers) declares posix_memalign; seen before the
// definition below, the two declarations agree. aarch64 and 32-bit ARM have no such header.
#if __has_include(<mm_malloc.h>)
#include <mm_malloc.h>
#endif
#include <atomic>
#include <cstddef>
#include <cstdlib>

#ifndef TSE3GNC_TEST_ASAN
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
}

#endif

namespace tse3gnc_test {
inline std::atomic<long> allocation_count{0};
inline long allocations() {
  return allocation_count.load();
}
}  // namespace tse3gnc_test

#ifdef TSE3GNC_TEST_ASAN
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*)(const volatile void*, std::size_t),
                                                         void (*)(const volatile void*));
namespace tse3gnc_test {
inline void asan_malloc_hook(const volatile void*, std::size_t) {
  allocation_count.fetch_add(1, std::memory_order_relaxed);
}
inline void asan_free_hook(const volatile void*) {}
inline const int asan_hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(asan_malloc_hook, asan_free_hook);
}  // namespace tse3gnc_test
#else

extern "C" {
void* malloc(std::size_t n) noexcept {
  tse3gnc_test::allocation_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t k, std::size_t n) noexcept {
  tse3gnc_test::allocation_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(k, n);
}
void* realloc(void* p, std::size_t n) noexcept {
  tse3gnc_test::allocation_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) noexcept {
  tse3gnc_test::allocation_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) noexcept {
  tse3gnc_test::allocation_count.fetch_add(1, std::memory_order_relaxed);
  *out = __libc_memalign(a, n);
  return *out ? 0 : 12;
}
}
#endif
