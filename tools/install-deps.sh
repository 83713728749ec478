#!/usr/bin/env bash
# Installs the Debian packages Penumbra builds against, only those missing.
# Safe to run again: with everything present it does nothing and asks no registry.
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config
  libembree-dev        # ray traversal (BVH build, packets, user geometry)
  libtbb-dev           # task parallelism (tiles, form factors)
  libglm-dev           # vector/matrix math, also in CUDA kernels
  libopenimageio-dev   # image output and input (.exr .jpg .hdr, PNG input, textures)
  openimageio-tools    # its CMake package names /usr/bin/iconvert and friends; configure fails without them
  libpng-dev           # PNG output without loading OpenImageIO
  nlohmann-json3-dev   # scene files and --stats JSON
  libcli11-dev         # command-line parsing
  libspdlog-dev libfmt-dev  # logging and formatting
  libassimp-dev        # mesh import: OBJ/MTL, PLY, glTF
  libgtest-dev libgmock-dev  # tests
  libbenchmark-dev     # benchmarks
  python3-matplotlib   # tools/studies plots (pulls in numpy)
  clang-14 libfuzzer-14-dev  # tools/fuzz.sh: the libFuzzer targets under ASan + UBSan
  python3-dev pybind11-dev python3-pybind11  # the Python module (python/)
  python3-numpy python3-pytest  # its arrays and its tests
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  exit 0
fi
echo "penumbra: installing ${missing[*]}" >&2
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
