# SPDX-License-Identifier: GPL-3.0-or-later
# Install rules (library, headers, GStreamer plugin, samples, webcam service) and the CPack .deb.
#
# Components: runtime (libraries, plugin), devel (headers, namelink), service (webcam launcher,
# unit, config, v4l2loopback files), doc (docs, samples). `cpack -G DEB` packs all of them.

# --- Directories ---------------------------------------------------------------------------------
# Debian's multiarch libdir, whatever prefix was configured: GNUInstallDirs only uses it for
# prefix /usr, but the .deb (prefix /usr) and `cmake --install --prefix /usr` from a default
# (/usr/local) build must land where ld.so and GStreamer look. /usr/local/lib/<triplet> is on
# Debian's linker path too.
if(CMAKE_LIBRARY_ARCHITECTURE AND EXISTS /etc/debian_version)
  set(RETEXTURE_INSTALL_LIBDIR "lib/${CMAKE_LIBRARY_ARCHITECTURE}")
else()
  set(RETEXTURE_INSTALL_LIBDIR "${CMAKE_INSTALL_LIBDIR}")
endif()

# GStreamer's own plugin folder, relative to the prefix when it lies under it.
set(RETEXTURE_INSTALL_PLUGINDIR "" CACHE STRING
    "Where libgstretexture.so goes, relative to the prefix (empty: from gstreamer-1.0's pluginsdir)")
if(RETEXTURE_INSTALL_PLUGINDIR STREQUAL "")
  pkg_get_variable(_gst_pluginsdir gstreamer-1.0 pluginsdir)
  set(RETEXTURE_INSTALL_PLUGINDIR "${RETEXTURE_INSTALL_LIBDIR}/gstreamer-1.0")
  if(_gst_pluginsdir)
    cmake_path(IS_PREFIX CMAKE_INSTALL_PREFIX "${_gst_pluginsdir}" NORMALIZE _under_prefix)
    if(_under_prefix)
      cmake_path(RELATIVE_PATH _gst_pluginsdir BASE_DIRECTORY "${CMAKE_INSTALL_PREFIX}"
                 OUTPUT_VARIABLE RETEXTURE_INSTALL_PLUGINDIR)
    endif()
  endif()
endif()
set(RETEXTURE_INSTALL_UNITDIR "lib/systemd/system")
message(STATUS "retexture: plugin -> <prefix>/${RETEXTURE_INSTALL_PLUGINDIR}, "
               "library -> <prefix>/${RETEXTURE_INSTALL_LIBDIR}")

# --- Library, headers, plugin -------------------------------------------------------------------
# Installed binaries carry no RPATH: libretexture.so sits in the system libdir next to everything
# else the plugin links.
foreach(_target retexture gstretexture retexture-image)
  if(TARGET ${_target})
    set_target_properties(${_target} PROPERTIES INSTALL_RPATH "")
  endif()
endforeach()

install(TARGETS retexture
  LIBRARY DESTINATION ${RETEXTURE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT devel)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/retexture
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT devel FILES_MATCHING PATTERN "*.hpp")
if(TARGET gstretexture)
  install(TARGETS gstretexture LIBRARY DESTINATION ${RETEXTURE_INSTALL_PLUGINDIR} COMPONENT runtime)
endif()

# --- Docs and samples ------------------------------------------------------------------------------
# Globbed when installing, so scripts added later need no re-configure.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/samples/
  DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples COMPONENT doc USE_SOURCE_PERMISSIONS
  FILES_MATCHING PATTERN "pipelines.md" PATTERN "*.sh")
install(FILES ${PROJECT_SOURCE_DIR}/docs/live-webcam.md
  DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT doc OPTIONAL)
install(FILES ${PROJECT_SOURCE_DIR}/cmake/debian/copyright
  DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT doc)

# --- Webcam service ---------------------------------------------------------------------------------
# Build-tree copies (configured prefix) for the tests.
set(RETEXTURE_SRC "${PROJECT_SOURCE_DIR}")
set(RETEXTURE_OUT "${PROJECT_BINARY_DIR}/systemd")
set(RETEXTURE_PREFIX "${CMAKE_INSTALL_PREFIX}")
set(RETEXTURE_BINDIR "${CMAKE_INSTALL_BINDIR}")
set(RETEXTURE_DOCDIR "${CMAKE_INSTALL_DOCDIR}")
include(${PROJECT_SOURCE_DIR}/systemd/ConfigureService.cmake)
set(RETEXTURE_WEBCAM_BUILD "${RETEXTURE_OUT}/retexture-webcam")
set(RETEXTURE_UNIT_BUILD "${RETEXTURE_OUT}/retexture-webcam@.service")

# Installed copies: written again with the prefix of this install (cmake --install --prefix, or
# /usr under cpack). file(INSTALL) applies DESTDIR and records the install manifest.
install(CODE "
  set(RETEXTURE_SRC \"${PROJECT_SOURCE_DIR}\")
  set(RETEXTURE_OUT \"${PROJECT_BINARY_DIR}/systemd/install\")
  set(RETEXTURE_PREFIX \"\${CMAKE_INSTALL_PREFIX}\")
  set(RETEXTURE_BINDIR \"${CMAKE_INSTALL_BINDIR}\")
  set(RETEXTURE_DOCDIR \"${CMAKE_INSTALL_DOCDIR}\")
  include(\"${PROJECT_SOURCE_DIR}/systemd/ConfigureService.cmake\")
  file(INSTALL \"\${RETEXTURE_OUT}/retexture-webcam\"
       DESTINATION \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}\" USE_SOURCE_PERMISSIONS)
  file(INSTALL \"\${RETEXTURE_OUT}/retexture-webcam@.service\"
       DESTINATION \"\${CMAKE_INSTALL_PREFIX}/${RETEXTURE_INSTALL_UNITDIR}\")
  # Never overwrite an edited configuration (the .deb marks it as a conffile instead).
  if(EXISTS \"\$ENV{DESTDIR}\${RETEXTURE_CONF}\")
    message(STATUS \"Keeping: \$ENV{DESTDIR}\${RETEXTURE_CONF}\")
  else()
    file(INSTALL \"${PROJECT_SOURCE_DIR}/systemd/webcam.conf\"
         DESTINATION \"\${RETEXTURE_SYSCONFDIR}/retexture\")
  endif()
" COMPONENT service)
install(FILES ${PROJECT_SOURCE_DIR}/systemd/modules-load.d/retexture.conf
  DESTINATION lib/modules-load.d COMPONENT service)
install(FILES ${PROJECT_SOURCE_DIR}/systemd/modprobe.d/retexture.conf
  DESTINATION lib/modprobe.d COMPONENT service)

# --- Debian package -------------------------------------------------------------------------------
set(RETEXTURE_MAINTAINER "retexture developers <retexture@example.invalid>" CACHE STRING
    "Maintainer field of the .deb")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME retexture)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "retexture")
set(CPACK_PACKAGE_CONTACT "${RETEXTURE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "live video retexturing GStreamer element and virtual webcam")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
    "retexture replaces the texture of a moving, deforming surface in live video while keeping\n"
    "its shading (Guo et al. 2005, Image and video retexturing). It ships the GStreamer\n"
    "element retexture, its engine library and a hardened systemd service\n"
    "(retexture-webcam@.service) that feeds a v4l2loopback virtual webcam for OBS, Zoom or Meet.")
set(CPACK_RESOURCE_FILE_LICENSE "${PROJECT_SOURCE_DIR}/LICENSE")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${RETEXTURE_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_SECTION video)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "https://example.invalid/retexture")
# Library dependencies come from dpkg-shlibdeps; the rest is what the webcam pipeline runs:
# videoconvert (base), gst-launch-1.0 (tools), v4l2src/v4l2sink/jpegdec (good).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "gstreamer1.0-plugins-base, gstreamer1.0-tools")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "gstreamer1.0-plugins-good")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "v4l2loopback-dkms, v4l2loopback-utils")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${PROJECT_SOURCE_DIR}/cmake/debian/postinst ${PROJECT_SOURCE_DIR}/cmake/debian/prerm
    ${PROJECT_SOURCE_DIR}/cmake/debian/postrm ${PROJECT_SOURCE_DIR}/cmake/debian/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_SOURCE_GENERATOR TGZ)
set(CPACK_SOURCE_IGNORE_FILES "/\\\\.git/" "/build[^/]*/")
include(CPack)
