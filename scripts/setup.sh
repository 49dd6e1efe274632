#!/usr/bin/env bash
# Installs every Debian package fitconnect needs, then configures and builds a Release build in
# build/. Idempotent; run as root (or with sudo available) on Debian 12.
#   scripts/setup.sh            install + build
#   SKIP_APT=1 scripts/setup.sh build only
#   PYTHON=/path/to/python3 scripts/setup.sh   build the Python module for another interpreter
#                                             (default: Debian's /usr/bin/python3, which has NumPy)
#   NATIVE=0 scripts/setup.sh   binaries for any x86-64 CPU; by default they are compiled for this
#                               machine's (-march=native, FITCONNECT_NATIVE: ~5 % faster, the same
#                               results bit for bit) and may not start on an older CPU
# clang and libclang-rt-14-dev are for the libFuzzer harnesses (scripts/fuzz.sh); the sanitizer
# builds (scripts/sanitize.sh) use gcc's ASan/UBSan and TSan runtimes (they come with g++).
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libnanoflann-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcairo2-dev
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
  clang libclang-rt-14-dev
)

if [[ "${SKIP_APT:-0}" != 1 ]]; then
  SUDO=""
  if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
  missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "setup: installing ${missing[*]}"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
  else
    echo "setup: all ${#PACKAGES[@]} Debian packages already installed"
  fi
fi

JOBS=${JOBS:-$(nproc)}
PYTHON=${PYTHON:-/usr/bin/python3}
NATIVE=${NATIVE:-1}
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "-DPython3_EXECUTABLE=$PYTHON" \
  "-DFITCONNECT_NATIVE=$([[ "$NATIVE" == 0 ]] && echo OFF || echo ON)"
cmake --build build -j "$JOBS"
echo "setup: built build/fitconnect"
