// SPDX-License-Identifier: GPL-3.0-or-later
// ElementFixture: a retexture element on its own bus, a temp dir with a texture, harness helpers.
#pragma once

#include <gst/check/gstharness.h>
#include <gst/gst.h>
#include <gst/video/video.h>
#include <gtest/gtest.h>

#include <deque>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

struct BusMessage {
  GstMessageType type = GST_MESSAGE_UNKNOWN;
  GQuark domain = 0;  // errors and warnings
  int code = 0;
  std::string text;  // error/warning message, or the element message's structure as text
  GstStructure* structure = nullptr;  // element messages (owned)
};

class ElementFixture : public ::testing::Test {
 protected:
  using Props = std::vector<std::pair<std::string, std::string>>;

  void SetUp() override;
  void TearDown() override;

  // A retexture element with the properties set from strings, posting to bus_.
  GstElement* makeElement(const Props& props);
  // Element in a harness, PLAYING, with the given input caps. The harness owns a reference.
  GstHarness* harness(GstElement* element, const GstVideoInfo& info);
  // Drains the bus.
  const std::deque<BusMessage>& drain();
  std::vector<const BusMessage*> ofType(GstMessageType type);
  std::vector<const GstStructure*> stats();  // "retexture-stats" element messages

  std::string writeImage(const std::string& name, const cv::Mat& image);
  std::string file(const std::string& name) const { return dir_ + "/" + name; }

  std::string dir_;
  std::string texture_;  // a striped PNG unlike anything in the test frames
  GstBus* bus_ = nullptr;
  std::deque<BusMessage> messages_;  // a deque: pointers handed out stay valid
  std::vector<GstElement*> elements_;
};
