// SPDX-License-Identifier: GPL-3.0-or-later
// retexture-look-strip: before/after strips of a clip (input | before options | after options).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "retexture/engine.hpp"
#include "retexture/engine_options.hpp"

namespace {

const char* kUsage =
    "Usage: retexture-look-strip --input CLIP (--mask M | --rect x,y,w,h) --out STRIP.png\n"
    "         [--texture T | --tartan] [--frames 0,30,60] [--panel-width 320]\n"
    "         [--shading-weight W] [--texture-scale F] [--first N] [--crop x,y,w,h]\n"
    "         [--before key=value,...] [--after key=value,...]\n"
    "CLIP is a directory of frame_%04d.png, read from frame N (the key frame) and cropped.\n"
    "Each listed frame (counted from N) becomes a row: the input, before and after.\n"
    "Before is shading=guo,texture-filter=bilinear and after the defaults, unless --before or\n"
    "--after gives engine options (the element's property names) instead.\n"
    "--tartan: a generated red-and-navy tartan instead of a texture file.\n";

struct Options {
  std::string input, mask, rect, texture, out;
  bool tartan = false;
  std::vector<int> frames = {0, 30, 60};
  int panelWidth = 320;
  double shadingWeight = retexture::EngineConfig().shadingWeight;
  double textureScale = 1.0;
  int first = 0;
  std::string crop;
  std::string before = "shading=guo,texture-filter=bilinear", after;
};

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool more = i + 1 < argc;
    if (a == "--tartan") {
      o.tartan = true;
    } else if (more && a == "--input") {
      o.input = argv[++i];
    } else if (more && a == "--mask") {
      o.mask = argv[++i];
    } else if (more && a == "--rect") {
      o.rect = argv[++i];
    } else if (more && a == "--texture") {
      o.texture = argv[++i];
    } else if (more && a == "--out") {
      o.out = argv[++i];
    } else if (more && a == "--panel-width") {
      o.panelWidth = std::atoi(argv[++i]);
    } else if (more && a == "--shading-weight") {
      o.shadingWeight = std::atof(argv[++i]);
    } else if (more && a == "--first") {
      o.first = std::atoi(argv[++i]);
    } else if (more && a == "--before") {
      o.before = argv[++i];
    } else if (more && a == "--after") {
      o.after = argv[++i];
    } else if (more && a == "--crop") {
      o.crop = argv[++i];
    } else if (more && a == "--texture-scale") {
      o.textureScale = std::atof(argv[++i]);
    } else if (more && a == "--frames") {
      o.frames.clear();
      std::stringstream list(argv[++i]);
      for (std::string n; std::getline(list, n, ',');) o.frames.push_back(std::atoi(n.c_str()));
    } else {
      return false;
    }
  }
  return !o.input.empty() && !o.out.empty() && (o.mask.empty() != o.rect.empty()) &&
         (o.tartan || !o.texture.empty()) && !o.frames.empty() && o.panelWidth >= 16;
}

// Red and navy bands with thin white and green stripes, woven (alternate texels per direction).
cv::Mat3b tartan(int size) {
  auto band = [](int i) {
    const int p = i % 96;
    if (p < 36) return cv::Vec3b(40, 30, 170);    // red
    if (p < 40) return cv::Vec3b(235, 235, 235);  // white
    if (p < 76) return cv::Vec3b(90, 30, 25);     // navy
    if (p < 84) return cv::Vec3b(40, 110, 30);    // green
    return cv::Vec3b(40, 30, 170);
  };
  cv::Mat3b t(size, size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) t(y, x) = ((x + y) & 2) ? band(x) : band(y);
  return t;
}

retexture::FrameView viewOf(cv::Mat3b& bgr) {
  retexture::FrameView v;
  v.format = retexture::PixelFormat::BGR;
  v.width = bgr.cols;
  v.height = bgr.rows;
  v.data[0] = bgr.data;
  v.stride[0] = static_cast<int>(bgr.step[0]);
  return v;
}

// The next frame of a directory of frame_%04d.png; empty when the clip has ended.
class Clip {
 public:
  Clip(const std::string& path, int first) : path_(path), index_(first) {}
  cv::Mat3b next() {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%04d.png", index_++);
    return cv::imread(path_ + name, cv::IMREAD_COLOR);
  }

 private:
  std::string path_;
  int index_ = 0;
};

// Applies "key=value,key=value" (engine option names) to `config`; false after a message.
bool applyOptions(const std::string& list, retexture::EngineConfig& config) {
  std::stringstream items(list);
  for (std::string item; std::getline(items, item, ',');) {
    const size_t eq = item.find('=');
    const retexture::Status st =
        eq == std::string::npos
            ? retexture::Status::error("'" + item + "' is not key=value")
            : retexture::setEngineOption(config, item.substr(0, eq), item.substr(eq + 1));
    if (!st) {
      std::fprintf(stderr, "retexture-look-strip: %s\n", st.message().c_str());
      return false;
    }
  }
  return true;
}

cv::Mat3b panel(const cv::Mat3b& image, int width, const char* label) {
  cv::Mat3b p;
  const int height = image.rows * width / image.cols;
  cv::resize(image, p, cv::Size(width, height), 0, 0, cv::INTER_AREA);
  cv::putText(p, label, {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 3, cv::LINE_AA);
  cv::putText(p, label, {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {255, 255, 255}, 1, cv::LINE_AA);
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse(argc, argv, o)) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const std::string texturePath = o.tartan ? o.out + ".tartan.png" : o.texture;
  if (o.tartan && !cv::imwrite(texturePath, tartan(512))) return 1;
  retexture::EngineConfig after;
  after.texturePath = texturePath;
  after.shadingWeight = o.shadingWeight;
  after.textureScale = o.textureScale;
  if (!o.mask.empty()) {
    after.regionSource = retexture::RegionSource::Mask;
    after.regionMaskPath = o.mask;
  } else {
    after.regionSource = retexture::RegionSource::Rect;
    retexture::RectI& r = after.regionRect;
    if (std::sscanf(o.rect.c_str(), "%d,%d,%d,%d", &r.x, &r.y, &r.width, &r.height) != 4) {
      std::fputs(kUsage, stderr);
      return 2;
    }
  }
  retexture::EngineConfig before = after;
  if (!applyOptions(o.before, before) || !applyOptions(o.after, after)) return 2;
  // The labels name the options, or for the defaults the look they give.
  const bool lookDefaults = o.before == Options().before && o.after.empty();
  const std::string beforeLabel = lookDefaults ? "before: guo, bilinear" : "before: " + o.before;
  const std::string afterLabel = lookDefaults ? "after: ratio, trilinear" : "after: " + o.after;
  retexture::Engine engines[2] = {retexture::Engine(before), retexture::Engine(after)};
  for (const retexture::Engine& e : engines)
    if (!e.valid()) {
      std::fprintf(stderr, "retexture-look-strip: %s\n", e.error().message().c_str());
      return 1;
    }
  Clip clip(o.input, o.first);
  cv::Rect crop;
  if (!o.crop.empty() && std::sscanf(o.crop.c_str(), "%d,%d,%d,%d", &crop.x, &crop.y, &crop.width,
                                     &crop.height) != 4) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const int last = *std::max_element(o.frames.begin(), o.frames.end());
  std::vector<cv::Mat3b> rows;
  for (int i = 0; i <= last; ++i) {
    cv::Mat3b frame = clip.next();
    if (frame.empty()) break;
    if (!crop.empty()) frame = frame(crop & cv::Rect(0, 0, frame.cols, frame.rows)).clone();
    cv::Mat3b out[2] = {frame.clone(), frame.clone()};
    for (int e = 0; e < 2; ++e) {
      retexture::FrameView v = viewOf(out[e]);
      engines[e].process(v);
    }
    if (std::find(o.frames.begin(), o.frames.end(), i) == o.frames.end()) continue;
    const std::string n = " " + std::to_string(i);
    cv::Mat3b row;
    cv::hconcat(std::vector<cv::Mat3b>{panel(frame, o.panelWidth, ("input" + n).c_str()),
                                       panel(out[0], o.panelWidth, beforeLabel.c_str()),
                                       panel(out[1], o.panelWidth, afterLabel.c_str())},
                row);
    rows.push_back(row);
  }
  if (o.tartan) std::filesystem::remove(texturePath);
  if (rows.empty()) {
    std::fprintf(stderr, "retexture-look-strip: no listed frame in %s\n", o.input.c_str());
    return 1;
  }
  cv::Mat3b strip;
  cv::vconcat(rows, strip);
  if (!cv::imwrite(o.out, strip, {cv::IMWRITE_PNG_COMPRESSION, 9})) return 1;
  std::printf("wrote %s (%zu frames)\n", o.out.c_str(), rows.size());
  return 0;
}
