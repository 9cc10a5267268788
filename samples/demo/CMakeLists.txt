# SPDX-License-Identifier: GPL-3.0-or-later
# demo_preview, the before/after grid of samples/demo.sh. Builds inside the project
# (add_subdirectory(demo) in samples/CMakeLists.txt) or on its own (cmake -S samples/demo).
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.25)
  project(retexture_demo LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
endif()
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
add_executable(demo_preview demo_preview.cpp)
target_link_libraries(demo_preview PRIVATE ${OpenCV_LIBS})
target_include_directories(demo_preview SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
