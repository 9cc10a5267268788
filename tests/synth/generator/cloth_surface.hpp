// SPDX-License-Identifier: GPL-3.0-or-later
// ClothSurface: a swaying sheet in perspective whose folds grow, fade and creep (a height field).
#pragma once

#include <vector>

#include "generator/surface_model.hpp"

namespace retexture::synth {

class ClothSurface : public SurfaceModel {
 public:
  ClothSurface(double scale, cv::RNG& rng);
  void build(double time, std::vector<SurfaceGrid>& grids) const override;
  cv::Size2d extent() const override;

  // Height toward the camera (world units) at sheet coordinates (x, y) about the centre.
  double height(double x, double y, double time) const;

 private:
  struct Fold {
    double nx, ny;     // ridge normal in the sheet plane
    double offset;     // ridge position at time 0
    double creep;      // world units per frame
    double width;      // Gaussian width
    double amplitude;  // peak height
    double period;     // frames per grow/fade cycle
    double phase;
  };
  double scale_;
  double width_ = 340, height_ = 270;
  std::vector<Fold> folds_;
};

}  // namespace retexture::synth
