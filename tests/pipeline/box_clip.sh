#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Pipeline test (b): OpenCV's box.mp4 (a hand-held printed box) retextured end to end.
# Usage: box_clip.sh CACHE_DIR WORK_DIR
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"
box=$("$here/fetch_box.sh" "$1") || exit $?
work=$2
rm -rf "$work" && mkdir -p "$work" && cd "$work"
check_plugin

run_logged texture.log -e videotestsrc pattern=checkers-8 num-buffers=1 ! \
  video/x-raw,width=256,height=256 ! videoconvert ! pngenc snapshot=true ! \
  filesink location=texture.png

# The box in the first frame (640x480): both visible faces, below the hand.
run_logged retexture.log -m -e filesrc location="$box" ! decodebin ! videoconvert ! \
  retexture texture=texture.png region-rect=293,14,304,229 stats-interval=1 ! videoconvert ! \
  x264enc speed-preset=ultrafast ! mp4mux ! filesink location=out.mp4
[ -s out.mp4 ] || fail "out.mp4 is missing or empty"
frames=$(count_frames "$box")
got=$(count_frames out.mp4)
[ "$got" -eq "$frames" ] || fail "out.mp4 decodes to $got frames, box.mp4 to $frames"
[ "$(stats_field retexture.log event | head -n 1)" = initialised ] || fail "frame 0 is not the key frame"
tracking=$(stats_field retexture.log state | grep -c '^tracking$' || true)
[ $((tracking * 10)) -ge $((frames * 8)) ] || fail "tracking in only $tracking of $frames frames"
echo "PASS: box.mp4 ($frames frames, tracking in $tracking) retextured to $work/out.mp4"
