// SPDX-License-Identifier: GPL-3.0-or-later
// retexture-image: the still-image contract and every bad-input case, run as a user would.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>

namespace {

struct CliRun {
  int status = -1;
  std::string err;
};

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "retexture_cli_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name() + "/";
    std::system(("rm -rf '" + dir_ + "' && mkdir -p '" + dir_ + "'").c_str());
    cv::Mat3b image(480, 640);
    cv::randu(image, 0, 255);
    cv::GaussianBlur(image, image, cv::Size(0, 0), 3);
    cv::circle(image, {320, 240}, 60, cv::Scalar(200, 120, 80), 6);  // Canny edges inside
    cv::imwrite(path("in.png"), image);
    cv::Mat1b mask(480, 640, uchar(0));
    cv::ellipse(mask, {320, 240}, {150, 110}, 20, 0, 360, 255, cv::FILLED);
    cv::imwrite(path("mask.png"), mask);
    cv::imwrite(path("tex.png"), cv::Mat3b(64, 64, cv::Vec3b(30, 160, 220)));
  }
  void TearDown() override { std::system(("rm -rf '" + dir_ + "'").c_str()); }

  std::string path(const std::string& name) const { return dir_ + name; }

  CliRun run(const std::string& args) const {
    const std::string errFile = path("stderr.txt");
    const std::string cmd =
        std::string("'") + RETEXTURE_IMAGE_BIN + "' " + args + " 2> '" + errFile + "' > /dev/null";
    CliRun r;
    r.status = std::system(cmd.c_str());
    std::ifstream in(errFile);
    std::stringstream ss;
    ss << in.rdbuf();
    r.err = ss.str();
    return r;
  }

  bool exists(const std::string& name) const { return std::ifstream(path(name)).good(); }

  // A failure: non-zero exit, exactly one line naming `what`, no output file.
  void expectFailure(const std::string& args, const std::string& what) {
    const CliRun r = run(args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_NE(r.err.find(what), std::string::npos) << "stderr: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "stderr: " << r.err;
    EXPECT_FALSE(exists("out.png")) << args;
  }

  std::string dir_;
};

TEST_F(CliTest, HelpSucceeds) {
  const CliRun r = run("--help");
  EXPECT_EQ(r.status, 0);
}

TEST_F(CliTest, RetexturesInsideAndKeepsOutsideBitForBit) {
  const CliRun r = run("--texture " + path("tex.png") + " --mask " + path("mask.png") +
                       " --shading-weight 1.0 " + path("in.png") + " " + path("out.png"));
  ASSERT_EQ(r.status, 0) << r.err;
  const cv::Mat3b in = cv::imread(path("in.png"));
  const cv::Mat3b out = cv::imread(path("out.png"));
  const cv::Mat1b mask = cv::imread(path("mask.png"), cv::IMREAD_GRAYSCALE);
  ASSERT_EQ(out.size(), in.size());
  cv::Mat1f inside, outside;
  cv::distanceTransform(mask, inside, cv::DIST_L2, 3);
  cv::distanceTransform(255 - mask, outside, cv::DIST_L2, 3);
  int checkedIn = 0, checkedOut = 0;
  for (int y = 0; y < in.rows; ++y)
    for (int x = 0; x < in.cols; ++x) {
      if (inside(y, x) > 2.f) {
        for (int c = 0; c < 3; ++c)
          ASSERT_NEAR(out(y, x)[c], cv::Vec3b(30, 160, 220)[c], 2) << x << "," << y;
        ++checkedIn;
      } else if (outside(y, x) > 2.f) {
        ASSERT_EQ(out(y, x), in(y, x)) << x << "," << y;
        ++checkedOut;
      }
    }
  EXPECT_GT(checkedIn, 40000);
  EXPECT_GT(checkedOut, 200000);
}

// Eq. 12 at m_t = 0 (shading=guo): Y = Yi.
TEST_F(CliTest, ShadingWeightZeroKeepsLuma) {
  const CliRun r =
      run("--texture " + path("tex.png") + " --mask " + path("mask.png") +
          " --shading guo --shading-weight 0 " + path("in.png") + " " + path("out.png"));
  ASSERT_EQ(r.status, 0) << r.err;
  cv::Mat1b yin, yout;
  cv::cvtColor(cv::imread(path("in.png")), yin, cv::COLOR_BGR2GRAY);
  cv::cvtColor(cv::imread(path("out.png")), yout, cv::COLOR_BGR2GRAY);
  cv::Mat diff;
  cv::absdiff(yin, yout, diff);
  double maxDiff = 0;
  cv::minMaxLoc(diff, nullptr, &maxDiff);
  EXPECT_LE(maxDiff, 2.0);
  EXPECT_GT(cv::norm(cv::imread(path("in.png")), cv::imread(path("out.png")), cv::NORM_L1), 1e5)
      << "chroma should have changed";
}

TEST_F(CliTest, DebugMeshWritten) {
  const CliRun r =
      run("--texture " + path("tex.png") + " --mask " + path("mask.png") + " --debug-mesh " +
          path("mesh.png") + " " + path("in.png") + " " + path("out.jpg"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(exists("out.jpg"));
  EXPECT_TRUE(exists("mesh.png"));
}

TEST_F(CliTest, MissingTexture) {
  expectFailure("--texture " + path("nope.png") + " --mask " + path("mask.png") + " " +
                    path("in.png") + " " + path("out.png"),
                "nope.png");
}

TEST_F(CliTest, UnreadableInput) {
  std::ofstream(path("junk.png")) << "not an image";
  expectFailure("--texture " + path("tex.png") + " --mask " + path("mask.png") + " " +
                    path("junk.png") + " " + path("out.png"),
                "junk.png");
}

TEST_F(CliTest, MissingMask) {
  expectFailure("--texture " + path("tex.png") + " --mask " + path("gone.png") + " " +
                    path("in.png") + " " + path("out.png"),
                "gone.png");
}

TEST_F(CliTest, MaskSizeMismatchNamesBothSizes) {
  cv::imwrite(path("small.png"), cv::Mat1b(240, 320, uchar(255)));
  const CliRun r = run("--texture " + path("tex.png") + " --mask " + path("small.png") + " " +
                       path("in.png") + " " + path("out.png"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("320x240"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("640x480"), std::string::npos) << r.err;
  EXPECT_FALSE(exists("out.png"));
}

TEST_F(CliTest, EmptyMask) {
  cv::imwrite(path("empty.png"), cv::Mat1b(480, 640, uchar(0)));
  expectFailure("--texture " + path("tex.png") + " --mask " + path("empty.png") + " " +
                    path("in.png") + " " + path("out.png"),
                "empty");
}

TEST_F(CliTest, TextureSwatchIsSynthesizedOverTheRegion) {
  // A striped swatch: the region shows its two colours, half and half, the outside stays.
  cv::Mat3b swatch(48, 48, cv::Vec3b(20, 40, 200));
  for (int x = 0; x < 48; x += 8) swatch(cv::Rect(x, 0, 4, 48)).setTo(cv::Vec3b(200, 220, 30));
  cv::imwrite(path("swatch.png"), swatch);
  const CliRun r =
      run("--texture-swatch " + path("swatch.png") + " --swatch-seed 3 --mask " + path("mask.png") +
          " --shading-weight 1.0 " + path("in.png") + " " + path("out.png"));
  ASSERT_EQ(r.status, 0) << r.err;
  const cv::Mat3b in = cv::imread(path("in.png")), out = cv::imread(path("out.png"));
  cv::Mat1b mask = cv::imread(path("mask.png"), cv::IMREAD_GRAYSCALE), core;
  cv::erode(mask, core, cv::Mat(), cv::Point(-1, -1), 3);
  EXPECT_NEAR(cv::mean(out, core)[0], cv::mean(swatch)[0], 10.0);
  EXPECT_NEAR(cv::mean(out, core)[2], cv::mean(swatch)[2], 10.0);
  cv::Mat1b far;
  cv::dilate(mask, far, cv::Mat(), cv::Point(-1, -1), 3);
  cv::Mat diff;
  cv::absdiff(in, out, diff);
  diff.setTo(cv::Scalar::all(0), far);
  EXPECT_EQ(cv::norm(diff, cv::NORM_INF), 0.0);
  std::remove(path("out.png").c_str());
  expectFailure("--texture " + path("tex.png") + " --texture-swatch " + path("swatch.png") +
                    " --mask " + path("mask.png") + " " + path("in.png") + " " + path("out.png"),
                "--texture-swatch");
  expectFailure("--texture-swatch " + path("tex.png") + " --swatch-seed x --mask " +
                    path("mask.png") + " " + path("in.png") + " " + path("out.png"),
                "--swatch-seed");
}

TEST_F(CliTest, ValuesOutOfRange) {
  const std::string files = " --texture " + path("tex.png") + " --mask " + path("mask.png") + " " +
                            path("in.png") + " " + path("out.png");
  expectFailure("--shading-weight 1.5" + files, "shading-weight");
  expectFailure("--mesh-spacing 2" + files, "mesh-spacing");
  expectFailure("--texture-scale 0" + files, "texture-scale");
  expectFailure("--k1 -1" + files, "k1");
  expectFailure("--k2 abc" + files, "k2");
}

TEST_F(CliTest, UsageErrors) {
  expectFailure(path("in.png") + " " + path("out.png"), "--texture");
  expectFailure(
      "--texture " + path("tex.png") + " --mask " + path("mask.png") + " " + path("in.png"),
      "OUTPUT");
  expectFailure("--bogus 1 " + path("in.png") + " " + path("out.png"), "--bogus");
  expectFailure("--texture " + path("tex.png") + " --mask " + path("mask.png") + " " +
                    path("in.png") + " " + path("out.xyz"),
                "out.xyz");
}

}  // namespace
