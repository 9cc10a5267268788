// SPDX-License-Identifier: GPL-3.0-or-later
// DenseRegistrar: registers the mesh to the key frame over every region pixel (robust
// Gauss-Newton).
#pragma once

#include <cmath>
#include <opencv2/core.hpp>
#include <vector>

#include "retexture/status.hpp"
#include "tracking/box_pyramid.hpp"
#include "tracking/mesh_normal_equations.hpp"
#include "tracking/registration_samples.hpp"

namespace retexture {

struct RegistrationOptions {
  int levels = 5;          // pyramid levels of the key and the frame (coarsest = levels - 1)
  int finestLevel = 0;     // processing resolution: the finest level solved
  int maxSamples = 12000;  // region pixels per level at most (a regular grid thins the rest)
  int minSamples = 150;    // coarser levels with fewer pixels are skipped
  int iterations = 4;      // Gauss-Newton steps per level at most
  double stopPx = 0.03;    // a step below this (level px) ends the level
  // Gaussian sigma (level px) of the high-pass both images are registered on; 0 = raw luma.
  // Shading on smooth material stays where the light is while the surface turns under it.
  double highPassSigma = 4.0;
  double smoothness = 0.05;  // mesh membrane against the best affine shape, per unit of data
  double temporal = 0.002;   // pull towards the prediction, per unit of data
  double photometricSmoothness = 1.0;   // gain and bias membrane, per unit of their data
  double photometricDamping = 0.02;     // gain and bias towards the previous frame's
  double minGain = 0.5, maxGain = 2.0;  // bounds of the photometric gain 1 + a
  double prevWeight = 0.5;  // the previous frame's appearance against the key's (1 = equal)
  double tukey = 4.685;     // Tukey's biweight cut-off in robust sigmas
  double coherence = 0.3;   // a triangle whose mean weight is below this is hidden as a whole
  double minSigma = 2.0;    // gray levels: the robust scale never goes below sensor noise
  double maxSigma = 12.0;   // gray levels: nor above what a registered surface leaves
  // A pixel fits when its residual is below inlierContrast times the key's robust contrast at
  // that level, and always when below inlierResidual (gray levels: flat surfaces, noise).
  double inlierContrast = 0.5;
  double inlierResidual = 4.0;
  double searchRadius = 48.0;  // full-resolution px of the translation search at the coarsest level

  Status check() const;
};

struct RegistrationResult {
  bool solved = false;  // every level's system was solved
  double inlierFraction =
      0.0;  // of the finest level's samples in view: fit the key or the last frame
  double keyInlierFraction = 0.0;  // of those: fit the key frame's appearance
  double visibleFraction = 0.0;    // of the finest level's samples: inside the frame
  // Normalised correlation of the key's and the frame's (high-passed) values over the finest
  // level's samples in view: a mesh with hundreds of nodes can fit a fair share of the pixels of
  // an unrelated textured patch, but not correlate with it.
  double correlation = 0.0;
  double sigma = 0.0;  // robust residual scale at the finest level, gray levels
  int iterations = 0;
};

// The finest solved level's samples that fit neither the key nor the previous frame's appearance,
// at their warped positions: where something is in front of the surface (or it changed beyond
// what the photometric model follows). Each sample marks the cell of the sampling grid it stands
// for, scaled up to frame px.
struct OutlierMap {
  cv::Rect box;      // frame px (may reach past the frame's edge); empty: no outliers
  cv::Mat1b mask;    // box-sized, 255 = outlier; a view into buffers kept across frames
  int outliers = 0;  // outlier samples
  int samples = 0;   // samples in view
  int cell = 1;      // frame px between samples (2^level * the sampling step)
};

// The residual of a region pixel x of the key frame is I(W(x)) - (1 + a(x)) K(x) - b(x): the
// current frame I sampled through the mesh warp W against the key luma K under a smooth
// photometric model (gain a and bias b per node, interpolated like positions), after Hilsmann &
// Eisert's mesh-based flow with an explicit illumination model. A second residual,
// I(W(x)) - P(x), compares with the previous frame's registered appearance P, which follows
// shading changes that the gain and bias cannot. Tukey weights drop occluders from both. A
// membrane on the mesh's deviation from the affine map of the key mesh that fits it best (so
// that a global move, turn or zoom costs nothing), and a pull towards the prediction, carry the
// nodes that see nothing.
class DenseRegistrar {
 public:
  explicit DenseRegistrar(const RegistrationOptions& options = {}) : options_(options) {}

  // Takes effect at the next setKey().
  void setOptions(const RegistrationOptions& options) { options_ = options; }
  void setKey(const cv::Mat1b& keyLuma, const cv::Mat1b& region,
              const std::vector<cv::Point2f>& keyPositions,
              const std::vector<cv::Vec3i>& triangles);
  // After a mesh edit: source[i] is node i's index before the edit, or -1 for a new node.
  void setMesh(const std::vector<cv::Point2f>& keyPositions,
               const std::vector<cv::Vec3i>& triangles, const std::vector<int>& source);
  // Forget the previous frame's appearance and the photometric state (after a jump).
  void resetAppearance();
  bool ready() const { return !levels_.empty(); }
  const RegistrationOptions& options() const { return options_; }

  // The frame's pyramid as run() needs it. Both images are high-passed over their boxes, the
  // outline included: masking the key to its region (as KeyAnchor does) measured worse here, since
  // the frame's own mask can only be the prediction's.
  void buildPyramid(const cv::Mat1b& luma, const cv::Rect& box, BoxPyramid& pyramid) const {
    pyramid.build(luma, box, options_.levels, options_.highPassSigma, options_.finestLevel);
  }
  // positions: in, the prediction (full-resolution px); out, the registered positions.
  RegistrationResult run(const BoxPyramid& current, std::vector<cv::Point2f>& positions);
  // The outliers of the last run(); valid until the next run().
  const OutlierMap& outliers() const { return outliers_; }

 private:
  struct Observed {  // the current frame at one sample's warped position
    float value = 0.f, gx = 0.f, gy = 0.f;
    bool inside = false;
  };

  void observe(const BoxPyramid::Level& image, const SampleLevel& level,
               const std::vector<cv::Point2f>& p);
  double robustSigma(const SampleLevel& level);
  struct Residual {  // one sample's residuals against the key and the previous frame, weighted
    float key = 0.f, keyWeight = 0.f, prev = 0.f, prevWeight = 0.f;
  };
  // Residuals and robust weights of every sample, triangle-coherent.
  void weigh(const SampleLevel& level, double sigma);
  void accumulate(const SampleLevel& level);
  void addPriors(const std::vector<cv::Point2f>& p, const std::vector<cv::Point2f>& prediction,
                 float scale);
  // The integer shift of the whole mesh, within searchRadius, that best correlates the level's
  // samples with the image: the basin of Gauss-Newton is a few px, a hand-held camera moves tens.
  cv::Point2f searchShift(const BoxPyramid::Level& image, const SampleLevel& level,
                          const std::vector<cv::Point2f>& p, int radius);
  void updateAppearance(SampleLevel& level);
  double keyResidual(const RegistrationSample& s, const Observed& o) const;
  void summarise(const SampleLevel& level, double sigma, RegistrationResult& result) const;
  // Residuals below this fit (key contrast based, see summarise()).
  float fitThreshold(const SampleLevel& level) const {
    return static_cast<float>(
        std::max(options_.inlierResidual, options_.inlierContrast * level.contrast));
  }
  static bool fitsKey(const Residual& r, float fit) {
    return r.keyWeight > 0.f && std::abs(r.key) < fit;
  }
  static bool fitsPrev(const Residual& r, float fit) {
    return r.prevWeight > 0.f && std::abs(r.prev) < fit;
  }
  // outliers_ from the level's residuals at positions p (level px).
  void mapOutliers(const SampleLevel& level, const std::vector<cv::Point2f>& p);

  RegistrationOptions options_;
  BoxPyramid key_;
  cv::Mat1b region_;
  std::vector<cv::Point2f> keyPositions_;
  std::vector<cv::Vec3i> triangles_;
  std::vector<SampleLevel> levels_;
  std::vector<double> gain_, bias_, prevGain_, prevBias_;
  MeshNormalEquations equations_;
  std::vector<Observed> observed_;
  std::vector<Residual> residuals_;
  std::vector<float> scratch_;
  std::vector<double> offset_;
  std::vector<cv::Point2f> fitted_, scaledKey_;
  double meanEdge_ = 1.0;  // key mesh, full-resolution px
  OutlierMap outliers_;
  std::vector<cv::Point> outlierPoints_;
  cv::Mat1b levelOutliers_, frameOutliers_;  // grow-only buffers behind outliers_.mask
};

}  // namespace retexture
