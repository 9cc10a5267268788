// SPDX-License-Identifier: GPL-3.0-or-later
// NodeRings: every node's one-ring in one contiguous table, for loops over all rings per frame.
#pragma once

#include <vector>

namespace retexture {

// A vector of vectors puts each ring in its own heap block; a loop over all of them, once per frame
// after the frame's pixels have flushed the cache, then waits on a miss per node. Here the rings
// sit back to back (compressed rows), so the hardware prefetcher streams them.
class NodeRings {
 public:
  NodeRings() = default;
  explicit NodeRings(const std::vector<std::vector<int>>& rings);

  int nodes() const { return static_cast<int>(start_.size()) - 1; }
  // Node i's neighbours are [begin(i), end(i)).
  const int* begin(int i) const { return nodes_.data() + start_[i]; }
  const int* end(int i) const { return nodes_.data() + start_[i + 1]; }
  int size(int i) const { return start_[i + 1] - start_[i]; }

  // Node i's neighbours as a range, for range-for.
  struct Ring {
    const int* first;
    const int* last;
    const int* begin() const { return first; }
    const int* end() const { return last; }
  };
  Ring ring(int i) const { return {begin(i), end(i)}; }

 private:
  std::vector<int> start_{0};
  std::vector<int> nodes_;
};

}  // namespace retexture
