// SPDX-License-Identifier: GPL-3.0-or-later
// KeyFrameBuilder: the heavy part of a key frame (region, mesh, mapping, texture, colour models,
// tracker keys), from copies only, so that it can run on a thread of its own.
#pragma once

#include <atomic>
#include <opencv2/core.hpp>

#include "engine/key_frame.hpp"
#include "retexture/frame_view.hpp"

namespace retexture {

class KeyFrameBuilder {
 public:
  // Fills `out` from `frame` (read only). Never throws: failures are out.status and out.failure.
  // A set `cancel` stops it between stages (out.status then fails).
  static void build(const KeyFrameInputs& in, const FrameView& frame, KeyFrame& out,
                    const std::atomic<bool>* cancel = nullptr);
  // The texture from the swatch for this map and config, unless `key` (what `texture` was made
  // for, if `have`) is it already; `made` says whether texture and key were replaced.
  static Status synthesize(const cv::Mat3b& swatch, const EngineConfig& config, const UvMap& map,
                           bool have, SwatchKey& key, Texture& texture, bool* made = nullptr);
  // After build(): registers `luma` (frame `index`, later than the key frame) to the key frame,
  // or to the last caught-up frame; out.caughtUp says whether one was found. Never throws.
  static void catchUp(const KeyFrameInputs& in, const cv::Mat1b& luma, uint64_t index,
                      KeyFrame& out);
  // The region's chroma (Cr, Cb) histogram, normalised to sum 1.
  static cv::Mat chromaHistogram(const FrameView& frame, const cv::Mat1b& region);

 private:
  static void run(const KeyFrameInputs& in, const FrameView& frame, KeyFrame& out,
                  const std::atomic<bool>* cancel);
  static Status selectRegion(const KeyFrameInputs& in, const FrameView& frame, cv::Mat1b& region,
                             std::string* warning, bool* isError);
  // Mesh, texture coordinates, feathered coverage and the synthesized texture.
  static Status mapRegion(const KeyFrameInputs& in, const cv::Mat1b& luma, KeyFrame& out);
  // The stages' key-frame state: spring per frame, anchor, colour models, tracker keys.
  static void learn(const KeyFrameInputs& in, const FrameView& frame, const cv::Mat1b& luma,
                    KeyFrame& out);
  static void setDenseKey(const KeyFrameInputs& in, const cv::Mat1b& luma, KeyFrame& out);
  static bool registered(const KeyFrameInputs& in, const cv::Mat1b& luma, KeyFrame& out,
                         std::vector<cv::Point2f>& positions);
};

}  // namespace retexture
