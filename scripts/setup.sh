#!/usr/bin/env bash
# Install every Debian package stray needs to build, test and run (idempotent, non-interactive),
# then configure and build. Usage: scripts/setup.sh [BUILD_DIR] [extra cmake args...]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
shift || true

packages=(
  build-essential cmake ninja-build pkg-config git python3 ca-certificates
  libembree-dev libassimp-dev libopencv-dev libeigen3-dev libtbb-dev
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  xplanet
  libopenmpi-dev openmpi-bin
  libnlopt-cxx-dev
  clang-14 libfuzzer-14-dev
  python3-dev pybind11-dev python3-numpy python3-matplotlib python3-pytest
  chromium chromium-driver python3-selenium
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -q
  "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# The Python module (python/, docs/python.md) with Debian's interpreter, whatever python3 is first on PATH.
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE="${STRAY_BUILD_TYPE:-Release}" -DSTRAY_MPI="${STRAY_MPI:-ON}" \
  -DSTRAY_PYTHON="${STRAY_PYTHON:-ON}" -DPython3_EXECUTABLE=/usr/bin/python3 "$@"
cmake --build "$build" --parallel "$(nproc)"
