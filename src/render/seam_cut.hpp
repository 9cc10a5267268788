// SPDX-License-Identifier: GPL-3.0-or-later
// SeamCut: the minimum-error seam between placed texture and a new patch (Kwatra et al. 2003).
#pragma once

#include <memory>
#include <opencv2/core.hpp>

#include "retexture/status.hpp"

namespace retexture {

class SeamCut {
 public:
  // States of a window cell, in `state`.
  static constexpr uint8_t kEmpty = 0;    // no texture yet: the new patch fills it
  static constexpr uint8_t kOutside = 1;  // beyond the canvas: no neighbour
  static constexpr uint8_t kFilled = 2;   // holds placed texture

  SeamCut();
  ~SeamCut();
  SeamCut(const SeamCut&) = delete;
  SeamCut& operator=(const SeamCut&) = delete;

  // old, state: the canvas around the patch, (P + 2) x (P + 2), the patch at offset (1, 1); the
  // one-pixel ring says what lies beyond the patch. patch: P x P. Each overlap cell (a filled
  // cell of the patch) keeps the old texture or takes the patch, by a min cut of the seams this
  // leaves: a neighbour pair that ends up with one colour from each costs the squared RGB step
  // between them (exact, asymmetric links; Kwatra et al.'s |A(s) - B(s)| + |A(t) - B(t)| only
  // bounds it). Empty cells take the patch; filled ring cells keep theirs.
  // take: P x P, 255 where the patch goes (every empty cell, and the overlap cells cut to it).
  Status cut(const cv::Mat3b& old, const cv::Mat1b& state, const cv::Mat3b& patch, cv::Mat1b& take);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace retexture
