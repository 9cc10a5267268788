// SPDX-License-Identifier: GPL-3.0-or-later
// MovingSquare: synthetic frames of a rigid textured square sliding over a flat background.
#include "moving_square.hpp"

#include <opencv2/imgproc.hpp>

const cv::Vec3b MovingSquare::kBackground(96, 112, 104);

MovingSquare::MovingSquare(const Geometry& geometry) : geometry_(geometry) {
  // Coarse noise upsampled bilinearly: gradients everywhere, no periodicity to confuse LK.
  const int coarse = geometry_.side / 6 + 2;
  cv::Mat3b noise(coarse, coarse);
  cv::RNG rng(20050701);
  rng.fill(noise, cv::RNG::UNIFORM, cv::Scalar(30, 30, 30), cv::Scalar(230, 230, 230));
  cv::resize(noise, surface_, cv::Size(geometry_.side, geometry_.side), 0, 0, cv::INTER_LINEAR);
}

cv::Rect MovingSquare::rect(int index) const {
  return cv::Rect(geometry_.start + index * geometry_.velocity,
                  cv::Size(geometry_.side, geometry_.side));
}

cv::Point2d MovingSquare::centre(int index) const {
  const cv::Rect r = rect(index);
  return cv::Point2d(r.x + (r.width - 1) / 2.0, r.y + (r.height - 1) / 2.0);
}

cv::Mat3b MovingSquare::frame(int index) const {
  cv::Mat3b out(geometry_.frame, kBackground);
  const cv::Rect r = rect(index) & cv::Rect(cv::Point(), geometry_.frame);
  surface_(cv::Rect(r.tl() - rect(index).tl(), r.size())).copyTo(out(r));
  return out;
}

cv::Mat1b MovingSquare::mask(int index) const {
  cv::Mat1b out(geometry_.frame, uchar(0));
  out(rect(index) & cv::Rect(cv::Point(), geometry_.frame)).setTo(255);
  return out;
}
