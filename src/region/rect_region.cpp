// SPDX-License-Identifier: GPL-3.0-or-later
// RectRegion: GrabCut foreground inside a user rectangle, cleaned to one component.
#include "region/rect_region.hpp"

#include <opencv2/imgproc.hpp>

#include "region/region_mask.hpp"

namespace retexture {
namespace {

std::string rectText(const RectI& r) {
  return std::to_string(r.x) + "," + std::to_string(r.y) + "," + std::to_string(r.width) + "," +
         std::to_string(r.height);
}

}  // namespace

Status RectRegion::select(const cv::Mat3b& bgr, const RectI& rect, cv::Mat1b& region) {
  if (bgr.empty()) return Status::error("GrabCut needs a key frame, got an empty image");
  const cv::Rect frame(0, 0, bgr.cols, bgr.rows);
  const cv::Rect inside = cv::Rect(rect.x, rect.y, rect.width, rect.height) & frame;
  if (inside.width < 8 || inside.height < 8) {
    return Status::error("region rect " + rectText(rect) + " is outside the " +
                         std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
                         " frame or smaller than 8x8 inside it");
  }
  try {
    // GrabCut only needs some background around the rect: work on a crop for speed.
    const int mx = std::max(8, inside.width / 5), my = std::max(8, inside.height / 5);
    const cv::Rect crop =
        cv::Rect(inside.x - mx, inside.y - my, inside.width + 2 * mx, inside.height + 2 * my) &
        frame;
    cv::Rect local = inside - crop.tl();
    // A rect covering the whole crop leaves GrabCut no background sample: keep a thin frame.
    if (local.size() == crop.size()) local = cv::Rect(2, 2, local.width - 4, local.height - 4);

    cv::Mat labels, bgdModel, fgdModel;
    cv::grabCut(bgr(crop), labels, local, bgdModel, fgdModel, 5, cv::GC_INIT_WITH_RECT);
    cv::Mat1b fg = (labels == cv::GC_FGD) | (labels == cv::GC_PR_FGD);
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5});
    cv::morphologyEx(fg, fg, cv::MORPH_OPEN, kernel);
    cv::morphologyEx(fg, fg, cv::MORPH_CLOSE, kernel);

    region = cv::Mat1b::zeros(bgr.size());
    fg.copyTo(region(crop));
    if (RegionMask::keepLargestComponent(region) == 0)
      return Status::error("GrabCut found no region in rect " + rectText(rect));
    return Status::success();
  } catch (const cv::Exception& e) {
    return Status::error("GrabCut failed in rect " + rectText(rect) + ": " + e.what());
  }
}

}  // namespace retexture
