#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Every systemd unit passes `systemd-analyze verify` cleanly and scores <= 2.0 in the offline
# security review. Works without a running systemd (CI containers).
# Usage: test_units.sh LAUNCHER UNIT...
#
# The trick: verify checks that ExecStart's program exists, and the unit names the installed path
# (/usr/local/bin/retexture-webcam, say), which a CI build does not have. So verify runs on a copy
# of the unit whose ExecStart points at the build tree's launcher, every other line unchanged;
# --man=no skips the man-page lookup of Documentation=. (--root= does not help: it also needs the
# whole target tree of systemd inside the root.) The security review does not look at binaries and
# runs on the unit as installed.
set -euo pipefail
. "$(dirname "$0")/common.sh"
launcher=$1
shift
max_exposure=2.0
command -v systemd-analyze >/dev/null || fail "systemd-analyze not found (apt-get install systemd)"
[ -x "$launcher" ] || fail "launcher $launcher is not executable"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

for unit in "$@"; do
  name=$(basename "$unit")
  sed "s|^ExecStart=[^ ]*|ExecStart=$launcher|" "$unit" >"$tmp/$name"
  grep -q "^ExecStart=$launcher" "$tmp/$name" || fail "$name: no ExecStart= to point at $launcher"

  # A template is checked as its generic instance and as the one the docs enable.
  checks=("$tmp/$name")
  case $name in *@.service) checks+=("$tmp/${name%@.service}@video0.service") ;; esac
  for check in "${checks[@]}"; do
    rc=0
    out=$(systemd-analyze verify --man=no --generators=no "$check" 2>&1) || rc=$?
    # Unknown keys and bad values are only warnings (status 0): any output is a failure.
    [ $rc -eq 0 ] && [ -z "$out" ] || fail "verify $(basename "$check") (status $rc): $out"
    echo "ok: verify $(basename "$check")"
  done

  out=$(systemd-analyze security --offline=true --no-pager "$unit" 2>&1) || true
  echo "$out" | grep -v '✓' || true
  level=$(echo "$out" | sed -n 's/.*Overall exposure level for .*: \([0-9.]*\) .*/\1/p')
  [ -n "$level" ] || fail "$name: no 'Overall exposure level' in the security review"
  awk -v l="$level" -v m="$max_exposure" 'BEGIN { exit !(l <= m) }' ||
    fail "$name: exposure $level > $max_exposure"
  echo "ok: $name exposure $level <= $max_exposure"
done
echo "PASS: $# unit(s)"
