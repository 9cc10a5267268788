# SPDX-License-Identifier: GPL-3.0-or-later
# Pipeline tests: gst-launch-1.0 pipelines through the build tree's retexture element.
add_executable(pipeline_make_clip make_clip.cpp ${PROJECT_SOURCE_DIR}/tests/element/moving_square.cpp)
target_include_directories(pipeline_make_clip PRIVATE ${PROJECT_SOURCE_DIR}/tests/element)
target_include_directories(pipeline_make_clip SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(pipeline_make_clip PRIVATE ${OpenCV_LIBS})

# The system plugins stay (videotestsrc, x264enc, decoders); the build tree's plugin comes first.
# Each test has its own registry file so that parallel runs do not rewrite each other's.
set(PIPELINE_PLUGIN_DIR ${PROJECT_BINARY_DIR}/gst-plugin)
foreach(name generated_clip box_clip)
  if(name STREQUAL generated_clip)
    set(args $<TARGET_FILE:pipeline_make_clip>)
  else()
    set(args ${PROJECT_BINARY_DIR}/cache/opencv-doc)
  endif()
  add_test(NAME pipeline.${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${name}.sh ${args} ${CMAKE_CURRENT_BINARY_DIR}/${name})
  set_tests_properties(pipeline.${name} PROPERTIES
    LABELS pipeline
    SKIP_RETURN_CODE 77
    TIMEOUT 900
    ENVIRONMENT "GST_PLUGIN_PATH=${PIPELINE_PLUGIN_DIR};GST_REGISTRY_1_0=${CMAKE_CURRENT_BINARY_DIR}/registry-${name}.bin")
endforeach()

# retexture-clip end to end (GoogleTest driving the installed-to-be binary and GStreamer).
add_executable(test_retexture_clip test_retexture_clip.cpp
  ${PROJECT_SOURCE_DIR}/tests/element/moving_square.cpp)
target_include_directories(test_retexture_clip PRIVATE ${PROJECT_SOURCE_DIR}/tests/element)
target_link_libraries(test_retexture_clip PRIVATE retexture_clip_parts GTest::gtest_main)
target_compile_definitions(test_retexture_clip PRIVATE
  RETEXTURE_CLIP_BIN="$<TARGET_FILE:retexture-clip>")
add_dependencies(test_retexture_clip retexture-clip)
gtest_discover_tests(test_retexture_clip DISCOVERY_TIMEOUT 60 PROPERTIES
  LABELS pipeline
  ENVIRONMENT "GST_REGISTRY_1_0=${CMAKE_CURRENT_BINARY_DIR}/registry-retexture-clip.bin")
