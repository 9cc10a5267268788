// SPDX-License-Identifier: GPL-3.0-or-later
// retexture-clip: retextures a recorded clip offline, in both directions from a key frame.
#include <gst/gst.h>
#include <malloc.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <opencv2/core/utils/logger.hpp>

#include "clip_command_line.hpp"
#include "clip_tool.hpp"

namespace {

std::atomic<bool> interrupted{false};

void onSignal(int) {
  interrupted = true;
}

// The first Ctrl-C stops between frames and removes the temporary files; a second one kills.
void catchSignals() {
  struct sigaction action {};
  action.sa_handler = onSignal;
  action.sa_flags = SA_RESETHAND;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

}  // namespace

int main(int argc, char** argv) {
  // As retexture-image: keep the engine's large scratch buffers between frames.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  retexture_clip::ClipCommandLine commandLine;
  if (const int code = commandLine.parse(argc, argv); code >= 0) return code;
  gst_init(nullptr, nullptr);
  catchSignals();
  retexture_clip::ClipTool tool(commandLine.options(), interrupted);
  if (const retexture::Status st = tool.run(); !st) {
    std::fprintf(stderr, "retexture-clip: %s\n", st.message().c_str());
    return interrupted ? 130 : 1;
  }
  return 0;
}
