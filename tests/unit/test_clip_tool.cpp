// SPDX-License-Identifier: GPL-3.0-or-later
// retexture-clip's parts: the frame store, staged outputs, progress, contact sheet, decode/encode.
#include <gst/app/gstappsink.h>
#include <gst/gst.h>
#include <gtest/gtest.h>
#include <stdio.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "clip_command_line.hpp"
#include "clip_decoder.hpp"
#include "clip_encoder.hpp"
#include "clip_frame_store.hpp"
#include "contact_sheet.hpp"
#include "media_pipeline.hpp"
#include "progress_meter.hpp"
#include "retexture/engine_options.hpp"
#include "staged_output.hpp"

namespace fs = std::filesystem;
using retexture::FrameView;
using retexture::PixelFormat;
using retexture::Status;
using namespace retexture_clip;

namespace {

// A fresh directory under the build tree's temp dir, removed with the test.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "test_clip_tool-XXXXXX").string();
    path_ = mkdtemp(pattern.data());
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  const fs::path& path() const { return path_; }
  size_t entries() const {
    return std::distance(fs::directory_iterator(path_), fs::directory_iterator());
  }

 private:
  fs::path path_;
};

// An I420 frame with padded rows whose bytes depend on (frame, plane, x, y).
struct PaddedFrame {
  PaddedFrame(int width, int height, int seed) {
    const int cw = (width + 1) / 2, ch = (height + 1) / 2;
    const int strides[3] = {width + 7, cw + 5, cw + 3};
    const int rows[3] = {height, ch, ch};
    const int cols[3] = {width, cw, cw};
    for (int p = 0; p < 3; ++p) {
      planes[p].assign(static_cast<size_t>(strides[p]) * rows[p], 0xEE);
      for (int y = 0; y < rows[p]; ++y)
        for (int x = 0; x < cols[p]; ++x)
          planes[p][y * strides[p] + x] = static_cast<uint8_t>(seed * 31 + p * 7 + x * 3 + y);
      view.data[p] = planes[p].data();
      view.stride[p] = strides[p];
    }
    view.format = PixelFormat::I420;
    view.width = width;
    view.height = height;
  }
  std::vector<uint8_t> planes[3];
  FrameView view;
};

bool samePixels(const FrameView& a, const FrameView& b) {
  const int cw = (a.width + 1) / 2, ch = (a.height + 1) / 2;
  const int rows[3] = {a.height, ch, ch};
  const int cols[3] = {a.width, cw, cw};
  for (int p = 0; p < 3; ++p)
    for (int y = 0; y < rows[p]; ++y)
      if (std::memcmp(a.data[p] + y * a.stride[p], b.data[p] + y * b.stride[p], cols[p]) != 0)
        return false;
  return true;
}

std::string readAll(std::FILE* file) {
  std::fflush(file);
  std::rewind(file);
  std::string text;
  char buffer[4096];
  size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, file)) > 0) text.append(buffer, n);
  return text;
}

size_t countOf(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST(ClipFrameStore, KeepsFramesInMemoryThenSpillsToAnUnlinkedFile) {
  TempDir dir;
  const int w = 37, h = 21;  // odd sizes: chroma rounds up
  std::vector<PaddedFrame> frames;
  for (int i = 0; i < 5; ++i) frames.emplace_back(w, h, i);
  ClipFrameStore probe(w, h, retexture::YuvMatrix::Bt601, true, 0);
  const size_t bytes = probe.frameBytes();
  EXPECT_EQ(bytes, size_t(w * h + 2 * 19 * 11));
  ClipFrameStore store(w, h, retexture::YuvMatrix::Bt709, true, 2 * bytes, dir.path().string());
  for (const auto& f : frames) ASSERT_TRUE(store.add(f.view).ok());
  EXPECT_EQ(store.count(), 5u);
  EXPECT_EQ(store.framesInMemory(), 2u);
  EXPECT_EQ(dir.entries(), 0u) << "the spill file must be unlinked at once";
  for (uint64_t i : {4u, 0u, 3u, 1u, 2u, 4u}) {
    FrameView view;
    ASSERT_TRUE(store.frame(i, view).ok());
    EXPECT_EQ(view.matrix, retexture::YuvMatrix::Bt709);
    EXPECT_TRUE(samePixels(view, frames[i].view)) << "frame " << i;
  }
  FrameView view;
  EXPECT_FALSE(store.frame(5, view).ok());
  PaddedFrame wrong(w + 1, h, 9);
  EXPECT_FALSE(store.add(wrong.view).ok());
}

TEST(StagedOutput, RecognisesSequencePatterns) {
  EXPECT_TRUE(StagedOutput::isSequence("out_%04d.png"));
  EXPECT_TRUE(StagedOutput::isSequence("dir/out%d.png"));
  EXPECT_FALSE(StagedOutput::isSequence("100%%.png"));
  EXPECT_FALSE(StagedOutput::isSequence("a_%04d_%d.png"));
  EXPECT_FALSE(StagedOutput::isSequence("%s.png"));
  EXPECT_FALSE(StagedOutput::isSequence("out.mp4"));
  EXPECT_FALSE(StagedOutput::isSequence("dir%03d/out.png"));
  EXPECT_EQ(StagedOutput::sequenceName("d/out_%04d.png", 7), "d/out_0007.png");
  EXPECT_EQ(StagedOutput::sequenceName("100%%_%d.png", 12), "100%_12.png");
}

TEST(StagedOutput, RenamesOnCommitAndRemovesOtherwise) {
  TempDir dir;
  {
    StagedOutput out;
    ASSERT_TRUE(out.open(dir / "a.mp4").ok());
    EXPECT_EQ(fs::path(out.stagingPath()).parent_path(), dir.path());
    std::ofstream(out.stagingPath()) << "half";
    EXPECT_FALSE(fs::exists(dir / "a.mp4"));
  }
  EXPECT_EQ(dir.entries(), 0u) << "an uncommitted output leaves nothing";
  StagedOutput out;
  ASSERT_TRUE(out.open(dir / "a.mp4").ok());
  std::ofstream(out.stagingPath()) << "whole";
  ASSERT_TRUE(out.commit().ok());
  EXPECT_EQ(dir.entries(), 1u);
  std::ifstream in(dir / "a.mp4");
  std::string text;
  in >> text;
  EXPECT_EQ(text, "whole");
  StagedOutput missing;
  EXPECT_FALSE(missing.open(dir / "no/such/dir/a.mp4").ok());
}

TEST(StagedOutput, CommitsASequenceFileByFile) {
  TempDir dir;
  {
    StagedOutput out;
    ASSERT_TRUE(out.open(dir / "f_%03d.png").ok());
    char name[4096];
    std::snprintf(name, sizeof name, out.stagingPath().c_str(), 0);
    std::ofstream(name) << "x";
  }
  EXPECT_EQ(dir.entries(), 0u);
  StagedOutput out;
  ASSERT_TRUE(out.open(dir / "f_%03d.png").ok());
  for (int i = 0; i < 3; ++i) {
    char name[4096];
    std::snprintf(name, sizeof name, out.stagingPath().c_str(), i);
    std::ofstream(name) << i;
  }
  ASSERT_TRUE(out.commit(3).ok());
  EXPECT_EQ(dir.entries(), 3u);
  for (const char* name : {"f_000.png", "f_001.png", "f_002.png"})
    EXPECT_TRUE(fs::exists(dir / name)) << name;
}

TEST(ProgressMeter, PlainLinesAtEveryTenth) {
  double now = 0.0;
  std::FILE* out = std::tmpfile();
  {
    ProgressMeter meter(ProgressMeter::Mode::Lines, out, [&] { return now; });
    meter.begin("forward", 100);
    for (int i = 1; i <= 100; ++i) {
      now += 0.1;
      meter.update(i);
      if (i == 50) {
        EXPECT_EQ(meter.status(), "50/100 frames, 10.0 fps, ETA 0:05");
      }
    }
    meter.end();
  }
  const std::string text = readAll(out);
  std::fclose(out);
  EXPECT_EQ(countOf(text, "\n"), 10u) << text;  // 10%..90%, then the end of the pass
  EXPECT_NE(text.find("retexture-clip: forward 50/100 frames, 10.0 fps, ETA 0:05\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("forward 100/100 frames, 10.0 fps, 0:10 elapsed\n"), std::string::npos)
      << text;
  EXPECT_EQ(text.find('\r'), std::string::npos);
}

TEST(ProgressMeter, OneRedrawnBarOnATerminal) {
  double now = 0.0;
  std::FILE* out = std::tmpfile();
  {
    ProgressMeter meter(ProgressMeter::Mode::Bar, out, [&] { return now; });
    meter.begin("backward", 48);
    for (int i = 1; i <= 24; ++i) {
      now += 0.25;
      meter.update(i);
    }
    meter.end();
  }
  const std::string text = readAll(out);
  std::fclose(out);
  EXPECT_EQ(countOf(text, "\n"), 1u) << text;
  EXPECT_GE(countOf(text, "\r"), 24u);
  EXPECT_NE(text.find("backward       [############............] 24/48 frames, 4.0 fps, ETA 0:06"),
            std::string::npos)
      << text;
}

TEST(ProgressMeter, QuietWritesNothing) {
  std::FILE* out = std::tmpfile();
  ProgressMeter meter(ProgressMeter::Mode::Quiet, out);
  meter.begin("decode", 10);
  meter.update(5);
  meter.note("hello");
  meter.end();
  EXPECT_EQ(readAll(out), "");
  std::fclose(out);
  EXPECT_EQ(ProgressMeter::modeFor(stderr, true), ProgressMeter::Mode::Quiet);
}

TEST(ContactSheet, PicksTheKeyFrameAndEvenlySpacedFrames) {
  EXPECT_EQ(ContactSheet::pick(90, 45, 6), (std::vector<uint64_t>{0, 22, 44, 45, 66, 89}));
  EXPECT_EQ(ContactSheet::pick(90, 44, 6), (std::vector<uint64_t>{0, 22, 44, 66, 89}));
  EXPECT_EQ(ContactSheet::pick(3, 1, 6), (std::vector<uint64_t>{0, 1, 2}));
  EXPECT_TRUE(ContactSheet::pick(0, 0, 6).empty());
}

TEST(ContactSheet, WritesBeforeAboveAfter) {
  TempDir dir;
  const int w = 64, h = 48;
  ClipFrameStore store(w, h, retexture::YuvMatrix::Bt601, true, 1 << 20);
  PaddedFrame grey(w, h, 0);
  for (int p = 0; p < 3; ++p) std::fill(grey.planes[p].begin(), grey.planes[p].end(), 128);
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(store.add(grey.view).ok());
  const cv::Mat bgr = ContactSheet::toBgr(grey.view);
  ASSERT_EQ(bgr.size(), cv::Size(w, h));
  const cv::Vec3b centre = bgr.at<cv::Vec3b>(h / 2, w / 2);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(centre[c], 130, 2);  // (128 - 16) * 255 / 219
  PaddedFrame black(w, h, 0);
  std::fill(black.planes[0].begin(), black.planes[0].end(), 16);
  for (int p = 1; p < 3; ++p) std::fill(black.planes[p].begin(), black.planes[p].end(), 128);
  ContactSheet sheet(4, 2, 6);
  EXPECT_FALSE(sheet.write(store, dir / "early.png").ok()) << "no after frames yet";
  for (uint64_t i = 0; i < 4; ++i) sheet.addAfter(i, black.view);
  ASSERT_TRUE(sheet.write(store, dir / "sheet.png").ok());
  const cv::Mat png = cv::imread(dir / "sheet.png");
  ASSERT_EQ(png.size(), cv::Size(4 * w, 2 * (h + 22)));
  EXPECT_NEAR(png.at<cv::Vec3b>(22 + h / 2, w / 2)[1], 130, 3);    // before: grey
  EXPECT_LE(png.at<cv::Vec3b>(h + 22 + 22 + h / 2, w / 2)[1], 3);  // after: black
}

// --- GStreamer in and out -------------------------------------------------------------------

namespace {

class ClipIo : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    gst_init(nullptr, nullptr);
    // A GStreamer critical (a misused API) fails the test instead of scrolling by.
    g_log_set_always_fatal(static_cast<GLogLevelFlags>(G_LOG_LEVEL_CRITICAL | G_LOG_LEVEL_ERROR));
  }

  // Runs a gst-launch description to EOS.
  static void launch(const std::string& description) {
    MediaPipeline p;
    ASSERT_TRUE(p.parse(description, "test pipeline").ok()) << description;
    ASSERT_TRUE(p.play().ok());
    const Status st = p.waitEos(60);
    ASSERT_TRUE(st.ok()) << st.message();
  }

  enum class Container { Mp4, MpegTs, Matroska };

  // 12 frames at 15 fps of 96x64 with an AAC (in Matroska, Vorbis) track.
  void makeClip(const std::string& path, Container container) {
    const char* mux[] = {"mp4mux", "mpegtsmux", "matroskamux"};
    const std::string audio =
        container == Container::Matroska ? "audioconvert ! vorbisenc" : "avenc_aac ! aacparse";
    launch(
        "videotestsrc num-buffers=12 pattern=ball ! video/x-raw,width=96,height=64,framerate=15/1 "
        "! x264enc speed-preset=ultrafast ! h264parse ! " +
        std::string(mux[static_cast<int>(container)]) + " name=mux ! filesink location=" + path +
        " audiotestsrc num-buffers=20 samplesperbuffer=1764 ! audio/x-raw,rate=44100 ! " + audio +
        " ! mux.");
  }

  // Every byte of the file's first audio stream as demuxed (no decoding).
  static std::vector<uint8_t> audioBytes(const std::string& path) {
    MediaPipeline p;
    EXPECT_TRUE(
        p.parse("filesrc location=" + path + " ! parsebin name=parse  appsink name=a sync=false",
                "audio")
            .ok());
    GstElement* parse = p.element("parse");
    GstElement* sink = p.element("a");
    struct Link {
      GstElement* sink;
      GstElement* pipeline;
    } link{sink, p.get()};
    g_signal_connect(parse, "pad-added", G_CALLBACK(+[](GstElement*, GstPad* pad, Link* l) {
                       GstCaps* caps = gst_pad_get_current_caps(pad);
                       const bool audio = g_str_has_prefix(
                           gst_structure_get_name(gst_caps_get_structure(caps, 0)), "audio/");
                       gst_caps_unref(caps);
                       GstElement* to = l->sink;
                       if (!audio) {
                         to = gst_element_factory_make("fakesink", nullptr);
                         gst_bin_add(GST_BIN(l->pipeline), to);
                         gst_element_sync_state_with_parent(to);
                       }
                       GstPad* in = gst_element_get_static_pad(to, "sink");
                       if (!gst_pad_is_linked(in)) gst_pad_link(pad, in);
                       gst_object_unref(in);
                     }),
                     &link);
    EXPECT_TRUE(p.play().ok());
    std::vector<uint8_t> bytes;
    while (GstSample* sample = gst_app_sink_try_pull_sample(GST_APP_SINK(sink), 5 * GST_SECOND)) {
      GstMapInfo map;
      GstBuffer* buffer = gst_sample_get_buffer(sample);
      gst_buffer_map(buffer, &map, GST_MAP_READ);
      bytes.insert(bytes.end(), map.data, map.data + map.size);
      gst_buffer_unmap(buffer, &map);
      gst_sample_unref(sample);
    }
    gst_object_unref(parse);
    gst_object_unref(sink);
    return bytes;
  }

  static void encodeAll(ClipDecoder& decoder, ClipEncoder& encoder,
                        const ClipEncoder::Options& options) {
    ASSERT_TRUE(encoder.open(options, decoder.info(), decoder.pts(), decoder.durations()).ok());
    for (uint64_t i = 0; i < decoder.frames().count(); ++i) {
      FrameView view;
      ASSERT_TRUE(decoder.frames().frame(i, view).ok());
      const Status st = encoder.push(i, view);
      ASSERT_TRUE(st.ok()) << st.message();
    }
    const Status st = encoder.finish();
    ASSERT_TRUE(st.ok()) << st.message();
  }

  TempDir dir_;
};

}  // namespace

TEST_F(ClipIo, DecodesEveryFrameWithItsTimestamps) {
  makeClip(dir_ / "in.mp4", Container::Mp4);
  ClipDecoder decoder;
  uint64_t calls = 0, lastEstimate = 0;
  const Status st = decoder.decode(dir_ / "in.mp4", {}, [&](uint64_t done, uint64_t estimate) {
    calls = done;
    lastEstimate = estimate;
    return true;
  });
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(decoder.frames().count(), 12u);
  EXPECT_EQ(calls, 12u);
  EXPECT_NEAR(static_cast<double>(lastEstimate), 12.0, 1.0);
  EXPECT_EQ(decoder.frames().width(), 96);
  EXPECT_EQ(decoder.info().fps_n, 15);
  EXPECT_TRUE(decoder.hasAudio());
  for (size_t i = 0; i < decoder.pts().size(); ++i)
    EXPECT_NEAR(static_cast<double>(decoder.pts()[i]), i * GST_SECOND / 15.0, GST_MSECOND) << i;
}

TEST_F(ClipIo, EncodesMp4WithTheAudioCopiedUntouched) {
  makeClip(dir_ / "in.mp4", Container::Mp4);
  ClipDecoder decoder;
  ASSERT_TRUE(decoder.decode(dir_ / "in.mp4", {}).ok());
  ClipEncoder encoder;
  ClipEncoder::Options options;
  options.location = dir_ / "out.mp4";
  options.audioFrom = ClipDecoder::uriOf(dir_ / "in.mp4");
  options.x264Preset = "ultrafast";
  encodeAll(decoder, encoder, options);
  EXPECT_EQ(encoder.audio(), ClipEncoder::Audio::Copied);
  ClipDecoder again;
  ASSERT_TRUE(again.decode(dir_ / "out.mp4", {}).ok());
  EXPECT_EQ(again.frames().count(), 12u);
  EXPECT_EQ(again.pts(), decoder.pts());
  EXPECT_TRUE(again.hasAudio());
  const auto in = audioBytes(dir_ / "in.mp4");
  EXPECT_GT(in.size(), 1000u);
  EXPECT_TRUE(in == audioBytes(dir_ / "out.mp4")) << "the AAC stream must be copied byte for byte";
}

// MPEG-TS: ADTS AAC on pads without fixed caps, timestamps that do not start at 0.
TEST_F(ClipIo, CopiesTheAudioOfAnMpegTsInput) {
  makeClip(dir_ / "in.ts", Container::MpegTs);
  ClipDecoder decoder;
  ASSERT_TRUE(decoder.decode(dir_ / "in.ts", {}).ok());
  EXPECT_EQ(decoder.frames().count(), 12u);
  EXPECT_EQ(decoder.pts().front(), 0u) << "running time, not the stream's offset";
  ClipEncoder encoder;
  ClipEncoder::Options options;
  options.location = dir_ / "out.mp4";
  options.audioFrom = ClipDecoder::uriOf(dir_ / "in.ts");
  options.x264Preset = "ultrafast";
  encodeAll(decoder, encoder, options);
  EXPECT_EQ(encoder.audio(), ClipEncoder::Audio::Copied) << encoder.audioCaps();
  ClipDecoder again;
  ASSERT_TRUE(again.decode(dir_ / "out.mp4", {}).ok());
  EXPECT_EQ(again.frames().count(), 12u);
  EXPECT_TRUE(again.hasAudio());
}

TEST_F(ClipIo, ReencodesAudioThatMp4CannotHold) {
  makeClip(dir_ / "in.mkv", Container::Matroska);
  ClipDecoder decoder;
  ASSERT_TRUE(decoder.decode(dir_ / "in.mkv", {}).ok());
  ASSERT_TRUE(decoder.hasAudio());
  ClipEncoder encoder;
  ClipEncoder::Options options;
  options.location = dir_ / "out.mp4";
  options.audioFrom = ClipDecoder::uriOf(dir_ / "in.mkv");
  options.x264Preset = "ultrafast";
  encodeAll(decoder, encoder, options);
  EXPECT_EQ(encoder.audio(), ClipEncoder::Audio::Reencoded);
  EXPECT_NE(encoder.audioCaps().find("audio/x-vorbis"), std::string::npos) << encoder.audioCaps();
  ClipDecoder again;
  ASSERT_TRUE(again.decode(dir_ / "out.mp4", {}).ok());
  EXPECT_EQ(again.frames().count(), 12u);
  EXPECT_TRUE(again.hasAudio());
}

TEST_F(ClipIo, WritesAPngSequence) {
  makeClip(dir_ / "in.mp4", Container::Mp4);
  ClipDecoder decoder;
  ASSERT_TRUE(decoder.decode(dir_ / "in.mp4", {}).ok());
  ClipEncoder encoder;
  ClipEncoder::Options options;
  options.location = dir_ / "%06d.png";
  options.pngSequence = true;
  encodeAll(decoder, encoder, options);
  for (int i = 0; i < 12; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", i);
    const cv::Mat png = cv::imread(dir_ / name);
    EXPECT_EQ(png.size(), cv::Size(96, 64)) << name;
  }
  EXPECT_FALSE(fs::exists(dir_ / "000012.png"));
}

TEST_F(ClipIo, DecodeErrorsSayWhatIsWrong) {
  ClipDecoder missing;
  Status st = missing.decode(dir_ / "nope.mp4", {});
  EXPECT_EQ(st.code(), retexture::StatusCode::NotFound);
  EXPECT_NE(st.message().find("nope.mp4"), std::string::npos) << st.message();
  std::ofstream(dir_ / "text.mp4") << "this is not a video\n";
  ClipDecoder text;
  st = text.decode(dir_ / "text.mp4", {});
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("cannot decode"), std::string::npos) << st.message();
  launch("audiotestsrc num-buffers=10 ! avenc_aac ! mp4mux ! filesink location=" +
         dir_ / "audio.mp4");
  ClipDecoder audioOnly;
  st = audioOnly.decode(dir_ / "audio.mp4", {});
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("has no video stream"), std::string::npos) << st.message();
}

// --- Command line -----------------------------------------------------------------------------

namespace {

// Parses `args` after the tool's name; returns parse()'s code, with stderr in `err`.
int parseLine(ClipCommandLine& line, std::vector<std::string> args, std::string* err = nullptr) {
  args.insert(args.begin(), "retexture-clip");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  testing::internal::CaptureStderr();
  const int code = line.parse(static_cast<int>(argv.size()), argv.data());
  const std::string text = testing::internal::GetCapturedStderr();
  if (err) *err = text;
  return code;
}

class CommandLine : public ::testing::Test {
 protected:
  void SetUp() override {
    texture_ = dir_ / "t.png";
    cv::imwrite(texture_, cv::Mat3b(8, 8, cv::Vec3b(1, 2, 3)));
  }
  std::vector<std::string> base(std::vector<std::string> more) const {
    std::vector<std::string> args{"--texture", texture_, "--rect", "1,2,30,40"};
    args.insert(args.end(), more.begin(), more.end());
    args.push_back("in.mp4");
    args.push_back("out.mp4");
    return args;
  }
  TempDir dir_;
  std::string texture_;
};

}  // namespace

TEST_F(CommandLine, DefaultsAreTheEngineAndClipDefaults) {
  ClipCommandLine line;
  ASSERT_EQ(parseLine(line, base({})), -1);
  const ClipToolOptions& o = line.options();
  EXPECT_EQ(o.input, "in.mp4");
  EXPECT_EQ(o.output, "out.mp4");
  EXPECT_EQ(o.clip.engine.regionSource, retexture::RegionSource::Rect);
  EXPECT_EQ(o.clip.engine.regionRect.height, 40);
  EXPECT_EQ(o.clip.engine.keyFrame, 0u);
  const retexture::EngineConfig defaults;
  for (const auto& option : retexture::engineOptions())
    EXPECT_EQ(option.format(o.clip.engine), option.format(defaults)) << option.name;
  EXPECT_EQ(o.clip.trajectorySmoothing, retexture::ClipConfig().trajectorySmoothing);
  EXPECT_FALSE(o.quiet);
}

// Every look, mesh, mapping, tracking, visibility and region option of the table is an option
// of the tool under the element's name, and reaches the engine config.
TEST_F(CommandLine, EveryTableOptionIsRegisteredAndApplied) {
  const std::string help = ClipCommandLine().help();
  int registered = 0;
  for (const auto& option : retexture::engineOptions()) {
    if (option.group == retexture::OptionGroup::Debug) continue;
    ++registered;
    EXPECT_NE(help.find("--" + std::string(option.name) + " "), std::string::npos) << option.name;
    // The far end of the range, or the other one where check() ties it to another option.
    bool applied = false;
    for (const double value : {option.max, option.min}) {
      retexture::EngineConfig wanted;
      option.set(wanted, value);
      ClipCommandLine line;
      std::vector<std::string> args{"--" + std::string(option.name), option.format(wanted)};
      // A set light must face the surface: light-x and light-y need a light-z.
      const std::string name = option.name;
      if (name == "light-x" || name == "light-y") args.insert(args.end(), {"--light-z", "1"});
      if (parseLine(line, base(args)) != -1) continue;
      EXPECT_EQ(option.get(line.options().clip.engine), value) << option.name;
      applied = true;
      break;
    }
    EXPECT_TRUE(applied) << option.name;
  }
  EXPECT_GE(registered, 30);
  EXPECT_EQ(help.find("--debug-overlay"), std::string::npos) << "--overlay does that";
}

TEST_F(CommandLine, ABoolOptionAloneMeansTrue) {
  ClipCommandLine line;
  ASSERT_EQ(parseLine(line, base({"--stabilize=false", "--visibility"})), -1);
  EXPECT_FALSE(line.options().clip.engine.stabilize);
  EXPECT_TRUE(line.options().clip.engine.visibility);
}

TEST_F(CommandLine, ErrorsNameTheOption) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--shading-weight", "1.5"}, "--shading-weight is 1.5; it must be between 0 and 1"},
      {{"--shading", "flat"}, "--shading: 'flat' is not guo or ratio"},
      {{"--key-frame", "x"}, "--key-frame: 'x' is not an integer"},
      {{"--smoothing", "2"}, "--smoothing"},
      {{"--quality", "60"}, "--quality 60"},
      {{"--preset", "warp"}, "--preset"},
      {{"--extra-key-frame", "5"}, "--extra-key-frame and --extra-mask come in pairs"},
      {{"--mask", "/no/such.png"}, "--mask"},
      {{"--color", "#12345"}, "--color"},
      {{"--wobble"}, "--wobble"},
  };
  for (const auto& [args, message] : cases) {
    ClipCommandLine line;
    std::string err;
    EXPECT_EQ(parseLine(line, base(args), &err), 2) << message;
    EXPECT_NE(err.find(message), std::string::npos) << err;
    EXPECT_EQ(err.rfind("retexture-clip: ", 0), 0u) << err;
  }
  ClipCommandLine noRegion;
  std::string err;
  EXPECT_EQ(parseLine(noRegion, {"--texture", texture_, "in.mp4", "out.mp4"}, &err), 2);
  EXPECT_NE(err.find("--mask, --rect or --color"), std::string::npos) << err;
  ClipCommandLine sequence;
  EXPECT_EQ(parseLine(sequence,
                      {"--texture", texture_, "--rect", "1,2,3,4", "in.mp4", "o_%03d.jpg"}, &err),
            2);
  EXPECT_NE(err.find("must end in .png"), std::string::npos) << err;
}

TEST_F(CommandLine, ExtraKeyFramesComeInPairsAndLeaveInAndOut) {
  const std::string mask = dir_ / "m.png";
  cv::imwrite(mask, cv::Mat1b(4, 4, uchar(255)));
  ClipCommandLine line;
  std::string err;
  ASSERT_EQ(parseLine(line,
                      base({"--extra-key-frame", "10", "--extra-mask", mask, "--extra-key-frame",
                            "20", "--extra-mask", mask}),
                      &err),
            -1)
      << err;
  const auto& extra = line.options().clip.extraKeys;
  ASSERT_EQ(extra.size(), 2u);
  EXPECT_EQ(extra[0].frame, 10u);
  EXPECT_EQ(extra[1].frame, 20u);
  EXPECT_EQ(extra[1].maskPath, mask);
  EXPECT_EQ(line.options().output, "out.mp4");
}

TEST(ProgressMeter, NoRateBeforeThereIsOne) {
  double now = 0.0;
  std::FILE* out = std::tmpfile();
  ProgressMeter meter(ProgressMeter::Mode::Lines, out, [&] { return now; });
  meter.begin("forward", 10);
  now = 0.001;
  meter.update(1);
  EXPECT_EQ(meter.status(), "1/10 frames");
  now = 0.5;
  EXPECT_EQ(meter.status(), "1/10 frames, 2.0 fps, ETA 0:05");
  std::fclose(out);
}

TEST_F(CommandLine, ATextureOrASwatchButNotBoth) {
  ClipCommandLine swatch;
  ASSERT_EQ(parseLine(swatch, {"--texture-swatch", texture_, "--swatch-seed", "7", "--rect",
                               "1,2,30,40", "in.mp4", "out.mp4"}),
            -1);
  EXPECT_EQ(swatch.options().clip.engine.textureSwatchPath, texture_);
  EXPECT_TRUE(swatch.options().clip.engine.texturePath.empty());
  EXPECT_EQ(swatch.options().clip.engine.swatchSeed, 7u);
  ClipCommandLine both;
  std::string err;
  EXPECT_EQ(parseLine(both, base({"--texture-swatch", texture_}), &err), 2);
  EXPECT_NE(err.find("--texture-swatch"), std::string::npos) << err;
  ClipCommandLine neither;
  EXPECT_EQ(parseLine(neither, {"--rect", "1,2,30,40", "in.mp4", "out.mp4"}, &err), 2);
  EXPECT_NE(err.find("--texture or --texture-swatch"), std::string::npos) << err;
}
