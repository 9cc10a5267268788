// SPDX-License-Identifier: GPL-3.0-or-later
// OverlapMatcher: SSD = corr(I^2, M) - 2 corr(I, M T) + sum(M T^2), correlations by DFT.
#include "render/overlap_matcher.hpp"

#include <opencv2/imgproc.hpp>

namespace retexture {

void OverlapMatcher::setSwatch(const cv::Mat3b& swatch, int side) {
  side_ = side;
  swatch_ = swatch.size();
  lastMask_.release();
  // Circular correlation is exact for every place the template fits: no padding beyond S.
  dft_ = cv::Size(cv::getOptimalDFTSize(swatch.cols), cv::getOptimalDFTSize(swatch.rows));
  cv::Mat1f planes[3], squares(swatch.size(), 0.f);
  cv::Mat3f f;
  swatch.convertTo(f, CV_32F);
  cv::split(f, planes);
  for (int c = 0; c < 3; ++c) {
    squares += planes[c].mul(planes[c]);
    cv::Mat1f padded(dft_, 0.f);
    planes[c].copyTo(padded(cv::Rect(cv::Point(), swatch.size())));
    cv::dft(padded, channel_[c], 0, swatch.rows);
  }
  cv::Mat1f padded(dft_, 0.f);
  squares.copyTo(padded(cv::Rect(cv::Point(), swatch.size())));
  cv::dft(padded, square_, 0, swatch.rows);
}

void OverlapMatcher::spectrum(const cv::Mat1f& image, cv::Mat& out) {
  padded_.create(dft_);
  padded_.setTo(0.f);
  image.copyTo(padded_(cv::Rect(0, 0, image.cols, image.rows)));
  cv::dft(padded_, out, 0, image.rows);  // rows past the template are zero
}

void OverlapMatcher::match(const cv::Mat3b& templ, const cv::Mat1b& mask, cv::Mat1f& cost) {
  CV_Assert(templ.rows == side_ && templ.cols == side_ && mask.size() == templ.size());
  cv::compare(mask, 0, binary_, cv::CMP_NE);
  // Most patches of a raster overlap the same way: corr(I^2, M) is kept for the last mask.
  if (lastMask_.size() != binary_.size() || cv::norm(lastMask_, binary_, cv::NORM_INF) != 0.0) {
    binary_.copyTo(lastMask_);
    binary_.convertTo(mask_, CV_32F, 1.0 / 255.0);
    spectrum(mask_, spectrum_);
    cv::mulSpectrums(square_, spectrum_, maskTerm_, 0, true);  // corr(I^2, M)
  }
  maskTerm_.copyTo(sum_);
  double constant = 0.0;
  for (int c = 0; c < 3; ++c) {
    cv::extractChannel(templ, binary_, c);
    binary_.convertTo(plane_, CV_32F);
    cv::multiply(plane_, mask_, masked_);
    constant += masked_.dot(plane_);  // sum(M T^2)
    spectrum(masked_, spectrum_);
    cv::mulSpectrums(channel_[c], spectrum_, product_, 0, true);  // corr(I, M T)
    cv::scaleAdd(product_, -2.0, sum_, sum_);
  }
  cv::dft(sum_, result_, cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
  const cv::Rect places(0, 0, swatch_.width - side_ + 1, swatch_.height - side_ + 1);
  result_(places).convertTo(cost, CV_32F, 1.0, constant);
}

}  // namespace retexture
