// SPDX-License-Identifier: GPL-3.0-or-later
// StagedOutput: an output file (or PNG sequence) written under a temporary name beside it and
// renamed into place only when complete, so that a failed run leaves no half-written output.
#pragma once

#include <cstdint>
#include <string>

#include "retexture/status.hpp"

namespace retexture_clip {

class StagedOutput {
 public:
  // True for a printf pattern of one integer conversion, like out_%04d.png ("%%" is a literal %).
  static bool isSequence(const std::string& path);
  // `path` with the pattern's number set to `index`.
  static std::string sequenceName(const std::string& pattern, uint64_t index);

  StagedOutput() = default;
  ~StagedOutput();  // removes whatever was staged and not committed
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;

  // Creates the temporary file (or, for a sequence, directory) in the final path's directory.
  retexture::Status open(const std::string& path);
  // Where the writer writes: a file path, or for a sequence a pattern "<dir>/%06d<ext>".
  const std::string& stagingPath() const { return staging_; }
  const std::string& finalPath() const { return final_; }
  bool sequence() const { return sequence_; }
  // Renames into place (a sequence's `frames` files 0..frames-1). An existing output is replaced.
  retexture::Status commit(uint64_t frames = 0);
  // Removes what was staged.
  void discard();

 private:
  std::string final_;
  std::string staging_;
  std::string stagingDir_;  // sequences only
  bool sequence_ = false;
  bool committed_ = false;
};

}  // namespace retexture_clip
