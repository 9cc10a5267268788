#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Installs the build and test dependencies (Debian 12), builds build/ and runs every test; then
# builds build-asan/ with AddressSanitizer + UBSan and runs the unit, element and fuzz tests there.
# RETEXTURE_SKIP_ASAN=1 skips the second pass.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ "$(id -u)" -eq 0 ] && [ "${RETEXTURE_SKIP_APT:-0}" != 1 ]; then
  apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
    ca-certificates cmake g++ make pkg-config file dpkg-dev \
    libopencv-dev libeigen3-dev libmaxflow-dev libgtest-dev libcli11-dev \
    libgstreamer1.0-dev libgstreamer-plugins-base1.0-dev \
    gstreamer1.0-tools gstreamer1.0-plugins-base gstreamer1.0-plugins-good \
    gstreamer1.0-plugins-bad gstreamer1.0-plugins-ugly gstreamer1.0-libav \
    systemd clang libclang-rt-14-dev
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j 2
(cd build && ctest --output-on-failure -j 2 "$@")

[ "${RETEXTURE_SKIP_ASAN:-0}" = 1 ] && exit 0
# Any sanitizer report fails its test: UBSan does not recover, ASan aborts. GStreamer and GLib
# keep their type system and registry until exit, so leaks are checked by the soak bench instead.
# clang, so that the same build carries the libFuzzer targets (with coverage of the library).
sanitize="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
CC=clang CXX=clang++ cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=None \
  -DCMAKE_CXX_FLAGS="-O1 $sanitize -fsanitize=fuzzer-no-link" \
  -DCMAKE_EXE_LINKER_FLAGS="$sanitize" -DCMAKE_SHARED_LINKER_FLAGS="$sanitize" \
  -DCMAKE_MODULE_LINKER_FLAGS="$sanitize" -DRETEXTURE_FUZZ=ON
cmake --build build-asan -j 2 --target retexture-image gstretexture test_element fuzz_targets \
  $(cd tests/unit && ls test_*.cpp | sed 's/\.cpp$//')
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:halt_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd build-asan && ctest --output-on-failure -j 2 -L 'unit|element|fuzz')
