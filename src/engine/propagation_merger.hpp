// SPDX-License-Identifier: GPL-3.0-or-later
// PropagationMerger: one frame's UV map from several key frames' propagations (RotoTexture's
// minimum advection tree: each surface point takes the coordinates of the first key that saw it).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "engine/mesh_frame.hpp"
#include "mapping/uv_map.hpp"

namespace retexture {

struct PropagationView {
  const UvMap* seen = nullptr;       // warped key map: coverage = what its key frame saw
  const MeshFrame* state = nullptr;  // for its visibility cut
  double weight = 1.0;               // temporal: ramps to 0 where this propagation ends
};

class PropagationMerger {
 public:
  // views in propagation order (the first key frame first). At each pixel the first view whose
  // key frame saw the point takes it (by its seen coverage times its weight); what is left goes
  // to the next one, and what none saw to the first view that shows the pixel. Coverage is the
  // largest of the views' (cut, or seen without a cut).
  static void merge(const std::vector<PropagationView>& views, cv::Size frameSize, UvMap& out);
  // Per frame, for one propagation's record: 1 inside a tracked run, ramping down over
  // seamFrames towards a run's end inside the clip (where another propagation takes over).
  static std::vector<double> temporalWeights(const std::vector<MeshFrame>& states, int seamFrames);
};

}  // namespace retexture
