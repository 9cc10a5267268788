#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Manual check (not in CTest: needs root, systemd-container and ~1 min): boots systemd in a
# throw-away container of this machine (systemd-nspawn --volatile=overlay: nothing persists),
# installs the .deb with apt and runs the real hardened unit with file ends, proving that GStreamer,
# ORC and OpenCV work under its sandbox, that a failing camera restarts the unit and that
# `systemctl stop` ends the stream with EOS.
# Usage: sudo tests/service/sandbox_check.sh build/retexture_0.1.0_amd64.deb
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
. "$here/common.sh"
deb=$(realpath "$1")
[ "$(id -u)" = 0 ] || fail "run as root"
command -v systemd-nspawn >/dev/null || fail "apt-get install systemd-container"
work=$(mktemp -d)
root=$work/root
had_nspawn_run=0
[ -e /run/systemd/nspawn ] && had_nspawn_run=1
cleanup() {
  if mountpoint -q "$root"; then umount "$root"; fi
  rm -rf "$work"
  # nspawn leaves its lock folders behind on a host without systemd.
  if [ $had_nspawn_run = 0 ]; then rm -rf /run/systemd/nspawn; fi
}
trap cleanup EXIT
mkdir -p "$root" "$work/share"
# nspawn refuses to boot "/" itself; a plain bind of it is accepted.
mount --bind / "$root"

make_clip mjpeg "$work/share/camera.mkv" 60
make_texture "$work/share/texture.png"
cp "$deb" "$work/share/retexture.deb"
cat >"$work/share/inner.sh" <<'INNER'
#!/bin/bash
# Runs inside the container as a boot job; every check appends one line to /share/results.
exec >/share/log.txt 2>&1
set -x
r=/share/results
ok() { echo "ok: $*" >>$r; }
bad() { echo "FAIL: $*" >>$r; }
apt-get install -y --no-install-recommends /share/retexture.deb && ok "apt install" || bad "apt install"
gst-inspect-1.0 retexture >/dev/null && ok "gst-inspect-1.0 retexture" || bad "gst-inspect-1.0"
install -m 644 /share/texture.png /share/camera.mkv /etc/retexture/
sed -i 's/^REGION=.*/REGION=region-rect=180,100,280,280/; s/^PROPERTIES=.*/PROPERTIES="key-frame=5"/;
        s/^INPUT_FORMAT=.*/INPUT_FORMAT=mjpeg/' /etc/retexture/webcam.conf
d=/etc/systemd/system
cam="filesrc location=/etc/retexture/camera.mkv ! matroskademux"
drop() { mkdir -p $d/retexture-webcam@$1.service.d; cat >$d/retexture-webcam@$1.service.d/t.conf; }
printf '[Service]\nEnvironment="RETEXTURE_SOURCE=%s" "RETEXTURE_SINK=%s"\n%s\n' "$cam" \
  "filesink location=/var/cache/retexture/out.yuv" \
  'ExecStartPre=/bin/sh -c "grep -q \"^Seccomp:.*2\" /proc/self/status && touch /var/cache/retexture/seccomp"' | drop video0
printf '[Service]\nEnvironment="RETEXTURE_SOURCE=%s ! identity error-after=15" "RETEXTURE_SINK=fakesink"\n' "$cam" | drop video1
printf '[Service]\nEnvironment="RETEXTURE_SOURCE=videotestsrc is-live=true ! jpegenc" "RETEXTURE_SINK=fakesink"\n' | drop video2
systemctl daemon-reload
systemctl start retexture-webcam@video0 retexture-webcam@video1 retexture-webcam@video2
for i in $(seq 120); do systemctl is-active -q retexture-webcam@video0 || break; sleep 1; done
[ "$(systemctl show -P Result retexture-webcam@video0)" = success ] && ok "file camera: success" || bad "file camera result"
size=$(stat -c %s /var/cache/private/retexture/out.yuv || echo 0)
[ "$size" = $((60 * 640 * 480 * 2)) ] && ok "60 frames reached the sink" || bad "sink got $size bytes"
[ -e /var/cache/private/retexture/seccomp ] && ok "seccomp filter active" || bad "no seccomp filter"
journalctl -u retexture-webcam@video0 | grep -q 'ORC: ERROR' && bad "ORC error" || ok "no ORC error"
sleep 12
n=$(systemctl show -P NRestarts retexture-webcam@video1)
[ "$n" -ge 1 ] && ok "failing camera restarted $n times" || bad "failing camera not restarted"
systemctl stop retexture-webcam@video2
[ "$(systemctl show -P Result retexture-webcam@video2)" = success ] && ok "stop ends with EOS" || bad "stop result"
journalctl -u retexture-webcam@video2 | grep -q 'Got EOS' || bad "no EOS on stop"
journalctl --no-pager -u 'retexture-webcam@*' | grep -v 'WARN' | tail -80
INNER
chmod +x "$work/share/inner.sh"
cat >"$work/share/check.service" <<'UNIT'
[Unit]
Description=retexture sandbox check
After=basic.target
[Service]
Type=oneshot
ExecStart=/share/inner.sh
ExecStopPost=/bin/systemctl poweroff --no-block
UNIT

timeout 300 systemd-nspawn -q -D "$root" --volatile=overlay --register=no --keep-unit \
  --link-journal=no --bind="$work/share:/share" \
  --bind-ro="$work/share/check.service:/etc/systemd/system/check.service" \
  -b systemd.unit=check.service >"$work/boot.log" 2>&1 || true
[ -s "$work/share/results" ] || { tail -30 "$work/boot.log"; fail "the container ran no checks"; }
cat "$work/share/results"
if grep -q '^FAIL' "$work/share/results" || [ "$(grep -c '^ok' "$work/share/results")" -ne 8 ]; then
  cut -c1-200 "$work/share/log.txt" | tail -60
  fail "sandbox check"
fi
echo "PASS: the hardened unit runs the pipeline under systemd $(systemctl --version | head -1)"
