# SPDX-License-Identifier: GPL-3.0-or-later
# Example programs.
add_executable(retexture-image retexture_image.cpp)
target_link_libraries(retexture-image PRIVATE retexture ${OpenCV_LIBS})
target_include_directories(retexture-image SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
install(TARGETS retexture-image RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
add_subdirectory(demo)

# Before/after strips for docs/ (docs/tools/look_strips.sh); built, not installed.
add_executable(retexture-look-strip look_strip.cpp)
target_link_libraries(retexture-look-strip PRIVATE retexture ${OpenCV_LIBS})
target_include_directories(retexture-look-strip SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# retexture-clip: offline retexturing of a recorded clip (GStreamer in and out, CLI11 options).
# Its classes are a static library too, for the unit tests.
find_package(CLI11 2.1 REQUIRED CONFIG)
pkg_check_modules(GSTAPP REQUIRED IMPORTED_TARGET gstreamer-app-1.0>=1.20 gstreamer-video-1.0>=1.20)
add_library(retexture_clip_parts STATIC
  retexture_clip/clip_command_line.cpp
  retexture_clip/clip_decoder.cpp
  retexture_clip/clip_encoder.cpp
  retexture_clip/clip_frame_store.cpp
  retexture_clip/clip_tool.cpp
  retexture_clip/clip_tool_options.cpp
  retexture_clip/clip_writer.cpp
  retexture_clip/contact_sheet.cpp
  retexture_clip/media_pipeline.cpp
  retexture_clip/progress_meter.cpp
  retexture_clip/staged_output.cpp)
target_include_directories(retexture_clip_parts PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/retexture_clip)
target_include_directories(retexture_clip_parts SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(retexture_clip_parts PUBLIC retexture PkgConfig::GSTAPP ${OpenCV_LIBS}
  PRIVATE CLI11::CLI11)
add_executable(retexture-clip retexture_clip/main.cpp)
target_link_libraries(retexture-clip PRIVATE retexture_clip_parts)
# Installed without RPATH, like retexture-image (cmake/Install.cmake): libretexture.so is in the
# system libdir.
set_target_properties(retexture-clip PROPERTIES INSTALL_RPATH "")
install(TARGETS retexture-clip RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
