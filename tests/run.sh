#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Installs the build and test dependencies (Debian 12), builds build/ and runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ "$(id -u)" -eq 0 ] && [ "${RETEXTURE_SKIP_APT:-0}" != 1 ]; then
  apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
    ca-certificates cmake g++ make pkg-config file dpkg-dev \
    libopencv-dev libeigen3-dev libmaxflow-dev libgtest-dev \
    libgstreamer1.0-dev libgstreamer-plugins-base1.0-dev \
    gstreamer1.0-tools gstreamer1.0-plugins-base gstreamer1.0-plugins-good \
    gstreamer1.0-plugins-bad gstreamer1.0-plugins-ugly gstreamer1.0-libav \
    systemd
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j 2
cd build
ctest --output-on-failure -j 2 "$@"
