#!/usr/bin/env bash
# Installs the Debian packages tether builds and tests with, when some are missing.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libopencv-dev libopencv-contrib-dev libeigen3-dev libceres-dev libyaml-cpp-dev
  libspdlog-dev libfmt-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libzstd-dev liblz4-dev util-linux
  gstreamer1.0-tools gstreamer1.0-plugins-base python3-statsmodels
  clang libclang-rt-14-dev
  libtorch-dev
  libwebsocketpp-dev libasio-dev chromium
  cyclonedds-dev cyclonedds-tools
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then missing+=(nodejs npm); fi
[ ${#missing[@]} -eq 0 ] && exit 0
echo "installing: ${missing[*]}"
sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
