# SPDX-License-Identifier: GPL-3.0-or-later
# Service and packaging tests: unit checks, the service pipeline on a file camera, camera loss,
# DESTDIR install and the .deb. cmake/Install.cmake writes the build-tree launcher and unit below.
set(_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(_launcher ${CMAKE_BINARY_DIR}/systemd/retexture-webcam)
set(_unit ${CMAKE_BINARY_DIR}/systemd/retexture-webcam@.service)
if(TARGET gstretexture)
  set(_have_plugin 1)
  set(_plugin_path "GST_PLUGIN_PATH=$<TARGET_FILE_DIR:gstretexture>")
else()
  set(_have_plugin 0)
  set(_plugin_path "GST_PLUGIN_PATH=${CMAKE_BINARY_DIR}/gst-plugin")
endif()

add_test(NAME service.units COMMAND ${_dir}/test_units.sh ${_launcher} ${_unit})

foreach(_format yuy2 mjpeg)
  add_test(NAME service.pipeline.${_format}
           COMMAND ${_dir}/test_pipeline.sh ${_launcher} ${_format})
  set_tests_properties(service.pipeline.${_format} PROPERTIES
    ENVIRONMENT "${_plugin_path}" TIMEOUT 300)
endforeach()

add_test(NAME service.config COMMAND ${_dir}/test_config.sh ${_launcher})
set_tests_properties(service.config PROPERTIES ENVIRONMENT "${_plugin_path}" TIMEOUT 300)

add_test(NAME service.camera_lost COMMAND ${_dir}/test_camera_lost.sh ${_launcher})
set_tests_properties(service.camera_lost PROPERTIES ENVIRONMENT "${_plugin_path}" TIMEOUT 120)

# Both write the install-time copies of the launcher and unit into the build tree.
add_test(NAME service.install COMMAND ${_dir}/test_install.sh ${CMAKE_BINARY_DIR} ${_have_plugin})
add_test(NAME service.deb
         COMMAND ${_dir}/test_deb.sh ${CMAKE_BINARY_DIR} ${PROJECT_VERSION} ${_have_plugin})
set_tests_properties(service.install service.deb PROPERTIES
  SKIP_RETURN_CODE 77 RESOURCE_LOCK retexture_install TIMEOUT 900)

set_property(TEST service.units service.pipeline.yuy2 service.pipeline.mjpeg service.config
  service.camera_lost
  service.install service.deb APPEND PROPERTY LABELS service)
