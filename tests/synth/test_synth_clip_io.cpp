// SPDX-License-Identifier: GPL-3.0-or-later
// retexture-synth CLI: the clip directory reads back bit-exactly as the in-memory render.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "generator/clip_io.hpp"
#include "generator/scene_renderer.hpp"

using namespace retexture::synth;
namespace fs = std::filesystem;

namespace {
bool sameBits(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int y = 0; y < a.rows; ++y)
    if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0) return false;
  return true;
}
int run(const std::string& args) {
  const int rc =
      std::system((std::string(RETEXTURE_SYNTH_BIN) + " " + args + " > /dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}
}  // namespace

TEST(SynthCli, WritesAClipThatReadsBackExactly) {
  const fs::path dir =
      fs::temp_directory_path() / ("retexture-synth-test-" + std::to_string(getpid()));
  fs::remove_all(dir);
  ASSERT_EQ(run("--scene arm --width 160 --height 120 --frames 3 --seed 5 --out " + dir.string()),
            0);
  EXPECT_TRUE(fs::exists(dir / "meta.json"));
  SceneConfig c;
  c.kind = SceneKind::Arm;
  c.width = 160;
  c.height = 120;
  c.frames = 3;
  c.seed = 5;
  SceneRenderer r(c);
  for (int i = 0; i < 3; ++i) {
    ClipFrame disk;
    ASSERT_TRUE(ClipIo::readFrame(dir.string(), i, cv::Size(160, 120), disk));
    const ClipFrame mem = r.render(i);
    EXPECT_TRUE(sameBits(disk.image, mem.image)) << i;
    EXPECT_TRUE(sameBits(disk.mask, mem.mask)) << i;
    EXPECT_TRUE(sameBits(disk.gt, mem.gt)) << i;
  }
  ClipFrame missing;
  EXPECT_FALSE(ClipIo::readFrame(dir.string(), 3, cv::Size(160, 120), missing));
  fs::remove_all(dir);
}

TEST(SynthCli, RejectsBadArguments) {
  EXPECT_EQ(run("--scene nosuch --out /tmp/x"), 2);
  EXPECT_EQ(run("--scene panel"), 2);
  EXPECT_EQ(run("--help"), 0);
}
