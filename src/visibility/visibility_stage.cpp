// SPDX-License-Identifier: GPL-3.0-or-later
// VisibilityStage: per frame trimap -> band cut -> mesh edit -> feathered coverage (Guo et al.,
// Fig. 4).
#include "visibility/visibility_stage.hpp"

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "visibility/frame_colour.hpp"

namespace retexture {
namespace {

BandCutOptions cutOptions(const VisibilityOptions& o) {
  BandCutOptions c;
  c.forceRebuild = !o.reuse;
  // Noise of a still webcam image moves a 4x4 cell's mean by about a level; 2 holds it.
  c.colourHysteresis = 2;
  return c;
}

}  // namespace

VisibilityStage::VisibilityStage(const VisibilityOptions& options)
    : options_(options), cut_(cutOptions(options)) {}

void VisibilityStage::setOptions(const VisibilityOptions& options) {
  options_ = options;
  cut_.setOptions(cutOptions(options));  // re-tabulates the costs of a learnt model
}

Status VisibilityStage::learn(const FrameView& keyFrame, const cv::Mat1b& region) {
  ready_ = false;
  const ColorModelOptions modelOptions;
  // The models see the region and a band around it only: crop to that, not the whole frame.
  const int band = modelOptions.bandWidth + 1;
  const cv::Rect frameRect(0, 0, keyFrame.width, keyFrame.height);
  const cv::Rect bbox = cv::boundingRect(region);
  if (bbox.empty()) return Status::error("visibility: empty key region");
  const cv::Rect box =
      cv::Rect(bbox.x - band, bbox.y - band, bbox.width + 2 * band, bbox.height + 2 * band) &
      frameRect;
  Status st = FrameColour::crop(keyFrame, box, colour_);
  if (!st) return st;
  st = model_.learn(colour_, region(box), modelOptions);
  if (!st) return st;
  st = separable(region(box), band);
  if (!st) return st;
  st = cut_.setModel(model_);
  if (!st) return st;
  ready_ = true;
  return Status::success();
}

Status VisibilityStage::separable(const cv::Mat1b& region, int band) const {
  // A cut between colour models that cannot tell the region from its surroundings wanders off
  // the object; the tracked mesh's own outline is the better guess then.
  cv::Mat1b near;
  cv::dilate(region, near, cv::getStructuringElement(cv::MORPH_RECT, {2 * band + 1, 2 * band + 1}));
  int64_t fg = 0, fgRight = 0, bg = 0, bgRight = 0;
  for (int y = 0; y < colour_.rows; y += 2) {
    const cv::Vec3b* c = colour_[y];
    for (int x = 0; x < colour_.cols; x += 2) {
      const int bin = ColorModel::binOf(c[x].val);
      const bool saysForeground = model_.foregroundCost(bin) < model_.backgroundCost(bin);
      if (region(y, x)) {
        ++fg;
        fgRight += saysForeground;
      } else if (near(y, x)) {
        ++bg;
        bgRight += !saysForeground;
      }
    }
  }
  const double f = fg ? double(fgRight) / double(fg) : 0.0;
  const double b = bg ? double(bgRight) / double(bg) : 0.0;
  if (f >= options_.minSeparation && b >= options_.minSeparation) return Status::success();
  char text[200];
  std::snprintf(text, sizeof text,
                "the region's colours are too close to its surroundings' (%.0f%% / %.0f%% "
                "told apart, %.0f%% needed): the outline follows the tracked mesh",
                100 * f, 100 * b, 100 * options_.minSeparation);
  return Status::error(text);
}

void VisibilityStage::keepAttached() {
  // Patches of region colour in the band (a brown chair behind a brown box) cut as foreground
  // but are not the object: keep only the pieces that contain certain foreground (T_F).
  const int count = cv::connectedComponents(region_, components_, 8, CV_32S);
  if (count <= 2) return;  // background and one piece
  attached_.assign(count, 0);
  const int s = trimap_.scale;
  for (int cy = 0; cy < trimap_.labels.rows; ++cy) {
    const uint8_t* cell = trimap_.labels[cy];
    const int y = std::min(cy * s + s / 2, components_.rows - 1);
    for (int cx = 0; cx < trimap_.labels.cols; ++cx)
      if (cell[cx] == Trimap::kForeground)
        attached_[components_(y, std::min(cx * s + s / 2, components_.cols - 1))] = 1;
  }
  attached_[0] = 0;
  for (int y = 0; y < region_.rows; ++y) {
    const int* label = components_[y];
    uint8_t* r = region_[y];
    for (int x = 0; x < region_.cols; ++x) r[x] = attached_[label[x]] ? 255 : 0;
  }
}

void VisibilityStage::rasterizeMesh(const Mesh& mesh, const std::vector<cv::Point2f>& positions) {
  const cv::Rect& box = trimap_.box;
  meshMask_.create(box.size());
  meshMask_.setTo(0);
  constexpr int kShift = 4;  // sub-pixel vertices for fillConvexPoly
  const float s = static_cast<float>(1 << kShift);
  for (const cv::Vec3i& t : mesh.triangles) {
    cv::Point p[3];
    for (int k = 0; k < 3; ++k) {
      const cv::Point2f q = positions[t[k]] - cv::Point2f(box.tl());
      p[k] = cv::Point(cvRound(q.x * s), cvRound(q.y * s));
    }
    cv::fillConvexPoly(meshMask_, p, 3, 255, cv::LINE_8, kShift);
  }
}

int VisibilityStage::keepOccluded() {
  // The surface behind an occluder is still there: its mesh stays, the composite skips it.
  const cv::Rect common = occluderBox_ & trimap_.box;
  int kept = 0;
  if (!common.empty() && occluder_.size() == occluderBox_.size()) {
    for (int y = common.y; y < common.br().y; ++y) {
      const uint8_t* o = occluder_.ptr<uint8_t>(y - occluderBox_.y) + (common.x - occluderBox_.x);
      const uint8_t* m = meshMask_.ptr<uint8_t>(y - trimap_.box.y) + (common.x - trimap_.box.x);
      uint8_t* r = region_.ptr<uint8_t>(y - trimap_.box.y) + (common.x - trimap_.box.x);
      for (int x = 0; x < common.width; ++x)
        if (o[x] >= 128 && m[x]) {
          r[x] = 255;
          ++kept;
        }
    }
  }
  occluder_ = cv::Mat1b();
  occluderBox_ = cv::Rect();
  return kept;
}

bool VisibilityStage::needsEdit() {
  const int k = 2 * slack() + 1;
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, {k, k});
  // Region the mesh does not reach, and mesh the region left.
  cv::dilate(meshMask_, scratch_, kernel);
  cv::bitwise_and(region_, ~scratch_, grown_);
  if (cv::countNonZero(grown_) > options_.editPixels) return true;
  cv::dilate(region_, scratch_, kernel);
  cv::bitwise_and(meshMask_, ~scratch_, grown_);
  return cv::countNonZero(grown_) > options_.editPixels;
}

Status VisibilityStage::update(const FrameView& frame, Mesh& mesh,
                               std::vector<cv::Point2f>& positions, VisibilityReport& report) {
  report = VisibilityReport();
  if (!ready_) return Status::error("visibility: no colour model");
  TrimapOptions trimapOptions;
  trimapOptions.scale = options_.trimapScale;
  trimapOptions.boxSlack = 2 * options_.trimapScale;
  Status st = trimap_.build(positions, mesh.triangles, {frame.width, frame.height}, trimapOptions);
  if (!st) return st;
  st = FrameColour::crop(frame, trimap_.box, colour_);
  if (!st) return st;
  BandCutReport cut;
  st = cut_.solve(trimap_, colour_, trimap_.box.tl(), region_, cut);
  if (!st) return st;
  report.bandPixels = cut.bandPixels;
  report.cutUs = cut.us;
  keepAttached();

  rasterizeMesh(mesh, positions);
  report.occluderPixels = keepOccluded();
  const double meshPixels = cv::countNonZero(meshMask_);
  const double cutPixels = cv::countNonZero(region_);
  if (std::abs(cutPixels - meshPixels) > options_.maxAreaChange * meshPixels) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "visibility: the cut differs from the tracked mesh by %.0f%% of its area; "
                  "not used this frame",
                  100 * std::abs(cutPixels - meshPixels) / std::max(meshPixels, 1.0));
    return Status::error(text);
  }
  if (needsEdit()) {
    Mesh current = mesh;
    current.positions = positions;
    std::vector<cv::Point2f> keys = mesh.positions;
    MeshEditOptions editOptions;
    editOptions.spacing = options_.spacing;
    editOptions.appendDistance = slack();
    MeshEditReport edit;
    st = MeshEditor(editOptions).edit(region_, trimap_.box.tl(), current, keys, edit);
    // A failed edit keeps the tracked mesh; the cut still draws the outline this frame.
    if (st && edit.changed && !current.empty()) {
      positions = std::move(current.positions);
      current.positions = std::move(keys);
      mesh = std::move(current);
      report.edited = true;
      report.added = edit.added;
      report.removed = edit.removed;
      report.source = std::move(edit.source);
    }
  }
  st = feather_.apply(region_, coverage_);
  if (!st) return st;
  coverageBox_ = cv::boundingRect(coverage_) + trimap_.box.tl();
  return Status::success();
}

void VisibilityStage::applyCoverage(UvMap& map) const {
  if (map.empty()) return;
  map.coverage.setTo(0);
  const cv::Rect common = map.box & trimap_.box;
  if (common.empty() || coverage_.size() != trimap_.box.size()) return;
  coverage_(common - trimap_.box.tl()).copyTo(map.coverage(common - map.box.tl()));
}

}  // namespace retexture
