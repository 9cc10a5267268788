// SPDX-License-Identifier: GPL-3.0-or-later
// retexture-mask-tool: makes and shows the real clips' reference masks (run by hand, not a test).
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "contact_sheet.hpp"
#include "mask_propagator.hpp"
#include "mask_spec.hpp"
#include "real_clip_list.hpp"

using namespace retexture;
namespace fs = std::filesystem;

namespace {

void usage() {
  std::printf(
      "usage: retexture-mask-tool make SPEC FRAMES_DIR MASK_DIR [--sheet OUT.png]\n"
      "       retexture-mask-tool sheet FRAMES_DIR OUT.png [--step N] [--masks MASK_DIR] [--grid]\n"
      "                                [--from F] [--to G]\n"
      "make: propagates the surface from frame 0 (spec: see tests/real/mask_spec.hpp) and writes\n"
      "  MASK_DIR/key.png, ref_NNNN.png and occ_NNNN.png (bilevel PNG at the spec's work width).\n"
      "sheet: frames every N (default 30) with the masks' outlines (green surface, red occluder);\n"
      "  --grid draws a 50 px grid in image coordinates, for writing the spec's polygons.\n");
}

bool writeBilevel(const std::string& path, const cv::Mat1b& m) {
  return cv::imwrite(path, m, {cv::IMWRITE_PNG_BILEVEL, 1, cv::IMWRITE_PNG_COMPRESSION, 9});
}

void drawGrid(cv::Mat3b& img) {
  for (int x = 0; x < img.cols; x += 50) {
    cv::line(img, {x, 0}, {x, img.rows - 1},
             x % 100 ? cv::Scalar(0, 200, 255) : cv::Scalar(255, 0, 255), 1);
    cv::putText(img, std::to_string(x), {x + 2, img.rows - 4}, cv::FONT_HERSHEY_PLAIN, 0.9,
                {255, 255, 0});
  }
  for (int y = 0; y < img.rows; y += 50) {
    cv::line(img, {0, y}, {img.cols - 1, y},
             y % 100 ? cv::Scalar(0, 200, 255) : cv::Scalar(255, 0, 255), 1);
    cv::putText(img, std::to_string(y), {2, y - 2}, cv::FONT_HERSHEY_PLAIN, 0.9, {255, 255, 0});
  }
}

int make(const std::string& specPath, const std::string& framesDir, const std::string& maskDir,
         const std::string& sheetPath) {
  real::MaskSpec spec;
  std::string error;
  if (!spec.read(specPath, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  const std::vector<std::string> files = bench::RealClipList::framePaths(framesDir);
  if (files.empty()) {
    std::fprintf(stderr, "no frame_%%04d.png in %s\n", framesDir.c_str());
    return 1;
  }
  fs::create_directories(maskDir);
  real::MaskPropagator propagator(spec);
  bench::ContactSheet sheet(360, 4);
  const int last = static_cast<int>(files.size()) - 1;
  for (int i = 0; i <= last; ++i) {
    const cv::Mat3b image = cv::imread(files[i], cv::IMREAD_COLOR);
    const double s = spec.workWidth > 0 ? double(spec.workWidth) / image.cols : 1.0;
    cv::Mat3b work = image;
    if (s != 1.0) cv::resize(image, work, {}, s, s, cv::INTER_AREA);
    cv::Mat1b occluder;
    const cv::Mat1b mask = propagator.next(work, i, s, occluder);
    if (i % spec.step != 0 && i != last) continue;
    char name[32];
    std::snprintf(name, sizeof name, "/ref_%04d.png", i);
    bool ok = writeBilevel(maskDir + name, mask);
    if (i == 0) ok = ok && writeBilevel(maskDir + "/key.png", mask);
    std::snprintf(name, sizeof name, "/occ_%04d.png", i);
    if (cv::countNonZero(occluder) > 0)
      ok = ok && writeBilevel(maskDir + name, occluder);
    else
      fs::remove(maskDir + name);
    if (!ok) {
      std::fprintf(stderr, "cannot write masks into %s\n", maskDir.c_str());
      return 1;
    }
    sheet.add(work, "frame " + std::to_string(i), {{mask, {0, 255, 0}}, {occluder, {0, 0, 255}}});
    std::fprintf(stderr, "frame %d: %d surface px, %d occluder px\n", i, cv::countNonZero(mask),
                 cv::countNonZero(occluder));
  }
  if (!sheetPath.empty() && !sheet.write(sheetPath)) {
    std::fprintf(stderr, "cannot write %s\n", sheetPath.c_str());
    return 1;
  }
  return 0;
}

int showSheet(const std::string& framesDir, const std::string& out, int step,
              const std::string& maskDir, bool grid, int from, int to) {
  const std::vector<std::string> files = bench::RealClipList::framePaths(framesDir);
  bench::ContactSheet sheet(grid ? 480 : 320, grid ? 3 : 4);
  const int last = static_cast<int>(files.size()) - 1;
  for (int i = from; i <= std::min(last, to); ++i) {
    if (i % step != 0 && i != last) continue;
    cv::Mat3b image = cv::imread(files[i], cv::IMREAD_COLOR);
    if (grid) drawGrid(image);
    std::vector<bench::ContactSheet::Outline> outlines;
    char name[32];
    for (const char* kind : {"ref", "occ"}) {
      std::snprintf(name, sizeof name, "/%s_%04d.png", kind, i);
      const cv::Mat1b m =
          maskDir.empty() ? cv::Mat1b() : cv::imread(maskDir + name, cv::IMREAD_GRAYSCALE);
      outlines.push_back({m, kind[0] == 'r' ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 0, 255)});
    }
    sheet.add(image, "frame " + std::to_string(i), outlines);
  }
  if (!sheet.write(out)) {
    std::fprintf(stderr, "no frames in %s, or cannot write %s\n", framesDir.c_str(), out.c_str());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> a(argv + 1, argv + argc);
  if (a.size() >= 4 && a[0] == "make") {
    const std::string sheet = a.size() >= 6 && a[4] == "--sheet" ? a[5] : "";
    return make(a[1], a[2], a[3], sheet);
  }
  if (a.size() >= 3 && a[0] == "sheet") {
    int step = 30;
    std::string masks;
    bool grid = false;
    int from = 0, to = 1 << 30;
    for (size_t i = 3; i + 1 < a.size(); ++i) {
      if (a[i] == "--grid") {
        grid = true;
        --i;  // no value
      } else if (a[i] == "--from") {
        from = std::stoi(a[i + 1]);
      } else if (a[i] == "--to") {
        to = std::stoi(a[i + 1]);
      } else if (a[i] == "--step") {
        step = std::max(1, std::stoi(a[i + 1]));
      } else if (a[i] == "--masks") {
        masks = a[i + 1];
      }
      ++i;
    }
    if (a.back() == "--grid") grid = true;
    return showSheet(a[1], a[2], step, masks, grid, from, to);
  }
  usage();
  return a.empty() || a[0] == "--help" ? 0 : 2;
}
