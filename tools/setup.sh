#!/usr/bin/env bash
# The README's first command: install what is missing, build in Release mode
# and render the default scene.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
tools/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build --target penumbra
mkdir -p out
build/tools/penumbra render scenes/cornell-box.json -o out/cornell-box.png
echo "penumbra: rendered the default scene to $root/out/cornell-box.png"
