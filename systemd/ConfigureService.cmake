# SPDX-License-Identifier: GPL-3.0-or-later
# Writes the webcam launcher and unit for one install prefix (run at configure time and at install time).
#
# In:  RETEXTURE_SRC (source tree), RETEXTURE_OUT (output folder), RETEXTURE_PREFIX (install prefix),
#      RETEXTURE_BINDIR and RETEXTURE_DOCDIR (relative to the prefix).
# Out: RETEXTURE_OUT/retexture-webcam, RETEXTURE_OUT/retexture-webcam@.service and the variable
#      RETEXTURE_SYSCONFDIR (absolute).
# The paths inside the files depend on the prefix given to `cmake --install` or cpack, not on the
# configured one, so this runs again when installing.

# GNUInstallDirs' rule: prefix /usr keeps its configuration in /etc.
if(RETEXTURE_PREFIX MATCHES "^/usr/?$")
  set(RETEXTURE_SYSCONFDIR /etc)
else()
  set(RETEXTURE_SYSCONFDIR "${RETEXTURE_PREFIX}/etc")
endif()
set(RETEXTURE_CONF "${RETEXTURE_SYSCONFDIR}/retexture/webcam.conf")
set(RETEXTURE_WEBCAM "${RETEXTURE_PREFIX}/${RETEXTURE_BINDIR}/retexture-webcam")
set(RETEXTURE_DOCDIR_FULL "${RETEXTURE_PREFIX}/${RETEXTURE_DOCDIR}")

configure_file("${RETEXTURE_SRC}/systemd/retexture-webcam.in" "${RETEXTURE_OUT}/retexture-webcam"
               @ONLY FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ
               GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
configure_file("${RETEXTURE_SRC}/systemd/retexture-webcam@.service.in"
               "${RETEXTURE_OUT}/retexture-webcam@.service" @ONLY)
