# SPDX-License-Identifier: GPL-3.0-or-later
# libFuzzer targets (clang only): the texture and mask loaders, the option table's and region parsers and
# the engine fed random frames. CTest runs each briefly from its seeds; README.md says how to run longer.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RETEXTURE_FUZZ needs clang (CXX=clang++): libFuzzer is part of clang")
endif()
add_custom_target(fuzz_targets)
set(FUZZ_RUNS 20000 CACHE STRING "Executions of each fuzz target in its CTest run")
foreach(name fuzz_loaders fuzz_properties fuzz_engine)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE retexture_internal)
  add_dependencies(fuzz_targets ${name})
endforeach()

# The loaders decode images from files and the engine takes a key frame per input: fewer runs
# (about 70 and 5 a second under the sanitizers).
math(EXPR _runs_fuzz_loaders "${FUZZ_RUNS} / 40")
set(_runs_fuzz_properties ${FUZZ_RUNS})
math(EXPR _runs_fuzz_engine "${FUZZ_RUNS} / 200")
# New inputs go to the build tree's corpus (the first directory); the seeds stay as committed.
foreach(name fuzz_loaders fuzz_properties fuzz_engine)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  add_test(NAME fuzz.${name}
           COMMAND ${name} -seed=1 -runs=${_runs_${name}} -max_len=4096 -timeout=30
                   ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name} ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 600 ENVIRONMENT
    "OPENCV_LOG_LEVEL=SILENT")
endforeach()
