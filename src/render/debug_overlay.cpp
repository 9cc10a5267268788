// SPDX-License-Identifier: GPL-3.0-or-later
// DebugOverlay: draws the tracked mesh, flagged nodes and the region outline onto a frame.
#include "render/debug_overlay.hpp"

#include <opencv2/imgproc.hpp>

namespace retexture {
namespace {

struct Ink {
  cv::Scalar rgb;  // R, G, B
  double y, cb, cr;
};

const Ink kWhite{{255, 255, 255}, 235, 128, 128};
const Ink kRed{{255, 0, 0}, 81, 90, 240};
const Ink kGreen{{0, 255, 0}, 145, 54, 34};
const Ink kYellow{{255, 255, 0}, 210, 16, 146};
const Ink kCyan{{0, 255, 255}, 170, 166, 16};

cv::Scalar colourFor(PixelFormat f, const Ink& ink) {
  const bool bgr = f == PixelFormat::BGR || f == PixelFormat::BGRx || f == PixelFormat::BGRA;
  const cv::Scalar& c = ink.rgb;
  return bgr ? cv::Scalar(c[2], c[1], c[0], 255) : cv::Scalar(c[0], c[1], c[2], 255);
}

void line(FrameView& f, cv::Point2f a, cv::Point2f b, const Ink& ink) {
  if (isYuv(f.format) || f.format == PixelFormat::GRAY8) {
    if (f.format == PixelFormat::YUY2) {
      // Packed: draw luma only, on every second byte, by drawing into a 2x-wide grey header.
      cv::Mat packed(f.height, f.width * 2, CV_8UC1, f.data[0], f.stride[0]);
      cv::line(packed, cv::Point2f(a.x * 2, a.y), cv::Point2f(b.x * 2, b.y), ink.y, 1);
      return;
    }
    cv::Mat y(f.height, f.width, CV_8UC1, f.data[0], f.stride[0]);
    cv::line(y, a, b, ink.y, 1, cv::LINE_8);
    return;
  }
  cv::Mat img(f.height, f.width, CV_8UC(bytesPerPixel(f.format)), f.data[0], f.stride[0]);
  cv::line(img, a, b, colourFor(f.format, ink), 1, cv::LINE_8);
}

void dot(FrameView& f, cv::Point2f p, const Ink& ink) {
  if (f.format == PixelFormat::I420) {
    cv::Mat y(f.height, f.width, CV_8UC1, f.data[0], f.stride[0]);
    cv::circle(y, p, 3, ink.y, cv::FILLED);
    const int cw = (f.width + 1) / 2, ch = (f.height + 1) / 2;
    cv::Mat u(ch, cw, CV_8UC1, f.data[1], f.stride[1]);
    cv::Mat v(ch, cw, CV_8UC1, f.data[2], f.stride[2]);
    cv::circle(u, p * 0.5f, 2, ink.cb, cv::FILLED);
    cv::circle(v, p * 0.5f, 2, ink.cr, cv::FILLED);
    return;
  }
  if (isYuv(f.format) || f.format == PixelFormat::GRAY8) {
    line(f, p - cv::Point2f(3, 0), p + cv::Point2f(3, 0), ink);
    line(f, p - cv::Point2f(0, 3), p + cv::Point2f(0, 3), ink);
    return;
  }
  cv::Mat img(f.height, f.width, CV_8UC(bytesPerPixel(f.format)), f.data[0], f.stride[0]);
  cv::circle(img, p, 3, colourFor(f.format, ink), cv::FILLED);
}

}  // namespace

void DebugOverlay::drawNormals(FrameView& frame, const cv::Mat3f& normals, cv::Rect box, int step) {
  if (normals.empty() || step < 1) return;
  const cv::Rect frameRect(0, 0, frame.width, frame.height);
  const float len = 2.f * static_cast<float>(step);
  for (int y = step / 2; y < normals.rows; y += step)
    for (int x = step / 2; x < normals.cols; x += step) {
      const cv::Vec3f n = normals(y, x);
      const cv::Point2f a(static_cast<float>(box.x + x), static_cast<float>(box.y + y));
      const cv::Point2f b = a + len * cv::Point2f(n[0], n[1]);
      if (!frameRect.contains(a) || !frameRect.contains(b)) continue;
      // Flat (viewer-facing) normals outside the region are not drawn at all.
      if (n[2] > 0.999f) continue;
      line(frame, a, b, kCyan);
    }
}

void DebugOverlay::drawBand(FrameView& frame, const cv::Mat1b& labels, cv::Rect box, int scale) {
  if (labels.empty() || scale < 1) return;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(labels == 128, contours, cv::RETR_LIST, cv::CHAIN_APPROX_SIMPLE);
  const float s = static_cast<float>(scale);
  const cv::Point2f o(static_cast<float>(box.x), static_cast<float>(box.y));
  const cv::Rect frameRect(0, 0, frame.width, frame.height);
  for (const std::vector<cv::Point>& c : contours)
    for (size_t i = 0; i < c.size(); ++i) {
      // Cell centres, in frame pixels, clipped so that drawing never leaves the frame.
      cv::Point2f a = o + cv::Point2f(c[i]) * s + cv::Point2f(0.5f, 0.5f) * (s - 1.f);
      cv::Point2f b =
          o + cv::Point2f(c[(i + 1) % c.size()]) * s + cv::Point2f(0.5f, 0.5f) * (s - 1.f);
      if (!frameRect.contains(a) || !frameRect.contains(b)) continue;
      line(frame, a, b, kYellow);
    }
}

void DebugOverlay::draw(FrameView& frame, const std::vector<cv::Point2f>& positions,
                        const std::vector<cv::Vec3i>& triangles, const std::vector<uint8_t>& stable,
                        const std::vector<uint8_t>& onBoundary) {
  for (const cv::Vec3i& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      const bool outline = a < (int)onBoundary.size() && b < (int)onBoundary.size() &&
                           onBoundary[a] && onBoundary[b];
      line(frame, positions[a], positions[b], outline ? kGreen : kWhite);
    }
  for (size_t i = 0; i < positions.size(); ++i)
    if (i < stable.size() && !stable[i]) dot(frame, positions[i], kRed);
}

}  // namespace retexture
