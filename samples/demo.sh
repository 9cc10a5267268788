#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The README's demo: installs what it needs (as root), builds build/, retextures a sample clip with a
# procedural texture and writes demo-out.mp4 and demo-preview.png (before above, after below).
# The clip is OpenCV's box.mp4 (Debian opencv-doc) when it can be had, else a generated one.
# Environment: RETEXTURE_BUILD_DIR (default build), RETEXTURE_DEMO_OUT (default: the repository),
# RETEXTURE_SKIP_APT=1 to skip apt-get.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=$(realpath -m "${RETEXTURE_BUILD_DIR:-build}")  # overridable, e.g. to keep build/ untouched
out=$(realpath -m "${RETEXTURE_DEMO_OUT:-$root}")

if [ "$(id -u)" -eq 0 ] && [ "${RETEXTURE_SKIP_APT:-0}" != 1 ]; then
  apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
    ca-certificates cmake g++ make pkg-config \
    libopencv-dev libeigen3-dev libmaxflow-dev libgtest-dev \
    libgstreamer1.0-dev libgstreamer-plugins-base1.0-dev \
    gstreamer1.0-tools gstreamer1.0-plugins-base gstreamer1.0-plugins-good \
    gstreamer1.0-plugins-ugly gstreamer1.0-libav
fi

cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j 2 --target gstretexture
# demo_preview is part of the project when samples/CMakeLists.txt has add_subdirectory(demo);
# otherwise it is built on its own (it needs only OpenCV).
if cmake --build "$build" -j 2 --target demo_preview >/dev/null 2>&1; then
  preview="$build/samples/demo/demo_preview"
else
  cmake -S samples/demo -B "$build/demo-preview" -DCMAKE_BUILD_TYPE=Release
  cmake --build "$build/demo-preview" -j 2
  preview="$build/demo-preview/demo_preview"
fi

export GST_PLUGIN_PATH="$build/gst-plugin${GST_PLUGIN_PATH:+:$GST_PLUGIN_PATH}"
export GST_REGISTRY_1_0="$build/demo-registry.bin"
work="$build/demo"
mkdir -p "$work" "$out"

# The clip and the box to retexture in its first frame.
if clip=$(tests/pipeline/fetch_box.sh "$build/cache/opencv-doc"); then
  rect=293,14,304,229  # the printed box in box.mp4's first frame (640x480)
  echo "demo clip: $clip (OpenCV's box.mp4)"
else
  echo "box.mp4 is not available: using a generated clip of a moving textured square"
  cmake --build "$build" -j 2 --target pipeline_make_clip
  "$build/tests/pipeline/pipeline_make_clip" 150 640 480 2>"$work/rect.txt" >"$work/clip.i420"
  rect=$(sed -n 's/^region-rect=//p' "$work/rect.txt")
  clip="$work/generated.mp4"
  gst-launch-1.0 -q -e filesrc location="$work/clip.i420" ! \
    rawvideoparse width=640 height=480 format=i420 framerate=30/1 ! \
    x264enc ! mp4mux ! filesink location="$clip"
  rm -f "$work/clip.i420"
fi

# A procedural texture: red/green checkers, each check 16 px on the surface (texture-scale 0.5).
gst-launch-1.0 -q videotestsrc pattern=checkers-8 num-buffers=1 ! video/x-raw,width=256,height=256 ! \
  videoconvert ! pngenc snapshot=true ! filesink location="$work/texture.png"

gst-launch-1.0 -e filesrc location="$clip" ! decodebin ! videoconvert ! \
  retexture texture="$work/texture.png" texture-scale=0.5 region-rect="$rect" ! videoconvert ! \
  x264enc ! mp4mux ! filesink location="$out/demo-out.mp4"

"$preview" "$clip" "$out/demo-out.mp4" "$out/demo-preview.png" 0
echo "wrote $out/demo-out.mp4 and $out/demo-preview.png"
