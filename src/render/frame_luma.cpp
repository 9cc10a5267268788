// SPDX-License-Identifier: GPL-3.0-or-later
// FrameLuma: luma and BGR copies of any FrameView, for tracking and key-frame region selection.
#include "render/frame_luma.hpp"

#include <opencv2/imgproc.hpp>

namespace retexture {

namespace {

int colorToGray(PixelFormat f) {
  switch (f) {
    case PixelFormat::BGR:
      return cv::COLOR_BGR2GRAY;
    case PixelFormat::RGB:
      return cv::COLOR_RGB2GRAY;
    case PixelFormat::BGRx:
    case PixelFormat::BGRA:
      return cv::COLOR_BGRA2GRAY;
    default:
      return cv::COLOR_RGBA2GRAY;
  }
}

int colorToBgr(PixelFormat f) {
  switch (f) {
    case PixelFormat::RGB:
      return cv::COLOR_RGB2BGR;
    case PixelFormat::BGRx:
    case PixelFormat::BGRA:
      return cv::COLOR_BGRA2BGR;
    case PixelFormat::RGBx:
    case PixelFormat::RGBA:
      return cv::COLOR_RGBA2BGR;
    default:
      return cv::COLOR_GRAY2BGR;
  }
}

}  // namespace

cv::Mat FrameLuma::plane(const FrameView& frame, int plane) {
  if (plane < 0 || plane > 2 || !frame.data[plane]) return {};
  const int cw = (frame.width + 1) / 2, chh = (frame.height + 1) / 2;
  switch (frame.format) {
    case PixelFormat::I420:
      if (plane == 0)
        return cv::Mat(frame.height, frame.width, CV_8UC1, frame.data[0], frame.stride[0]);
      return cv::Mat(chh, cw, CV_8UC1, frame.data[plane], frame.stride[plane]);
    case PixelFormat::NV12:
      if (plane == 0)
        return cv::Mat(frame.height, frame.width, CV_8UC1, frame.data[0], frame.stride[0]);
      if (plane == 1) return cv::Mat(chh, cw, CV_8UC2, frame.data[1], frame.stride[1]);
      return {};
    default:
      if (plane != 0) return {};
      return cv::Mat(frame.height, frame.width, CV_8UC(bytesPerPixel(frame.format)), frame.data[0],
                     frame.stride[0]);
  }
}

cv::Mat1b FrameLuma::luma(const FrameView& frame, cv::Mat1b& scratch) {
  if (!frame.valid()) return {};
  const cv::Mat p0 = plane(frame, 0);
  if (frame.format == PixelFormat::I420 || frame.format == PixelFormat::NV12 ||
      frame.format == PixelFormat::GRAY8)
    return p0;
  try {
    const int code =
        frame.format == PixelFormat::YUY2 ? cv::COLOR_YUV2GRAY_YUY2 : colorToGray(frame.format);
    cv::cvtColor(p0, scratch, code);
  } catch (const cv::Exception&) {
    return {};
  }
  return scratch;
}

cv::Mat3b FrameLuma::toBgr(const FrameView& frame) {
  if (!frame.valid()) return {};
  const int w = frame.width, h = frame.height;
  cv::Mat bgr;
  try {
    if (frame.format == PixelFormat::I420 || frame.format == PixelFormat::NV12) {
      // OpenCV's 4:2:0 converters want even sizes and contiguous planes: repack, replicating
      // the last row/column when the size is odd, and crop after converting.
      const int ew = (w + 1) & ~1, eh = (h + 1) & ~1;
      cv::Mat1b packed(eh + eh / 2, ew);
      cv::copyMakeBorder(plane(frame, 0), packed.rowRange(0, eh), 0, eh - h, 0, ew - w,
                         cv::BORDER_REPLICATE);
      uint8_t* chroma = packed.ptr(eh);
      const size_t quarter = static_cast<size_t>(ew / 2) * (eh / 2);
      if (frame.format == PixelFormat::I420) {
        plane(frame, 1).copyTo(cv::Mat(eh / 2, ew / 2, CV_8UC1, chroma));
        plane(frame, 2).copyTo(cv::Mat(eh / 2, ew / 2, CV_8UC1, chroma + quarter));
        cv::cvtColor(packed, bgr, cv::COLOR_YUV2BGR_I420);
      } else {
        plane(frame, 1).copyTo(cv::Mat(eh / 2, ew / 2, CV_8UC2, chroma));
        cv::cvtColor(packed, bgr, cv::COLOR_YUV2BGR_NV12);
      }
      if (ew != w || eh != h) bgr = bgr(cv::Rect(0, 0, w, h)).clone();
      return bgr;
    }
    const cv::Mat p0 = plane(frame, 0);
    switch (frame.format) {
      case PixelFormat::YUY2:
        cv::cvtColor(p0, bgr, cv::COLOR_YUV2BGR_YUY2);
        break;
      case PixelFormat::BGR:
        bgr = p0.clone();
        break;
      default:
        cv::cvtColor(p0, bgr, colorToBgr(frame.format));
        break;
    }
  } catch (const cv::Exception&) {
    return {};  // only on allocation failure; callers treat an empty image as an error
  }
  return bgr;
}

}  // namespace retexture
