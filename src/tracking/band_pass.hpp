// SPDX-License-Identifier: GPL-3.0-or-later
// subtractLowPass and maskedHighPass: the band-pass images NodeTracker and KeyAnchor run LK on.
#pragma once

#include <opencv2/core.hpp>

namespace retexture {

constexpr double kBandPassGain = 3.0;

// out = gain * (image - low) + 128: the detail of image without its shading. Gain 3 spreads
// low-contrast weave over more of LK's 8 bits. out may be a region of a larger image.
inline void subtractLowPass(const cv::Mat1b& image, const cv::Mat1b& low, cv::Mat1b& out) {
  cv::addWeighted(image, kBandPassGain, low, -kBandPassGain, 128.0, out);
}

// The same high-pass (Gaussian sigma, px) of the region only: the low-pass is a normalised
// convolution over mask (0-255, soft edges allowed) and the detail fades to 128 outside it. An
// outline against a contrasting background then leaves no edge and no halo for LK to lock onto:
// on a surface sliding past its own silhouette (a turning body) that edge stays still while the
// texture moves.
// buffers: its working images, kept by a caller that filters every few frames, so that the
// filter neither allocates nor faults in fresh pages each time (the key anchor at 720p: 2.2-5.8
// ms with fresh buffers).
struct HighPassBuffers {
  cv::Mat1f weight, weighted, low, norm;  // grow-only
};
void maskedHighPass(const cv::Mat1b& image, const cv::Mat1b& mask, double sigma, cv::Mat1b& out,
                    HighPassBuffers& buffers);
inline void maskedHighPass(const cv::Mat1b& image, const cv::Mat1b& mask, double sigma,
                           cv::Mat1b& out) {
  HighPassBuffers buffers;
  maskedHighPass(image, mask, sigma, out, buffers);
}

}  // namespace retexture
