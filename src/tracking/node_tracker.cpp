// SPDX-License-Identifier: GPL-3.0-or-later
// NodeTracker: pyramidal Lucas-Kanade on stored pyramids, with a forward-backward check.
#include "tracking/node_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "mesh/triangle_raster.hpp"
#include "render/frame_buffer.hpp"
#include "tracking/band_pass.hpp"

namespace retexture {
namespace {

// Whether a level's low-pass can be blurred one pyramid level down (pyrDown has variance 1 px^2)
// and brought back with pyrUp: 4x fewer pixels to blur. Only when the blur left to do there is
// wide (>= 1.9 px), since it must also remove what pyrDown aliased; deeper levels alias visibly.
bool blurBelow(double sigma) {
  return sigma * sigma - 1.0 >= 3.8 * 3.8;
}

}  // namespace

void NodeTracker::bandPass(int level, bool below, const cv::Rect& box, cv::Mat1b& band) {
  const cv::Mat1b image = raw_[level];
  const double sigma = options_.highPassSigma;
  if (!below) {
    low_ = FrameBuffer::viewOf(lowStore_, box.size());
    cv::GaussianBlur(image(box), low_, cv::Size(0, 0), sigma);  // reads the pixels around box
  } else {
    // Blur one level down on the box's footprint plus a margin for pyrUp's border, then bring it
    // back: pixel j of the result is pixel 2 * lower.x + j of this level.
    const cv::Mat1b next = raw_[level + 1];
    const int m = 4;
    const cv::Rect lower = cv::Rect(box.x / 2 - m, box.y / 2 - m, box.width / 2 + 2 * m + 1,
                                    box.height / 2 + 2 * m + 1) &
                           cv::Rect(cv::Point(), next.size());
    lowBelow_ = FrameBuffer::viewOf(lowBelowStore_, lower.size());
    cv::GaussianBlur(next(lower), lowBelow_, cv::Size(0, 0), std::sqrt(sigma * sigma - 1.0) / 2);
    low_ = FrameBuffer::viewOf(lowStore_, lowBelow_.size() * 2);
    cv::pyrUp(lowBelow_, low_, low_.size());
    low_ = low_(cv::Rect(box.tl() - 2 * lower.tl(), box.size()));
  }
  cv::Mat1b out = band(box);
  subtractLowPass(image(box), low_, out);
}

const cv::Mat1b& NodeTracker::baseOf(const cv::Mat1b& luma) {
  if (options_.baseLevel <= 0) return luma;
  base_.resize(options_.baseLevel);
  const cv::Mat1b* from = &luma;
  for (cv::Mat1b& level : base_) {
    cv::pyrDown(*from, level);
    from = &level;
  }
  return base_.back();
}

void NodeTracker::toBase(const std::vector<cv::Point2f>& in, std::vector<cv::Point2f>& out) const {
  const float s = baseScale();
  out.resize(in.size());
  // pyrDown's pixel i covers full-resolution pixels 2i - 1 .. 2i + 1: centres map by s exactly.
  for (size_t i = 0; i < in.size(); ++i) out[i] = in[i] * s;
}

cv::Mat1b NodeTracker::LevelBuffers::bandFor(cv::Size size, int window) {
  const cv::Size whole(size.width + 2 * window, size.height + 2 * window);
  if (padded.size() != whole) {
    padded.create(whole);
    padded.setTo(128);
    written = cv::Rect();
  }
  const cv::Mat1b band = padded(cv::Rect(window, window, size.width, size.height));
  if (!written.empty()) band(written).setTo(128);  // flat again outside this frame's box
  return band;
}

void NodeTracker::pushFrame(const cv::Mat1b& frameLuma) {
  const cv::Mat1b& luma = baseOf(frameLuma);
  std::swap(previous_, current_);
  current_.clear();  // headers of two frames ago: its buffers, in sets_[set_ ^ 1], are reused
  set_ ^= 1;
  saved_ = 0;
  const cv::Size window(options_.window, options_.window);
  const double sigma = options_.highPassSigma;
  box_ = cv::Rect(cv::Point(), luma.size());
  if (sigma <= 0.0) {
    // Level 0 is copied into the pyramid's own buffer: the caller may reuse the frame's.
    cv::buildOpticalFlowPyramid(luma, plain_[set_], window, options_.levels, true,
                                cv::BORDER_REFLECT_101, cv::BORDER_CONSTANT, false);
    current_ = plain_[set_];
    return;
  }
  // A band-pass pyramid: every level minus its own low-pass (sigma in that level's px), so each
  // level keeps the detail of its scale and loses the shading. Only the box around the last
  // tracked nodes is filtered; the rest is flat (128), which LK never reaches.
  const bool below = blurBelow(sigma);
  cv::buildPyramid(luma, raw_, options_.levels + (below ? 1 : 0));
  const cv::Rect frame(cv::Point(), luma.size());
  cv::Rect box = roi_ & frame;
  if (box.area() * 10 >= frame.area() * 9 || box.empty()) box = frame;
  box_ = box;
  std::vector<LevelBuffers>& store = sets_[set_];
  store.resize(static_cast<size_t>(options_.levels) + 1);
  for (int level = 0; level <= options_.levels; ++level) {
    const cv::Mat& image = raw_[level];
    if (image.cols <= window.width || image.rows <= window.height) break;
    const int f = 1 << level;
    const cv::Rect levelBox =
        cv::Rect(box.x / f, box.y / f, (box.width + f - 1) / f + 1, (box.height + f - 1) / f + 1) &
        cv::Rect(cv::Point(), image.size());
    // The band is written into the padded image LK reads, which OpenCV then takes as it is.
    LevelBuffers& b = store[static_cast<size_t>(level)];
    cv::Mat1b band = b.bandFor(image.size(), options_.window);
    b.written = box == frame ? cv::Rect(cv::Point(), image.size()) : levelBox;
    bandPass(level, below, b.written, band);
    // The pad as OpenCV's own copy would have it (the band reflected), built in place: the
    // band is a view of the padded image, so the border must not be read from it (ISOLATED).
    const int w = options_.window;
    cv::copyMakeBorder(band, b.padded, w, w, w, w, cv::BORDER_REFLECT_101 | cv::BORDER_ISOLATED);
    one_.assign({band, b.deriv});
    cv::buildOpticalFlowPyramid(band, one_, window, 0, true, cv::BORDER_REFLECT_101,
                                cv::BORDER_CONSTANT, true);
    b.deriv = one_[1];
    current_.push_back(one_[0]);
    current_.push_back(one_[1]);
  }
}

void NodeTracker::reserve() {
  // The set the next frame fills, laid out as the current one and touched here: its pages are
  // then not faulted in on the streaming thread (14 ms at 720p in the first tracked frame).
  const std::vector<LevelBuffers>& from = sets_[set_];
  std::vector<LevelBuffers>& to = sets_[set_ ^ 1];
  to.resize(from.size());
  for (size_t i = 0; i < from.size(); ++i) {
    if (from[i].padded.empty()) continue;
    to[i].bandFor(from[i].padded.size() - cv::Size(2, 2) * options_.window, options_.window);
    if (from[i].deriv.empty()) continue;
    cv::Size whole;
    cv::Point offset;
    from[i].deriv.locateROI(whole, offset);
    cv::Mat padded(whole, from[i].deriv.type(), cv::Scalar::all(0));
    to[i].deriv = padded(cv::Rect(offset, from[i].deriv.size()));
  }
}

void NodeTracker::restrictTo(const std::vector<cv::Point2f>& positions,
                             const std::vector<cv::Vec3i>& triangles) {
  if (options_.baseLevel <= 0) return restrictBase(positions, triangles);
  toBase(positions, scaled_);
  restrictBase(scaled_, triangles);
}

void NodeTracker::restrictBase(const std::vector<cv::Point2f>& positions,
                               const std::vector<cv::Vec3i>& triangles) {
  if (current_.empty() || positions.empty()) return;
  // The engine restricts again at the end of a frame whose mesh an edit already restricted to.
  if (saved_ > 0 && positions == restrictedPositions_ && triangles == restrictedTriangles_) return;
  restrictedPositions_ = positions;
  restrictedTriangles_ = triangles;
  const int levels = static_cast<int>(current_.size() / 2);
  const cv::Rect frame(cv::Point(), current_[0].size());
  // Derivatives are zero already outside the band-passed box but for a 1 px rim: work on that box
  // with a margin, aligned to the coarsest level so that each level's part is one resize away.
  const int a = 1 << (levels - 1), m = 2 * a;
  const int x0 = std::max(0, (box_.x - m) / a * a), y0 = std::max(0, (box_.y - m) / a * a);
  const int x1 = (box_.br().x + m + a - 1) / a * a, y1 = (box_.br().y + m + a - 1) / a * a;
  const cv::Rect box = cv::Rect(x0, y0, x1 - x0, y1 - y0) & frame;
  region_ = FrameBuffer::viewOf(regionStore_, box.size());
  region_.setTo(0);
  cv::Point2f corners[3];
  const cv::Point2f origin(box.tl());
  for (const cv::Vec3i& t : triangles) {
    // The pixels the texture's warp draws for the same triangles.
    for (int k = 0; k < 3; ++k) corners[k] = positions[t[k]] - origin;
    TriangleRaster::fill(region_, corners, uchar(255));
  }
  for (int level = 0; level < levels; ++level) {
    cv::Mat deriv = current_[2 * level + 1];
    const int f = 1 << level;
    const cv::Rect part =
        cv::Rect(box.x / f, box.y / f, (box.width + f - 1) / f, (box.height + f - 1) / f) &
        cv::Rect(cv::Point(), deriv.size());
    if (part.empty()) continue;
    if (level == 0) {
      regionLevel_ = region_(cv::Rect(cv::Point(), part.size()));
    } else {
      regionLevel_ = FrameBuffer::viewOf(regionLevelStore_, part.size());
      cv::resize(region_, regionLevel_, part.size(), 0, 0, cv::INTER_AREA);
    }
    outside_ = FrameBuffer::viewOf(outsideStore_, part.size());
    cv::compare(regionLevel_, 0, outside_, cv::CMP_EQ);
    // The pyramid owns these buffers: writing the view changes what LK reads. The first
    // restriction keeps the originals, so that a later one (a grown mesh) can start over.
    cv::Mat view = deriv(part);
    if (unrestricted_.size() <= static_cast<size_t>(level)) unrestricted_.resize(level + 1);
    cv::Mat kept = FrameBuffer::viewOf(unrestricted_[level], part.size(), view.type());
    if (saved_ <= level) {
      view.copyTo(kept);
      saved_ = level + 1;
    } else {
      kept.copyTo(view);
    }
    view.setTo(cv::Scalar::all(0), outside_);
  }
}

void NodeTracker::aroundNodes(const std::vector<cv::Point2f>& positions) {
  // Next frame's band-pass box: where these nodes are, plus what LK may travel and its window.
  const int margin = options_.window + 32;
  const cv::Rect r = cv::boundingRect(positions);
  roi_ = cv::Rect(r.x - margin, r.y - margin, r.width + 2 * margin, r.height + 2 * margin);
}

void NodeTracker::reset() {
  saved_ = 0;  // the buffers stay, for the frames to come
  previous_.clear();
  current_.clear();
  roi_ = cv::Rect();
}

std::vector<uint8_t> NodeTracker::trackable(const std::vector<cv::Point2f>& points) {
  std::vector<uint8_t> status(points.size(), 0);
  if (current_.empty() || points.empty()) return status;
  toBase(points, scaled_);
  found_ = scaled_;
  const cv::Size window(options_.window, options_.window);
  cv::calcOpticalFlowPyrLK(
      current_, current_, scaled_, found_, status, errors_, window, options_.levels,
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 5, 0.1),
      cv::OPTFLOW_USE_INITIAL_FLOW);
  return status;
}

void NodeTracker::track(const std::vector<cv::Point2f>& previous, TrackResult& result,
                        const std::vector<cv::Vec3i>* triangles,
                        const std::vector<cv::Point2f>* guess) {
  const size_t n = previous.size();
  const bool guessed = guess && guess->size() == n;
  result.positions = guessed ? *guess : previous;  // the initial guess
  result.good.assign(n, 0);
  result.fbError.assign(n, 1e9f);
  result.goodCount = 0;
  if (!canTrack() || n == 0) return;

  toBase(previous, scaled_);
  if (guessed)
    toBase(*guess, found_);
  else
    found_ = scaled_;
  const cv::Size window(options_.window, options_.window);
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 0.03);
  cv::calcOpticalFlowPyrLK(previous_, current_, scaled_, found_, statusForward_, errors_, window,
                           options_.levels, criteria, cv::OPTFLOW_USE_INITIAL_FLOW);
  if (triangles) {
    // Points LK lost keep their old place, so that their triangles stay where the mesh was.
    masked_ = found_;
    for (size_t i = 0; i < n; ++i)
      if (!statusForward_[i]) masked_[i] = scaled_[i];
    restrictBase(masked_, *triangles);
  }
  back_ = scaled_;
  cv::calcOpticalFlowPyrLK(current_, previous_, found_, back_, statusBackward_, errors_, window,
                           options_.levels, criteria, cv::OPTFLOW_USE_INITIAL_FLOW);
  aroundNodes(found_);
  const float limit = static_cast<float>(options_.fbThreshold);
  const float f = static_cast<float>(1 << std::max(0, options_.baseLevel));
  for (size_t i = 0; i < n; ++i) {
    result.positions[i] = found_[i] * f;
    if (!statusForward_[i] || !statusBackward_[i]) continue;
    const cv::Point2f d = back_[i] - scaled_[i];
    const float error = std::sqrt(d.dot(d));
    result.fbError[i] = error * f;
    if (error <= limit) {
      result.good[i] = 1;
      ++result.goodCount;
    }
  }
}

}  // namespace retexture
