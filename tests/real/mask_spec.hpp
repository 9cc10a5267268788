// SPDX-License-Identifier: GPL-3.0-or-later
// MaskSpec: how one real clip's reference masks are made (tests/real/specs/<clip>.txt).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace retexture::real {

// One line per setting or edit, '#' comments:
//   step N            reference mask every Nth frame (and at the last); default 30
//   work W            processing width in px (masks are written at that size); default: the frame's
//   band B            half-width (work px) of the uncertain band around the propagated mask; 10
//   rect X Y W H      frame-0 GrabCut rectangle (image px)
//   fg F x,y x,y ...  polygon that is surface at frame F (image px); "fg F-G ..." for a range
//   bg F x,y ...      polygon that is not surface at frame F (or range)
//   occ F x,y ...     occluder in front of the surface at frame F (or range): not surface either
//   holes R           occluders also = holes of the surface closed with radius R (work px)
//   relearn           re-learn the surface's colours every frame (default: frame 0's)
//   hull              occluders also = the convex hull of the surface less the surface (a
//                     surface under one large occluder, e.g. a blanket under a kitten)
struct MaskEdit {
  enum Kind { Fg, Bg, Occ } kind = Fg;
  int first = 0, last = 0;
  std::vector<cv::Point> polygon;
};

struct MaskSpec {
  int step = 30;
  int workWidth = 0;
  int band = 10;
  int holeRadius = 0;
  bool hull = false;
  bool relearn = false;
  cv::Rect rect;
  std::vector<MaskEdit> edits;

  // Reads the file; false with `error` set on a malformed line.
  bool read(const std::string& path, std::string& error);
  // The frame-F polygons of one kind, scaled by `s`, filled into a mask of `size`.
  cv::Mat1b filled(MaskEdit::Kind kind, int frame, cv::Size size, double s) const;
};

}  // namespace retexture::real
