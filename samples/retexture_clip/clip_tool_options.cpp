// SPDX-License-Identifier: GPL-3.0-or-later
// ClipToolOptions::check(): output names that cannot work are refused before any decoding.
#include "clip_tool_options.hpp"

#include "staged_output.hpp"

namespace retexture_clip {

using retexture::Status;

namespace {

bool endsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

Status ClipToolOptions::check() const {
  if (StagedOutput::isSequence(output) && !endsWith(output, ".png"))
    return Status::error("OUT '" + output + "' is a sequence pattern: it must end in .png");
  if (!overlayPath.empty() && StagedOutput::isSequence(overlayPath))
    return Status::error("--overlay '" + overlayPath + "' must be an MP4 file, not a pattern");
  if (!overlayPath.empty() && (overlayPath == output || overlayPath == contactSheetPath))
    return Status::error("--overlay '" + overlayPath + "' would overwrite another output");
  if (!contactSheetPath.empty() && !endsWith(contactSheetPath, ".png"))
    return Status::error("--contact-sheet '" + contactSheetPath + "' must end in .png");
  if (!contactSheetPath.empty() && contactSheetPath == output)
    return Status::error("--contact-sheet '" + contactSheetPath + "' would overwrite OUT");
  if (sheetColumns < 2 || sheetColumns > 16)
    return Status::error("--sheet-frames " + std::to_string(sheetColumns) + ": 2 to 16");
  if (quality < 0 || quality > 51)
    return Status::error("--quality " + std::to_string(quality) + ": 0 to 51");
  if (memoryMiB < 1) return Status::error("--memory 0: at least 1 MiB");
  return clip.check();
}

}  // namespace retexture_clip
