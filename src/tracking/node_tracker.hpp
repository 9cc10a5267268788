// SPDX-License-Identifier: GPL-3.0-or-later
// NodeTracker: pyramidal Lucas-Kanade on stored pyramids, with a forward-backward check.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace retexture {

struct TrackerOptions {
  int window = 21;
  int levels = 3;
  double fbThreshold = 1.0;    // px
  double highPassSigma = 0.0;  // > 0: track on each level minus its Gaussian blur (sigma, level px)
  // Pyramid level LK starts at: a large region is tracked as if its video were 2^baseLevel times
  // smaller, so that the cost follows the node count, not the pixels. Points and results stay in
  // full-resolution px; fbThreshold is in px of that level, as for the smaller video.
  int baseLevel = 0;
};

struct TrackResult {
  std::vector<cv::Point2f> positions;  // tracked positions in the current frame
  std::vector<uint8_t> good;   // LK found it both ways and the round trip is within threshold
  std::vector<float> fbError;  // forward-backward round-trip error, px (large if LK failed)
  int goodCount = 0;
};

class NodeTracker {
 public:
  explicit NodeTracker(const TrackerOptions& options) : options_(options) {}

  // Builds the pyramid of the new frame once; the previous frame's pyramid is kept for track().
  void pushFrame(const cv::Mat1b& luma);
  // After a key frame's pushFrame: the buffers of the frame after it, so that its first tracked
  // frame allocates nothing (the pyramids' buffers alternate and are reused otherwise).
  void reserve();
  // Forgets the frames (not the buffers).
  void reset();
  // The only option that can change without rebuilding the pyramids.
  void setFbThreshold(double px) { options_.fbThreshold = px; }
  bool canTrack() const { return !previous_.empty() && !current_.empty(); }

  // Tracks points from the previous frame to the current one. With triangles (a mesh over the
  // points), the current frame is then restricted to the mesh where LK put it (restrictTo), for
  // the backward check and for the next frame.
  // guess: where LK starts in the current frame (default: previous), e.g. a registration's.
  void track(const std::vector<cv::Point2f>& previous, TrackResult& result,
             const std::vector<cv::Vec3i>* triangles = nullptr,
             const std::vector<cv::Point2f>* guess = nullptr);

  // The region in the current frame is this mesh: LK templates taken from this frame see nothing
  // outside it. OpenCV's LK weighs every pixel by the template's gradient, which is zeroed there,
  // so the background around the region (static, often textured) cannot hold windows on the
  // outline still while the surface slides past its own silhouette (a turning body's limbs).
  // The outline's own edge, inside, still shows the region's gross motion at coarse levels.
  // Each call starts from the pyramid as built, so a grown mesh can be restricted again.
  void restrictTo(const std::vector<cv::Point2f>& positions,
                  const std::vector<cv::Vec3i>& triangles);

  // Which points LK can track at all in the current frame (enough texture in their window):
  // LK run from the current frame onto itself. Flat areas fail here and are not a sign of loss.
  std::vector<uint8_t> trackable(const std::vector<cv::Point2f>& points);

  const std::vector<cv::Mat>& currentPyramid() const { return current_; }

 private:
  // Level `level` of raw_ minus its low-pass, inside box (level px); 128 elsewhere. below: blur
  // one level down and pyrUp the result.
  void bandPass(int level, bool below, const cv::Rect& box, cv::Mat1b& band);
  // restrictTo with positions in base-level px.
  void restrictBase(const std::vector<cv::Point2f>& positions,
                    const std::vector<cv::Vec3i>& triangles);

  // The frame at baseLevel (luma itself at 0); points into its px.
  const cv::Mat1b& baseOf(const cv::Mat1b& luma);
  float baseScale() const { return 1.0f / static_cast<float>(1 << options_.baseLevel); }
  void toBase(const std::vector<cv::Point2f>& in, std::vector<cv::Point2f>& out) const;
  // roi_ := the box around these base-level positions that the next frame is band-passed in.
  void aroundNodes(const std::vector<cv::Point2f>& positions);

  // One level of LK's pyramid: the band-passed image inside its pad (LK reads the pad), the
  // derivatives, and the box written in the last frame that used them.
  struct LevelBuffers {
    cv::Mat1b padded;
    cv::Mat deriv;
    cv::Rect written;
    cv::Mat1b bandFor(cv::Size size, int window);  // the image's view, 128 outside the box
  };

  TrackerOptions options_;
  std::vector<cv::Mat1b> base_;              // pyrDown steps from the frame to baseLevel
  std::vector<cv::Point2f> scaled_, found_;  // base-level px
  std::vector<cv::Mat> raw_, one_;           // the plain pyramid; one level of LK's pyramid
  // Two sets, alternating: the previous frame's pyramid lives in one, the current in the other.
  std::vector<LevelBuffers> sets_[2];
  std::vector<cv::Mat> plain_[2];  // the same without the band-pass (highPassSigma 0)
  int set_ = 0;
  cv::Mat1b low_, lowBelow_, region_, regionLevel_, outside_;  // views of the stores below
  cv::Mat1b lowStore_, lowBelowStore_, regionStore_, regionLevelStore_, outsideStore_;
  cv::Rect roi_;  // where the last tracked nodes are, with a margin; empty = whole frame
  std::vector<cv::Mat> previous_, current_;
  std::vector<cv::Mat> unrestricted_;  // current_'s derivatives before restrictTo, in its box
  int saved_ = 0;                      // levels of unrestricted_ that hold this frame's
  std::vector<cv::Point2f> restrictedPositions_;  // the last restrictTo's mesh
  std::vector<cv::Vec3i> restrictedTriangles_;
  cv::Rect box_;  // level 0 px: where the current pyramid is band-passed
  std::vector<uint8_t> statusForward_, statusBackward_;
  std::vector<float> errors_;
  std::vector<cv::Point2f> back_, masked_;
};

}  // namespace retexture
