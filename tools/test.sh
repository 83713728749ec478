#!/usr/bin/env bash
# The README's second command (and CI's): install what is missing, build
# everything with warnings as errors, run the whole test suite.
# PENUMBRA_SANITIZE=1 tools/test.sh runs it under ASan + UBSan (build-sanitize/),
# PENUMBRA_SANITIZE=thread the renderer's and radiosity's suites under
# ThreadSanitizer (build-tsan/). What each covers, what it leaves out and how
# long it takes: tools/NOTES.md, "Sanitizers".
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
tools/install-deps.sh

build=build-test
flags=(-DCMAKE_BUILD_TYPE=Release -DPENUMBRA_WERROR=ON)
targets=(all)
tests=()
case "${PENUMBRA_SANITIZE:-0}" in
  0) ;;
  1)
    # The CUDA back end adds nothing to test here: nvcc code is not
    # instrumented and CI has no GPU; its host code is built either way.
    # -O1: the sanitizers' code at -O2 takes CI's time (bench/sanitizers.md).
    build=build-sanitize
    flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
      -DPENUMBRA_WERROR=ON -DPENUMBRA_SANITIZE=ON -DPENUMBRA_CUDA=OFF -DPENUMBRA_BUILD_BENCHMARKS=OFF)
    tests=(--timeout 900)
    ;;
  thread)
    build=build-tsan
    flags=(-DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS=-g1 -DPENUMBRA_WERROR=ON -DPENUMBRA_SANITIZE=thread
      -DPENUMBRA_CUDA=OFF -DPENUMBRA_PYTHON=OFF -DPENUMBRA_BUILD_BENCHMARKS=OFF)
    targets=(raytrace_tests radiosity_tests)
    tests=(-L '^(raytrace|radiosity)$' --timeout 1800)
    ;;
  *)
    echo "tools/test.sh: PENUMBRA_SANITIZE=${PENUMBRA_SANITIZE}: use 1 (ASan + UBSan) or thread (ThreadSanitizer)" >&2
    exit 2
    ;;
esac
cmake -S . -B "$build" -G Ninja "${flags[@]}"
cmake --build "$build" --target "${targets[@]}"
cd "$build"
ctest --output-on-failure -j "$(nproc)" "${tests[@]}"
