// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzz target: the texture and region-mask loaders read any file without crashing; a texture
// they accept is within the size limits.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "region/region_mask.hpp"
#include "render/texture.hpp"

namespace {

std::string scratchPath() {
  return "/tmp/retexture-fuzz-loaders-" + std::to_string(getpid());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = scratchPath();
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  retexture::Texture texture;
  if (texture.load(path).ok()) {
    if (texture.width() < 2 || texture.height() < 2 ||
        texture.width() > retexture::Texture::kSoftMaxSide ||
        texture.height() > retexture::Texture::kSoftMaxSide)
      std::abort();
  }
  cv::Mat1b raw;
  retexture::RegionMask::load(path, raw);
  std::remove(path.c_str());
  return 0;
}
