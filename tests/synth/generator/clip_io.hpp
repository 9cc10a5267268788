// SPDX-License-Identifier: GPL-3.0-or-later
// ClipIo: writes and reads a clip directory (lossless PNG frames, raw float ground truth, meta).
#pragma once

#include <string>

#include "generator/clip_frame.hpp"
#include "generator/scene_config.hpp"
#include "retexture/status.hpp"

namespace retexture::synth {

// Layout of DIR:
//   frame_%04d.png  8-bit BGR frame (lossless)
//   mask_%04d.png   8-bit, 255 = the region's surface is visible at the pixel centre
//   occluder_%04d.png 8-bit, 255 = an occluder hides the region there (all 0 if absent)
//   gt_%04d.f32     raw little-endian float32, row-major, 2 per pixel: (s, t) in texture px,
//                   NaN outside the mask; width and height are in meta.json
//   meta.json       scene, size, frames, seed, noise, supersample, speed, extent, gt layout
class ClipIo {
 public:
  static Status writeMeta(const std::string& dir, const SceneConfig& config, cv::Size2d extent);
  static Status writeFrame(const std::string& dir, const ClipFrame& frame);
  // Reads frame `index` (image, mask, occluder, gt; shade is left empty).
  static Status readFrame(const std::string& dir, int index, cv::Size size, ClipFrame& frame);
  static std::string path(const std::string& dir, const char* stem, int index, const char* ext);
};

}  // namespace retexture::synth
