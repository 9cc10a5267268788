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
