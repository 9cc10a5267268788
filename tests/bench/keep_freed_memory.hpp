// SPDX-License-Identifier: GPL-3.0-or-later
// keepFreedMemoryInHeap: the benchmarks' heap settings, so that timings exclude first-touch faults.
#pragma once

#include <malloc.h>

namespace retexture {

// A streaming pipeline holds its buffers in pools. Left to its defaults, glibc returns large freed
// blocks to the OS and the next allocation page-faults them in again, which the benchmarks would
// charge to whichever stage ran next. Keep blocks below 32 MiB in the heap, and trim only past
// 256 MiB.
inline void keepFreedMemoryInHeap() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

}  // namespace retexture
