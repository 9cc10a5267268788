# SPDX-License-Identifier: GPL-3.0-or-later
# Shared helpers of the service tests: a camera-like clip, a webcam.conf for it, frame comparison.
# shellcheck shell=bash

W=640
H=480
FRAME_BYTES=$((W * H * 2)) # YUY2

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# make_clip FORMAT FILE FRAMES: 30 fps 640x480 clip of a textured square on a flat background, as a
# webcam sends it: raw YUY2 or MJPEG, in Matroska so the demuxer restores the caps.
make_clip() {
  local format=$1 file=$2 frames=$3 enc
  case $format in
    yuy2) enc="videoconvert ! video/x-raw,format=YUY2" ;;
    mjpeg) enc="videoconvert ! video/x-raw,format=I420 ! jpegenc quality=90" ;;
    *) fail "make_clip: unknown format $format" ;;
  esac
  # shellcheck disable=SC2086
  gst-launch-1.0 -q compositor name=mix sink_1::xpos=200 sink_1::ypos=120 \
    ! video/x-raw,width=$W,height=$H,framerate=30/1 ! $enc ! matroskamux ! filesink location="$file" \
    videotestsrc pattern=solid-color foreground-color=0xff3060a0 num-buffers="$frames" \
    ! video/x-raw,width=$W,height=$H,framerate=30/1 ! mix. \
    videotestsrc pattern=checkers-8 num-buffers="$frames" \
    ! video/x-raw,width=240,height=240,framerate=30/1 ! mix. ||
    fail "could not make the $format clip"
  [ -s "$file" ] || fail "empty clip $file"
}

# write_conf FILE FORMAT TEXTURE: the shipped settings, pointed at the clip's square.
write_conf() {
  cat >"$1" <<CONF
TEXTURE=$3
REGION=region-rect=180,100,280,280
PROPERTIES="key-frame=5 shading-weight=0.6"
WIDTH=$W
HEIGHT=$H
FRAMERATE=30
INPUT_FORMAT=$2
OUTPUT_DEVICE=/dev/video10
GST_DEBUG=2
CONF
}

# make_texture FILE: a small PNG texture.
make_texture() {
  gst-launch-1.0 -q videotestsrc pattern=checkers-4 num-buffers=1 ! video/x-raw,width=64,height=64 \
    ! videoconvert ! pngenc ! filesink location="$1" || fail "could not make the texture"
}

# frame FILE INDEX: md5 of one YUY2 frame of a raw file.
frame() {
  dd if="$1" bs=$FRAME_BYTES skip="$2" count=1 2>/dev/null | md5sum | cut -d' ' -f1
}
