// SPDX-License-Identifier: GPL-3.0-or-later
// retexture-synth: writes a ground-truth clip directory (see generator/clip_io.hpp for the layout).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "generator/clip_io.hpp"
#include "generator/scene_renderer.hpp"

using namespace retexture::synth;

namespace {
void usage() {
  std::printf(
      "usage: retexture-synth --scene NAME --out DIR [--width 640] [--height 480] [--frames N]\n"
      "       [--seed 1] [--noise SIGMA] [--supersample 3] [--speed 1] [--blur SAMPLES]\n"
      "--frames: default the scene's own length (90; turn-back 120)\n"
      "scenes:");
  for (SceneKind k : allScenes()) std::printf(" %s", sceneName(k));
  std::printf("\nhard scenes:");
  for (SceneKind k : hardScenes()) std::printf(" %s", sceneName(k));
  std::printf("\n");
}
}  // namespace

int main(int argc, char** argv) {
  SceneConfig config;
  config.frames = 0;  // the scene's own length unless given
  std::string out;
  bool haveScene = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool more = i + 1 < argc;
    if (a == "--help" || a == "-h") {
      usage();
      return 0;
    } else if (a == "--scene" && more) {
      if (!parseScene(argv[++i], config.kind)) {
        std::fprintf(stderr, "unknown scene '%s'\n", argv[i]);
        usage();
        return 2;
      }
      haveScene = true;
    } else if (a == "--out" && more) {
      out = argv[++i];
    } else if (a == "--width" && more) {
      config.width = std::atoi(argv[++i]);
    } else if (a == "--height" && more) {
      config.height = std::atoi(argv[++i]);
    } else if (a == "--frames" && more) {
      config.frames = std::atoi(argv[++i]);
    } else if (a == "--seed" && more) {
      config.seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--noise" && more) {
      config.noiseSigma = std::atof(argv[++i]);
    } else if (a == "--supersample" && more) {
      config.supersample = std::atoi(argv[++i]);
    } else if (a == "--speed" && more) {
      config.speed = std::atof(argv[++i]);
    } else if (a == "--blur" && more) {
      config.blurSamples = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "unknown or incomplete option '%s'\n", a.c_str());
      usage();
      return 2;
    }
  }
  if (haveScene && config.frames == 0) config.frames = sceneFrames(config.kind);
  if (!haveScene || out.empty() || config.width < 16 || config.height < 16 || config.frames < 1) {
    usage();
    return 2;
  }
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) {
    std::fprintf(stderr, "cannot create %s: %s\n", out.c_str(), ec.message().c_str());
    return 1;
  }
  SceneRenderer renderer(config);
  retexture::Status st = ClipIo::writeMeta(out, renderer.config(), renderer.extent());
  try {
    for (int i = 0; st && i < config.frames; ++i) st = ClipIo::writeFrame(out, renderer.render(i));
  } catch (const cv::Exception& e) {  // the h264 scene's codec
    st = retexture::Status::error(e.what());
  }
  if (!st) {
    std::fprintf(stderr, "%s\n", st.message().c_str());
    return 1;
  }
  std::printf("wrote %d frames of %s (%dx%d) to %s\n", config.frames, sceneName(config.kind),
              config.width, config.height, out.c_str());
  return 0;
}
