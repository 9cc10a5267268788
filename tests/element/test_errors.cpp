// SPDX-License-Identifier: GPL-3.0-or-later
// Error cases: each one posts an error or a warning on the bus naming the problem, and never
// crashes.
#include <glib/gstdio.h>

#include <fstream>

#include "element_fixture.hpp"
#include "moving_square.hpp"
#include "video_buffers.hpp"

class ErrorTest : public ElementFixture {
 protected:
  // READY -> PAUSED must fail with exactly one error; returns its text.
  std::string startFails(GstElement* e, GstResourceError code) {
    EXPECT_EQ(gst_element_set_state(e, GST_STATE_PAUSED), GST_STATE_CHANGE_FAILURE);
    gst_element_set_state(e, GST_STATE_NULL);
    const auto errors = ofType(GST_MESSAGE_ERROR);
    EXPECT_EQ(errors.size(), 1u);
    if (errors.empty()) return "";
    EXPECT_EQ(errors[0]->domain, GST_RESOURCE_ERROR);
    EXPECT_EQ(errors[0]->code, int(code)) << errors[0]->text;
    return errors[0]->text;
  }

  void startSucceeds(GstElement* e) {
    EXPECT_EQ(gst_element_set_state(e, GST_STATE_PAUSED), GST_STATE_CHANGE_SUCCESS);
    gst_element_set_state(e, GST_STATE_NULL);
    EXPECT_TRUE(ofType(GST_MESSAGE_ERROR).empty());
  }

  // READY -> PAUSED succeeds passing frames through, with one warning; returns its text.
  std::string startWarns(GstElement* e) {
    startSucceeds(e);
    const auto warnings = ofType(GST_MESSAGE_WARNING);
    EXPECT_EQ(warnings.size(), 1u);
    return warnings.empty() ? "" : warnings[0]->text;
  }

  // Pushes frames of the moving square; returns how many came out.
  int push(GstHarness* h, const GstVideoInfo& info, int count, bool* unchanged = nullptr) {
    int pulled = 0;
    if (unchanged) *unchanged = true;
    for (int i = 0; i < count; ++i) {
      GstBuffer* in = bufferFromBgr(square_.frame(i), info, i);
      GstBuffer* reference = gst_buffer_copy_deep(in);
      if (gst_harness_push(h, in) == GST_FLOW_OK) {
        if (GstBuffer* out = gst_harness_pull(h)) {
          ++pulled;
          if (unchanged && cv::countNonZero(changedPixels(reference, out, info)) != 0)
            *unchanged = false;
          gst_buffer_unref(out);
        }
      }
      gst_buffer_unref(reference);
    }
    return pulled;
  }

  MovingSquare square_;
  const GstVideoInfo info_ = videoInfo(GST_VIDEO_FORMAT_I420, 320, 240);
};

TEST_F(ErrorTest, MissingTextureFailsStartNamingTheFile) {
  const std::string missing = file("no-such-texture.png");
  GstElement* e = makeElement({{"texture", missing}, {"region-rect", "50,50,100,100"}});
  ASSERT_NE(e, nullptr);
  EXPECT_NE(startFails(e, GST_RESOURCE_ERROR_NOT_FOUND).find(missing), std::string::npos);
}

TEST_F(ErrorTest, UnreadableTextureFailsStart) {
  const std::string bogus = file("not-an-image.png");
  std::ofstream(bogus) << "this is not a PNG";
  GstElement* e = makeElement({{"texture", bogus}, {"region-rect", "50,50,100,100"}});
  ASSERT_NE(e, nullptr);
  EXPECT_NE(startFails(e, GST_RESOURCE_ERROR_SETTINGS).find(bogus), std::string::npos);
}

TEST_F(ErrorTest, MissingMaskFailsStartNamingTheFile) {
  const std::string missing = file("no-such-mask.png");
  GstElement* e = makeElement({{"texture", texture_}, {"region-mask", missing}});
  ASSERT_NE(e, nullptr);
  EXPECT_NE(startFails(e, GST_RESOURCE_ERROR_NOT_FOUND).find(missing), std::string::npos);
}

TEST_F(ErrorTest, NoRegionSourceWarnsNamingTheOptions) {
  GstElement* e = makeElement({{"texture", texture_}});
  ASSERT_NE(e, nullptr);
  const std::string text = startWarns(e);
  for (const char* option : {"region-mask", "region-rect", "region-color"})
    EXPECT_NE(text.find(option), std::string::npos) << text;
}

TEST_F(ErrorTest, NoTextureFailsStart) {
  GstElement* e = makeElement({{"region-rect", "50,50,100,100"}});
  ASSERT_NE(e, nullptr);
  EXPECT_NE(startFails(e, GST_RESOURCE_ERROR_SETTINGS).find("texture"), std::string::npos);
}

// A value that does not parse is refused when it is set; with no other region the start warns
// naming it, and frames pass through.
TEST_F(ErrorTest, BadRectSyntaxIsRefusedNamingTheValue) {
  for (const char* bad : {"12,abc,4", "1,2,3", "1,2,3,4,5", "10,10,0,20", "-5,10,20,20", "a"}) {
    GstElement* e = makeElement({{"texture", texture_}, {"region-rect", bad}});
    ASSERT_NE(e, nullptr);
    gchar* kept = nullptr;
    g_object_get(e, "region-rect", &kept, nullptr);
    EXPECT_EQ(kept, nullptr) << bad;
    g_free(kept);
    EXPECT_NE(startWarns(e).find(std::string("\"") + bad + "\""), std::string::npos) << bad;
    messages_.clear();
  }
}

TEST_F(ErrorTest, BadColorSyntaxIsRefusedNamingTheValue) {
  GstElement* e = makeElement({{"texture", texture_}, {"region-color", "#12345g"}});
  ASSERT_NE(e, nullptr);
  EXPECT_NE(startWarns(e).find("#12345g"), std::string::npos);
}

TEST_F(ErrorTest, LastRegionSetWins) {
  // A bad rect followed by a good colour: the colour is the source, start succeeds.
  GstElement* a =
      makeElement({{"texture", texture_}, {"region-rect", "oops"}, {"region-color", "#6070e0"}});
  ASSERT_NE(a, nullptr);
  startSucceeds(a);
  // A good colour followed by a bad rect: the rect is refused, the colour stays the source.
  GstElement* b =
      makeElement({{"texture", texture_}, {"region-color", "#6070e0"}, {"region-rect", "oops"}});
  ASSERT_NE(b, nullptr);
  startSucceeds(b);
  EXPECT_TRUE(ofType(GST_MESSAGE_WARNING).empty());
  // Clearing the active source leaves none: frames pass through, with a warning.
  messages_.clear();
  GstElement* c = makeElement({{"texture", texture_}, {"region-rect", "50,50,100,100"}});
  ASSERT_NE(c, nullptr);
  g_object_set(c, "region-rect", static_cast<const char*>(nullptr), nullptr);
  EXPECT_NE(startWarns(c).find("region-rect"), std::string::npos);
}

TEST_F(ErrorTest, MissingTextureWhilePlayingWarnsAndKeepsGoing) {
  GstElement* e = makeElement({{"texture", texture_}, {"region-rect", "50,50,100,100"}});
  ASSERT_NE(e, nullptr);
  GstHarness* h = harness(e, info_);
  EXPECT_EQ(push(h, info_, 2), 2);
  const std::string missing = file("gone.png");
  gst_util_set_object_arg(G_OBJECT(e), "texture", missing.c_str());
  EXPECT_EQ(push(h, info_, 3), 3);
  const auto warnings = ofType(GST_MESSAGE_WARNING);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0]->text.find(missing), std::string::npos) << warnings[0]->text;
  EXPECT_TRUE(ofType(GST_MESSAGE_ERROR).empty());
  gst_harness_teardown(h);
}

TEST_F(ErrorTest, EmptyMaskWarnsOnceAndPassesThrough) {
  const std::string mask = writeImage("empty.png", cv::Mat1b(240, 320, uchar(0)));
  GstElement* e = makeElement({{"texture", texture_}, {"region-mask", mask}});
  ASSERT_NE(e, nullptr);
  GstHarness* h = harness(e, info_);
  bool unchanged = false;
  EXPECT_EQ(push(h, info_, 5, &unchanged), 5);
  EXPECT_TRUE(unchanged) << "an empty region must pass frames through";
  const auto warnings = ofType(GST_MESSAGE_WARNING);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0]->text.find("empty"), std::string::npos) << warnings[0]->text;
  EXPECT_TRUE(ofType(GST_MESSAGE_ERROR).empty());
  // reinit tries again (and warns again) instead of staying silent.
  g_signal_emit_by_name(e, "reinit");
  EXPECT_EQ(push(h, info_, 1), 1);
  EXPECT_EQ(ofType(GST_MESSAGE_WARNING).size(), 2u);
  gst_harness_teardown(h);
}

TEST_F(ErrorTest, MaskOfAnotherSizeWarnsAndIsScaled) {
  // Half-size mask of frame 0's square: scaled up it covers the square again.
  MovingSquare::Geometry half;
  half.frame = cv::Size(160, 120);
  half.side = 40;
  half.start = cv::Point(30, 30);
  const std::string mask = writeImage("half.png", MovingSquare(half).mask(0));
  GstElement* e = makeElement({{"texture", texture_}, {"region-mask", mask}});
  ASSERT_NE(e, nullptr);
  GstHarness* h = harness(e, info_);
  bool unchanged = true;
  EXPECT_EQ(push(h, info_, 3, &unchanged), 3);
  EXPECT_FALSE(unchanged) << "the scaled mask should still retexture the square";
  const auto warnings = ofType(GST_MESSAGE_WARNING);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0]->text.find("160x120"), std::string::npos) << warnings[0]->text;
  EXPECT_NE(warnings[0]->text.find("320x240"), std::string::npos) << warnings[0]->text;
  EXPECT_TRUE(ofType(GST_MESSAGE_ERROR).empty());
  gst_harness_teardown(h);
}

namespace {

void countRetextureWarnings(GstDebugCategory* category, GstDebugLevel level, const gchar*,
                            const gchar*, gint, GObject*, GstDebugMessage*, gpointer count) {
  if (level == GST_LEVEL_WARNING && g_str_equal(gst_debug_category_get_name(category), "retexture"))
    ++*static_cast<int*>(count);
}

void countGlibWarnings(const gchar*, GLogLevelFlags, const gchar*, gpointer count) {
  ++*static_cast<int*>(count);
}

}  // namespace

TEST_F(ErrorTest, BadRectIsAGstWarningNotAGWarning) {
  // A typo in a property is logged to the retexture debug category, never a GLib warning.
  int gstWarnings = 0, glibWarnings = 0;
  const bool wasActive = gst_debug_is_active();
  gst_debug_set_active(TRUE);
  gst_debug_set_threshold_for_name("retexture", GST_LEVEL_WARNING);
  // The functions, not gstinfo.h's macros of the same name: those compare a function pointer
  // with void * (a -Wpedantic warning under clang); NULL is how the functions name the default.
  (gst_debug_remove_log_function)(nullptr);
  (gst_debug_add_log_function)(countRetextureWarnings, &gstWarnings, nullptr);
  const guint handler =
      g_log_set_handler(nullptr, G_LOG_LEVEL_WARNING, countGlibWarnings, &glibWarnings);

  GstElement* e = makeElement({{"texture", texture_}, {"region-rect", "x,y"}});
  gst_util_set_object_arg(G_OBJECT(e), "region-color", "#zzzzzz");

  g_log_remove_handler(nullptr, handler);
  (gst_debug_remove_log_function)(countRetextureWarnings);
  (gst_debug_add_log_function)(nullptr, nullptr, nullptr);
  gst_debug_unset_threshold_for_name("retexture");
  gst_debug_set_active(wasActive);
  EXPECT_EQ(gstWarnings, 2);
  EXPECT_EQ(glibWarnings, 0);
}
