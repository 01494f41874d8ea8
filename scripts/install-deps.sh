#!/usr/bin/env bash
# Installs every Debian 12 package skyisle needs to build, test and render.
# Idempotent: only missing packages are installed. Run as root (or via sudo).
# --no-install-recommends keeps a fresh machine small, so every header a build
# includes indirectly is listed explicitly (libxrandr-dev: GLFW/glfw3native.h).
# Optional extras, installed only on request:
#   --fuzz   clang-19 + libclang-rt-19-dev, for the libFuzzer harnesses (tests/fuzz/)
# The PyTorch benchmark peer installs its own package (bench/peer/).
set -euo pipefail
PKGS=(
  # toolchain
  build-essential cmake ninja-build pkg-config
  # libraries of sim/ rl/ app/
  libbox2d-dev libglm-dev libeigen3-dev nlohmann-json3-dev libcli11-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # render/ (OSMesa) and the window mode (GLFW + X11 headers glfw3native.h needs)
  libosmesa6-dev libglu1-mesa-dev libstb-dev libpng-dev libimgui-dev libglfw3-dev
  libx11-dev libxrandr-dev
  # headless window test, video output
  xvfb xauth ffmpeg
  # distributed experiments (skyisle experiment under mpirun, docs/distributed.md)
  libopenmpi-dev openmpi-bin
  # Python bindings and their tests (python/)
  python3-dev python3-numpy python3-pytest pybind11-dev python3-pybind11
)
for arg in "$@"; do
  case "$arg" in
    --fuzz) PKGS+=(clang-19 libclang-rt-19-dev) ;;
    *) echo "install-deps: unknown option $arg (known: --fuzz)" >&2; exit 2 ;;
  esac
done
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
