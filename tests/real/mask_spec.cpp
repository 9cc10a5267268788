// SPDX-License-Identifier: GPL-3.0-or-later
// MaskSpec: the spec file's parser and its polygons as masks.
#include "mask_spec.hpp"

#include <fstream>
#include <opencv2/imgproc.hpp>
#include <sstream>

namespace retexture::real {

namespace {
bool parseRange(const std::string& s, int& first, int& last) {
  const size_t dash = s.find('-');
  try {
    first = std::stoi(s.substr(0, dash));
    last = dash == std::string::npos ? first : std::stoi(s.substr(dash + 1));
  } catch (...) {
    return false;
  }
  return first >= 0 && last >= first;
}

bool parseEdit(std::istringstream& in, MaskEdit& e) {
  std::string range, pt;
  if (!(in >> range) || !parseRange(range, e.first, e.last)) return false;
  while (in >> pt) {
    int x = 0, y = 0;
    if (std::sscanf(pt.c_str(), "%d,%d", &x, &y) != 2) return false;
    e.polygon.emplace_back(x, y);
  }
  return e.polygon.size() >= 3;
}
}  // namespace

bool MaskSpec::read(const std::string& path, std::string& error) {
  std::ifstream file(path);
  if (!file) {
    error = "cannot read " + path;
    return false;
  }
  std::string line;
  for (int n = 1; std::getline(file, line); ++n) {
    line = line.substr(0, line.find('#'));
    std::istringstream in(line);
    std::string key;
    if (!(in >> key)) continue;
    bool ok = true;
    if (key == "step") {
      ok = bool(in >> step) && step > 0;
    } else if (key == "work") {
      ok = bool(in >> workWidth);
    } else if (key == "band") {
      ok = bool(in >> band) && band > 0;
    } else if (key == "holes") {
      ok = bool(in >> holeRadius);
    } else if (key == "relearn") {
      relearn = true;
    } else if (key == "hull") {
      hull = true;
    } else if (key == "rect") {
      ok = bool(in >> rect.x >> rect.y >> rect.width >> rect.height);
    } else if (key == "fg" || key == "bg" || key == "occ") {
      MaskEdit e;
      e.kind = key == "fg" ? MaskEdit::Fg : key == "bg" ? MaskEdit::Bg : MaskEdit::Occ;
      ok = parseEdit(in, e);
      edits.push_back(e);
    } else {
      ok = false;
    }
    if (!ok) {
      error = path + ":" + std::to_string(n) + ": cannot read '" + line + "'";
      return false;
    }
  }
  return true;
}

cv::Mat1b MaskSpec::filled(MaskEdit::Kind kind, int frame, cv::Size size, double s) const {
  cv::Mat1b m = cv::Mat1b::zeros(size);
  for (const MaskEdit& e : edits) {
    if (e.kind != kind || frame < e.first || frame > e.last) continue;
    std::vector<cv::Point> p;
    for (const cv::Point& q : e.polygon) p.emplace_back(cvRound(q.x * s), cvRound(q.y * s));
    cv::fillPoly(m, std::vector<std::vector<cv::Point>>{p}, 255);
  }
  return m;
}

}  // namespace retexture::real
