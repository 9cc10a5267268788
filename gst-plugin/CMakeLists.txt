# SPDX-License-Identifier: GPL-3.0-or-later
# The retexture GStreamer element: libgstretexture.so, a thin client of libretexture.
file(GLOB GST_RETEXTURE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(gstretexture MODULE ${GST_RETEXTURE_SOURCES})
target_link_libraries(gstretexture PRIVATE retexture PkgConfig::GST)
# What GST_PLUGIN_DEFINE reports about the plugin (gst-inspect-1.0 retexture).
target_compile_definitions(gstretexture PRIVATE
  PACKAGE="retexture"
  VERSION="${PROJECT_VERSION}"
  GST_LICENSE="GPL"
  GST_PACKAGE_NAME="retexture"
  GST_PACKAGE_ORIGIN="https://example.invalid/retexture")
# The default build RPATH finds libretexture.so in the build tree; cmake/Install.cmake installs it.
