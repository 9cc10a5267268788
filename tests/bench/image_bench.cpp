// SPDX-License-Identifier: GPL-3.0-or-later
// retexture-image-bench: times key-frame initialisation and whole still-image retexturing.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "keep_freed_memory.hpp"
#include "retexture/engine.hpp"

namespace {

struct Case {
  const char* name;
  cv::Size frame;
  cv::Size region;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  // The key frame's large scratch buffers: first-touch page faults cost more than the Poisson
  // solve otherwise (measured: 100 ms -> 40 ms for the 720p mapping stage).
  retexture::keepFreedMemoryInHeap();
  const int runs = argc > 1 ? std::max(5, std::atoi(argv[1])) : 7;
  const std::string dir = "/tmp/retexture-image-bench-" + std::to_string(::getpid()) + "/";
  std::system(("mkdir -p " + dir).c_str());
  cv::Mat3b texture(512, 512);
  cv::randu(texture, 0, 255);
  cv::GaussianBlur(texture, texture, cv::Size(0, 0), 2);
  cv::imwrite(dir + "texture.png", texture);

  const Case cases[] = {{"640x480, region 300x300", {640, 480}, {300, 300}},
                        {"1280x720, region 600x500", {1280, 720}, {600, 500}}};
  std::printf("%-28s %8s %12s %14s %12s\n", "case", "nodes", "init ms", "retexture ms", "runs");
  for (const Case& c : cases) {
    // A shaded, textured scene so that Canny and the Poisson solve have work to do.
    cv::Mat3b image(c.frame);
    cv::randu(image, 0, 255);
    cv::GaussianBlur(image, image, cv::Size(0, 0), 4);
    for (int y = 0; y < image.rows; ++y)
      for (int x = 0; x < image.cols; ++x)
        image(y, x) = image(y, x) * (0.6 + 0.4 * std::sin(x * 0.03) * std::cos(y * 0.02));
    cv::Mat1b mask(c.frame, uchar(0));
    const cv::Point centre(c.frame.width / 2, c.frame.height / 2);
    cv::ellipse(mask, centre, c.region / 2, 0, 0, 360, 255, cv::FILLED);
    cv::imwrite(dir + "mask.png", mask);

    retexture::EngineConfig config;
    config.texturePath = dir + "texture.png";
    config.regionSource = retexture::RegionSource::Mask;
    config.regionMaskPath = dir + "mask.png";
    std::vector<double> init, total;
    int nodes = 0;
    for (int r = 0; r < runs; ++r) {
      cv::Mat3b frame = image.clone();
      retexture::FrameView view;
      view.format = retexture::PixelFormat::BGR;
      view.width = frame.cols;
      view.height = frame.rows;
      view.data[0] = frame.data;
      view.stride[0] = static_cast<int>(frame.step[0]);
      const auto start = std::chrono::steady_clock::now();
      retexture::FrameStats stats;
      const retexture::Status st = retexture::retextureImage(config, view, &stats);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count();
      if (!st) {
        std::fprintf(stderr, "retexture failed: %s\n", st.message().c_str());
        return 1;
      }
      init.push_back(stats.us.init / 1000.0);
      total.push_back(ms);
      nodes = stats.nodes;
    }
    std::printf("%-28s %8d %12.1f %14.1f %12d\n", c.name, nodes, median(init), median(total), runs);
  }
  std::printf("(median of %d runs; retexture = load texture and mask + init + composite)\n", runs);
  std::system(("rm -rf " + dir).c_str());
  return 0;
}
