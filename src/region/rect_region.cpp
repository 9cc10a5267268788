// SPDX-License-Identifier: GPL-3.0-or-later
// RectRegion: GrabCut foreground inside a user rectangle, cleaned of specks.
#include "region/rect_region.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "region/pinned_rng.hpp"
#include "region/region_mask.hpp"

namespace retexture {
namespace {

std::string rectText(const RectI& r) {
  return std::to_string(r.x) + "," + std::to_string(r.y) + "," + std::to_string(r.width) + "," +
         std::to_string(r.height);
}

}  // namespace

Status RectRegion::select(const cv::Mat3b& bgr, const RectI& rect, cv::Mat1b& region,
                          std::string* warning) {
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

    // GrabCut's max-flow grows badly with the pixel count on busy content (a checkerboard took
    // minutes at 640x480), so it runs on at most kMaxPixels and the mask is scaled back.
    constexpr double kMaxPixels = 60000.0;
    const double scale = std::min(1.0, std::sqrt(kMaxPixels / crop.area()));
    cv::Mat small = bgr(crop);
    cv::Rect smallRect = local;
    if (scale < 1.0) {
      cv::resize(bgr(crop), small, cv::Size(), scale, scale, cv::INTER_AREA);
      smallRect = cv::Rect(cvRound(local.x * scale), cvRound(local.y * scale),
                           cvRound(local.width * scale), cvRound(local.height * scale)) &
                  cv::Rect(1, 1, small.cols - 2, small.rows - 2);
    }
    cv::Mat labels, bgdModel, fgdModel;
    {
      const PinnedRng pinned;  // GrabCut's k-means: the same region whatever ran before
      cv::grabCut(small, labels, smallRect, bgdModel, fgdModel, 5, cv::GC_INIT_WITH_RECT);
    }
    cv::Mat1b fg = (labels == cv::GC_FGD) | (labels == cv::GC_PR_FGD);
    if (scale < 1.0) {
      cv::Mat1b up, inRect(crop.size(), uchar(0));
      cv::resize(fg, up, crop.size(), 0, 0, cv::INTER_LINEAR);
      inRect(local).setTo(255);
      fg = (up > 127) & inRect;
    }
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5});
    cv::morphologyEx(fg, fg, cv::MORPH_OPEN, kernel);
    cv::morphologyEx(fg, fg, cv::MORPH_CLOSE, kernel);

    region = cv::Mat1b::zeros(bgr.size());
    fg.copyTo(region(crop));
    const PartsKept parts = RegionMask::keepParts(region, kRule);
    if (parts.area == 0) return Status::error("GrabCut found no region in rect " + rectText(rect));
    RegionMask::addWarning(warning, parts.warning(kRule));
    return Status::success();
  } catch (const cv::Exception& e) {
    return Status::error("GrabCut failed in rect " + rectText(rect) + ": " + e.what());
  }
}

}  // namespace retexture
