#!/usr/bin/env bash
# The README's second command (and CI's): install what is missing, build
# everything with warnings as errors, run the whole test suite.
# PENUMBRA_SANITIZE=1 tools/test.sh does the same under ASan + UBSan.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
tools/install-deps.sh

build=build-test
flags=(-DCMAKE_BUILD_TYPE=Release -DPENUMBRA_WERROR=ON)
if [[ "${PENUMBRA_SANITIZE:-0}" == 1 ]]; then
  build=build-sanitize
  flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DPENUMBRA_WERROR=ON -DPENUMBRA_SANITIZE=ON)
fi
cmake -S . -B "$build" -G Ninja "${flags[@]}"
cmake --build "$build"
cd "$build"
ctest --output-on-failure -j "$(nproc)"
