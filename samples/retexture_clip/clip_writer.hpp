// SPDX-License-Identifier: GPL-3.0-or-later
// ClipWriter: the engine's render pass fanned out to the video, the overlay video and the sheet.
#pragma once

#include "clip_encoder.hpp"
#include "contact_sheet.hpp"
#include "retexture/clip_retexturer.hpp"

namespace retexture_clip {

class ClipWriter : public retexture::ClipOutput {
 public:
  // Any of them may be nullptr; they stay owned by the caller.
  ClipWriter(ClipEncoder* video, ClipEncoder* overlay, ContactSheet* sheet)
      : video_(video), overlay_(overlay), sheet_(sheet) {}

  retexture::Status write(uint64_t index, const retexture::FrameView& retextured,
                          const retexture::FrameView* overlay) override;
  uint64_t written() const { return written_; }

 private:
  ClipEncoder* video_;
  ClipEncoder* overlay_;
  ContactSheet* sheet_;
  uint64_t written_ = 0;
};

}  // namespace retexture_clip
