// SPDX-License-Identifier: GPL-3.0-or-later
// LightModel: the Lambertian light the normal field inverts (direction, ambient and peak luma).
#pragma once

#include <opencv2/core.hpp>

namespace retexture {

// luma = ambient + (peak - ambient) * max(0, N . direction), in 8-bit luma levels.
// Image axes: x right, y down, z towards the viewer; direction is a unit vector towards the light.
struct LightModel {
  cv::Vec3d direction{0.0, 0.0, 1.0};
  double ambient = 0.0;
  double peak = 255.0;
  bool fromContour = false;  // estimated from the occluding contour (else set or the fallback)
  double contourFit = 0.0;   // R^2 of the contour fit, 0 when not estimated
  bool estimated = false;    // from the region (contour or fallback), not set by the user
};

}  // namespace retexture
