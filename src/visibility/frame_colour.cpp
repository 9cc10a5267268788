// SPDX-License-Identifier: GPL-3.0-or-later
// FrameColour: row loops over the frame's planes inside the box, cvtColor for RGB layouts.
#include "visibility/frame_colour.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace retexture {
namespace {

int toYCrCb(PixelFormat f) {
  switch (f) {
    case PixelFormat::BGR:
      return cv::COLOR_BGR2YCrCb;
    case PixelFormat::RGB:
      return cv::COLOR_RGB2YCrCb;
    default:
      return -1;  // 4-channel layouts go through a 3-channel copy
  }
}

}  // namespace

Status FrameColour::crop(const FrameView& frame, cv::Rect box, cv::Mat3b& out) {
  if (!frame.valid()) return Status::error("frame colour: invalid frame");
  box &= cv::Rect(0, 0, frame.width, frame.height);
  if (box.empty()) return Status::error("frame colour: the box lies outside the frame");
  try {
    out.create(box.size());
    const int x0 = box.x, y0 = box.y;
    switch (frame.format) {
      case PixelFormat::I420:
      case PixelFormat::NV12: {
        // Chroma sample c of a row serves pixels 2c and 2c + 1; separate loops per layout let the
        // compiler keep the inner loop branch-free.
        const bool planar = frame.format == PixelFormat::I420;
        for (int y = 0; y < box.height; ++y) {
          const int fy = y0 + y;
          const uint8_t* luma = frame.data[0] + static_cast<size_t>(fy) * frame.stride[0];
          const uint8_t* u = frame.data[1] + static_cast<size_t>(fy / 2) * frame.stride[1];
          const uint8_t* v =
              planar ? frame.data[2] + static_cast<size_t>(fy / 2) * frame.stride[2] : u + 1;
          const int step = planar ? 1 : 2;  // NV12: U V interleaved
          uint8_t* d = out.ptr<uint8_t>(y);
          int fx = x0;
          const int end = x0 + box.width;
          if (fx & 1) {
            const int c = (fx >> 1) * step;
            d[0] = luma[fx], d[1] = v[c], d[2] = u[c];
            d += 3, ++fx;
          }
          for (; fx + 1 < end; fx += 2, d += 6) {
            const int c = (fx >> 1) * step;
            const uint8_t cr = v[c], cb = u[c];
            d[0] = luma[fx], d[1] = cr, d[2] = cb;
            d[3] = luma[fx + 1], d[4] = cr, d[5] = cb;
          }
          if (fx < end) {
            const int c = (fx >> 1) * step;
            d[0] = luma[fx], d[1] = v[c], d[2] = u[c];
          }
        }
        break;
      }
      case PixelFormat::YUY2:
        for (int y = 0; y < box.height; ++y) {
          const uint8_t* p = frame.data[0] + static_cast<size_t>(y0 + y) * frame.stride[0];
          cv::Vec3b* row = out[y];
          for (int x = 0; x < box.width; ++x) {
            const int fx = x0 + x;
            const uint8_t* pair = p + 4 * (fx / 2);  // Y0 U Y1 V
            row[x] = cv::Vec3b(pair[(fx & 1) ? 2 : 0], pair[3], pair[1]);
          }
        }
        break;
      case PixelFormat::GRAY8:
        for (int y = 0; y < box.height; ++y) {
          const uint8_t* p = frame.data[0] + static_cast<size_t>(y0 + y) * frame.stride[0] + x0;
          cv::Vec3b* row = out[y];
          for (int x = 0; x < box.width; ++x) row[x] = cv::Vec3b(p[x], 128, 128);
        }
        break;
      default: {
        const int channels = bytesPerPixel(frame.format);
        const cv::Mat whole(frame.height, frame.width, CV_8UC(channels), frame.data[0],
                            frame.stride[0]);
        const cv::Mat roi = whole(box);
        const int code = toYCrCb(frame.format);
        if (code >= 0) {
          cv::cvtColor(roi, out, code);
        } else {
          const bool bgrOrder =
              frame.format == PixelFormat::BGRx || frame.format == PixelFormat::BGRA;
          cv::Mat3b three;
          cv::cvtColor(roi, three, bgrOrder ? cv::COLOR_BGRA2BGR : cv::COLOR_RGBA2BGR);
          cv::cvtColor(three, out, cv::COLOR_BGR2YCrCb);
        }
        break;
      }
    }
    return Status::success();
  } catch (const std::exception& e) {  // cv::Exception or bad_alloc
    return Status::error(std::string("frame colour: ") + e.what());
  }
}

}  // namespace retexture
