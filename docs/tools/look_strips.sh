#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Before/after strips into docs/: the look (issue 20) on a rendered cloth clip and two clips from
# Debian's opencv-doc (apt-get install opencv-doc; decoded with gst-launch-1.0), and the mapping
# (issue 17, Poisson | spring) on the opencv-doc sweater and, when extracted, a real hoodie.
# Usage: docs/tools/look_strips.sh [BUILD_DIR]   (after cmake --build BUILD_DIR)
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
data=/usr/share/doc/opencv-doc/examples/data
strip=$build/samples/retexture-look-strip
synth=$build/tests/synth/retexture-synth
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# First N frames of a video as frame_%04d.png.
decode() {
  mkdir -p "$tmp/$2"
  gst-launch-1.0 -q filesrc location="$1" ! decodebin ! videoconvert ! video/x-raw,format=RGB \
    ! identity eos-after="$3" ! pngenc ! multifilesink location="$tmp/$2/frame_%04d.png" >/dev/null
}

# Rendered: the folded plain cloth (albedo x shade), its true key mask as the region.
"$synth" --scene cloth-plain --out "$tmp/cloth" --frames 41 >/dev/null
"$strip" --input "$tmp/cloth" --mask "$tmp/cloth/mask_0000.png" --tartan --frames 0,20,40 \
  --panel-width 200 --out "$root/docs/look_cloth.png"

# Real: a walking man's dark jacket (vtest.avi), and a sweater (Megamind.avi, from frame 120).
decode "$data/vtest.avi" vtest 40
"$strip" --input "$tmp/vtest" --crop 380,120,260,180 --rect 115,45,40,72 --tartan \
  --texture-scale 0.5 --frames 0,8,16 --panel-width 220 --out "$root/docs/look_vtest.png"
decode "$data/Megamind.avi" megamind 160
"$strip" --input "$tmp/megamind" --first 120 --crop 300,180,420,348 --rect 125,140,150,200 \
  --tartan --frames 0,12,24 --panel-width 200 --out "$root/docs/look_megamind.png"
"$strip" --input "$tmp/megamind" --first 120 --crop 300,180,420,348 --rect 125,140,150,200 \
  --tartan --frames 0,12,24 --panel-width 240 --before mapping=poisson --after mapping=spring \
  --out "$root/docs/spring_megamind.png"

# Real shirt: the plain orange hoodie of tests/real/clips.txt's "signer" (CC BY 4.0, Intel IoT
# DevKit sample-videos), when it has been extracted: tests/real/extract_clip.sh signer GIT_DIR.
# Its outline does not explain its luma (the light's contour fit has R^2 0.07), so an estimated
# light gives flat normals and spring = Poisson; the strip sets the office's ceiling light.
signer=${RETEXTURE_REAL_CACHE:-$build/real-cache}/signer
if [ -f "$signer/frame_0030.png" ]; then
  "$strip" --input "$signer" --crop 150,120,320,360 --rect 38,72,244,262 --tartan \
    --frames 0,15,30 --panel-width 240 --before mapping=poisson \
    --after mapping=spring,light-x=0,light-y=-0.5,light-z=0.866 \
    --out "$root/docs/spring_signer.png"
else
  echo "look_strips.sh: no $signer (tests/real/extract_clip.sh signer): spring_signer.png kept"
fi
