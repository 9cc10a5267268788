#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# `cpack -G DEB` makes retexture_<version>_amd64.deb with its Depends, maintainer scripts, conffile
# and the plugin in GStreamer's plugin folder; the unpacked plugin loads.
# Usage: test_deb.sh BUILD_DIR VERSION HAVE_PLUGIN(0|1)   (exits 77 = skipped without the plugin)
set -euo pipefail
. "$(dirname "$0")/common.sh"
build=$1
version=$2
have_plugin=$3
[ "$have_plugin" = 1 ] || { echo "SKIP: no gstretexture target"; exit 77; }
command -v dpkg-shlibdeps >/dev/null || fail "dpkg-shlibdeps not found (apt-get install dpkg-dev)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

(cd "$tmp" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$tmp/out") >"$tmp/cpack.log" 2>&1 ||
  {
    cat "$tmp/cpack.log"
    # cpack first builds every target ("preinstall"); a compile error shows here.
    find "$tmp/out" -name PreinstallOutput.log -exec tail -40 {} \;
    fail "cpack failed"
  }
deb=$tmp/out/retexture_${version}_$(dpkg --print-architecture).deb
[ -f "$deb" ] || { ls "$tmp/out"; fail "no $(basename "$deb")"; }

field() { dpkg-deb -f "$deb" "$1"; }
[ "$(field Package)" = retexture ] || fail "Package"
[ "$(field Version)" = "$version" ] || fail "Version $(field Version)"
[ "$(field Section)" = video ] || fail "Section"
[ -n "$(field Maintainer)" ] || fail "no Maintainer"
depends=$(field Depends)
echo "Depends: $depends"
for dep in libgstreamer1.0-0 libgstreamer-plugins-base1.0-0 libopencv-core406 libc6 \
  gstreamer1.0-plugins-base gstreamer1.0-tools; do
  [[ ", $depends," == *", $dep "* || ", $depends," == *", $dep,"* ]] || fail "Depends lacks $dep"
done

pluginsdir=$(pkg-config --variable=pluginsdir gstreamer-1.0)
libdir=$(pkg-config --variable=libdir gstreamer-1.0)
dpkg-deb -c "$deb" >"$tmp/contents"
for f in "$pluginsdir/libgstretexture.so" "$libdir/libretexture.so.0" /usr/bin/retexture-webcam \
  /usr/lib/systemd/system/retexture-webcam@.service /etc/retexture/webcam.conf \
  /usr/lib/modprobe.d/retexture.conf /usr/lib/modules-load.d/retexture.conf; do
  grep -q " \.$f\( \|$\)" "$tmp/contents" || fail "the .deb lacks $f"
done

dpkg-deb -e "$deb" "$tmp/control"
grep -qx /etc/retexture/webcam.conf "$tmp/control/conffiles" || fail "webcam.conf is not a conffile"
for script in postinst prerm postrm; do
  [ -x "$tmp/control/$script" ] || fail "no executable $script"
done
grep -q ldconfig "$tmp/control/postinst" || fail "postinst does not run ldconfig"
grep -q 'daemon-reload' "$tmp/control/postinst" || fail "postinst does not reload systemd"

# The packaged files, unpacked: the unit runs the packaged launcher and the plugin loads.
dpkg-deb -x "$deb" "$tmp/root"
grep -qx 'ExecStart=/usr/bin/retexture-webcam %i' "$tmp/root/usr/lib/systemd/system/retexture-webcam@.service" ||
  fail "the packaged unit does not run /usr/bin/retexture-webcam"
env -u GST_PLUGIN_PATH GST_REGISTRY="$tmp/registry.bin" \
  GST_PLUGIN_SYSTEM_PATH_1_0="$tmp/root$pluginsdir" LD_LIBRARY_PATH="$tmp/root$libdir" \
  gst-inspect-1.0 retexture >"$tmp/inspect" 2>&1 || { cat "$tmp/inspect"; fail "gst-inspect-1.0"; }
echo "PASS: $(basename "$deb")"
