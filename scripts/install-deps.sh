#!/usr/bin/env bash
# Installs the Debian 12 packages mesoscan builds against, if any is missing.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libopencv-dev libopencv-contrib-dev   # images, calibration; structured_light for the benchmark baseline
  libeigen3-dev libcli11-dev nlohmann-json3-dev libpugixml-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libsdl2-dev libx11-dev                # full-screen pattern display (acquisition)
  libgphoto2-dev                        # tethered DSLR / mirrorless cameras
  libhdf5-dev                           # HDF5 C++ API: OpenCSP SOFAST measurements (import sofast)
  xvfb xauth                            # a private X server for the display and GUI tests (xvfb-run needs xauth)
  qt6-base-dev libqt6opengl6-dev        # mesoscan-gui (Qt 6 Widgets, OpenGL widgets, Concurrent, Test)
  clang-14 libclang-rt-14-dev llvm-14   # sanitizer build, libFuzzer, llvm-symbolizer
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib  # the Python module, its tests and examples
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
