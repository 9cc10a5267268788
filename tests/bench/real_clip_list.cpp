// SPDX-License-Identifier: GPL-3.0-or-later
// RealClipList: the list's parser and the committed masks, brought back to the frame size.
#include "real_clip_list.hpp"

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

namespace retexture::bench {

namespace fs = std::filesystem;

namespace {
std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return {};
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

cv::Mat1b loadScaled(const std::string& path, cv::Size size) {
  cv::Mat1b m = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (m.empty() || size.empty() || m.size() == size) return m;
  cv::Mat1b out;
  cv::resize(m, out, size, 0, 0, cv::INTER_NEAREST);
  return out;
}
}  // namespace

bool RealClipList::read(const std::string& path, std::vector<RealClip>& clips, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = "cannot read " + path;
    return false;
  }
  const fs::path base = fs::absolute(fs::path(path)).parent_path();
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream s(line);
    std::string field;
    while (std::getline(s, field, '|')) f.push_back(trim(field));
    if (f.size() != 8 || f[0].empty()) {
      error = path + ":" + std::to_string(n) + ": expected 8 fields separated by '|'";
      return false;
    }
    RealClip c{f[0], f[1], f[2], f[3], f[4], f[5], f[6], (base / f[7]).string()};
    clips.push_back(c);
  }
  return true;
}

std::vector<std::string> RealClipList::framePaths(const std::string& dir) {
  std::vector<std::string> files;
  for (int i = 0;; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%04d.png", i);
    if (!fs::exists(dir + name)) break;
    files.push_back(dir + name);
  }
  return files;
}

cv::Mat1b RealClipList::keyMask(const RealClip& clip, cv::Size size) {
  return loadScaled(clip.maskDir + "/key.png", size);
}

std::map<int, cv::Mat1b> RealClipList::masks(const RealClip& clip, const std::string& kind,
                                             cv::Size size) {
  std::map<int, cv::Mat1b> out;
  std::error_code ec;
  const std::string prefix = kind + "_";
  for (const auto& e : fs::directory_iterator(clip.maskDir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(prefix, 0) != 0 || e.path().extension() != ".png") continue;
    const int index = std::atoi(n.c_str() + prefix.size());
    const cv::Mat1b m = loadScaled(e.path().string(), size);
    if (!m.empty()) out[index] = m;
  }
  return out;
}

}  // namespace retexture::bench
