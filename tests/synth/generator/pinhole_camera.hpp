// SPDX-License-Identifier: GPL-3.0-or-later
// PinholeCamera: camera at the origin looking along +Z, x right, y down; pixel centres at integers.
#pragma once

#include <opencv2/core.hpp>

namespace retexture::synth {

struct PinholeCamera {
  double focal = 600.0;
  double cx = 319.5;
  double cy = 239.5;

  cv::Point2d project(const cv::Vec3d& p) const {
    return {focal * p[0] / p[2] + cx, focal * p[1] / p[2] + cy};
  }
};

}  // namespace retexture::synth
