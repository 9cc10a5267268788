// SPDX-License-Identifier: GPL-3.0-or-later
// retexture-image: retextures one still image with the engine's key-frame stages.
#include <malloc.h>
#include <cstdio>
#include <cstdlib>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "retexture/engine.hpp"

namespace {

const char* kUsage =
    "Usage: retexture-image (--texture T | --texture-swatch S) --mask M [options] INPUT OUTPUT\n"
    "Replaces the texture of the masked region of INPUT, keeping its shading (Guo et al. 2005).\n"
    "INPUT, OUTPUT, T and M are PNG or JPEG files; M is 8-bit, non-zero marks the region.\n"
    "  --texture-swatch S   synthesize the texture from the small swatch S (16..256 px a side)\n"
    "                       by graph-cut quilting instead of using an image as it is\n"
    "  --swatch-seed N      random seed of that synthesis (default 1; the same seed, the same)\n"
    "  --shading-weight W   0..1, texture luma weight m_t (default 0.6; 1 = texture colours)\n"
    "  --shading S          ratio (default: texture times the shading) or guo (eq. 10-12)\n"
    "  --k1 A, --k2 B       Poisson distortion gains (default 0.6, 0.3)\n"
    "  --mapping M          poisson (default) or spring (RotoTexture: foreshortened by the\n"
    "                       normals recovered from shading)\n"
    "  --mesh-spacing S     4..128 px between mesh nodes (default 16)\n"
    "  --texture-scale F    texture px per image px (default 1)\n"
    "  --texture-angle D    texture rotation in degrees (default 0)\n"
    "  --debug-mesh FILE    also write INPUT with the mesh drawn on it\n"
    "  --help               show this help\n";

int fail(const std::string& message) {
  std::fprintf(stderr, "retexture-image: %s\n", message.c_str());
  return 1;
}

bool parseDouble(const std::string& text, double& value) {
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return !text.empty() && end && *end == '\0';
}

bool parseInt(const std::string& text, int& value) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || !end || *end != '\0' || v < -1000000 || v > 1000000) return false;
  value = static_cast<int>(v);
  return true;
}

retexture::FrameView viewOf(cv::Mat& bgr) {
  retexture::FrameView view;
  view.format = retexture::PixelFormat::BGR;
  view.width = bgr.cols;
  view.height = bgr.rows;
  view.data[0] = bgr.data;
  view.stride[0] = static_cast<int>(bgr.step[0]);
  return view;
}

bool writable(const std::string& path) {
  return cv::haveImageWriter(path);
}

}  // namespace

int main(int argc, char** argv) {
  // Keep the key frame's large scratch buffers in the heap between stages: glibc would otherwise
  // return them to the OS after each one, and first-touch page faults then cost more than the
  // Poisson solve (measured: 100 ms -> 40 ms for the 720p mapping stage).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  // Our own messages name the problem; OpenCV's would add a second, less helpful line.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  retexture::EngineConfig config;
  config.regionSource = retexture::RegionSource::Mask;
  std::string debugMesh;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (arg.rfind("--", 0) != 0) {
      positional.push_back(arg);
      continue;
    }
    if (i + 1 >= argc) return fail(arg + " needs a value (see --help)");
    const std::string value = argv[++i];
    double d = 0.0;
    int n = 0;
    if (arg == "--texture") {
      config.texturePath = value;
    } else if (arg == "--texture-swatch") {
      config.textureSwatchPath = value;
    } else if (arg == "--swatch-seed") {
      if (!parseInt(value, n) || n < 0)
        return fail("--swatch-seed: '" + value + "' is not a whole number >= 0");
      config.swatchSeed = static_cast<uint64_t>(n);
    } else if (arg == "--mask") {
      config.regionMaskPath = value;
    } else if (arg == "--debug-mesh") {
      debugMesh = value;
    } else if (arg == "--shading") {
      if (value != "guo" && value != "ratio") return fail("--shading: guo or ratio");
      config.shading =
          value == "guo" ? retexture::ShadingModel::Guo : retexture::ShadingModel::Ratio;
    } else if (arg == "--mapping") {
      if (value != "poisson" && value != "spring") return fail("--mapping: poisson or spring");
      config.mapping =
          value == "spring" ? retexture::MappingKind::Spring : retexture::MappingKind::Poisson;
    } else if (arg == "--mesh-spacing") {
      if (!parseInt(value, n)) return fail("--mesh-spacing: '" + value + "' is not a whole number");
      config.meshSpacing = n;
    } else if (arg == "--shading-weight" || arg == "--k1" || arg == "--k2" ||
               arg == "--texture-scale" || arg == "--texture-angle") {
      if (!parseDouble(value, d)) return fail(arg + ": '" + value + "' is not a number");
      if (arg == "--shading-weight") config.shadingWeight = d;
      if (arg == "--k1") config.k1 = d;
      if (arg == "--k2") config.k2 = d;
      if (arg == "--texture-scale") config.textureScale = d;
      if (arg == "--texture-angle") config.textureAngle = d;
    } else {
      return fail("unknown option " + arg + " (see --help)");
    }
  }
  if (config.texturePath.empty() == config.textureSwatchPath.empty())
    return fail("give one of --texture and --texture-swatch (see --help)");
  if (config.regionMaskPath.empty()) return fail("--mask is required (see --help)");
  if (positional.size() != 2) return fail("give exactly one INPUT and one OUTPUT (see --help)");
  const std::string& input = positional[0];
  const std::string& output = positional[1];

  if (retexture::Status st = config.check(); !st) return fail(st.message());
  if (!writable(output)) return fail("cannot write '" + output + "': use a .png or .jpg name");
  if (!debugMesh.empty() && !writable(debugMesh))
    return fail("cannot write '" + debugMesh + "': use a .png or .jpg name");

  cv::Mat image;
  try {
    image = cv::imread(input, cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
  }
  if (image.empty()) return fail("cannot read input image '" + input + "'");

  cv::Mat original = image.clone();
  retexture::FrameView view = viewOf(image);
  if (retexture::Status st = retexture::retextureImage(config, view); !st)
    return fail(st.message());

  try {
    if (!cv::imwrite(output, image)) return fail("cannot write '" + output + "'");
    if (!debugMesh.empty()) {
      config.debugOverlay = true;
      config.shadingWeight = 0.0;  // show the image itself under the mesh
      retexture::FrameView debugView = viewOf(original);
      if (retexture::Status st = retexture::retextureImage(config, debugView); !st)
        return fail(st.message());
      if (!cv::imwrite(debugMesh, original)) return fail("cannot write '" + debugMesh + "'");
    }
  } catch (const cv::Exception& e) {
    return fail("cannot write '" + output + "': " + e.what());
  }
  return 0;
}
