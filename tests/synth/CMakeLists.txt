# SPDX-License-Identifier: GPL-3.0-or-later
# Ground-truth clip generator (retexture_synth), the drift/coverage/jitter metrics
# (retexture_metrics), the retexture-synth CLI and their validation tests.
file(GLOB SYNTH_GENERATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/generator/*.cpp)
add_library(retexture_synth STATIC ${SYNTH_GENERATOR_SOURCES})
target_include_directories(retexture_synth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(retexture_synth SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
# Only for retexture/status.hpp (header-only): the generator does not need the engine.
target_include_directories(retexture_synth PUBLIC ${PROJECT_SOURCE_DIR}/include)
# videoio (its GStreamer backend) only for the h264 scene's encode and decode.
target_link_libraries(retexture_synth PUBLIC ${OpenCV_LIBS} opencv_videoio)

file(GLOB SYNTH_METRICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/metrics/*.cpp)
if(SYNTH_METRICS_SOURCES)
  add_library(retexture_metrics STATIC ${SYNTH_METRICS_SOURCES})
  target_link_libraries(retexture_metrics PUBLIC retexture_synth retexture)
endif()

add_executable(retexture-synth tools/synth_main.cpp)
target_link_libraries(retexture-synth PRIVATE retexture_synth)

file(GLOB SYNTH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${SYNTH_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE retexture_metrics GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE RETEXTURE_SYNTH_BIN="$<TARGET_FILE:retexture-synth>")
  add_dependencies(${name} retexture-synth)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS synth)
endforeach()
