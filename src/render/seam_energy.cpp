// SPDX-License-Identifier: GPL-3.0-or-later
// SeamEnergy: squared colour steps across patch borders and across the swatch.
#include "render/seam_energy.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace retexture {
namespace {

double step(const cv::Vec3b& a, const cv::Vec3b& b) {
  const double d0 = double(a[0]) - b[0], d1 = double(a[1]) - b[1], d2 = double(a[2]) - b[2];
  return d0 * d0 + d1 * d1 + d2 * d2;
}

// Calls f(p, q) for every right and down neighbour pair, wrapping at the edges if asked.
template <class F>
void forPairs(cv::Size size, bool wrap, F&& f) {
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const cv::Point p(x, y);
      if (x + 1 < size.width || wrap) f(p, cv::Point((x + 1) % size.width, y));
      if (y + 1 < size.height || wrap) f(p, cv::Point(x, (y + 1) % size.height));
    }
  }
}

}  // namespace

double SeamEnergy::meanGradientEnergy(const cv::Mat3b& image, bool wrap) {
  double sum = 0.0;
  int64_t count = 0;
  forPairs(image.size(), wrap, [&](cv::Point p, cv::Point q) {
    sum += step(image(p), image(q));
    ++count;
  });
  return count ? sum / double(count) : 0.0;
}

SeamEnergyReport SeamEnergy::measure(const cv::Mat3b& texture, const cv::Mat1i& patches,
                                     const cv::Mat3b& swatch, bool wrap, int band) {
  SeamEnergyReport r;
  if (texture.empty() || patches.size() != texture.size()) return r;
  double sum = 0.0;
  int64_t count = 0;
  forPairs(texture.size(), wrap, [&](cv::Point p, cv::Point q) {
    if (patches(p) == patches(q)) return;
    sum += step(texture(p), texture(q));
    ++count;
  });
  r.seamPairs = static_cast<int>(count);
  r.seam = count ? sum / double(count) : 0.0;
  r.swatch = meanGradientEnergy(swatch, false);
  r.ratio = r.swatch > 0.0 ? r.seam / r.swatch : 0.0;
  // The band: seam pixels dilated by `band` (wrapping like the texture).
  cv::Mat1b seams(texture.size(), uchar(0));
  forPairs(texture.size(), wrap, [&](cv::Point p, cv::Point q) {
    if (patches(p) != patches(q)) seams(p) = seams(q) = 255;
  });
  const int b = std::max(band, 0);
  cv::Mat1b padded, wide;
  cv::copyMakeBorder(seams, padded, b, b, b, b, wrap ? cv::BORDER_WRAP : cv::BORDER_CONSTANT, 0);
  cv::dilate(padded, wide, cv::getStructuringElement(cv::MORPH_RECT, {2 * b + 1, 2 * b + 1}));
  const cv::Mat1b near = wide(cv::Rect(b, b, texture.cols, texture.rows));
  double bandSum = 0.0;
  int64_t bandCount = 0;
  forPairs(texture.size(), wrap, [&](cv::Point p, cv::Point q) {
    if (!near(p) && !near(q)) return;
    bandSum += step(texture(p), texture(q));
    ++bandCount;
  });
  if (bandCount && r.swatch > 0.0) r.bandRatio = bandSum / double(bandCount) / r.swatch;
  return r;
}

}  // namespace retexture
