# SPDX-License-Identifier: GPL-3.0-or-later
# libretexture: the engine, one folder per stage.
file(GLOB_RECURSE RETEXTURE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(retexture SHARED ${RETEXTURE_SOURCES})
set_target_properties(retexture PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)
target_include_directories(retexture
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(retexture PRIVATE ${OpenCV_LIBS} Eigen3::Eigen PkgConfig::MAXFLOW)
target_include_directories(retexture SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# Stage tests link the internals directly, so expose them to the test tree.
add_library(retexture_internal INTERFACE)
target_include_directories(retexture_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(retexture_internal INTERFACE retexture ${OpenCV_LIBS} Eigen3::Eigen PkgConfig::MAXFLOW)
