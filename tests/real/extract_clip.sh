#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Takes one real clip of tests/real/clips.txt out of a fetched git dir and decodes its frame range
# to CACHE/NAME/frame_%04d.png (renumbered from 0), which is what `retexture-bench --real` reads.
# usage: extract_clip.sh NAME GIT_DIR [CACHE]   (CACHE defaults to build/real-cache)
# Uses only GStreamer (gst-launch-1.0, installed by tests/run.sh).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
name="${1:?usage: extract_clip.sh NAME GIT_DIR [CACHE]}"
gitdir="${2:?usage: extract_clip.sh NAME GIT_DIR [CACHE]}"
cache="${3:-$here/../../build/real-cache}"

# clips.txt: name | repository | path | licence | frames FIRST-LAST | size | surface | masks
line="$(grep -E "^${name}[[:space:]]*\|" "$here/clips.txt" || true)"
[ -n "$line" ] || { echo "no clip '$name' in $here/clips.txt" >&2; exit 2; }
field() { echo "$line" | awk -F'|' -v n="$1" '{ gsub(/^[ \t]+|[ \t]+$/, "", $n); print $n }'; }
path="$(field 3)"
range="$(field 5)"
first="${range%-*}"
last="${range#*-}"

out="$cache/$name"
raw="$cache/.raw-$name"
rm -rf "$out" "$raw"
mkdir -p "$out" "$raw"
src="$cache/.src-$name"
if git -C "$gitdir" cat-file -e "HEAD:$path" 2>/dev/null &&
   [ "$(git -C "$gitdir" cat-file -t "HEAD:$path")" = tree ]; then
  # A folder of numbered JPEG/PNG frames: take them in name order.
  i=0
  for f in $(git -C "$gitdir" ls-tree --name-only HEAD "$path/" | sort); do
    ext="${f##*.}"
    git -C "$gitdir" show "HEAD:$f" > "$raw/in.$ext"
    dec=jpegdec; [ "$ext" = png ] && dec=pngdec
    gst-launch-1.0 -q filesrc location="$raw/in.$ext" ! "$dec" ! videoconvert ! \
      video/x-raw,format=RGB ! pngenc ! filesink location="$(printf "$raw/f_%05d.png" "$i")"
    i=$((i + 1))
  done
  rm -f "$raw/in.$ext"
else
  git -C "$gitdir" show "HEAD:$path" > "$src"
  # videoflip follows the stream's orientation tag, as a player would.
  gst-launch-1.0 -q filesrc location="$src" ! decodebin ! videoflip video-direction=auto ! \
    videoconvert ! video/x-raw,format=RGB ! pngenc compression-level=1 ! \
    multifilesink location="$raw/f_%05d.png"
  rm -f "$src"
fi
n=0
for ((i = first; i <= last; ++i)); do
  f="$(printf "$raw/f_%05d.png" "$i")"
  [ -f "$f" ] || break
  mv "$f" "$(printf "$out/frame_%04d.png" "$n")"
  n=$((n + 1))
done
rm -rf "$raw"
[ "$n" -gt 0 ] || { echo "$name: no frames decoded in $range" >&2; exit 1; }
echo "$name: $n frames in $out"
