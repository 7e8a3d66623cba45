#!/bin/bash
# SPDX-License-Identifier: MIT
# Installs the Debian 12 packages soilbin_twin needs (idempotent: packages already
# installed are not fetched again). Runs as root, or through sudo when not root.
set -euo pipefail

PACKAGES=(
  # build
  cmake g++ make pkg-config
  # ROS 1 as packaged by Debian 12 (docs/ROS-DEBIAN.md §1)
  ros-core-dev python3-rostest rosbash libtf2-ros-dev librviz-dev rviz
  libdiagnostic-msgs-dev libtopic-tools-dev
  python3-geometry-msgs python3-sensor-msgs python3-nav-msgs python3-visualization-msgs
  python3-tf2-msgs python3-rosbag python3-diagnostic-msgs python3-std-srvs
  # hardware side
  liblcm-dev liblcm-bin iproute2
  # core libraries
  libeigen3-dev libyaml-cpp-dev libnlopt-cxx-dev
  # command lines of soilbin and the programs (typed options, --help per subcommand)
  libcli11-dev
  # the fusion tests read their gzip-compressed recordings with zlib
  zlib1g-dev
  # tests, benchmarks, screenshots, report
  libgtest-dev libgmock-dev libbenchmark-dev xvfb x11-apps imagemagick
  python3-matplotlib python3-numpy python3-yaml
  # reference DEM engine: the benchmark and the twin's LIGGGHTS jobs (docs/LIGGGHTS.md)
  liggghts openmpi-bin
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} Debian packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null; then SUDO="sudo"; else
    echo "install_deps: not root and no sudo; install these packages: ${missing[*]}" >&2
    exit 1
  fi
fi
echo "install_deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install_deps: done"
