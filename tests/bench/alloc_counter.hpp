// SPDX-License-Identifier: GPL-3.0-or-later
// AllocCounter: counts heap allocations of every thread while armed (malloc hook of the binary).
#pragma once

#include <cstdint>

namespace retexture::bench {

// The binary that links alloc_counter.cpp defines malloc, calloc, realloc, free, memalign,
// posix_memalign and aligned_alloc over glibc's own (__libc_malloc ...), so every allocation of
// the process goes through it: the engine's, OpenCV's cv::Mat (posix_memalign), operator new
// (libstdc++ calls malloc), on any thread. Not seen: memory that bypasses malloc, e.g. TBB's own
// task pools when libtbbmalloc is loaded, and direct mmap. Under AddressSanitizer, whose
// allocator must stay in charge, no hook is built and available() is false.
class AllocCounter {
 public:
  static bool available();
  static void arm();     // start counting (a relaxed flag: a few calls already in flight may miss)
  static void disarm();  // stop counting; the counts are kept
  static void reset();   // counts to 0
  static uint64_t allocations();  // malloc, calloc, memalign family; realloc to a non-zero size
  static uint64_t bytes();        // requested, of those allocations
  static uint64_t frees();        // free of a non-null pointer
};

}  // namespace retexture::bench
