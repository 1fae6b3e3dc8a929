#!/usr/bin/env bash
# Installs, from Debian bookworm's archive, every package the project needs to
# build, test and run. Does nothing when all are present, so it is cheap to call
# before every build.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libmrpt-dev mrpt-apps mrpt-common
  libopencv-dev libpcl-dev libwxgtk3.2-dev libeigen3-dev
  # io/JpegErrors.cpp: libjpeg's error manager (jpeglib.h).
  libjpeg62-turbo-dev
  # io/GzFileStream.cpp: rawlogs read through zlib.
  zlib1g-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  xvfb xauth
  # The fuzz targets (share/scripts/fuzz.sh): clang's libFuzzer, ASan, UBSan.
  clang libclang-rt-14-dev
  # Off-screen rendering for the simulator's cameras (MRPT's CFBORender
  # through EGL, in software where there is no GPU).
  libegl1 libegl-mesa0 libgl1-mesa-dri
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "[install-deps] installing: ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  SUDO=sudo
else
  SUDO=
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
