// SPDX-License-Identifier: GPL-3.0-or-later
// ElementFixture: a retexture element on its own bus, a temp dir with a texture, harness helpers.
#include "element_fixture.hpp"

#include <glib/gstdio.h>

#include "video_buffers.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

void ElementFixture::SetUp() {
  gchar* dir = g_dir_make_tmp("retexture-element-XXXXXX", nullptr);
  ASSERT_NE(dir, nullptr);
  dir_ = dir;
  g_free(dir);
  // Saturated diagonal stripes: every pixel of the square changes when they are composited.
  cv::Mat3b stripes(96, 96);
  const cv::Vec3b colours[3] = {{30, 30, 220}, {220, 60, 20}, {20, 220, 240}};
  for (int y = 0; y < stripes.rows; ++y)
    for (int x = 0; x < stripes.cols; ++x) stripes(y, x) = colours[((x + y) / 8) % 3];
  texture_ = writeImage("texture.png", stripes);
  bus_ = gst_bus_new();
}

void ElementFixture::TearDown() {
  for (GstElement* e : elements_) {
    gst_element_set_state(e, GST_STATE_NULL);
    gst_object_unref(e);
  }
  for (BusMessage& m : messages_)
    if (m.structure) gst_structure_free(m.structure);
  if (bus_) {
    gst_bus_set_flushing(bus_, TRUE);
    gst_object_unref(bus_);
  }
  if (GDir* d = g_dir_open(dir_.c_str(), 0, nullptr)) {
    while (const gchar* name = g_dir_read_name(d)) g_remove(file(name).c_str());
    g_dir_close(d);
  }
  g_rmdir(dir_.c_str());
}

GstElement* ElementFixture::makeElement(const Props& props) {
  GstElement* e = gst_element_factory_make("retexture", nullptr);
  EXPECT_NE(e, nullptr) << "the retexture plugin is not on GST_PLUGIN_PATH";
  if (!e) return nullptr;
  for (const auto& [name, value] : props)
    gst_util_set_object_arg(G_OBJECT(e), name.c_str(), value.c_str());
  gst_element_set_bus(e, bus_);
  elements_.push_back(GST_ELEMENT(gst_object_ref(e)));
  gst_object_unref(e);
  return e;
}

GstHarness* ElementFixture::harness(GstElement* element, const GstVideoInfo& info) {
  GstHarness* h = gst_harness_new_with_element(element, "sink", "src");
  gst_harness_set_src_caps_str(h, capsString(info).c_str());
  // Like a file pipeline: key-frame-mode=auto is then sync, and the key frame is textured. The
  // harness answers latency queries as live by default; the async tests ask for that.
  gst_harness_set_live(h, FALSE);
  return h;
}

const std::deque<BusMessage>& ElementFixture::drain() {
  while (GstMessage* msg = gst_bus_pop(bus_)) {
    BusMessage m;
    m.type = GST_MESSAGE_TYPE(msg);
    GError* error = nullptr;
    if (m.type == GST_MESSAGE_ERROR) gst_message_parse_error(msg, &error, nullptr);
    if (m.type == GST_MESSAGE_WARNING) gst_message_parse_warning(msg, &error, nullptr);
    if (error) {
      m.domain = error->domain;
      m.code = error->code;
      m.text = error->message;
      g_error_free(error);
    }
    if (m.type == GST_MESSAGE_ELEMENT && gst_message_get_structure(msg)) {
      m.structure = gst_structure_copy(gst_message_get_structure(msg));
      gchar* text = gst_structure_to_string(m.structure);
      m.text = text;
      g_free(text);
    }
    messages_.push_back(m);
    gst_message_unref(msg);
  }
  return messages_;
}

std::vector<const BusMessage*> ElementFixture::ofType(GstMessageType type) {
  std::vector<const BusMessage*> out;
  for (const BusMessage& m : drain())
    if (m.type == type) out.push_back(&m);
  return out;
}

std::vector<const GstStructure*> ElementFixture::stats() {
  std::vector<const GstStructure*> out;
  for (const BusMessage& m : drain())
    if (m.structure && gst_structure_has_name(m.structure, "retexture-stats"))
      out.push_back(m.structure);
  return out;
}

std::string ElementFixture::writeImage(const std::string& name, const cv::Mat& image) {
  const std::string path = file(name);
  EXPECT_TRUE(cv::imwrite(path, image)) << path;
  return path;
}
