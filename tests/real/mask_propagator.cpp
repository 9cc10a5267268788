// SPDX-License-Identifier: GPL-3.0-or-later
// MaskPropagator: flow-warped trimap, GrabCut on the mask's box, the spec's edits as hard labels.
#include "mask_propagator.hpp"

#include <opencv2/imgproc.hpp>

namespace retexture::real {

namespace {
cv::Mat1b disc(int r) {
  return cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * r + 1, 2 * r + 1});
}

cv::Mat1b grey(const cv::Mat3b& bgr) {
  cv::Mat1b g;
  cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
  return g;
}
}  // namespace

MaskPropagator::MaskPropagator(const MaskSpec& spec)
    : spec_(spec), flow_(cv::DISOpticalFlow::create(cv::DISOpticalFlow::PRESET_MEDIUM)) {}

cv::Mat1b MaskPropagator::next(const cv::Mat3b& frame, int index, double s, cv::Mat1b& occluder) {
  const cv::Mat1b fg = spec_.filled(MaskEdit::Fg, index, frame.size(), s);
  const cv::Mat1b bg = spec_.filled(MaskEdit::Bg, index, frame.size(), s);
  occluder = spec_.filled(MaskEdit::Occ, index, frame.size(), s);
  cv::Mat1b trimap;
  if (index == 0 || previous_.empty()) {
    trimap = cv::Mat1b(frame.size(), cv::GC_BGD);
    const cv::Rect r(cvRound(spec_.rect.x * s), cvRound(spec_.rect.y * s),
                     cvRound(spec_.rect.width * s), cvRound(spec_.rect.height * s));
    trimap(r & cv::Rect({}, frame.size())).setTo(cv::GC_PR_FGD);
  } else {
    const cv::Mat1b moved = warped(frame);
    cv::Mat1b inner, outer;
    cv::erode(moved, inner, disc(spec_.band));
    // The flow tears where an occluder crosses: the unmoved mask keeps those pixels in the band.
    cv::dilate(moved | previous_, outer, disc(spec_.band));
    trimap = cv::Mat1b(frame.size(), cv::GC_BGD);
    trimap.setTo(cv::GC_PR_BGD, outer);
    trimap.setTo(cv::GC_PR_FGD, moved);
    trimap.setTo(cv::GC_FGD, inner);
  }
  trimap.setTo(cv::GC_FGD, fg);
  trimap.setTo(cv::GC_BGD, bg | occluder);
  cv::Mat1b mask = tidy(cut(frame, trimap));
  mask.setTo(255, fg);
  mask.setTo(0, bg | occluder);
  if (spec_.holeRadius > 0) {
    cv::Mat1b closed;
    cv::morphologyEx(mask, closed, cv::MORPH_CLOSE, disc(spec_.holeRadius));
    occluder |= closed & ~mask;
  }
  if (spec_.hull && cv::countNonZero(mask) > 0) {
    std::vector<cv::Point> points, hull;
    cv::findNonZero(mask, points);
    cv::convexHull(points, hull);
    cv::Mat1b inside = cv::Mat1b::zeros(mask.size());
    cv::fillConvexPoly(inside, hull, 255);
    occluder |= inside & ~mask;
  }
  occluder = dropSpecks(occluder, cv::countNonZero(mask) / 100 + 25);
  previous_ = mask;
  previousFrame_ = frame.clone();
  return mask;
}

cv::Mat1b MaskPropagator::warped(const cv::Mat3b& frame) const {
  // Flow from this frame back to the previous one: each pixel looks up where it was.
  cv::Mat2f f;
  flow_->calc(grey(frame), grey(previousFrame_), f);
  cv::Mat2f map(f.size());
  for (int y = 0; y < f.rows; ++y)
    for (int x = 0; x < f.cols; ++x) map(y, x) = f(y, x) + cv::Vec2f(float(x), float(y));
  cv::Mat1b moved;
  cv::remap(previous_, moved, map, cv::noArray(), cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0);
  return moved;
}

cv::Mat1b MaskPropagator::cut(const cv::Mat3b& frame, cv::Mat1b trimap) {
  cv::Mat1b maybe = trimap != cv::GC_BGD;
  if (cv::countNonZero(maybe) == 0) return cv::Mat1b::zeros(frame.size());
  // The background model needs a fair sample of the surroundings, not just a thin ring.
  cv::Rect box = cv::boundingRect(maybe);
  const int pad = std::max(2 * spec_.band, std::max(box.width, box.height) / 2);
  box = cv::Rect(box.x - pad, box.y - pad, box.width + 2 * pad, box.height + 2 * pad) &
        cv::Rect({}, frame.size());
  cv::Mat1b sub = trimap(box).clone();
  cv::Mat bgdModel, fgdModel;
  try {
    if (keyModel_.empty() || spec_.relearn) {
      cv::grabCut(frame(box), sub, cv::Rect(), bgdModel, fgdModel, 5, cv::GC_INIT_WITH_MASK);
      if (keyModel_.empty()) keyModel_ = fgdModel.clone();
    } else {
      // The surroundings change (camera, occluders): learn them from this frame's trimap; the
      // surface keeps its key-frame colours, so the cut cannot drift onto a look-alike.
      cv::Mat1b learn = sub.clone();
      cv::grabCut(frame(box), learn, cv::Rect(), bgdModel, fgdModel, 1, cv::GC_INIT_WITH_MASK);
      fgdModel = keyModel_.clone();
      cv::grabCut(frame(box), sub, cv::Rect(), bgdModel, fgdModel, 1, cv::GC_EVAL_FREEZE_MODEL);
    }
  } catch (const cv::Exception&) {
    // Too few samples of one side for its GMM: keep the trimap's own guess.
  }
  cv::Mat1b out = cv::Mat1b::zeros(frame.size());
  out(box).setTo(255, (sub == cv::GC_FGD) | (sub == cv::GC_PR_FGD));
  return out;
}

cv::Mat1b MaskPropagator::dropSpecks(const cv::Mat1b& mask, int minArea) {
  // Slivers along the outline are the cut's noise, not something in front of the surface.
  cv::Mat1i labels;
  cv::Mat stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8);
  cv::Mat1b out = cv::Mat1b::zeros(mask.size());
  for (int i = 1; i < n; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) >= minArea) out.setTo(255, labels == i);
  return out;
}

cv::Mat1b MaskPropagator::tidy(const cv::Mat1b& mask) {
  // Keep the large pieces (an occluder may split the surface), fill the small holes of the cut.
  cv::Mat1i labels;
  cv::Mat stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8);
  int largest = 0;
  for (int i = 1; i < n; ++i) largest = std::max(largest, stats.at<int>(i, cv::CC_STAT_AREA));
  cv::Mat1b out = cv::Mat1b::zeros(mask.size());
  for (int i = 1; i < n; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) >= largest / 10) out.setTo(255, labels == i);
  cv::Mat1b inverse = ~out;
  const int holes = cv::connectedComponentsWithStats(inverse, labels, stats, centroids, 4);
  for (int i = 1; i < holes; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) < largest / 200 + 4) out.setTo(255, labels == i);
  return out;
}

}  // namespace retexture::real
