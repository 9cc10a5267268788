# SPDX-License-Identifier: GPL-3.0-or-later
# retexture-bench (built, not run as a test) and the CTest quality gate (label "gate").
# Both use the engine through its public API only.
add_library(retexture_bench_support STATIC engine_method.cpp flow_method.cpp loop_check.cpp
                                           result_table.cpp drift_plot.cpp
                                           contact_sheet.cpp real_clip_list.cpp mask_score.cpp
                                           engine_options.cpp stage_timing.cpp real_result.cpp
                                           real_table.cpp real_bench.cpp speed_table.cpp core_bench.cpp
                                           key_frame_stall.cpp
                                           look_meter.cpp shape_bench.cpp clip_scene_run.cpp)
target_include_directories(retexture_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(retexture_bench_support PUBLIC retexture_metrics retexture ${OpenCV_LIBS})

# The allocation counter is a malloc hook: only the binaries that link this object carry it.
add_library(retexture_alloc_counter OBJECT alloc_counter.cpp)
target_include_directories(retexture_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(retexture-bench bench_main.cpp speed_bench.cpp speed_pass.cpp)
target_link_libraries(retexture-bench PRIVATE retexture_bench_support retexture_alloc_counter)

add_executable(test_quality_gate test_quality_gate.cpp)
target_link_libraries(test_quality_gate PRIVATE retexture_bench_support GTest::gtest_main)
gtest_discover_tests(test_quality_gate DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gate TIMEOUT 300)

add_executable(test_bench_tools test_bench_tools.cpp)
target_link_libraries(test_bench_tools PRIVATE retexture_bench_support GTest::gtest_main)
gtest_discover_tests(test_bench_tools DISCOVERY_TIMEOUT 60 PROPERTIES LABELS bench)

add_executable(test_alloc_counter test_alloc_counter.cpp)
target_link_libraries(test_alloc_counter PRIVATE retexture_alloc_counter ${OpenCV_LIBS}
  GTest::gtest_main)
gtest_discover_tests(test_alloc_counter DISCOVERY_TIMEOUT 60 PROPERTIES LABELS bench)

# Still-image timings (foundation issue): built, not a test. Run build/tests/bench/retexture-image-bench.
add_executable(retexture-image-bench image_bench.cpp)
target_link_libraries(retexture-image-bench PRIVATE retexture ${OpenCV_LIBS})

# Element cost per frame (element issue): `cmake --build build --target bench-element`.
add_custom_target(bench-element
  COMMAND ${PROJECT_SOURCE_DIR}/tests/bench/element_cost.sh ${PROJECT_BINARY_DIR}
  DEPENDS gstretexture USES_TERMINAL)
add_executable(test_no_flips test_no_flips.cpp)
target_link_libraries(test_no_flips PRIVATE retexture_bench_support GTest::gtest_main)
gtest_discover_tests(test_no_flips DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gate TIMEOUT 300)

# The camera-like scenes (hardScenes()), with limits of their own (label "gate").
add_executable(test_hard_scene_gate test_hard_scene_gate.cpp)
target_link_libraries(test_hard_scene_gate PRIVATE retexture_bench_support GTest::gtest_main)
gtest_discover_tests(test_hard_scene_gate DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gate TIMEOUT 300)

# Element passthrough cost and soak (element-hardening issue): built, not tests. Run with
# GST_PLUGIN_PATH=build/gst-plugin build/tests/bench/retexture-passthrough-bench (or -soak-bench).
add_executable(retexture-passthrough-bench passthrough_bench.cpp)
target_link_libraries(retexture-passthrough-bench PRIVATE PkgConfig::GSTCHECK PkgConfig::GST
  ${OpenCV_LIBS})
target_include_directories(retexture-passthrough-bench SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
add_executable(retexture-soak-bench soak_bench.cpp ${PROJECT_SOURCE_DIR}/tests/element/moving_square.cpp
  ${PROJECT_SOURCE_DIR}/tests/element/video_buffers.cpp)
target_include_directories(retexture-soak-bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/element)
target_include_directories(retexture-soak-bench SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(retexture-soak-bench PRIVATE PkgConfig::GSTCHECK PkgConfig::GST
  ${OpenCV_LIBS})

# Shading, outline and shimmer against the rendered truth (issue 20): label "gate".
add_executable(test_look_gate test_look_gate.cpp)
target_link_libraries(test_look_gate PRIVATE retexture_bench_support GTest::gtest_main)
gtest_discover_tests(test_look_gate DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gate TIMEOUT 300)

# Texture synthesis from a swatch (issue 17): built, not a test. Run
# build/tests/bench/retexture-swatch-bench [PHOTO...] (--help for the columns).
add_library(retexture_swatch_kinds STATIC swatch_kinds.cpp)
target_include_directories(retexture_swatch_kinds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(retexture_swatch_kinds PUBLIC ${OpenCV_LIBS})
add_executable(retexture-swatch-bench swatch_bench.cpp)
target_link_libraries(retexture-swatch-bench PRIVATE retexture_swatch_kinds retexture_internal)
# The offline clip retexturer (issue 18): built, not a test. Run build/tests/bench/retexture-clip-bench.
add_executable(retexture-clip-bench clip_bench_main.cpp)
target_link_libraries(retexture-clip-bench PRIVATE retexture_bench_support)
# The clip retexturer's seam and look-ahead smoothing against the rendered truth (label "gate").
add_executable(test_clip_gate test_clip_gate.cpp)
target_link_libraries(test_clip_gate PRIVATE retexture_bench_support GTest::gtest_main)
gtest_discover_tests(test_clip_gate DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gate TIMEOUT 600)

# build/tests/bench/retexture-spring-solver-bench: the spring network's fine stage by our Eigen
# Gauss-Newton and by Ceres on the same springs (the README's solver choice). Built only where
# Ceres is installed (apt-get install libceres-dev); neither the engine nor CI needs it.
find_package(Ceres QUIET)
if(Ceres_FOUND)
  add_executable(retexture-spring-solver-bench spring_solver_bench.cpp)
  target_link_libraries(retexture-spring-solver-bench PRIVATE retexture_internal Ceres::ceres)
endif()
