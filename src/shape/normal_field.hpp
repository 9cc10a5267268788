// SPDX-License-Identifier: GPL-3.0-or-later
// NormalField: crude Lambertian shape from shading on the luma (Fang & Hart, after TextureShop).
#pragma once

#include <opencv2/core.hpp>

#include "retexture/status.hpp"
#include "shape/light_model.hpp"

namespace retexture {

struct ShapeOptions {
  // Gaussian sigma (px) of the region-normalised low-pass of the luma before inversion: the
  // albedo's print and weave are not shape.
  double lumaSigma = 4.0;
  // Gaussian sigma (px) of the normal field afterwards.
  double normalSigma = 3.0;
  // No normal tilts further than this from the viewer (degrees): the spring mapping's
  // foreshortening stays finite (1 / cos 75 = 3.9).
  double maxSlantDeg = 75.0;
  // Set light direction (towards the light, x right, y down, z to the viewer); all zero =
  // estimate it from the occluding contour.
  cv::Vec3d light{0.0, 0.0, 0.0};
  // Above this RMS residual (as a share of peak - ambient) the contour does not explain its luma
  // (it is not an occluding contour): the light is taken from the viewer's direction, ambient 0.
  double maxContourResidual = 0.12;
  // Luma gradient (levels per px) below which the lean direction is uncertain and the normal
  // leans less: lean scale = |g| / (|g| + floor).
  double gradientFloor = 0.2;
  // With a light from the occluding contour the floor is this share of gradientFloor.
  double contourFloorScale = 0.5;
  // Otherwise it is gradientFloor / R^(2 p) with R^2 the contour fit's (0 = the floor as is).
  double fitFloorPower = 3.0;

  Status check() const;
};

class NormalField {
 public:
  explicit NormalField(const ShapeOptions& options = {}) : options_(options) {}

  // Normals over `box` (frame coordinates; clipped to the frame) from the 8-bit luma inside the
  // region mask (frame-sized, 0/255). Outside the region the normal faces the viewer. With
  // `fixed`, that light is used as is (per frame: the key frame's light keeps the field steady);
  // otherwise it is estimated (or set by the options) and kept in light().
  Status compute(const cv::Mat1b& luma, const cv::Mat1b& mask, cv::Rect box,
                 const LightModel* fixed = nullptr);

  // Light from the region's outline: there the normal is the outline's outward normal, in the
  // image plane, so luma = ambient + k (n . l) fits l's image-plane part by least squares; the
  // peak luma (where N = light) then gives its z. Outline pixels on the box's edge are not
  // contour. smoothLuma: the region-normalised low-pass (for the peak), contourLuma: a light
  // one (the outline's own luma), both box-sized like mask.
  static LightModel estimateLight(const cv::Mat1f& smoothLuma, const cv::Mat1f& contourLuma,
                                  const cv::Mat1b& mask, const ShapeOptions& options);

  cv::Rect box() const { return box_; }
  const cv::Mat3f& normals() const { return normals_; }  // box-sized, unit
  const LightModel& light() const { return light_; }
  // The normal at a frame position (nearest pixel); outside the box it faces the viewer.
  cv::Vec3f at(cv::Point2f p) const;
  // Lambertian shade N . light of every box pixel, 0-1 (the inverse check, and the overlay).
  cv::Mat1f shade() const;

 private:
  ShapeOptions options_;
  cv::Rect box_;
  cv::Mat3f normals_;
  LightModel light_;
  cv::Mat1f smooth_, weight_;  // scratch
};

}  // namespace retexture
