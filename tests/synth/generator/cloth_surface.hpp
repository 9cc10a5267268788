// SPDX-License-Identifier: GPL-3.0-or-later
// ClothSurface: a sheet in perspective whose folds grow, fade and creep (a height field): a
// hanging garment, a hand-held satin cushion, or a shirt that dips behind a table's edge.
#pragma once

#include <vector>

#include "generator/surface_model.hpp"

namespace retexture::synth {

class ClothSurface : public SurfaceModel {
 public:
  enum class Style {
    Hanging,   // slow sway, mostly vertical folds
    HandHeld,  // ~30 px/frame shake, deep quick folds (squeezed satin)
    Lowering,  // slow sway at depth 650, dipping about 50 px mid-clip (the look-alike scene)
  };
  ClothSurface(double scale, cv::RNG& rng, Style style = Style::Hanging);
  void build(double time, std::vector<SurfaceGrid>& grids) const override;
  cv::Size2d extent() const override;

  // Height toward the camera (world units) at sheet coordinates (x, y) about the centre.
  double height(double x, double y, double time) const;
  // Sheet-to-camera pose at `time`: X = R * (x, y, -height) + T.
  void pose(double time, cv::Matx33d& r, cv::Vec3d& t) const;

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
  // Random fold parameters, drawn uniformly in these ranges (ridge i near first + i * spacing).
  struct FoldRanges {
    int count;
    double tilt;  // ridge normal within +-tilt radians of horizontal
    double first, spacing, jitter, creep;
    double width[2], amplitude[2], period[2];
  };
  void addFolds(cv::RNG& rng, const FoldRanges& ranges);
  void handHeldPose(double time, cv::Matx33d& r, cv::Vec3d& t) const;

  double scale_;
  Style style_;
  double width_ = 340, height_ = 270;
  std::vector<Fold> folds_;
};

}  // namespace retexture::synth
