// SPDX-License-Identifier: GPL-3.0-or-later
// PixelRow: one row's pixels of any FrameView as three channels, in the frame's own colour space.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

#include "retexture/frame_view.hpp"

namespace retexture {

// For models that only compare a frame's pixels with each other (a two-colour matte): the
// channels as stored, so that nothing is converted. YUV layouts give (Y, U, V) with chroma
// repeated over its block, packed RGB layouts their first three bytes, GRAY8 (Y, 128, 128).
class PixelRow {
 public:
  PixelRow(const FrameView& frame, int y) {
    const uint8_t* row = frame.data[0] + static_cast<size_t>(y) * frame.stride[0];
    const size_t chromaRow = static_cast<size_t>(y / 2);
    // Every layout as c_k = p_k[(x >> shift_k) * step_k] (offsets folded into p_k), so that
    // reading a pixel does not branch on the format.
    switch (frame.format) {
      case PixelFormat::I420:
        set(row, 1, frame.data[1] + chromaRow * frame.stride[1], 1,
            frame.data[2] + chromaRow * frame.stride[2], 1, 1);
        break;
      case PixelFormat::NV12: {
        const uint8_t* uv = frame.data[1] + chromaRow * frame.stride[1];
        set(row, 1, uv, 2, uv + 1, 2, 1);
        break;
      }
      case PixelFormat::YUY2:  // Y0 U Y1 V
        set(row, 2, row + 1, 4, row + 3, 4, 1);
        break;
      case PixelFormat::GRAY8:
        set(row, 1, &kNeutral, 0, &kNeutral, 0, 0);
        break;
      default: {
        const int b = bytesPerPixel(frame.format);
        set(row, b, row + 1, b, row + 2, b, 0);
        break;
      }
    }
  }

  // Channels 1 and 2 are shared by 2x2 (I420, NV12) or 2x1 (YUY2) pixels.
  static bool subsampledChroma(PixelFormat f) {
    return f == PixelFormat::I420 || f == PixelFormat::NV12 || f == PixelFormat::YUY2;
  }

  // Asks the cache for pixel x's bytes ahead of at(x): a walk along an outline reads a few pixels
  // per row, a row apart, which the hardware prefetcher does not foresee.
  void prefetch(int x) const {
    const int c = x >> shift_;
    __builtin_prefetch(p_[0] + x * step_[0]);
    __builtin_prefetch(p_[1] + c * step_[1]);
    __builtin_prefetch(p_[2] + c * step_[2]);
  }

  cv::Vec3f at(int x) const {
    const int c = x >> shift_;
    return {static_cast<float>(p_[0][x * step_[0]]), static_cast<float>(p_[1][c * step_[1]]),
            static_cast<float>(p_[2][c * step_[2]])};
  }

 private:
  static constexpr uint8_t kNeutral = 128;

  void set(const uint8_t* p0, int s0, const uint8_t* p1, int s1, const uint8_t* p2, int s2,
           int shift) {
    p_[0] = p0, p_[1] = p1, p_[2] = p2;
    step_[0] = s0, step_[1] = s1, step_[2] = s2;
    shift_ = shift;
  }

  const uint8_t* p_[3];
  int step_[3];
  int shift_;
};

}  // namespace retexture
