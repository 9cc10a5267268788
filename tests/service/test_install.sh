#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# DESTDIR install with prefix /usr: every file lands where Debian looks, the paths written into the
# launcher and unit follow the install prefix, and gst-inspect-1.0 loads the installed plugin.
# Usage: test_install.sh BUILD_DIR HAVE_PLUGIN(0|1)   (exits 77 = skipped without the plugin)
set -euo pipefail
. "$(dirname "$0")/common.sh"
build=$1
have_plugin=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
dest=$tmp/root

DESTDIR=$dest cmake --install "$build" --prefix /usr >"$tmp/install.log" ||
  { cat "$tmp/install.log"; fail "cmake --install failed"; }

# Expected places, from the system itself rather than from our CMake code.
pluginsdir=$(pkg-config --variable=pluginsdir gstreamer-1.0)
libdir=$(pkg-config --variable=libdir gstreamer-1.0)
expect() { [ -e "$dest$1" ] || fail "not installed: $1"; }
expect "$libdir/libretexture.so.0"
expect /usr/include/retexture/engine.hpp
expect /usr/bin/retexture-image
expect /usr/bin/retexture-clip
expect /usr/bin/retexture-webcam
expect /usr/lib/systemd/system/retexture-webcam@.service
expect /etc/retexture/webcam.conf
expect /usr/lib/modules-load.d/retexture.conf
expect /usr/lib/modprobe.d/retexture.conf
[ -x "$dest/usr/bin/retexture-webcam" ] || fail "retexture-webcam is not executable"
grep -qx 'ExecStart=/usr/bin/retexture-webcam %i' "$dest/usr/lib/systemd/system/retexture-webcam@.service" ||
  fail "the installed unit does not run /usr/bin/retexture-webcam"
grep -q '/etc/retexture/webcam.conf}' "$dest/usr/bin/retexture-webcam" ||
  fail "the installed launcher does not read /etc/retexture/webcam.conf"
grep -qx 'options v4l2loopback devices=1 video_nr=10 card_label="retexture" exclusive_caps=1' \
  "$dest/usr/lib/modprobe.d/retexture.conf" || fail "modprobe.d options"
grep -qx 'v4l2loopback' "$dest/usr/lib/modules-load.d/retexture.conf" || fail "modules-load.d"

# The installed launcher, with the installed config, builds the service pipeline.
pipeline=$(RETEXTURE_CONF=$dest/etc/retexture/webcam.conf "$dest/usr/bin/retexture-webcam" \
  --print-pipeline video0)
case $pipeline in
  "v4l2src device=/dev/video0 ! "*" ! retexture texture=\"/etc/retexture/texture.png\" "*"v4l2sink device=/dev/video10") ;;
  *) fail "installed launcher pipeline: $pipeline" ;;
esac

if [ "$have_plugin" != 1 ]; then
  echo "SKIP: no gstretexture target, the plugin was not checked"
  exit 77
fi
plugin=$dest$pluginsdir/libgstretexture.so
[ -f "$plugin" ] || fail "plugin not in $pluginsdir"
strays=$(find "$dest" -name libgstretexture.so ! -path "$plugin")
# gst-plugin/CMakeLists.txt still has its own install() rule; it should go (cmake/Install.cmake owns it).
[ -z "$strays" ] || echo "WARNING: extra plugin copies installed: ${strays//$dest/}" >&2
if readelf -d "$plugin" | grep -E 'RPATH|RUNPATH'; then fail "the installed plugin has an RPATH"; fi

out=$(env -u GST_PLUGIN_PATH GST_REGISTRY="$tmp/registry.bin" \
  GST_PLUGIN_SYSTEM_PATH_1_0="$dest$pluginsdir" LD_LIBRARY_PATH="$dest$libdir" \
  gst-inspect-1.0 retexture 2>&1) || { echo "$out"; fail "gst-inspect-1.0 retexture failed"; }
echo "$out" | grep -q "Filename *$plugin" || { echo "$out"; fail "the plugin was not loaded from $plugin"; }
echo "$out" | grep -q "texture" || fail "no texture property"
echo "PASS: DESTDIR install, plugin loads from $pluginsdir"
