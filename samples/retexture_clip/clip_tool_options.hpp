// SPDX-License-Identifier: GPL-3.0-or-later
// ClipToolOptions: everything retexture-clip was asked to do, as parsed from its command line.
#pragma once

#include <cstddef>
#include <string>

#include "retexture/clip_retexturer.hpp"

namespace retexture_clip {

struct ClipToolOptions {
  std::string input;   // a path or a URI
  std::string output;  // an MP4 file, or a PNG sequence pattern like out_%04d.png
  retexture::ClipConfig clip;
  std::string overlayPath;       // optional MP4 with the mesh drawn
  std::string contactSheetPath;  // optional PNG
  int sheetColumns = 6;          // frames on the contact sheet, the key frame among them
  bool quiet = false;
  size_t memoryMiB = 1024;  // decoded frames kept in memory; the rest go to a file in $TMPDIR
  std::string x264Preset = "medium";
  int quality = 20;  // x264 constant-quality quantizer

  // What the engine cannot know: the files the tool writes.
  retexture::Status check() const;
};

}  // namespace retexture_clip
