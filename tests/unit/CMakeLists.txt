# SPDX-License-Identifier: GPL-3.0-or-later
# One GoogleTest executable per stage file: tests/unit/test_<stage>.cpp.
file(GLOB UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${UNIT_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE retexture_internal GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    RETEXTURE_IMAGE_BIN="$<TARGET_FILE:retexture-image>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endforeach()
# The swatch tests share the bench's generated swatches.
target_link_libraries(test_swatch PRIVATE retexture_swatch_kinds)
# retexture-clip's classes (samples/retexture_clip) and the GStreamer pipelines they build.
target_link_libraries(test_clip_tool PRIVATE retexture_clip_parts)
# The async key frame's catch-up is checked on a rendered clip.
target_link_libraries(test_key_frame_async PRIVATE retexture_metrics)
