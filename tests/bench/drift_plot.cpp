// SPDX-License-Identifier: GPL-3.0-or-later
// DriftPlot: axes with ticks, a linear scale clipped at 30 px, and a legend.
#include "drift_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace retexture::bench {

namespace {
const cv::Scalar kColours[] = {{200, 90, 20},  {40, 40, 220},   {30, 160, 30}, {0, 150, 230},
                               {160, 40, 160}, {120, 120, 120}, {20, 200, 200}};

double niceStep(double range) {
  const double raw = range / 5;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}
}  // namespace

cv::Mat3b DriftPlot::draw(const std::vector<BenchRow>& rows, const std::string& scene, int width,
                          int height) {
  const int w = 640, h = 400, left = 60, right = 150, top = 34, bottom = 44;
  cv::Mat3b img(h, w, cv::Vec3b(255, 255, 255));
  std::vector<const BenchRow*> lines;
  double ymax = 1.0;
  int frames = 2;
  for (const BenchRow& r : rows) {
    if (r.scene != scene || r.width != width || r.height != height || !r.measured) continue;
    if (r.result.metrics.frames.empty()) continue;
    lines.push_back(&r);
    frames = std::max(frames, static_cast<int>(r.result.metrics.frames.size()));
    for (const auto& f : r.result.metrics.frames)
      if (std::isfinite(f.driftMedian)) ymax = std::max(ymax, f.driftMedian);
  }
  // Static paste can drift far more than the rest: clip so the trackers stay readable.
  const bool clipped = ymax * 1.05 > 30.0;
  ymax = std::min(ymax * 1.05, 30.0);
  const double step = niceStep(ymax);
  ymax = std::ceil(ymax / step) * step;
  const cv::Rect plot(left, top, w - left - right, h - top - bottom);
  auto px = [&](double frame, double drift) {
    return cv::Point2d(plot.x + plot.width * frame / (frames - 1),
                       plot.y + plot.height * (1 - std::min(drift, ymax) / ymax));
  };
  const cv::Scalar black(0, 0, 0), grey(210, 210, 210);
  char label[64];
  for (double y = 0; y <= ymax + 1e-9; y += step) {
    const cv::Point2d a = px(0, y), b = px(frames - 1, y);
    cv::line(img, a, b, grey, 1, cv::LINE_AA);
    std::snprintf(label, sizeof label, step < 1 ? "%.1f" : "%.0f", y);
    cv::putText(img, label, a + cv::Point2d(-40, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1,
                cv::LINE_AA);
  }
  const double xstep = niceStep(frames - 1);
  for (double x = 0; x <= frames - 1 + 1e-9; x += xstep) {
    const cv::Point2d a = px(x, 0);
    cv::line(img, a, a + cv::Point2d(0, 4), black, 1);
    std::snprintf(label, sizeof label, "%.0f", x);
    cv::putText(img, label, a + cv::Point2d(-8, 18), cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1,
                cv::LINE_AA);
  }
  cv::rectangle(img, plot, black, 1);
  cv::putText(img, "frame", cv::Point(plot.x + plot.width / 2 - 20, h - 8),
              cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  cv::putText(img, "px", cv::Point(8, plot.y + plot.height / 2), cv::FONT_HERSHEY_SIMPLEX, 0.45,
              black, 1, cv::LINE_AA);
  std::snprintf(label, sizeof label, "%s %dx%d: median drift (texture px)", scene.c_str(), width,
                height);
  cv::putText(img, label, cv::Point(left, 22), cv::FONT_HERSHEY_SIMPLEX, 0.55, black, 1,
              cv::LINE_AA);
  // Drawn last-first so the first methods (the reference and the engine) stay on top.
  for (size_t n = lines.size(); n-- > 0;) {
    const cv::Scalar colour = kColours[n % (sizeof kColours / sizeof kColours[0])];
    std::vector<cv::Point> pts;
    for (const auto& f : lines[n]->result.metrics.frames) {
      if (!std::isfinite(f.driftMedian)) continue;
      const cv::Point2d p = px(f.index, f.driftMedian);
      pts.emplace_back(cvRound(p.x), cvRound(p.y));
    }
    const int thickness = lines[n]->result.name == "engine" ? 3 : 2;
    cv::polylines(img, pts, false, colour, thickness, cv::LINE_AA);
    const cv::Point key(plot.br().x + 12, plot.y + 16 + 20 * static_cast<int>(n));
    cv::line(img, key, key + cv::Point(22, 0), colour, thickness, cv::LINE_AA);
    cv::putText(img, lines[n]->result.name, key + cv::Point(28, 4), cv::FONT_HERSHEY_SIMPLEX, 0.42,
                black, 1, cv::LINE_AA);
  }
  if (clipped)
    cv::putText(img, "(clipped at the top)", cv::Point(plot.br().x + 12, plot.br().y - 4),
                cv::FONT_HERSHEY_SIMPLEX, 0.38, black, 1, cv::LINE_AA);
  return img;
}

cv::Mat3b DriftPlot::tile(const std::vector<cv::Mat3b>& panels) {
  if (panels.empty()) return cv::Mat3b();
  const int w = panels[0].cols, h = panels[0].rows;
  const int rows = static_cast<int>((panels.size() + 1) / 2);
  cv::Mat3b out(rows * h, 2 * w, cv::Vec3b(255, 255, 255));
  for (size_t i = 0; i < panels.size(); ++i)
    panels[i].copyTo(out(cv::Rect(static_cast<int>(i % 2) * w, static_cast<int>(i / 2) * h, w, h)));
  return out;
}

}  // namespace retexture::bench
