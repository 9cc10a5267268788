# SPDX-License-Identifier: GPL-3.0-or-later
# Element tests: GoogleTest + GstHarness against the build tree's libgstretexture.so only.
file(GLOB ELEMENT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pkg_check_modules(GSTCONTROLLER REQUIRED IMPORTED_TARGET gstreamer-controller-1.0>=1.20)
add_executable(test_element ${ELEMENT_TEST_SOURCES})
target_link_libraries(test_element PRIVATE retexture PkgConfig::GSTCHECK PkgConfig::GST
  PkgConfig::GSTCONTROLLER GTest::gtest ${OpenCV_LIBS})
target_include_directories(test_element SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
add_dependencies(test_element gstretexture)

set(RETEXTURE_PLUGIN_DIR ${PROJECT_BINARY_DIR}/gst-plugin)
set(ELEMENT_TEST_REGISTRY ${CMAKE_CURRENT_BINARY_DIR}/gst-registry.bin)
target_compile_definitions(test_element PRIVATE
  RETEXTURE_PLUGIN_DIR="${RETEXTURE_PLUGIN_DIR}"
  RETEXTURE_TEST_REGISTRY="${ELEMENT_TEST_REGISTRY}")
gtest_discover_tests(test_element DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES PROPERTIES LABELS element)

# Only the retexture plugin: an empty system path keeps installed plugins out of the tests.
# gtest_discover_tests' PROPERTIES cannot carry a list, so the environment is set on the
# discovered tests by a script CTest includes after the discovery's own.
set(ELEMENT_TEST_ENV
  "GST_PLUGIN_SYSTEM_PATH_1_0=;GST_PLUGIN_PATH=${RETEXTURE_PLUGIN_DIR};GST_REGISTRY_1_0=${ELEMENT_TEST_REGISTRY};GST_REGISTRY_FORK=no")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/element_test_env.cmake
  "foreach(test IN LISTS test_element_TESTS)\n"
  "  set_tests_properties(\"\${test}\" PROPERTIES ENVIRONMENT \"${ELEMENT_TEST_ENV}\")\n"
  "endforeach()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  ${CMAKE_CURRENT_BINARY_DIR}/element_test_env.cmake)
