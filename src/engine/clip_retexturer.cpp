// SPDX-License-Identifier: GPL-3.0-or-later
// ClipRetexturer: the public facade over ClipRetexturerImpl, ClipConfig::check and pass names.
#include "retexture/clip_retexturer.hpp"

#include <set>

#include "engine/clip_retexturer_impl.hpp"

namespace retexture {

Status ClipConfig::check() const {
  Status st = engine.check();
  if (!st) return st;
  if (!(trajectorySmoothing >= 0.0 && trajectorySmoothing <= 1.0))
    return Status::error("trajectory-smoothing must be between 0 and 1");
  if (seamFrames < 0 || seamFrames > 1000)
    return Status::error("seam-frames must be between 0 and 1000");
  std::set<uint64_t> seen{engine.keyFrame};
  for (const ExtraKey& k : extraKeys) {
    if (k.maskPath.empty())
      return Status::error("extra key frame " + std::to_string(k.frame) + " has no mask");
    if (k.frame == engine.keyFrame)
      return Status::error("extra key frame " + std::to_string(k.frame) +
                           " is the key frame: give it a different frame");
    if (!seen.insert(k.frame).second)
      return Status::error("extra key frame " + std::to_string(k.frame) + " is given twice");
  }
  return Status::success();
}

const char* toString(ClipPass pass) {
  switch (pass) {
    case ClipPass::Forward:
      return "forward";
    case ClipPass::Backward:
      return "backward";
    case ClipPass::Render:
      return "render";
  }
  return "unknown";
}

ClipRetexturer::ClipRetexturer(const ClipConfig& config)
    : impl_(std::make_unique<ClipRetexturerImpl>(config)) {}
ClipRetexturer::~ClipRetexturer() = default;
bool ClipRetexturer::valid() const {
  return impl_->error().ok();
}
const Status& ClipRetexturer::error() const {
  return impl_->error();
}
Status ClipRetexturer::run(ClipFrames& frames, ClipOutput& out, const ClipProgressFn& progress) {
  return impl_->run(frames, out, progress);
}
const std::vector<FrameStats>& ClipRetexturer::stats() const {
  return impl_->stats();
}

}  // namespace retexture
