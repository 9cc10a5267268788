#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Benchmark (not a test): the retexture element's cost per I420 frame at 640x480, 1280x720 and
# 1920x1080 with a region of 40% of the frame, as (retexture run - identity run) / frames, and the
# engine's mean microseconds per stage from its retexture-stats messages.
# Usage: tests/bench/element_cost.sh [BUILD_DIR] [FRAMES]     (defaults: build, 150)
# The source is videotestsrc checkers-8 scrolling 1 px/frame: textured everywhere and moving, so the
# engine tracks every frame. The region is a centred mask covering 40% of the frame; a region-rect
# is not used because GrabCut has nothing to separate in a frame that is checkers inside and out.
set -euo pipefail
build=$(cd "${1:-build}" && pwd)
frames=${2:-150}
pattern=${PATTERN:-"checkers-8 horizontal-speed=1"}
export GST_PLUGIN_PATH="$build/gst-plugin${GST_PLUGIN_PATH:+:$GST_PLUGIN_PATH}"
export GST_REGISTRY_1_0="$build/tests/bench/registry-element-cost.bin"
mkdir -p "$build/tests/bench"
gst-inspect-1.0 retexture >/dev/null 2>&1 || {
  echo "the retexture element is not in $build/gst-plugin: build the gstretexture target" >&2
  exit 1
}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# A procedural texture, like the demo's.
gst-launch-1.0 -q videotestsrc pattern=circular num-buffers=1 ! video/x-raw,width=256,height=256 ! \
  videoconvert ! pngenc snapshot=true ! filesink location="$work/texture.png"

now_ns() { date +%s%N; }

# Seconds for one run of the pipeline with FILTER in the middle; the log keeps gst-launch -m output.
run() {
  local w=$1 h=$2 filter=$3 log=$4 start end
  start=$(now_ns)
  # shellcheck disable=SC2086  # $pattern and $filter are property lists
  gst-launch-1.0 -m videotestsrc num-buffers="$frames" pattern=$pattern ! \
    video/x-raw,format=I420,width="$w",height="$h",framerate=30/1 ! $filter ! fakesink >"$log" 2>&1 ||
    { tail -n 20 "$log" >&2; echo "pipeline failed at ${w}x${h}" >&2; exit 1; }
  end=$(now_ns)
  echo $(((end - start) / 1000))  # microseconds
}

# Mean of each us-* field, and the share of frames in the tracking state, from a -m log.
stage_means() {
  grep -o 'retexture-stats, .*' "$1" | awk '
    {
      n++
      if ($0 ~ /state=\(string\)tracking/) tracked++
      for (i = 1; i <= NF; i++)
        if (match($i, /^us-[a-z]+=\(gint64\)[0-9]+/)) {
          split($i, kv, "=\\(gint64\\)"); sum[kv[1]] += kv[2] + 0
        }
    }
    END {
      if (n == 0) { print "  no retexture-stats messages"; exit }
      printf "  tracking %d/%d frames; mean us/frame:", tracked, n
      split("us-init us-pyramid us-track us-stabilize us-anchor us-visibility us-warp us-composite us-total", order, " ")
      for (k = 1; k <= 8; k++) printf " %s=%.0f", substr(order[k], 4), sum[order[k]] / n
      printf "\n"
    }'
}

printf '%-10s %16s %16s %16s\n' resolution "retexture ms/f" "identity ms/f" "cost ms/f"
details=()
for size in 640x480 1280x720 1920x1080; do
  w=${size%x*}
  h=${size#*x}
  # A centred box of 0.632 x 0.632 of the frame: 40% of its area.
  bw=$((w * 632 / 1000 / 2 * 2))
  bh=$((h * 632 / 1000 / 2 * 2))
  left=$(((w - bw) / 2))
  top=$(((h - bh) / 2))
  mask="$work/mask-$size.png"
  gst-launch-1.0 -q videotestsrc pattern=white num-buffers=1 ! video/x-raw,width=$bw,height=$bh ! \
    videobox fill=black left=-$left top=-$top right=-$((w - bw - left)) bottom=-$((h - bh - top)) ! \
    videoconvert ! pngenc snapshot=true ! filesink location="$mask"

  t_id=$(run "$w" "$h" identity "$work/identity-$size.log")
  t_rt=$(run "$w" "$h" "retexture texture=$work/texture.png region-mask=$mask stats-interval=1" \
    "$work/retexture-$size.log")
  awk -v s="$size" -v a="$t_rt" -v b="$t_id" -v n="$frames" \
    'BEGIN { printf "%-10s %16.2f %16.2f %16.2f\n", s, a / n / 1000, b / n / 1000, (a - b) / n / 1000 }'
  details+=("$size (region ${bw}x${bh} at $left,$top):" "$(stage_means "$work/retexture-$size.log")")
done
echo
echo "Engine stages (from retexture-stats, $frames frames each; init is the key frame's, averaged):"
printf '%s\n' "${details[@]}"
