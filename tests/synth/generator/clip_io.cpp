// SPDX-License-Identifier: GPL-3.0-or-later
// ClipIo: the on-disk clip format.
#include "generator/clip_io.hpp"

#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

namespace retexture::synth {

std::string ClipIo::path(const std::string& dir, const char* stem, int index, const char* ext) {
  char name[64];
  std::snprintf(name, sizeof name, "/%s_%04d.%s", stem, index, ext);
  return dir + name;
}

Status ClipIo::writeMeta(const std::string& dir, const SceneConfig& c, cv::Size2d extent) {
  std::ofstream out(dir + "/meta.json");
  if (!out) return Status::error("cannot write " + dir + "/meta.json");
  out << "{\n"
      << "  \"scene\": \"" << sceneName(c.kind) << "\",\n"
      << "  \"width\": " << c.width << ",\n  \"height\": " << c.height << ",\n"
      << "  \"frames\": " << c.frames << ",\n  \"seed\": " << c.seed << ",\n"
      << "  \"noise_sigma\": " << c.effectiveNoise() << ",\n"
      << "  \"supersample\": " << c.supersample << ",\n  \"speed\": " << c.speed << ",\n"
      << "  \"blur_samples\": " << c.effectiveBlurSamples() << ",\n"
      << "  \"extent\": [" << extent.width << ", " << extent.height << "],\n"
      << "  \"gt\": \"gt_%04d.f32: float32 little-endian, row-major, (s, t) per pixel in texture "
         "px,"
         " NaN outside the mask\",\n"
      << "  \"mask\": \"mask_%04d.png: 255 = region visible at the pixel centre\",\n"
      << "  \"occluder\": \"occluder_%04d.png: 255 = an occluder in front of the region\",\n"
      << "  \"frame\": \"frame_%04d.png: BGR 8-bit\"\n"
      << "}\n";
  return out ? Status::success() : Status::error("cannot write " + dir + "/meta.json");
}

Status ClipIo::writeFrame(const std::string& dir, const ClipFrame& f) {
  const std::string img = path(dir, "frame", f.index, "png");
  const std::string mask = path(dir, "mask", f.index, "png");
  const std::string occluder = path(dir, "occluder", f.index, "png");
  try {
    if (!cv::imwrite(img, f.image) || !cv::imwrite(mask, f.mask) ||
        (!f.occluder.empty() && !cv::imwrite(occluder, f.occluder)))
      return Status::error("cannot write " + img);
  } catch (const cv::Exception& e) {
    return Status::error("cannot write " + img + ": " + e.what());
  }
  const std::string gt = path(dir, "gt", f.index, "f32");
  std::ofstream out(gt, std::ios::binary);
  for (int y = 0; y < f.gt.rows && out; ++y)
    out.write(reinterpret_cast<const char*>(f.gt.ptr(y)), f.gt.cols * sizeof(cv::Vec2f));
  return out ? Status::success() : Status::error("cannot write " + gt);
}

Status ClipIo::readFrame(const std::string& dir, int index, cv::Size size, ClipFrame& f) {
  f.index = index;
  f.image = cv::imread(path(dir, "frame", index, "png"), cv::IMREAD_COLOR);
  f.mask = cv::imread(path(dir, "mask", index, "png"), cv::IMREAD_GRAYSCALE);
  if (f.image.empty() || f.mask.empty() || f.image.size() != size || f.mask.size() != size)
    return Status::error("cannot read frame " + std::to_string(index) + " from " + dir);
  f.occluder = cv::imread(path(dir, "occluder", index, "png"), cv::IMREAD_GRAYSCALE);
  if (f.occluder.size() != size) f.occluder = cv::Mat1b::zeros(size);
  const std::string gt = path(dir, "gt", index, "f32");
  std::ifstream in(gt, std::ios::binary);
  f.gt.create(size);
  for (int y = 0; y < size.height && in; ++y)
    in.read(reinterpret_cast<char*>(f.gt.ptr(y)), size.width * sizeof(cv::Vec2f));
  if (!in) return Status::error("cannot read " + gt);
  f.shade.release();
  return Status::success();
}

}  // namespace retexture::synth
