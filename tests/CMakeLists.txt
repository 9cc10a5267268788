# SPDX-License-Identifier: GPL-3.0-or-later
# All tests run under CTest: unit (GoogleTest), element (GstHarness), pipeline (gst-launch), gate.
include(GoogleTest)
add_subdirectory(synth)
add_subdirectory(unit)
add_subdirectory(element)
add_subdirectory(pipeline)
add_subdirectory(bench)
add_subdirectory(real)
add_subdirectory(service)
# libFuzzer targets: a clang build with -DRETEXTURE_FUZZ=ON (tests/run.sh's sanitizer pass).
option(RETEXTURE_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(RETEXTURE_FUZZ)
  add_subdirectory(fuzz)
endif()
