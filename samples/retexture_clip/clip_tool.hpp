// SPDX-License-Identifier: GPL-3.0-or-later
// ClipTool: retexture-clip's run: decode, retexture both ways, encode, with progress and staging.
#pragma once

#include <atomic>
#include <memory>

#include "clip_decoder.hpp"
#include "clip_encoder.hpp"
#include "clip_tool_options.hpp"
#include "contact_sheet.hpp"
#include "progress_meter.hpp"
#include "staged_output.hpp"

namespace retexture_clip {

class ClipTool {
 public:
  // `interrupted` (set by a signal handler) cancels the run between frames.
  ClipTool(const ClipToolOptions& options, const std::atomic<bool>& interrupted);
  // Writes every output or none; the error says what went wrong.
  retexture::Status run();

 private:
  retexture::Status stageOutputs();
  retexture::Status decode();
  retexture::Status checkMask(const std::string& path, const char* option) const;
  retexture::Status checkKeyFrames() const;
  retexture::Status openEncoders();
  retexture::Status retexture();
  retexture::Status finishOutputs();
  void noteAudio();

  const ClipToolOptions& options_;
  const std::atomic<bool>& interrupted_;
  ProgressMeter meter_;
  ClipDecoder decoder_;
  StagedOutput output_;
  StagedOutput overlayOutput_;
  StagedOutput sheetOutput_;
  ClipEncoder encoder_;
  std::unique_ptr<ClipEncoder> overlayEncoder_;
  std::unique_ptr<ContactSheet> sheet_;
  std::unique_ptr<retexture::ClipRetexturer> retexturer_;
};

}  // namespace retexture_clip
