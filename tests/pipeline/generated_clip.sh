#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Pipeline test (a): a generated moving-square clip, encoded, decoded, retextured, re-encoded.
# Usage: generated_clip.sh MAKE_CLIP_BINARY WORK_DIR
set -euo pipefail
source "$(dirname "$0")/lib.sh"
make_clip=$1
work=$2
frames=60
rm -rf "$work" && mkdir -p "$work" && cd "$work"
check_plugin

# The clip: raw I420 from make_clip, H.264 in MP4 like a camera recording.
"$make_clip" "$frames" 320 240 2>rect.txt >clip.i420
rect=$(sed -n 's/^region-rect=//p' rect.txt)
[ -n "$rect" ] || fail "make_clip printed no region-rect"
run_logged encode.log -e filesrc location=clip.i420 ! \
  rawvideoparse width=320 height=240 format=i420 framerate=30/1 ! \
  x264enc speed-preset=ultrafast ! mp4mux ! filesink location=in.mp4
rm -f clip.i420
[ "$(count_frames in.mp4)" -eq "$frames" ] || fail "in.mp4 does not decode to $frames frames"

# A procedural texture.
run_logged texture.log -e videotestsrc pattern=checkers-8 num-buffers=1 ! \
  video/x-raw,width=128,height=128 ! videoconvert ! pngenc snapshot=true ! \
  filesink location=texture.png

run_logged retexture.log -m -e filesrc location=in.mp4 ! decodebin ! videoconvert ! \
  retexture texture=texture.png region-rect="$rect" stats-interval=1 ! videoconvert ! \
  x264enc speed-preset=ultrafast ! mp4mux ! filesink location=out.mp4
[ -s out.mp4 ] || fail "out.mp4 is missing or empty"
got=$(count_frames out.mp4)
[ "$got" -eq "$frames" ] || fail "out.mp4 decodes to $got frames, expected $frames"

# Every frame went through the engine, which tracked the square from the key frame on.
[ "$(stats_field retexture.log state | wc -l)" -eq "$frames" ] || fail "expected $frames stats messages"
[ "$(stats_field retexture.log event | head -n 1)" = initialised ] || fail "frame 0 is not the key frame"
tracking=$(stats_field retexture.log state | grep -c '^tracking$' || true)
[ "$tracking" -eq "$frames" ] || fail "tracking in $tracking of $frames frames"
! grep -q "WARNING\|ERROR" retexture.log || fail "warnings or errors on the bus (see $work/retexture.log)"
echo "PASS: $frames frames retextured and encoded to $work/out.mp4"
