# SPDX-License-Identifier: GPL-3.0-or-later
# Shared helpers for the pipeline tests (sourced): checks, frame counting, stats parsing.
# shellcheck shell=bash

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# The retexture element must come from this build tree, not from an installed copy.
check_plugin() {
  local file
  file=$(gst-inspect-1.0 retexture 2>/dev/null | awk '/Filename/ {print $2}')
  [ -n "$file" ] || fail "gst-inspect-1.0 cannot find the retexture element (GST_PLUGIN_PATH=${GST_PLUGIN_PATH:-})"
  case "$file" in
    "${GST_PLUGIN_PATH%%:*}"/*) ;;
    *) fail "retexture is loaded from $file, not from $GST_PLUGIN_PATH" ;;
  esac
}

# Number of video frames a file decodes to.
count_frames() {
  gst-launch-1.0 -v filesrc location="$1" ! decodebin ! fakesink silent=false 2>&1 |
    grep -c 'last-message = chain' || true
}

# Values of one field over all retexture-stats messages in a gst-launch -m log.
stats_field() {
  grep -o "retexture-stats, .*" "$1" | sed -n "s/.* $2=([a-z0-9]*)\"\{0,1\}\([^,;\"]*\).*/\1/p"
}

# gst-launch with a log; fails the test with the log's tail on a non-zero exit.
run_logged() {
  local log=$1
  shift
  if ! gst-launch-1.0 "$@" >"$log" 2>&1; then
    tail -n 30 "$log" >&2
    fail "gst-launch-1.0 $* exited with an error"
  fi
  grep -q "Got EOS from element" "$log" || fail "no EOS in $log"
}
