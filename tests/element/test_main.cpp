// SPDX-License-Identifier: GPL-3.0-or-later
// Element tests' main: loads only the build tree's plugin, initialises GStreamer, runs GoogleTest.
#include <gst/gst.h>
#include <gtest/gtest.h>

int main(int argc, char** argv) {
  // CTest sets these (ENVIRONMENT); the defaults make a direct run behave the same.
  g_setenv("GST_PLUGIN_SYSTEM_PATH_1_0", "", FALSE);
  g_setenv("GST_PLUGIN_PATH", RETEXTURE_PLUGIN_DIR, FALSE);
  g_setenv("GST_REGISTRY_1_0", RETEXTURE_TEST_REGISTRY, FALSE);
  // Scanning the plugin in this process keeps it under the sanitizers and the debugger.
  g_setenv("GST_REGISTRY_FORK", "no", FALSE);
  testing::InitGoogleTest(&argc, argv);
  gst_init(&argc, &argv);
  // A g_critical is a bug in the element or in how it drives GStreamer: fail loudly.
  g_log_set_always_fatal(static_cast<GLogLevelFlags>(G_LOG_LEVEL_CRITICAL | G_LOG_LEVEL_ERROR));
  const int result = RUN_ALL_TESTS();
  gst_deinit();
  return result;
}
