// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzz target: the engine fed frames of random formats, sizes, strides, contents and regions,
// then settings changed while tracking, never crashes and reports bad frames as errors.
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "retexture/engine.hpp"

namespace {

using retexture::PixelFormat;

const PixelFormat kFormats[] = {PixelFormat::I420, PixelFormat::NV12, PixelFormat::YUY2,
                                PixelFormat::BGR,  PixelFormat::RGB,  PixelFormat::BGRx,
                                PixelFormat::RGBx, PixelFormat::BGRA, PixelFormat::RGBA};

std::string texturePath() {
  static const std::string path = [] {
    const std::string p = "/tmp/retexture-fuzz-texture-" + std::to_string(getpid()) + ".png";
    cv::Mat3b stripes(16, 16);
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x) stripes(y, x) = cv::Vec3b(40 * (x / 4), 200, 30 * (y / 4));
    cv::imwrite(p, stripes);
    return p;
  }();
  return path;
}

// Reads the next byte (0 once the input is used up).
struct Bytes {
  const uint8_t* data;
  size_t size;
  uint8_t next() { return size ? (--size, *data++) : 0; }
};

// A frame of the chosen format over `storage`, planes laid out as GStreamer does (with padding
// from the input), filled from the input.
retexture::FrameView makeFrame(Bytes& in, PixelFormat format, int w, int h,
                               std::vector<uint8_t>& storage) {
  retexture::FrameView v;
  v.format = format;
  v.width = w;
  v.height = h;
  v.limitedRange = in.next() & 1;
  v.matrix = (in.next() & 1) ? retexture::YuvMatrix::Bt709 : retexture::YuvMatrix::Bt601;
  const int pad = in.next() % 8;
  const int cw = (w + 1) / 2, ch = (h + 1) / 2;
  int rows[3] = {h, 0, 0};
  switch (format) {
    case PixelFormat::I420:
      v.stride[0] = w + pad, v.stride[1] = v.stride[2] = cw + pad;
      rows[1] = rows[2] = ch;
      break;
    case PixelFormat::NV12:
      v.stride[0] = w + pad, v.stride[1] = 2 * cw + pad;
      rows[1] = ch;
      break;
    case PixelFormat::YUY2:
      v.stride[0] = 4 * cw + pad;  // 2 bytes per pixel, whole Y0 U Y1 V groups
      break;
    default:
      v.stride[0] = w * retexture::bytesPerPixel(format) + pad;
      break;
  }
  size_t total = 0, offset[3] = {0, 0, 0};
  for (int p = 0; p < 3; ++p) offset[p] = total, total += size_t(v.stride[p]) * rows[p];
  storage.resize(total);
  for (size_t i = 0; i < total; ++i) storage[i] = in.size ? in.next() : uint8_t(i * 37);
  for (int p = 0; p < 3; ++p) v.data[p] = rows[p] ? storage.data() + offset[p] : nullptr;
  return v;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Bytes in{data, size};
  const PixelFormat format = kFormats[in.next() % 9];
  const int w = 1 + in.next() % 64, h = 1 + in.next() % 64;
  retexture::EngineConfig config;
  config.texturePath = texturePath();
  config.regionSource =
      (in.next() & 1) ? retexture::RegionSource::Rect : retexture::RegionSource::Color;
  config.regionRect = {in.next() % 64, in.next() % 64, 1 + in.next() % 64, 1 + in.next() % 64};
  config.regionColor = {in.next(), in.next(), in.next()};
  config.meshSpacing = 4 + in.next() % 13;
  config.visibility = in.next() & 1;
  retexture::Engine engine(config);
  if (!engine.valid()) return 0;
  std::vector<uint8_t> storage;
  for (int frame = 0; frame < 3; ++frame) {
    retexture::FrameView view = makeFrame(in, format, w, h, storage);
    const retexture::FrameStats stats = engine.process(view);
    if (!view.valid() && stats.event != retexture::FrameEvent::Error) __builtin_trap();
    if (frame == 1) {
      retexture::EngineConfig look = config;
      look.textureAngle = in.next() * 1.4 - 180.0;
      look.textureScale = 0.1 + in.next() / 32.0;
      look.shadingWeight = in.next() / 255.0;
      engine.update(look);
      if (in.next() & 1) engine.resync();
    }
  }
  return 0;
}
