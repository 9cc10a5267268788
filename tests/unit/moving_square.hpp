// SPDX-License-Identifier: GPL-3.0-or-later
// Test helpers shared by the engine tests: a BGR frame view and the moving textured square scene.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "retexture/frame_view.hpp"

namespace retexture {

// A FrameView of a BGR image (writes go to the image).
inline FrameView bgrView(const cv::Mat3b& bgr) {
  FrameView v;
  v.format = PixelFormat::BGR;
  v.width = bgr.cols;
  v.height = bgr.rows;
  v.data[0] = bgr.data;
  v.stride[0] = static_cast<int>(bgr.step[0]);
  return v;
}

// The engine tests' scene: a dark bluish blurred-noise 320x240 background and an 80x80 textured
// square (seeded, so every test sees the same pixels).
inline void makeSquareScene(cv::Mat3b& background, cv::Mat3b& square) {
  cv::RNG rng(7);
  background.create(240, 320);
  rng.fill(background, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(background, background, cv::Size(0, 0), 1.5);
  background = background * 0.3 + cv::Scalar(120, 60, 20);
  square.create(80, 80);
  rng.fill(square, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(square, square, cv::Size(0, 0), 1.5);
  square = square * 0.5 + cv::Scalar(60, 110, 160);
}

}  // namespace retexture
