// SPDX-License-Identifier: GPL-3.0-or-later
// AllocCounter: the malloc family forwarded to glibc's __libc_* entry points, counted when armed.
#include "alloc_counter.hpp"

#include <atomic>
#include <cerrno>
#include <cstddef>

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RETEXTURE_ALLOC_NO_HOOK 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define RETEXTURE_ALLOC_NO_HOOK 1
#endif

namespace {
// Constant-initialised: malloc may run before any constructor.
std::atomic<bool> armed{false};
std::atomic<uint64_t> allocationCount{0}, byteCount{0}, freeCount{0};

inline void countAllocation(size_t n) {
  if (!armed.load(std::memory_order_relaxed)) return;
  allocationCount.fetch_add(1, std::memory_order_relaxed);
  byteCount.fetch_add(n, std::memory_order_relaxed);
}
}  // namespace

#ifndef RETEXTURE_ALLOC_NO_HOOK
extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t count, size_t size);
void* __libc_realloc(void* p, size_t size);
void __libc_free(void* p);
void* __libc_memalign(size_t alignment, size_t size);

void* malloc(size_t size) {
  countAllocation(size);
  return __libc_malloc(size);
}

void* calloc(size_t count, size_t size) {
  countAllocation(count * size);
  return __libc_calloc(count, size);
}

void* realloc(void* p, size_t size) {
  if (size) countAllocation(size);
  return __libc_realloc(p, size);
}

void free(void* p) {
  if (p && armed.load(std::memory_order_relaxed)) freeCount.fetch_add(1, std::memory_order_relaxed);
  __libc_free(p);
}

void* memalign(size_t alignment, size_t size) {
  countAllocation(size);
  return __libc_memalign(alignment, size);
}

void* aligned_alloc(size_t alignment, size_t size) {
  countAllocation(size);
  return __libc_memalign(alignment, size);
}

int posix_memalign(void** out, size_t alignment, size_t size) {
  // POSIX: a power of two and a multiple of sizeof(void*).
  if (alignment % sizeof(void*) || (alignment & (alignment - 1)) || !alignment) return EINVAL;
  countAllocation(size);
  void* p = __libc_memalign(alignment, size);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
}
#endif

namespace retexture::bench {

bool AllocCounter::available() {
#ifdef RETEXTURE_ALLOC_NO_HOOK
  return false;
#else
  return true;
#endif
}

void AllocCounter::arm() {
  armed.store(true, std::memory_order_relaxed);
}
void AllocCounter::disarm() {
  armed.store(false, std::memory_order_relaxed);
}

void AllocCounter::reset() {
  allocationCount.store(0, std::memory_order_relaxed);
  byteCount.store(0, std::memory_order_relaxed);
  freeCount.store(0, std::memory_order_relaxed);
}

uint64_t AllocCounter::allocations() {
  return allocationCount.load(std::memory_order_relaxed);
}
uint64_t AllocCounter::bytes() {
  return byteCount.load(std::memory_order_relaxed);
}
uint64_t AllocCounter::frees() {
  return freeCount.load(std::memory_order_relaxed);
}

}  // namespace retexture::bench
