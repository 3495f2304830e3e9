#!/usr/bin/env bash
# Installs every Debian 12 package ttool builds or runs with, and only what is missing.
# Nothing is vendored or downloaded at build time: this script is the whole supply chain.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libcli11-dev libspdlog-dev libfmt-dev nlohmann-json3-dev libyaml-cpp-dev
  libtbb-dev libgtest-dev libgmock-dev
  libopencv-dev libopencv-contrib-dev libapriltag-dev
  libopenimageio-dev openimageio-tools libembree-dev
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev libopenmesh-dev
  libssl-dev
  colmap blender
  python3-torch python3-torchvision
  chromium
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages are present."
  exit 0
fi

echo "install-deps: installing ${#missing[@]} missing packages: ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
