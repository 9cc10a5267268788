// SPDX-License-Identifier: GPL-3.0-or-later
// ArmSurface: a tapered sleeve lifting and rolling about a shoulder; its outline changes.
#pragma once

#include "generator/surface_model.hpp"

namespace retexture::synth {

class ArmSurface : public SurfaceModel {
 public:
  explicit ArmSurface(double scale);
  // Grid 0 is the sleeve (region); 1 the shoulder ball and 2 the hand ball (occluders).
  void build(double time, std::vector<SurfaceGrid>& grids) const override;
  cv::Size2d extent() const override;

 private:
  double scale_;
  double length_ = 260, r0_ = 42, r1_ = 32;
};

}  // namespace retexture::synth
