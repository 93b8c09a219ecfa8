#!/usr/bin/env bash
# Installs the Debian packages mien needs, only those that are missing.
# usage: setup.sh [--with-browser]   (also chromium, which renders the experiments' report in a test)
set -euo pipefail
packages=(build-essential cmake libopencv-dev libopencv-contrib-dev opencv-data libeigen3-dev
  libceres-dev libboost-program-options-dev libgtest-dev libgmock-dev libbenchmark-dev
  nlohmann-json3-dev libtinyxml2-dev libyaml-dev zlib1g-dev libpng-dev libjpeg-dev pkg-config clang lld help2man
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib parallel)
[ "${1:-}" = "--with-browser" ] && packages+=(chromium)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq "${missing[@]}" >/dev/null
fi
