// SPDX-License-Identifier: GPL-3.0-or-later
// ProgressMeter: the tool's progress: a one-line bar on a terminal, plain lines otherwise, or none.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>

namespace retexture_clip {

class ProgressMeter {
 public:
  enum class Mode { Bar, Lines, Quiet };
  using Clock = std::function<double()>;  // seconds, monotonic

  // Bar when `out` is a terminal, else Lines; Quiet when `quiet`.
  static Mode modeFor(std::FILE* out, bool quiet);

  explicit ProgressMeter(Mode mode, std::FILE* out = stderr, Clock clock = {});
  ~ProgressMeter();

  // Starts a pass ("decode", "forward", ...) of `total` frames (0: not known in advance).
  void begin(const std::string& pass, uint64_t total);
  // The pass's total once known (the decoder estimates it after its first frame).
  void setTotal(uint64_t total) { total_ = total; }
  // `done` frames of the current pass are finished; redraws at most 10 times a second (Bar) or
  // prints a line at every tenth of the pass (Lines).
  void update(uint64_t done);
  // Ends the current pass with its final count.
  void end();
  // Ends the current pass where it is, after an error: the bar keeps its line, no summary.
  void abandon();
  // A message between passes (e.g. what happens to the audio); on its own line in every mode
  // but Quiet.
  void note(const std::string& message);

  Mode mode() const { return mode_; }
  // "12/90 frames, 30.1 fps, ETA 0:03" for the current pass (what both modes show).
  std::string status() const;

 private:
  void draw();
  void line();

  Mode mode_;
  std::FILE* out_;
  Clock clock_;
  std::string pass_;
  uint64_t total_ = 0;
  uint64_t done_ = 0;
  double start_ = 0.0;
  double lastDraw_ = -1.0;
  uint64_t lastTenth_ = 0;
  bool open_ = false;  // a pass has begun and not ended
};

}  // namespace retexture_clip
