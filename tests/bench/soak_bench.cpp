// SPDX-License-Identifier: GPL-3.0-or-later
// Soak benchmark (not a test): 10,000 720p I420 frames of a moving square through the element,
// the texture, the region and the look changed every 500 frames; resident memory at the start,
// the middle and the end. More than 1 MiB of growth is a finding. "Start" is frame 1600, after
// the first change of each kind: each first change sizes buffers for the rest of the run (a new
// region's mesh and maps, a texture's Y'CbCr copy), which is a high-water mark, not a leak;
// frame 100, before any change, is reported as well.
// Usage: retexture-soak-bench [FRAMES] (default 10000); GST_PLUGIN_PATH must hold the element.
#include <gst/check/gstharness.h>
#include <gst/gst.h>

#include <malloc.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "moving_square.hpp"
#include "video_buffers.hpp"

namespace {

// Resident memory, after handing freed heap back to the system (malloc_trim), so that the
// samples count live memory rather than where glibc's arenas happen to stand.
double rssMiB() {
  malloc_trim(0);
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

// The square goes back and forth over 200 frames, so that it stays in the frame for ever.
int squareIndex(int frame) {
  const int t = frame % 400;
  return t < 200 ? t : 399 - t;
}

std::string rectAround(const cv::Rect& r, int margin) {
  return std::to_string(r.x - margin) + "," + std::to_string(r.y - margin) + "," +
         std::to_string(r.width + 2 * margin) + "," + std::to_string(r.height + 2 * margin);
}

std::string writeTexture(const std::string& path, int period, cv::Vec3b a, cv::Vec3b b) {
  cv::Mat3b t(128, 128);
  for (int y = 0; y < t.rows; ++y)
    for (int x = 0; x < t.cols; ++x) t(y, x) = ((x + y) / period) % 2 ? a : b;
  cv::imwrite(path, t);
  return path;
}

}  // namespace

int main(int argc, char** argv) {
  gst_init(&argc, &argv);
  const int frames = argc > 1 ? std::atoi(argv[1]) : 10000;
  MovingSquare::Geometry g;
  g.frame = cv::Size(1280, 720);
  g.side = 240;
  g.start = cv::Point(200, 150);
  const MovingSquare square(g);
  const GstVideoInfo info = videoInfo(GST_VIDEO_FORMAT_I420, 1280, 720);
  std::vector<GstBuffer*> clip;
  for (int i = 0; i < 200; ++i) clip.push_back(bufferFromBgr(square.frame(i), info, 0));
  const std::string textures[2] = {
      writeTexture("/tmp/retexture-soak-a.png", 8, {30, 30, 220}, {220, 200, 20}),
      writeTexture("/tmp/retexture-soak-b.png", 13, {20, 220, 60}, {240, 240, 240})};

  GstElement* e = gst_element_factory_make("retexture", nullptr);
  if (!e) {
    std::fprintf(stderr, "no retexture element on GST_PLUGIN_PATH\n");
    return 1;
  }
  g_object_set(e, "texture", textures[0].c_str(), "region-rect",
               rectAround(square.rect(0), 12).c_str(), "stats-interval", 0u, nullptr);
  GstHarness* h = gst_harness_new_with_element(e, "sink", "src");
  gst_object_unref(e);
  gst_harness_set_src_caps_str(h, capsString(info).c_str());
  double warm = 0, start = 0, middle = 0;
  std::printf("frame  rss MiB  change\n");
  for (int i = 0; i < frames; ++i) {
    if (i > 0 && i % 500 == 0) {
      const int k = i / 500;
      // Each in turn: a new texture, a new region (a re-key around where the square is), a look.
      const char* what = k % 3 == 0 ? "texture" : k % 3 == 1 ? "region" : "look";
      if (k % 3 == 0) g_object_set(e, "texture", textures[k % 2].c_str(), nullptr);
      if (k % 3 == 1)
        g_object_set(e, "region-rect", rectAround(square.rect(squareIndex(i)), 10 + k % 5).c_str(),
                     nullptr);
      if (k % 3 == 2)
        g_object_set(e, "shading-weight", 0.3 + 0.1 * (k % 6), "texture-angle", 15.0 * (k % 7),
                     "texture-scale", 0.8 + 0.1 * (k % 4), nullptr);
      std::printf("%5d  %7.2f  %s\n", i, rssMiB(), what);
    }
    GstBuffer* in = gst_buffer_copy_deep(clip[squareIndex(i)]);
    GST_BUFFER_PTS(in) = static_cast<GstClockTime>(i) * GST_SECOND / 30;
    GST_BUFFER_DURATION(in) = GST_SECOND / 30;
    GstBuffer* out = gst_harness_push_and_pull(h, in);
    if (out) gst_buffer_unref(out);
    if (i == 99) warm = rssMiB();  // after the key frame's allocations have settled
    if (i == 1599 || (i == frames - 1 && start == 0)) start = rssMiB();
    if (i == frames / 2) middle = rssMiB();
  }
  const double end = rssMiB();
  std::printf(
      "RSS before any change (frame 100) %.2f MiB; start (frame 1600) %.2f MiB, middle "
      "(frame %d) %.2f MiB, end (frame %d) %.2f MiB; growth start->end %.2f MiB, "
      "middle->end %.2f MiB%s\n",
      warm, start, frames / 2, middle, frames, end, end - start, end - middle,
      end - start > 1.0 ? "  FINDING: more than 1 MiB" : "");
  gst_harness_teardown(h);
  for (GstBuffer* b : clip) gst_buffer_unref(b);
  for (const std::string& t : textures) std::remove(t.c_str());
  return 0;
}
