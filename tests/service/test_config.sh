#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Every bad setting the element can detect makes the launcher exit 78 (not retried by systemd)
# before the pipeline starts; the shipped settings pass `--check`.
# Usage: test_config.sh LAUNCHER   (GST_PLUGIN_PATH must hold libgstretexture.so)
set -euo pipefail
. "$(dirname "$0")/common.sh"
launcher=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
make_texture "$tmp/texture.png"
echo "this is not a PNG" >"$tmp/text.png"
# A valid 1x1 PNG: the element refuses textures under 2x2.
gst-launch-1.0 -q videotestsrc num-buffers=1 ! video/x-raw,width=1,height=1 ! videoconvert \
  ! pngenc ! filesink location="$tmp/one.png" || fail "could not make the 1x1 texture"

# expect STATUS TEXTURE REGION [PROPERTIES]: runs --check on that configuration.
expect() {
  local want=$1 texture=$2 region=$3 properties=${4-}
  write_conf "$tmp/webcam.conf" yuy2 "$texture"
  sed -i "s|^REGION=.*|REGION=\"$region\"|" "$tmp/webcam.conf"
  [ -z "$properties" ] || sed -i "s|^PROPERTIES=.*|PROPERTIES=\"$properties\"|" "$tmp/webcam.conf"
  local rc=0 out
  out=$(RETEXTURE_CONF=$tmp/webcam.conf timeout -k 5 60 "$launcher" --check video0 2>&1) || rc=$?
  [ "$rc" -eq "$want" ] || fail "texture $texture, region '$region' '$properties': exit $rc, expected $want: $out"
  echo "ok: exit $rc for texture $(basename "$texture"), region '$region' '$properties'"
}

expect 0 "$tmp/texture.png" "region-rect=180,100,280,280"
expect 0 "$tmp/texture.png" "region-color=#2060c0"
expect 78 "$tmp/text.png" "region-rect=180,100,280,280"
expect 78 "$tmp/one.png" "region-rect=180,100,280,280"
expect 78 "$tmp/texture.png" "a,b"
expect 78 "$tmp/texture.png" "region-rect=a,b"
expect 78 "$tmp/texture.png" "region-mask=$tmp/no-such-mask.png"
expect 78 "$tmp/texture.png" "region-rect=180,100,280,280" "region-color=#zzzzzz"
expect 78 "$tmp/texture.png" "region-rect=180,100,280,280" "mesh-spacing=2"

# The same check runs before a real start: a bad setting never reaches the camera.
write_conf "$tmp/webcam.conf" yuy2 "$tmp/one.png"
rc=0
RETEXTURE_SOURCE="videotestsrc num-buffers=5" RETEXTURE_SINK=fakesink \
  timeout -k 5 60 "$launcher" video0 >"$tmp/log" 2>&1 || rc=$?
[ $rc -eq 78 ] || fail "a start with a 1x1 texture exited $rc, expected 78: $(cat "$tmp/log")"
echo "PASS: configuration checks"
