// SPDX-License-Identifier: GPL-3.0-or-later
// FrameCopy: an owned, writable copy of a FrameView in the same layout (the clip's render pass).
#pragma once

#include <cstdint>
#include <vector>

#include "retexture/frame_view.hpp"

namespace retexture {

class FrameCopy {
 public:
  // Copies `source` (which must be valid) into storage kept across calls of the same size.
  void assign(const FrameView& source);
  FrameView& view() { return view_; }
  const FrameView& view() const { return view_; }

 private:
  std::vector<uint8_t> storage_;
  FrameView view_;
};

}  // namespace retexture
