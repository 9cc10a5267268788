// SPDX-License-Identifier: GPL-3.0-or-later
// make_clip: writes raw I420 frames of a moving textured square to stdout, for gst rawvideoparse.
#include <cstdio>
#include <cstdlib>
#include <opencv2/imgproc.hpp>

#include "moving_square.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s FRAMES WIDTH HEIGHT > clip.i420\n", argv[0]);
    return 2;
  }
  const int frames = std::atoi(argv[1]);
  MovingSquare::Geometry g;
  g.frame = cv::Size(std::atoi(argv[2]), std::atoi(argv[3]));
  if (frames <= 0 || g.frame.width < 64 || g.frame.height < 64 || g.frame.width % 2 ||
      g.frame.height % 2) {
    std::fprintf(stderr, "frames > 0; width and height even and >= 64\n");
    return 2;
  }
  // A square a third of the frame high that crosses most of the frame in `frames` frames.
  g.side = g.frame.height / 3;
  g.start = cv::Point(g.frame.width / 10, g.frame.height / 6);
  const int travel = g.frame.width - g.side - 2 * g.start.x;
  g.velocity = cv::Point(travel >= 2 * frames ? 2 : 1, 0);
  const MovingSquare square(g);
  cv::Mat i420;
  for (int i = 0; i < frames; ++i) {
    cv::cvtColor(square.frame(i), i420, cv::COLOR_BGR2YUV_I420);
    if (std::fwrite(i420.data, 1, i420.total(), stdout) != i420.total()) return 1;
  }
  // The key-frame rectangle for the caller: the square plus a margin.
  const cv::Rect r = square.rect(0);
  std::fprintf(stderr, "region-rect=%d,%d,%d,%d\n", r.x - 8, r.y - 8, r.width + 16, r.height + 16);
  return 0;
}
