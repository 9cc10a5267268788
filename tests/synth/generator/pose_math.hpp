// SPDX-License-Identifier: GPL-3.0-or-later
// Small rotation helpers shared by the surface models (angles in degrees).
#pragma once

#include <cmath>
#include <opencv2/core.hpp>

namespace retexture::synth {

constexpr double kPi = 3.14159265358979323846;
inline double deg(double d) {
  return d * kPi / 180.0;
}

inline cv::Matx33d rotX(double degrees) {
  const double c = std::cos(deg(degrees)), s = std::sin(deg(degrees));
  return {1, 0, 0, 0, c, -s, 0, s, c};
}
inline cv::Matx33d rotY(double degrees) {
  const double c = std::cos(deg(degrees)), s = std::sin(deg(degrees));
  return {c, 0, s, 0, 1, 0, -s, 0, c};
}
inline cv::Matx33d rotZ(double degrees) {
  const double c = std::cos(deg(degrees)), s = std::sin(deg(degrees));
  return {c, -s, 0, s, c, 0, 0, 0, 1};
}

}  // namespace retexture::synth
