// SPDX-License-Identifier: GPL-3.0-or-later
// ClipWriter: one retextured frame to every output that was asked for.
#include "clip_writer.hpp"

namespace retexture_clip {

using retexture::Status;

Status ClipWriter::write(uint64_t index, const retexture::FrameView& retextured,
                         const retexture::FrameView* overlay) {
  if (index != written_)
    return Status::error("the engine wrote frame " + std::to_string(index) + " where " +
                             std::to_string(written_) + " was due",
                         retexture::StatusCode::Internal);
  if (video_)
    if (Status st = video_->push(index, retextured); !st) return st;
  if (overlay_) {
    if (!overlay)
      return Status::error("the engine gave no overlay for frame " + std::to_string(index),
                           retexture::StatusCode::Internal);
    if (Status st = overlay_->push(index, *overlay); !st) return st;
  }
  if (sheet_) sheet_->addAfter(index, retextured);
  ++written_;
  return Status::success();
}

}  // namespace retexture_clip
