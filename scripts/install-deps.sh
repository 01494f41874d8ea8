#!/usr/bin/env bash
# Installs every Debian 12 package skyisle needs to build, test and render.
# Idempotent: only missing packages are installed. Run as root (or via sudo).
set -euo pipefail
PKGS=(
  build-essential cmake ninja-build pkg-config
  libbox2d-dev libglm-dev libeigen3-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libosmesa6-dev libglu1-mesa-dev libstb-dev libimgui-dev libglfw3-dev
  xvfb xauth ffmpeg
  python3-torch
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PKGS[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
