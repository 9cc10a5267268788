// SPDX-License-Identifier: GPL-3.0-or-later
// ProgressMeter: frames done and total, fps, ETA and the pass, drawn as a bar or as lines.
#include "progress_meter.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace retexture_clip {
namespace {

double steadySeconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

std::string clockText(double seconds) {
  const long s = std::lround(seconds);
  char text[32];
  if (s >= 3600)
    std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(text, sizeof text, "%ld:%02ld", s / 60, s % 60);
  return text;
}

constexpr int kBarWidth = 24;
constexpr double kMinRateSeconds = 0.05;
constexpr uint64_t kLinesWhenUnknown = 100;  // frames between plain lines when the total is unknown

}  // namespace

ProgressMeter::Mode ProgressMeter::modeFor(std::FILE* out, bool quiet) {
  if (quiet) return Mode::Quiet;
  return isatty(fileno(out)) ? Mode::Bar : Mode::Lines;
}

ProgressMeter::ProgressMeter(Mode mode, std::FILE* out, Clock clock)
    : mode_(mode), out_(out), clock_(clock ? std::move(clock) : Clock(steadySeconds)) {}

ProgressMeter::~ProgressMeter() {
  if (open_ && mode_ == Mode::Bar) std::fputc('\n', out_);
}

void ProgressMeter::begin(const std::string& pass, uint64_t total) {
  if (open_) end();
  pass_ = pass;
  total_ = total;
  done_ = 0;
  start_ = clock_();
  lastDraw_ = -1.0;
  lastTenth_ = 0;
  open_ = true;
  if (mode_ == Mode::Bar) draw();
}

std::string ProgressMeter::status() const {
  const double elapsed = clock_() - start_;
  // A rate over the first few milliseconds would be noise (a million fps).
  const double fps = elapsed >= kMinRateSeconds ? done_ / elapsed : 0.0;
  std::string text = std::to_string(done_);
  if (total_ > 0) text += "/" + std::to_string(total_);
  text += " frames";
  if (fps > 0.0) {
    char rate[32];
    std::snprintf(rate, sizeof rate, ", %.1f fps", fps);
    text += rate;
  }
  if (total_ > 0 && done_ < total_ && fps > 0.0)
    text += ", ETA " + clockText((total_ - done_) / fps);
  else if (total_ > 0 && done_ >= total_)
    text += ", " + clockText(elapsed) + " elapsed";
  return text;
}

void ProgressMeter::update(uint64_t done) {
  if (!open_ || mode_ == Mode::Quiet) return;
  done_ = done;
  if (total_ > 0 && done_ > total_) total_ = done_;  // an estimated total was short
  if (mode_ == Mode::Bar) {
    if (clock_() - lastDraw_ >= 0.1) draw();
    return;
  }
  const uint64_t step = total_ > 0 ? (total_ + 9) / 10 : kLinesWhenUnknown;
  if (done_ / step > lastTenth_ && done_ < total_) {
    lastTenth_ = done_ / step;
    line();
  }
}

void ProgressMeter::end() {
  if (!open_) return;
  total_ = done_;  // an estimate may have been off
  if (mode_ == Mode::Bar) {
    draw();
    std::fputc('\n', out_);
  } else if (mode_ == Mode::Lines) {
    line();
  }
  std::fflush(out_);
  open_ = false;
}

void ProgressMeter::abandon() {
  if (open_ && mode_ == Mode::Bar) std::fputc('\n', out_);
  std::fflush(out_);
  open_ = false;
}

void ProgressMeter::note(const std::string& message) {
  if (mode_ == Mode::Quiet) return;
  if (open_ && mode_ == Mode::Bar) std::fputs("\r\033[K", out_);
  std::fprintf(out_, "retexture-clip: %s\n", message.c_str());
  if (open_ && mode_ == Mode::Bar) draw();
  std::fflush(out_);
}

void ProgressMeter::draw() {
  lastDraw_ = clock_();
  std::string bar(kBarWidth, '.');
  if (total_ > 0) {
    const auto filled = static_cast<size_t>(kBarWidth * std::min<uint64_t>(done_, total_) / total_);
    bar.replace(0, filled, filled, '#');
  }
  // \r and erase-to-end-of-line: the one line is redrawn in place.
  std::fprintf(out_, "\r%-14s [%s] %s\033[K", pass_.c_str(), bar.c_str(), status().c_str());
  std::fflush(out_);
}

void ProgressMeter::line() {
  std::fprintf(out_, "retexture-clip: %s %s\n", pass_.c_str(), status().c_str());
  std::fflush(out_);
}

}  // namespace retexture_clip
