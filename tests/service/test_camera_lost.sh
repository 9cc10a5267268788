#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# A camera that is missing or fails mid-stream makes the service pipeline exit non-zero, promptly
# (so systemd restarts it): no hang, no success status.
# Usage: test_camera_lost.sh LAUNCHER   (GST_PLUGIN_PATH must hold libgstretexture.so)
set -euo pipefail
. "$(dirname "$0")/common.sh"
launcher=$1
frames=60
fail_after=15
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

make_clip yuy2 "$tmp/camera.mkv" $frames
make_texture "$tmp/texture.png"
write_conf "$tmp/webcam.conf" yuy2 "$tmp/texture.png"
export RETEXTURE_CONF=$tmp/webcam.conf

# expect_failure NAME: runs the launcher (arguments after NAME) under a 20 s timeout.
expect_failure() {
  local name=$1 rc=0
  shift
  timeout -k 5 20 "$@" >"$tmp/$name.log" 2>&1 || rc=$?
  cat "$tmp/$name.log"
  [ $rc -ne 124 ] && [ $rc -ne 137 ] || fail "$name: the pipeline hung (killed by timeout)"
  [ $rc -ne 0 ] || fail "$name: the pipeline exited 0"
  [ $rc -ne 78 ] || fail "$name: rejected as a configuration error, not a camera failure"
  grep -q "^ERROR: " "$tmp/$name.log" || fail "$name: no GStreamer error reported"
  echo "ok: $name exits $rc"
}

# 1. The service's own v4l2src on a camera that is not there (unplugged before the start).
RETEXTURE_SINK=fakesink expect_failure missing "$launcher" videomissing
grep -q "/dev/videomissing" "$tmp/missing.log" || fail "missing: the error does not name the device"

# 2. A camera that dies while streaming: the file camera errors after $fail_after frames, while the
# element is tracking (key frame 5), as v4l2src does when the device vanishes.
RETEXTURE_SOURCE="filesrc location=$tmp/camera.mkv ! matroskademux ! identity error-after=$fail_after" \
  RETEXTURE_SINK="filesink location=$tmp/loopback.yuv" expect_failure midstream "$launcher" video0
size=$(stat -c %s "$tmp/loopback.yuv")
[ "$size" -gt $((5 * FRAME_BYTES)) ] && [ "$size" -lt $((frames * FRAME_BYTES)) ] ||
  fail "midstream: $size bytes reached the loopback; expected the stream to stop part way"
echo "PASS: camera loss ends the pipeline with an error"
