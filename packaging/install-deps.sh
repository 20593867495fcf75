#!/bin/sh
# Installs everything StereoAvoid needs to build, test and run on Debian 12.
# This is the single list of the project's system dependencies.
set -eu

BUILD_DEPS="
  build-essential cmake ninja-build pkg-config dpkg-dev file help2man man-db
  qt6-base-dev qt6-base-dev-tools libgl-dev
  libopencv-dev libdc1394-dev libeigen3-dev
"
RUN_DEPS="
  qt6-qpa-plugins libqt6widgets6 libqt6gui6 libqt6core6
  xvfb xauth fonts-dejavu-core
"

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
# shellcheck disable=SC2086
$SUDO apt-get install -y -q --no-install-recommends $BUILD_DEPS $RUN_DEPS
