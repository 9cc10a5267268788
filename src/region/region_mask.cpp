// SPDX-License-Identifier: GPL-3.0-or-later
// RegionMask: reads a mask file and turns it into the key frame's region (every part but specks).
#include "region/region_mask.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace retexture {
namespace {

std::string sizeText(cv::Size s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

}  // namespace

Status RegionMask::load(const std::string& path, cv::Mat1b& raw) {
  try {
    // Checked first so a wrong path is our error alone, without OpenCV's log line.
    if (!std::ifstream(path))
      return Status::error("cannot read region mask '" + path + "'", StatusCode::NotFound);
    // ANYDEPTH so that a 16-bit mask with small values is not truncated to 0 by the 8-bit scale.
    cv::Mat image = cv::imread(path, cv::IMREAD_GRAYSCALE | cv::IMREAD_ANYDEPTH);
    if (image.empty()) return Status::error("cannot read region mask '" + path + "'");
    if (image.depth() == CV_8U) {
      raw = image;
    } else {
      raw = image != 0;  // keeps the "non-zero = region" meaning for any depth
    }
    return Status::success();
  } catch (const cv::Exception& e) {
    return Status::error("cannot read region mask '" + path + "': " + e.what());
  }
}

Status RegionMask::prepare(const cv::Mat1b& raw, cv::Size frameSize, bool scaleIfMismatched,
                           cv::Mat1b& region, std::string* warning) {
  if (raw.empty()) return Status::error("region mask is empty (no pixel)");
  try {
    cv::Mat1b sized = raw;
    if (raw.size() != frameSize) {
      const std::string sizes =
          "region mask is " + sizeText(raw.size()) + " but the frame is " + sizeText(frameSize);
      if (!scaleIfMismatched) return Status::error(sizes);
      cv::resize(raw, sized, frameSize, 0, 0, cv::INTER_NEAREST);
      addWarning(warning, sizes + "; scaled the mask (nearest neighbour)");
    }
    region = sized != 0;
    const PartsKept parts = keepParts(region, kMaskRule);
    if (parts.area == 0) return Status::error("region mask is empty (no non-zero pixel)");
    addWarning(warning, parts.warning(kMaskRule));
    return Status::success();
  } catch (const cv::Exception& e) {
    return Status::error(std::string("cannot prepare region mask: ") + e.what());
  }
}

PartsKept RegionMask::keepParts(cv::Mat1b& mask, const PartRule& rule) {
  cv::Mat1i labels, stats;
  cv::Mat1d centroids;
  const int count =
      cv::connectedComponentsWithStats(mask != 0, labels, stats, centroids, 8, CV_32S);
  int largest = 0;
  for (int label = 1; label < count; ++label)
    largest = std::max(largest, stats(label, cv::CC_STAT_AREA));
  const double least = std::max<double>(rule.minArea, rule.minShare * largest);
  std::vector<uint8_t> keep(std::max(count, 1), 0);
  PartsKept out;
  for (int label = 1; label < count; ++label) {
    const int area = stats(label, cv::CC_STAT_AREA);
    keep[label] = area == largest || area >= least ? 255 : 0;
    (keep[label] ? out.area : out.droppedArea) += area;
    ++(keep[label] ? out.kept : out.dropped);
  }
  if (out.dropped == 0) {
    if (count <= 1)
      mask.setTo(0);
    else
      cv::compare(labels, 0, mask, cv::CMP_NE);  // in place: mask may be a view into a frame
    return out;
  }
  for (int y = 0; y < mask.rows; ++y) {
    const int* label = labels[y];
    uint8_t* m = mask[y];
    for (int x = 0; x < mask.cols; ++x) m[x] = keep[label[x]];
  }
  return out;
}

std::string PartsKept::warning(const PartRule& rule) const {
  if (dropped == 0) return std::string();
  char text[200];
  std::snprintf(text, sizeof text,
                "region: kept %d part%s (%d px), dropped %d speck%s (%d px) under %d px or %.0f%% "
                "of the largest part",
                kept, kept == 1 ? "" : "s", area, dropped, dropped == 1 ? "" : "s", droppedArea,
                rule.minArea, 100.0 * rule.minShare);
  return text;
}

void RegionMask::addWarning(std::string* warning, const std::string& text) {
  if (!warning || text.empty()) return;
  *warning += (warning->empty() ? "" : "; ") + text;
}

}  // namespace retexture
