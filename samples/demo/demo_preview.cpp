// SPDX-License-Identifier: GPL-3.0-or-later
// demo_preview: a before/after grid of a retextured clip: the key frame and three later frames.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

namespace {

int countFrames(const std::string& path) {
  cv::VideoCapture cap(path);
  int n = 0;
  while (cap.grab()) ++n;
  return n;
}

void label(cv::Mat& tile, const std::string& text) {
  const cv::Point at(8, 22);
  cv::putText(tile, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 4, cv::LINE_AA);
  cv::putText(tile, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
}

// One row: the frames at `indices`, scaled to `width` and labelled.
cv::Mat row(const std::string& path, const std::vector<int>& indices, int width,
            const std::string& what, int keyFrame) {
  cv::VideoCapture cap(path);
  std::vector<cv::Mat> tiles;
  cv::Mat frame;
  for (int i = 0; tiles.size() < indices.size() && cap.read(frame); ++i) {
    if (i != indices[tiles.size()]) continue;
    cv::Mat tile;
    cv::resize(frame, tile, cv::Size(width, frame.rows * width / frame.cols), 0, 0, cv::INTER_AREA);
    label(tile, what + (i == keyFrame ? ", key frame " : ", frame ") + std::to_string(i));
    tiles.push_back(tile);
  }
  if (tiles.size() != indices.size()) return cv::Mat();
  cv::Mat out;
  cv::hconcat(tiles, out);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4 || argc > 5) {
    std::fprintf(stderr, "usage: %s BEFORE.mp4 AFTER.mp4 OUT.png [KEY_FRAME]\n", argv[0]);
    return 2;
  }
  const int keyFrame = argc == 5 ? std::atoi(argv[4]) : 0;
  try {
    const int frames = std::min(countFrames(argv[1]), countFrames(argv[2]));
    if (frames <= keyFrame) {
      std::fprintf(stderr, "%s / %s: %d frames, none after the key frame %d\n", argv[1], argv[2],
                   frames, keyFrame);
      return 1;
    }
    std::vector<int> indices;
    for (int j = 0; j < 4; ++j) indices.push_back(keyFrame + (frames - 1 - keyFrame) * j / 3);
    const cv::Mat before = row(argv[1], indices, 320, "before", keyFrame);
    const cv::Mat after = row(argv[2], indices, 320, "after", keyFrame);
    if (before.empty() || after.empty() || before.size() != after.size()) {
      std::fprintf(stderr, "could not read the same frames from %s and %s\n", argv[1], argv[2]);
      return 1;
    }
    cv::Mat grid;
    cv::vconcat(before, after, grid);
    if (!cv::imwrite(argv[3], grid)) {
      std::fprintf(stderr, "cannot write %s\n", argv[3]);
      return 1;
    }
  } catch (const cv::Exception& e) {
    std::fprintf(stderr, "OpenCV error: %s\n", e.what());
    return 1;
  }
  return 0;
}
