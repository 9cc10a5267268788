// SPDX-License-Identifier: GPL-3.0-or-later
// NodeRings: every node's one-ring in one contiguous table, for loops over all rings per frame.
#include "mesh/node_rings.hpp"

#include <cstddef>

namespace retexture {

NodeRings::NodeRings(const std::vector<std::vector<int>>& rings) {
  start_.reserve(rings.size() + 1);
  std::size_t total = 0;
  for (const std::vector<int>& ring : rings) total += ring.size();
  nodes_.reserve(total);
  for (const std::vector<int>& ring : rings) {
    nodes_.insert(nodes_.end(), ring.begin(), ring.end());
    start_.push_back(static_cast<int>(nodes_.size()));
  }
}

}  // namespace retexture
