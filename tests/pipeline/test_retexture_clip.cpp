// SPDX-License-Identifier: GPL-3.0-or-later
// retexture-clip end to end: a generated clip with an AAC track, key frame in the middle; both
// directions retextured, every frame and the audio kept, the error cases, the progress modes.
#include <gst/gst.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>

#include "clip_decoder.hpp"
#include "media_pipeline.hpp"
#include "moving_square.hpp"

namespace fs = std::filesystem;
using retexture_clip::ClipDecoder;

namespace {

constexpr int kFrames = 60;
constexpr int kKey = 30;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

size_t lines(const std::string& text) {
  return static_cast<size_t>(std::count(text.begin(), text.end(), '\n'));
}

MovingSquare::Geometry geometry() {
  MovingSquare::Geometry g;
  g.frame = cv::Size(320, 240);
  g.side = 80;
  g.start = cv::Point(32, 40);
  g.velocity = cv::Point(2, 0);
  return g;
}

class RetextureClip : public ::testing::Test {
 protected:
  struct Run {
    int code = -1;
    std::string out, err;
  };

  void SetUp() override {
    gst_init(nullptr, nullptr);
    std::string pattern = (fs::temp_directory_path() / "test_retexture_clip-XXXXXX").string();
    dir_ = mkdtemp(pattern.data());
    makeClip();
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // The moving square as H.264 in MP4 with a sine tone in AAC, like a camera recording; the key
  // frame's mask, a wrong-sized mask and a checker texture beside it.
  void makeClip() {
    const MovingSquare square(geometry());
    {
      std::ofstream raw(path("clip.i420"), std::ios::binary);
      cv::Mat i420;
      for (int i = 0; i < kFrames; ++i) {
        cv::cvtColor(square.frame(i), i420, cv::COLOR_BGR2YUV_I420);
        raw.write(reinterpret_cast<const char*>(i420.data),
                  static_cast<std::streamsize>(i420.total()));
      }
    }
    retexture_clip::MediaPipeline p;
    ASSERT_TRUE(
        p.parse("filesrc location=" + path("clip.i420") +
                    " ! rawvideoparse width=320 height=240 format=i420 framerate=30/1 ! "
                    "x264enc speed-preset=ultrafast ! mp4mux name=mux ! filesink location=" +
                    path("in.mp4") +
                    " audiotestsrc num-buffers=60 samplesperbuffer=1470 ! "
                    "audio/x-raw,rate=44100 ! avenc_aac ! mux.",
                "clip")
            .ok());
    ASSERT_TRUE(p.play().ok());
    ASSERT_TRUE(p.waitEos(60).ok());
    fs::remove(path("clip.i420"));
    cv::imwrite(path("mask.png"), square.mask(kKey));
    cv::imwrite(path("mask50.png"), square.mask(50));
    cv::imwrite(path("small_mask.png"), cv::Mat1b(80, 100, uchar(255)));
    cv::Mat3b texture(64, 64);
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x)
        texture(y, x) = ((x / 8 + y / 8) % 2) ? cv::Vec3b(20, 20, 230) : cv::Vec3b(230, 230, 20);
    cv::imwrite(path("texture.png"), texture);
  }

  // Runs the tool with stdout and stderr to files (a pipe: not a terminal).
  Run run(const std::string& args) const {
    // A GStreamer critical (a misused API) aborts the tool and fails the test.
    const std::string command = "G_DEBUG=fatal-criticals " + std::string(RETEXTURE_CLIP_BIN) +
                                " --texture " + path("texture.png") + " --preset ultrafast " +
                                args + " >" + path("stdout.txt") + " 2>" + path("stderr.txt");
    Run r;
    const int status = std::system(command.c_str());
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(path("stdout.txt"));
    r.err = slurp(path("stderr.txt"));
    return r;
  }

  // Files the tool left beside its outputs besides the inputs (temporaries would show here).
  size_t leftovers() const {
    size_t n = 0;
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string name = e.path().filename().string();
      if (name[0] == '.') ++n;
    }
    return n;
  }

  // Mean absolute BGR difference inside `rect` between two frames.
  static double meanDiff(const cv::Mat& a, const cv::Mat& b, const cv::Rect& rect) {
    cv::Mat diff;
    cv::absdiff(a(rect), b(rect), diff);
    const cv::Scalar m = cv::mean(diff);
    return (m[0] + m[1] + m[2]) / 3.0;
  }

  void expectOneErrorLine(const Run& r, const std::string& contains) const {
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find(contains), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("out.mp4")));
    EXPECT_EQ(leftovers(), 0u) << "temporary files left behind";
  }

  fs::path dir_;
};

cv::Mat bgrOf(retexture_clip::ClipFrameStore& frames, uint64_t index) {
  retexture::FrameView view;
  EXPECT_TRUE(frames.frame(index, view).ok());
  cv::Mat yuv(view.height * 3 / 2, view.width, CV_8UC1, view.data[0]);  // the store is compact
  cv::Mat bgr;
  cv::cvtColor(yuv, bgr, cv::COLOR_YUV2BGR_I420);
  return bgr;
}

}  // namespace

TEST_F(RetextureClip, RetexturesBothDirectionsAndKeepsEveryFrameAndTheAudio) {
  const Run r = run("--mask " + path("mask.png") + " --key-frame " + std::to_string(kKey) +
                    " --quiet --memory 1 --contact-sheet " + path("sheet.png") + " --overlay " +
                    path("overlay.mp4") + " " + path("in.mp4") + " " + path("out.mp4"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "") << "--quiet prints nothing";
  EXPECT_EQ(leftovers(), 0u);
  ClipDecoder in, out, overlay;
  ASSERT_TRUE(in.decode(path("in.mp4"), {}).ok());
  ASSERT_TRUE(out.decode(path("out.mp4"), {}).ok());
  ASSERT_EQ(out.frames().count(), uint64_t(kFrames));
  EXPECT_EQ(out.pts(), in.pts()) << "timestamps from the input";
  EXPECT_EQ(out.info().fps_n, 30);
  EXPECT_TRUE(out.hasAudio()) << "the audio track is kept";
  ASSERT_TRUE(overlay.decode(path("overlay.mp4"), {}).ok());
  EXPECT_EQ(overlay.frames().count(), uint64_t(kFrames));
  // --memory 1 keeps 9 frames in memory: the rest went through the disk cache.
  // Every frame, before the key frame as after it, has a new texture on the square and the
  // background left alone.
  const MovingSquare square(geometry());
  double least = 1e9, background = 0.0;
  for (int i = 0; i < kFrames; ++i) {
    const cv::Mat a = bgrOf(in.frames(), i), b = bgrOf(out.frames(), i);
    const cv::Rect inside = square.rect(i) - cv::Point(-8, -8) - cv::Size(16, 16);
    least = std::min(least, meanDiff(a, b, inside));
    background = std::max(background, meanDiff(a, b, cv::Rect(0, 180, 320, 60)));
  }
  std::printf("square changed by >= %.1f levels in every frame; background <= %.2f\n", least,
              background);
  EXPECT_GT(least, 40.0);
  EXPECT_LT(background, 2.0);
  const cv::Mat sheet = cv::imread(path("sheet.png"));
  EXPECT_EQ(sheet.size(), cv::Size(6 * 320, 2 * (240 + 22)));  // frames 0 14 29 30 44 59
}

TEST_F(RetextureClip, TakesAnExtraKeyFrame) {
  const Run r =
      run("--mask " + path("mask.png") + " --key-frame 30 --extra-key-frame 50 " + "--extra-mask " +
          path("mask50.png") + " " + path("in.mp4") + " " + path("out.mp4"));
  ASSERT_EQ(r.code, 0) << r.err;
  ClipDecoder out;
  ASSERT_TRUE(out.decode(path("out.mp4"), {}).ok());
  EXPECT_EQ(out.frames().count(), uint64_t(kFrames));
  EXPECT_NE(r.err.find("retexture-clip: render+encode 60/60 frames, "), std::string::npos) << r.err;
}

TEST_F(RetextureClip, WritesAPngSequence) {
  fs::create_directory(path("seq"));
  const Run r = run("--rect 24,32,96,96 --quiet " + path("in.mp4") + " " + path("seq/f_%03d.png"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(std::distance(fs::directory_iterator(path("seq")), fs::directory_iterator()), kFrames);
  EXPECT_EQ(cv::imread(path("seq/f_059.png")).size(), cv::Size(320, 240));
  EXPECT_EQ(leftovers(), 0u);
}

TEST_F(RetextureClip, AnUnreadableInputIsOneClearError) {
  expectOneErrorLine(run("--rect 24,32,96,96 " + path("missing.mp4") + " " + path("out.mp4")),
                     "cannot read the input '" + path("missing.mp4") + "'");
  std::ofstream(path("text.mp4")) << "not a video\n";
  expectOneErrorLine(run("--rect 24,32,96,96 " + path("text.mp4") + " " + path("out.mp4")),
                     "cannot decode '" + path("text.mp4") + "'");
}

TEST_F(RetextureClip, AKeyFrameBeyondTheClipLeavesAnOldOutputAlone) {
  std::ofstream(path("old.mp4")) << "previous output\n";
  const Run r =
      run("--rect 24,32,96,96 --key-frame 60 --quiet " + path("in.mp4") + " " + path("old.mp4"));
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("--key-frame 60 is beyond the clip: it has 60 frames (0 to 59)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(slurp(path("old.mp4")), "previous output\n");
  EXPECT_EQ(leftovers(), 0u);
}

TEST_F(RetextureClip, AMaskOfTheWrongSizeIsOneClearError) {
  expectOneErrorLine(run("--mask " + path("small_mask.png") + " --key-frame 30 --quiet " +
                         path("in.mp4") + " " + path("out.mp4")),
                     "--mask '" + path("small_mask.png") + "' is 100x80, the video is 320x240");
}

TEST_F(RetextureClip, ABadOptionIsNamed) {
  Run r = run("--rect 24,32,96,96 --shading-weight 1.5 " + path("in.mp4") + " " + path("out.mp4"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--shading-weight is 1.5; it must be between 0 and 1"), std::string::npos)
      << r.err;
  r = run("--rect 24,32,96 " + path("in.mp4") + " " + path("out.mp4"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--rect: "), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("out.mp4")));
}

TEST_F(RetextureClip, PlainProgressLinesWhenNotATerminal) {
  const Run r = run("--rect 84,32,96,96 --key-frame 30 " + path("in.mp4") + " " + path("out.mp4"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << "no bar on a pipe";
  for (const char* pass : {"decode", "forward", "backward", "render+encode"}) {
    const std::string last = std::string("retexture-clip: ") + pass + " ";
    EXPECT_NE(r.err.find(last), std::string::npos) << pass << "\n" << r.err;
  }
  EXPECT_NE(r.err.find("retexture-clip: forward 30/30 frames, "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("retexture-clip: backward 30/30 frames, "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("retexture-clip: render+encode 60/60 frames, "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" fps, ETA "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("audio: copied through untouched"), std::string::npos) << r.err;
  EXPECT_LE(lines(r.err), 50u) << "a line per tenth of a pass, not per frame";
}

TEST_F(RetextureClip, OneProgressBarOnATerminal) {
  // script(1) gives the tool a pseudo-terminal for stdout and stderr.
  const std::string tool = std::string(RETEXTURE_CLIP_BIN) + " --texture " + path("texture.png") +
                           " --preset ultrafast --rect 84,32,96,96 --key-frame 30 " +
                           path("in.mp4") + " " + path("out.mp4");
  const std::string command =
      "script -qec '" + tool + "' /dev/null >" + path("tty.txt") + " 2>&1 </dev/null";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << slurp(path("tty.txt"));
  const std::string text = slurp(path("tty.txt"));
  for (const char* pass : {"decode", "forward", "backward", "render+encode"}) {
    EXPECT_NE(text.find(std::string("\r") + pass), std::string::npos) << pass << "\n" << text;
  }
  EXPECT_NE(text.find("[########################] 30/30 frames"), std::string::npos) << text;
  EXPECT_NE(text.find("\033[K"), std::string::npos) << "the line is redrawn in place";
  EXPECT_EQ(text.find("retexture-clip: forward"), std::string::npos) << "no plain lines";
  // One finished line per pass, the audio note and the summary.
  EXPECT_LE(lines(text), 8u) << text;
}

TEST_F(RetextureClip, CtrlCStopsBetweenFramesAndLeavesNoOutput) {
  const std::string command = "exec " + std::string(RETEXTURE_CLIP_BIN) + " --texture " +
                              path("texture.png") + " --rect 84,32,96,96 --key-frame 30 " +
                              path("in.mp4") + " " + path("out.mp4");
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fds[1], STDERR_FILENO);
    close(fds[0]);
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  close(fds[1]);
  // SIGINT once the forward pass is under way, read from the tool's own progress lines.
  std::string err;
  bool sent = false;
  char buffer[512];
  ssize_t n = 0;
  while ((n = read(fds[0], buffer, sizeof buffer)) > 0) {
    err.append(buffer, static_cast<size_t>(n));
    if (!sent && err.find("retexture-clip: forward ") != std::string::npos) {
      kill(pid, SIGINT);
      sent = true;
    }
  }
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(sent) << err;
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 130) << err;
  EXPECT_NE(err.find("retexture-clip: interrupted; no output was written\n"), std::string::npos)
      << err;
  EXPECT_FALSE(fs::exists(path("out.mp4")));
  EXPECT_EQ(leftovers(), 0u);
}
