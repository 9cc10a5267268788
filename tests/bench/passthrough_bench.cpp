// SPDX-License-Identifier: GPL-3.0-or-later
// Benchmark (not a test): what the retexture element costs per 720p I420 frame while it passes
// frames through (no region set), over GStreamer's identity element, in one process.
// Usage: retexture-passthrough-bench [FRAMES] (default 20000); GST_PLUGIN_PATH must hold the
// element. Prints one row per round and the median difference in ms per frame.
#include <gst/check/gstharness.h>
#include <gst/gst.h>
#include <gst/video/video.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

namespace {

// Seconds to push and pull `frames` buffers through the element described by `launch`. The same
// buffer goes round: with passthrough nothing is copied or written.
double run(const std::string& launch, const std::string& caps, GstBuffer* frame, int frames) {
  GstHarness* h = gst_harness_new_parse(launch.c_str());
  gst_harness_set_src_caps_str(h, caps.c_str());
  for (int i = 0; i < 50; ++i)
    gst_buffer_unref(gst_harness_push_and_pull(h, gst_buffer_ref(frame)));
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < frames; ++i) {
    GstBuffer* in = gst_buffer_ref(frame);
    GST_BUFFER_PTS(in) = GST_BUFFER_DURATION(frame) * static_cast<guint64>(i + 50);
    gst_buffer_unref(gst_harness_push_and_pull(h, in));
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  gst_harness_teardown(h);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  gst_init(&argc, &argv);
  const int frames = argc > 1 ? std::max(100, std::atoi(argv[1])) : 20000;
  const std::string texture = "/tmp/retexture-passthrough-bench.png";
  cv::imwrite(texture, cv::Mat3b(64, 64, cv::Vec3b(30, 90, 200)));
  GstVideoInfo info;
  gst_video_info_set_format(&info, GST_VIDEO_FORMAT_I420, 1280, 720);
  info.fps_n = 30;
  info.fps_d = 1;
  GstCaps* c = gst_video_info_to_caps(&info);
  gchar* text = gst_caps_to_string(c);
  const std::string caps = text;
  g_free(text);
  gst_caps_unref(c);
  GstBuffer* frame = gst_buffer_new_allocate(nullptr, GST_VIDEO_INFO_SIZE(&info), nullptr);
  gst_buffer_memset(frame, 0, 128, GST_VIDEO_INFO_SIZE(&info));
  GST_BUFFER_DURATION(frame) = GST_SECOND / 30;

  std::vector<double> diffs;
  std::printf("round  identity ms/frame  retexture ms/frame  difference ms/frame\n");
  for (int round = 0; round < 5; ++round) {
    const double id = run("identity", caps, frame, frames);
    const double rt = run("retexture texture=" + texture, caps, frame, frames);
    diffs.push_back((rt - id) * 1e3 / frames);
    std::printf("%5d  %17.5f  %18.5f  %19.5f\n", round, id * 1e3 / frames, rt * 1e3 / frames,
                diffs.back());
  }
  std::sort(diffs.begin(), diffs.end());
  std::printf("median passthrough cost over identity: %.5f ms per 720p frame (%d frames a run)\n",
              diffs[diffs.size() / 2], frames);
  gst_buffer_unref(frame);
  std::remove(texture.c_str());
  return 0;
}
