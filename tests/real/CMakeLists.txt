# SPDX-License-Identifier: GPL-3.0-or-later
# Real clips (public footage, fetched by hand, never in CTest's data): the mask maker, built only,
# and a unit test of the real bench's helpers on generated data.
add_executable(retexture-mask-tool mask_tool.cpp mask_spec.cpp mask_propagator.cpp)
target_link_libraries(retexture-mask-tool PRIVATE retexture_bench_support ${OpenCV_LIBS})

add_executable(test_real_tools test_real_tools.cpp mask_spec.cpp mask_propagator.cpp)
target_include_directories(test_real_tools PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_real_tools PRIVATE retexture_bench_support GTest::gtest_main)
gtest_discover_tests(test_real_tools DISCOVERY_TIMEOUT 60 PROPERTIES LABELS bench)
