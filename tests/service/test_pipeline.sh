#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Runs the webcam service's exact pipeline, camera replaced by a file and loopback by a file sink.
# Usage: test_pipeline.sh LAUNCHER yuy2|mjpeg   (GST_PLUGIN_PATH must hold libgstretexture.so)
set -euo pipefail
. "$(dirname "$0")/common.sh"
launcher=$1
format=$2
frames=30
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

make_clip "$format" "$tmp/camera.mkv" $frames
make_texture "$tmp/texture.png"
write_conf "$tmp/webcam.conf" "$format" "$tmp/texture.png"
export RETEXTURE_CONF=$tmp/webcam.conf
source="filesrc location=$tmp/camera.mkv ! matroskademux"
sink="filesink location=$tmp/loopback.yuv"

# Only the two ends may differ from what the service runs on video0.
service=$("$launcher" --print-pipeline video0)
tested=$(RETEXTURE_SOURCE=$source RETEXTURE_SINK=$sink "$launcher" --print-pipeline video0)
expected=${service/"v4l2src device=/dev/video0"/$source}
expected=${expected/"v4l2sink device=/dev/video10"/$sink}
[ "$tested" = "$expected" ] || fail "tested pipeline differs from the service's: $tested"
case $service in
  *" ! retexture texture="*) ;;
  *) fail "the service pipeline has no retexture element: $service" ;;
esac

rc=0
RETEXTURE_SOURCE=$source RETEXTURE_SINK=$sink timeout -k 5 120 "$launcher" video0 \
  >"$tmp/log" 2>&1 || rc=$?
cat "$tmp/log"
[ $rc -eq 0 ] || fail "the service pipeline exited with $rc"
grep -q "EOS" "$tmp/log" || fail "no EOS"
size=$(stat -c %s "$tmp/loopback.yuv")
[ "$size" -eq $((frames * FRAME_BYTES)) ] ||
  fail "loopback got $size bytes, expected $frames YUY2 ${W}x$H frames"

# The same decode without the element, for comparison.
[ "$format" = mjpeg ] && decode="image/jpeg ! jpegdec !" || decode=""
# shellcheck disable=SC2086
gst-launch-1.0 -q filesrc location="$tmp/camera.mkv" ! matroskademux ! $decode videoconvert \
  ! video/x-raw,format=YUY2 ! filesink location="$tmp/reference.yuv"
# Before the key frame (5) the element passes frames through; after it, it retextures the square.
[ "$(frame "$tmp/loopback.yuv" 0)" = "$(frame "$tmp/reference.yuv" 0)" ] ||
  fail "frame 0 (before the key frame) was changed"
last=$((frames - 1))
[ "$(frame "$tmp/loopback.yuv" $last)" != "$(frame "$tmp/reference.yuv" $last)" ] ||
  fail "frame $last was not retextured"
echo "PASS: $format service pipeline, $frames frames"
