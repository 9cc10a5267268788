// SPDX-License-Identifier: GPL-3.0-or-later
// RegionMask: reads a mask file and turns it into the key frame's single-component region.
#include "region/region_mask.hpp"

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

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
      if (warning) *warning = sizes + "; scaled the mask (nearest neighbour)";
    }
    region = sized != 0;
    if (keepLargestComponent(region) == 0)
      return Status::error("region mask is empty (no non-zero pixel)");
    return Status::success();
  } catch (const cv::Exception& e) {
    return Status::error(std::string("cannot prepare region mask: ") + e.what());
  }
}

int RegionMask::keepLargestComponent(cv::Mat1b& mask) {
  cv::Mat1i labels, stats;
  cv::Mat1d centroids;
  const int count =
      cv::connectedComponentsWithStats(mask != 0, labels, stats, centroids, 8, CV_32S);
  int best = 0, bestArea = 0;
  for (int label = 1; label < count; ++label) {
    const int area = stats(label, cv::CC_STAT_AREA);
    if (area > bestArea) {
      best = label;
      bestArea = area;
    }
  }
  if (bestArea == 0) {
    mask.setTo(0);
    return 0;
  }
  cv::compare(labels, best, mask, cv::CMP_EQ);  // in place: mask may be a view into a frame
  return bestArea;
}

}  // namespace retexture
