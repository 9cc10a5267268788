// SPDX-License-Identifier: GPL-3.0-or-later
// AllocCounter: counts malloc, new and cv::Mat allocations on any thread, and nothing disarmed.
#include <gtest/gtest.h>

#include <cstdlib>
#include <opencv2/core.hpp>
#include <thread>

#include "alloc_counter.hpp"

using retexture::bench::AllocCounter;

namespace {
// Stores through a volatile pointer so that the compiler cannot elide an allocation.
void* volatile sink = nullptr;

uint64_t countedBy(void (*work)()) {
  AllocCounter::reset();
  AllocCounter::arm();
  work();
  AllocCounter::disarm();
  return AllocCounter::allocations();
}

void mallocOne() {
  sink = std::malloc(100);
  std::free(sink);
}

void newOne() {
  int* p = new int[25];
  sink = p;
  delete[] p;
}

void matOne() {
  cv::Mat1f m(64, 64);
  sink = m.data;
}
}  // namespace

TEST(AllocCounter, CountsMallocNewAndMat) {
  ASSERT_TRUE(AllocCounter::available()) << "built without the hook (AddressSanitizer?)";
  EXPECT_EQ(countedBy(mallocOne), 1u);
  EXPECT_EQ(AllocCounter::bytes(), 100u);
  EXPECT_EQ(AllocCounter::frees(), 1u);
  EXPECT_EQ(countedBy(newOne), 1u);
  EXPECT_EQ(AllocCounter::bytes(), 100u);
  // cv::Mat: the pixels (fastMalloc -> posix_memalign) and the allocator's header.
  EXPECT_GE(countedBy(matOne), 1u);
  EXPECT_GE(AllocCounter::bytes(), 64u * 64u * sizeof(float));
}

TEST(AllocCounter, CountsNothingWhileDisarmed) {
  AllocCounter::reset();
  mallocOne();
  newOne();
  matOne();
  EXPECT_EQ(AllocCounter::allocations(), 0u);
  EXPECT_EQ(AllocCounter::bytes(), 0u);
  EXPECT_EQ(AllocCounter::frees(), 0u);
  // Counts kept across disarm: a count taken while armed survives later allocations.
  EXPECT_EQ(countedBy(mallocOne), 1u);
  matOne();
  EXPECT_EQ(AllocCounter::allocations(), 1u);
}

TEST(AllocCounter, CountsOtherThreads) {
  ASSERT_TRUE(AllocCounter::available());
  uint64_t inThread = 0;
  AllocCounter::reset();
  AllocCounter::arm();
  std::thread worker([&inThread] {
    const uint64_t before = AllocCounter::allocations();
    mallocOne();
    inThread = AllocCounter::allocations() - before;
  });
  worker.join();
  AllocCounter::disarm();
  EXPECT_EQ(inThread, 1u);
}
