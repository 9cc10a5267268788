// SPDX-License-Identifier: GPL-3.0-or-later
// PatchSampler: small Y'CbCr patches around node positions, read from any frame layout.
#include "tracking/patch_sampler.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

namespace retexture {
namespace {

struct Ycc {
  int y, cb, cr;
};

// BT.601 full range, integer; chroma quality is enough for a consistency check.
inline int lumaOf(int r, int g, int b) {
  return (77 * r + 150 * g + 29 * b + 128) >> 8;
}

// One pixel of a YUV frame whose layout is known at compile time, so that the per-pixel switch
// goes.
template <PixelFormat F>
inline Ycc at(const FrameView& f, const uint8_t* row, int x, int y) {
  if constexpr (F == PixelFormat::I420) {
    return {row[x], f.data[1][(y / 2) * f.stride[1] + x / 2],
            f.data[2][(y / 2) * f.stride[2] + x / 2]};
  } else if constexpr (F == PixelFormat::NV12) {
    const uint8_t* uv = f.data[1] + (y / 2) * f.stride[1] + (x / 2) * 2;
    return {row[x], uv[0], uv[1]};
  } else if constexpr (F == PixelFormat::YUY2) {
    const uint8_t* px = row + (x / 2) * 4;
    return {px[(x & 1) * 2], px[1], px[3]};
  } else {
    return {row[x], 128, 128};
  }
}

template <PixelFormat F>
void fill(const FrameView& f, int cx, int cy, PatchSampler::Patch& patch) {
  constexpr int r = PatchSampler::kRadius;
  int k = 0, cb = 0, cr = 0;
  for (int y = cy - r; y <= cy + r; ++y) {
    const uint8_t* row = f.data[0] + static_cast<size_t>(y) * f.stride[0];
    for (int x = cx - r; x <= cx + r; ++x, ++k) {
      const Ycc c = at<F>(f, row, x, y);
      patch.y[k] = static_cast<uint8_t>(c.y);
      cb += c.cb;
      cr += c.cr;
    }
  }
  patch.cb = static_cast<float>(cb) / PatchSampler::kSamples;
  patch.cr = static_cast<float>(cr) / PatchSampler::kSamples;
  patch.valid = true;
}

// RGB layouts: kBytes per pixel, red and blue at kR and kB, green at 1. Chroma is linear in R, B
// and Y, so its patch means follow from the channel sums rather than from per-pixel chroma.
template <int kBytes, int kR, int kB>
void fillRgb(const FrameView& f, int cx, int cy, PatchSampler::Patch& patch) {
  constexpr int r = PatchSampler::kRadius;
  int k = 0, sumY = 0, sumR = 0, sumB = 0;
  for (int y = cy - r; y <= cy + r; ++y) {
    const uint8_t* px = f.data[0] + static_cast<size_t>(y) * f.stride[0] + (cx - r) * kBytes;
    for (int x = -r; x <= r; ++x, ++k, px += kBytes) {
      const int luma = lumaOf(px[kR], px[1], px[kB]);
      patch.y[k] = static_cast<uint8_t>(luma);
      sumY += luma;
      sumR += px[kR];
      sumB += px[kB];
    }
  }
  constexpr float kScale = 1.f / (256.f * PatchSampler::kSamples);
  patch.cb = 128.f + static_cast<float>(144 * (sumB - sumY)) * kScale;
  patch.cr = 128.f + static_cast<float>(183 * (sumR - sumY)) * kScale;
  patch.valid = true;
}

}  // namespace

PatchSampler::Patch PatchSampler::sample(const FrameView& frame, cv::Point2f p) {
  Patch patch;
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) return patch;
  const int cx = cvRound(p.x), cy = cvRound(p.y);
  if (cx < kRadius || cy < kRadius || cx >= frame.width - kRadius || cy >= frame.height - kRadius)
    return patch;
  switch (frame.format) {
    case PixelFormat::I420:
      fill<PixelFormat::I420>(frame, cx, cy, patch);
      break;
    case PixelFormat::NV12:
      fill<PixelFormat::NV12>(frame, cx, cy, patch);
      break;
    case PixelFormat::YUY2:
      fill<PixelFormat::YUY2>(frame, cx, cy, patch);
      break;
    case PixelFormat::GRAY8:
      fill<PixelFormat::GRAY8>(frame, cx, cy, patch);
      break;
    case PixelFormat::BGR:
      fillRgb<3, 2, 0>(frame, cx, cy, patch);
      break;
    case PixelFormat::RGB:
      fillRgb<3, 0, 2>(frame, cx, cy, patch);
      break;
    case PixelFormat::BGRx:
    case PixelFormat::BGRA:
      fillRgb<4, 2, 0>(frame, cx, cy, patch);
      break;
    case PixelFormat::RGBx:
    case PixelFormat::RGBA:
      fillRgb<4, 0, 2>(frame, cx, cy, patch);
      break;
  }
  return patch;
}

void PatchSampler::sampleAll(const FrameView& frame, const std::vector<cv::Point2f>& points,
                             std::vector<Patch>& patches) {
  // Patches are scattered over a frame that no longer sits in the cache: the reads are cache
  // misses, so the rows of the patches a few nodes ahead are requested before they are needed.
  constexpr size_t kAhead = 6;
  patches.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    if (i + kAhead < points.size()) prefetch(frame, points[i + kAhead]);
    patches[i] = sample(frame, points[i]);
  }
}

void PatchSampler::prefetch(const FrameView& frame, cv::Point2f p) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
  const int cx = cvRound(p.x), cy = cvRound(p.y);
  if (cx < kRadius || cy < kRadius || cx >= frame.width - kRadius || cy >= frame.height - kRadius)
    return;
  int bytes = 1;  // per pixel of plane 0
  switch (frame.format) {
    case PixelFormat::YUY2:
      bytes = 2;
      break;
    case PixelFormat::BGR:
    case PixelFormat::RGB:
      bytes = 3;
      break;
    case PixelFormat::BGRx:
    case PixelFormat::BGRA:
    case PixelFormat::RGBx:
    case PixelFormat::RGBA:
      bytes = 4;
      break;
    default:
      break;
  }
  const bool chroma = frame.format == PixelFormat::I420 || frame.format == PixelFormat::NV12;
  for (int y = cy - kRadius; y <= cy + kRadius; ++y) {
    const uint8_t* row = frame.data[0] + static_cast<size_t>(y) * frame.stride[0];
    const uint8_t* first = row + (cx - kRadius) * bytes;
    const uint8_t* last = row + (cx + kRadius) * bytes + bytes - 1;
    __builtin_prefetch(first);
    // A second request only where the row crosses into the next cache line.
    if ((reinterpret_cast<uintptr_t>(first) ^ reinterpret_cast<uintptr_t>(last)) >= 64)
      __builtin_prefetch(last);
    if (chroma && (y & 1) == 0) {
      __builtin_prefetch(frame.data[1] + (y / 2) * frame.stride[1] + cx);
      if (frame.format == PixelFormat::I420)
        __builtin_prefetch(frame.data[2] + (y / 2) * frame.stride[2] + cx / 2);
    }
  }
}

float PatchSampler::difference(const Patch& a, const Patch& b) {
  if (!a.valid || !b.valid) return std::numeric_limits<float>::infinity();
  int sum = 0;
  for (int k = 0; k < kSamples; ++k) sum += std::abs(a.y[k] - b.y[k]);
  return static_cast<float>(sum) / kSamples + std::fabs(a.cb - b.cb) + std::fabs(a.cr - b.cr);
}

}  // namespace retexture
