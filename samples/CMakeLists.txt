# SPDX-License-Identifier: GPL-3.0-or-later
# Example programs.
add_executable(retexture-image retexture_image.cpp)
target_link_libraries(retexture-image PRIVATE retexture ${OpenCV_LIBS})
target_include_directories(retexture-image SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
install(TARGETS retexture-image RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
add_subdirectory(demo)
