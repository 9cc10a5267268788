// SPDX-License-Identifier: GPL-3.0-or-later
// VisibilityStage: per frame trimap -> band cut -> mesh edit -> feathered coverage (Guo et al.,
// Fig. 4).
#include "visibility/visibility_stage.hpp"

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "mesh/triangle_raster.hpp"
#include "render/frame_buffer.hpp"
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
  meshKnown_ = false;
  keyNextId_ = -1;
  visible_.reset({});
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
  LocalModelsOptions localOptions;
  localOptions.window = options_.window;
  st = local_.learn(colour_, box.tl(), region(box), localOptions, &model_);
  if (!st) return st;
  // Windows whose colours do not separate follow the tracked shape on their own; without
  // windows the global model must separate, or the stage stays off.
  if (local_.empty()) st = separable(region(box), band);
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

void VisibilityStage::rasterizeMesh(const std::vector<cv::Vec3i>& triangles,
                                    const std::vector<cv::Point2f>& positions) {
  const cv::Rect& box = trimap_.box;
  meshMask_ = FrameBuffer::viewOf(meshBuffer_, box.size());  // the box moves every frame
  meshMask_.setTo(0);
  for (const cv::Vec3i& t : triangles) {
    cv::Point2f p[3];
    for (int k = 0; k < 3; ++k) p[k] = positions[t[k]] - cv::Point2f(box.tl());
    TriangleRaster::fill(meshMask_, p, uchar(255));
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

int VisibilityStage::pixelsBeyond(const cv::Mat1b& what, const cv::Mat1b& from, int size) {
  // Views of kept buffers, and no ~Mat temporaries: each was a box-sized allocation per frame
  // (about 0.3 MB at 720p, so an mmap and its page faults). ISOLATED: the views' buffers hold
  // stale pixels beyond them, which the dilation must not read.
  scratch_ = FrameBuffer::viewOf(scratchBuffer_, from.size());
  grown_ = FrameBuffer::viewOf(grownBuffer_, from.size());
  cv::dilate(from, scratch_, cv::getStructuringElement(cv::MORPH_RECT, {size, size}), {-1, -1}, 1,
             cv::BORDER_CONSTANT | cv::BORDER_ISOLATED);
  cv::bitwise_not(scratch_, scratch_);
  cv::bitwise_and(what, scratch_, grown_);
  return cv::countNonZero(grown_);
}

bool VisibilityStage::needsEdit(const Mesh& mesh, const std::vector<cv::Point2f>& positions) {
  // Region that no triangle reaches, drawn or hidden, needs nodes. Key-frame mesh that the region
  // left is hidden, not deleted, and comes back with its own coordinates; only appended mesh
  // (extrapolated coordinates) that the region left goes.
  // Growth waits for about four triangles' worth of new region: the cut draws the outline either
  // way (the warp extrapolates the coordinates beyond the mesh), and one edit that appends a run
  // of nodes costs what one that appends a node does (720p: with 24 px the mesh was edited on most
  // frames, 7 ms each; webcam's visibility stage went from 11.7 to 5.3 ms, still-shirt's from 19.3
  // to 9.1, their IoU unchanged or better).
  const int growth = std::max(options_.editPixels, 2 * options_.spacing * options_.spacing);
  if (pixelsBeyond(region_, meshMask_, 2 * slack() + 1) > growth) return true;
  appended_.clear();
  for (const cv::Vec3i& t : mesh.triangles)
    if (mesh.ids[t[0]] >= keyNextId_ || mesh.ids[t[1]] >= keyNextId_ ||
        mesh.ids[t[2]] >= keyNextId_)
      appended_.push_back(t);
  if (appended_.empty()) return false;
  // Appended mesh goes once the region left it by half a spacing over half a triangle's area: on
  // a wobbling outline a slack of a few px made this fire nearly every frame (webcam at 720p: 151
  // of 165 frames, 7.4 ms each).
  rasterizeMesh(appended_, positions);
  const int reach = 2 * std::max(slack(), options_.spacing / 2) + 1;
  return pixelsBeyond(meshMask_, region_, reach) >
         std::max(options_.editPixels, options_.spacing * options_.spacing / 4);
}

void VisibilityStage::classify(const Mesh& mesh, const std::vector<cv::Point2f>& positions) {
  keyAreas_.resize(mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    keyAreas_[t] = Mesh::signedArea(mesh.positions, mesh.triangles[t]);
  visible_.update(region_, trimap_.box.tl(), positions, mesh.triangles, keyAreas_);
}

void VisibilityStage::editMesh(Mesh& mesh, std::vector<cv::Point2f>& positions,
                               VisibilityReport& report) {
  Mesh current = mesh;
  current.positions = positions;
  std::vector<cv::Point2f> keys = mesh.positions;
  MeshEditOptions editOptions;
  editOptions.spacing = options_.spacing;
  editOptions.appendDistance = slack();
  editOptions.keepAll = true;
  editOptions.keyIds = keyNextId_;
  MeshEditReport edit;
  const Status st = MeshEditor(editOptions).edit(region_, trimap_.box.tl(), current, keys, edit);
  // A failed edit keeps the tracked mesh; the cut still draws the outline this frame.
  if (!st || !edit.changed || current.empty()) return;
  const std::vector<cv::Vec3i> before = mesh.triangles;
  positions = std::move(current.positions);
  current.positions = std::move(keys);
  mesh = std::move(current);
  visible_.remap(before, mesh.triangles, edit.source);
  report.edited = true;
  report.added = edit.added;
  report.removed = edit.removed;
  report.source = std::move(edit.source);
}

Status VisibilityStage::update(const FrameView& frame, Mesh& mesh,
                               std::vector<cv::Point2f>& positions, VisibilityReport& report) {
  report = VisibilityReport();
  if (!ready_) return Status::error("visibility: no colour model");
  TrimapOptions trimapOptions;
  trimapOptions.scale = options_.trimapScale;
  trimapOptions.boxSlack = 2 * options_.trimapScale;
  if (!meshKnown_) visible_.reset(mesh.triangles);
  if (keyNextId_ < 0) keyNextId_ = mesh.nextId;  // the first update after a key frame
  meshKnown_ = true;
  // The band follows the outline of what is shown: an occluder's hole in the drawn mesh has its
  // own band, and hidden surface is T_B until the band reaches it again.
  const std::vector<cv::Vec3i>& drawn =
      visible_.drawn().empty() ? mesh.triangles : visible_.drawn();
  Status st = trimap_.build(positions, drawn, {frame.width, frame.height}, trimapOptions);
  if (!st) return st;
  st = FrameColour::crop(frame, trimap_.box, colour_);
  if (!st) return st;
  const cv::Mat1w* probability = nullptr;
  if (!local_.empty()) {
    // The shape prior is what was shown last frame (SnapCut's warped previous mask): hidden
    // surface behind an occluder must not pull the cut over the occluder.
    rasterizeMesh(drawn, positions);
    local_.place(mesh, positions);
    local_.probability(trimap_, positions, drawn, colour_, meshMask_, probability_);
    probability = &probability_;
    report.windows = static_cast<int>(local_.windows().size());
    report.separabilityMin = local_.separabilityMin();
    report.separabilityMean = local_.separabilityMean();
  }
  BandCutReport cut;
  st = cut_.solve(trimap_, colour_, trimap_.box.tl(), region_, cut, probability);
  if (!st) return st;
  report.bandPixels = cut.bandPixels;
  report.cutUs = cut.us;
  keepAttached();

  // Only growth is guarded: a cut smaller than the mesh merely hides triangles, which come back
  // when the cut covers them again, but a cut that floods beyond the whole mesh (drawn or hidden)
  // would grow it onto look-alike surroundings. Only without windows: with them, where the colours
  // do not separate, the shape prior already holds the cut to the tracked mesh (measured: with
  // windows the rule never changed a result on blazer and the lookalike scene).
  rasterizeMesh(mesh.triangles, positions);
  report.occluderPixels = keepOccluded();
  const double meshPixels = cv::countNonZero(meshMask_);
  const double cutPixels = cv::countNonZero(region_);
  if (local_.empty() && cutPixels - meshPixels > options_.maxAreaChange * meshPixels) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "visibility: the cut exceeds the tracked mesh by %.0f%% of its area; "
                  "not used this frame",
                  100 * (cutPixels - meshPixels) / std::max(meshPixels, 1.0));
    return Status::error(text);
  }
  if (needsEdit(mesh, positions)) editMesh(mesh, positions, report);
  classify(mesh, positions);
  report.hiddenNodes = visible_.hiddenNodeCount();
  return featherCoverage();
}

Status VisibilityStage::featherCoverage() {
  coverage_ = FrameBuffer::viewOf(coverageBuffer_, region_.size());
  const Status st = feather_.apply(region_, coverage_);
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
