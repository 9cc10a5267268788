// SPDX-License-Identifier: GPL-3.0-or-later
// ParallelRows: per-pixel row loops over cv::parallel_for_, kept on one thread for small regions.
#pragma once

#include <algorithm>
#include <opencv2/core/utility.hpp>

namespace retexture {

class ParallelRows {
 public:
  // Below this many pixels a loop stays on the calling thread: handing work to another core
  // costs more than it saves.
  static constexpr long kMinPixels = 32768;

  // How many chunks to split `count` items covering `pixels` pixels into: 1 below kMinPixels, else
  // up to four per OpenCV thread (so that uneven strips, e.g. the region's sparse top and bottom,
  // even out), no more than `count` and none under kMinPixels.
  static int chunks(int count, long pixels) {
    if (count <= 1 || pixels < 2 * kMinPixels) return 1;
    const int threads = std::max(1, cv::getNumThreads());
    return static_cast<int>(std::min<long>({count, 4L * threads, pixels / kMinPixels}));
  }

  // Calls f(item, chunk) for every item of [0, count) (strips or bands of rows), n chunks
  // (chunks()) spread over the threads: chunk c takes items c, c + n, c + 2n, ... in order, so a
  // caller may keep scratch per chunk. Items must be independent, which makes the result the same
  // for any thread count.
  template <typename F>
  static void forEach(int count, int n, F&& f) {
    const Body<F> body(f, count, n);
    if (n == 1)
      body(cv::Range(0, 1));
    else
      cv::parallel_for_(cv::Range(0, n), body, n);
  }

 private:
  // A ParallelLoopBody over chunks (no std::function, which would allocate for a large capture).
  template <typename F>
  class Body : public cv::ParallelLoopBody {
   public:
    Body(F& f, int count, int chunks) : f_(f), count_(count), chunks_(chunks) {}
    void operator()(const cv::Range& range) const override {
      for (int c = range.start; c < range.end; ++c)
        for (int item = c; item < count_; item += chunks_) f_(item, c);
    }

   private:
    F& f_;
    int count_, chunks_;
  };
};

}  // namespace retexture
