#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Prints the path of box.mp4 (OpenCV's sample clip, Debian package opencv-doc), fetching it into
# CACHE_DIR if the package is not installed. Exit 77 (CTest's skip) when it cannot be had.
# Usage: fetch_box.sh CACHE_DIR
set -euo pipefail
cache=$(realpath -m "$1")
mkdir -p "$cache"
out="$cache/box.mp4"
if [ -s "$out" ]; then echo "$out"; exit 0; fi

# Debian 12 ships it under opencv4/html; older layouts had it with the other sample data.
for gz in /usr/share/doc/opencv-doc/opencv4/html/box.mp4.gz \
          /usr/share/doc/opencv-doc/examples/data/box.mp4.gz; do
  if [ -f "$gz" ]; then gunzip -c "$gz" >"$out.tmp" && mv "$out.tmp" "$out" && echo "$out" && exit 0; fi
done

skip() { echo "SKIP: $*" >&2; exit 77; }
command -v apt-get >/dev/null || skip "no apt-get to download opencv-doc"
command -v dpkg-deb >/dev/null || skip "no dpkg-deb to unpack opencv-doc"
cd "$cache"
debs=(opencv-doc_*.deb)
deb=${debs[0]}
if [ ! -f "$deb" ]; then
  echo "downloading opencv-doc (~95 MB) into $cache" >&2
  timeout 900 apt-get download opencv-doc >&2 || skip "apt-get download opencv-doc failed (no network or package lists?)"
  debs=(opencv-doc_*.deb)
  deb=${debs[0]}
  [ -f "$deb" ] || skip "apt-get download left no opencv-doc_*.deb in $cache"
fi
member=$(dpkg-deb -c "$deb" | awk '{print $NF}' | grep '/box\.mp4\.gz$' | head -n 1 || true)
[ -n "$member" ] || skip "$deb has no box.mp4.gz"
dpkg-deb --fsys-tarfile "$deb" | tar -x -O "$member" | gunzip -c >"$out.tmp"
mv "$out.tmp" "$out"
rm -f "$deb"  # only the 2 MB clip is worth keeping
echo "$cache/box.mp4"
