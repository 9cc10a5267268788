// SPDX-License-Identifier: GPL-3.0-or-later
// AlbedoPainter: procedural albedo (value noise, weave, marks) and the blue-green background.
#pragma once

#include <opencv2/core.hpp>

namespace retexture::synth {

class AlbedoPainter {
 public:
  explicit AlbedoPainter(cv::RNG& rng) : rng_(rng) {}

  // Smooth value noise with features about `cell` px apart, roughly in [-1, 1].
  cv::Mat1f noise(cv::Size size, double cell);
  // Plain weave with `period` px threads and per-thread irregularity, in [-1, 1].
  cv::Mat1f weave(cv::Size size, double period);
  // base colour (B, G, R in 0-1) times (1 + modulation), per texel.
  static cv::Mat3f tint(const cv::Vec3f& bgr, const cv::Mat1f& modulation);
  // A few dark, soft marks (spots and short strokes) of about `radius` px, `contrast` deep.
  void marks(cv::Mat1f& modulation, int count, double radius, double contrast);
  // Textured blue-green noise, unlike the warm objects; `scale` = image px per base px.
  cv::Mat3f background(cv::Size size, double scale);

 private:
  cv::RNG& rng_;
};

}  // namespace retexture::synth
