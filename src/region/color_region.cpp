// SPDX-License-Identifier: GPL-3.0-or-later
// ColorRegion: chroma key (BT.601 Cb/Cr distance) to the key colour, cleaned of specks.
#include "region/color_region.hpp"

#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "region/region_mask.hpp"

namespace retexture {
namespace {

std::string colorText(ColorRgb c) {
  char text[8];
  std::snprintf(text, sizeof text, "#%02X%02X%02X", c.r, c.g, c.b);
  return text;
}

}  // namespace

Status ColorRegion::select(const cv::Mat3b& bgr, ColorRgb color, int tolerance, cv::Mat1b& region,
                           std::string* warning) {
  if (bgr.empty()) return Status::error("colour key needs a key frame, got an empty image");
  try {
    // Convert the key colour with the same routine so both sides use identical rounding.
    const cv::Mat3b key(1, 1, cv::Vec3b(color.b, color.g, color.r));
    cv::Mat3b keyYcc, ycc;
    cv::cvtColor(key, keyYcc, cv::COLOR_BGR2YCrCb);
    cv::cvtColor(bgr, ycc, cv::COLOR_BGR2YCrCb);
    const int keyCr = keyYcc(0, 0)[1], keyCb = keyYcc(0, 0)[2];
    const int limit = std::max(tolerance, 0) * std::max(tolerance, 0);

    region.create(bgr.size());
    for (int y = 0; y < ycc.rows; ++y) {
      const cv::Vec3b* in = ycc[y];
      uint8_t* out = region[y];
      for (int x = 0; x < ycc.cols; ++x) {
        const int dcr = in[x][1] - keyCr, dcb = in[x][2] - keyCb;
        out[x] = dcr * dcr + dcb * dcb <= limit ? 255 : 0;
      }
    }
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {7, 7});
    cv::morphologyEx(region, region, cv::MORPH_CLOSE, kernel);
    const PartsKept parts = RegionMask::keepParts(region, kRule);
    if (parts.area == 0) {
      return Status::error("no region of colour " + colorText(color) + " (tolerance " +
                           std::to_string(tolerance) + ") in the key frame");
    }
    RegionMask::addWarning(warning, parts.warning(kRule));
    return Status::success();
  } catch (const cv::Exception& e) {
    return Status::error("colour key " + colorText(color) + " failed: " + e.what());
  }
}

}  // namespace retexture
