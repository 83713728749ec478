#!/usr/bin/env bash
# The one device-machine run for the CUDA back end (issue 6): builds (Release,
# CUDA, sm_90, only the two targets, -j16), runs the CUDA unit tests, then
# tools/gpu_bench/gpu_validate: GPU traversal against Embree ray by ray, the
# device Jacobi against a double CPU Jacobi, and one benchmark table. Writes
# $OUT/gpu_validate.txt (the table and a digest of the tests) and
# $OUT/cuda_tests.txt (the full test log) when OUT is set.
#
#   tools/gpu_validate.sh [build-dir]        build on the device machine (default build-gpu;
#                                            -Werror off there: its compilers may warn anew)
#   tools/gpu_validate.sh --prebuilt DIR     run DIR/bin/{cuda_tests,gpu_validate} built elsewhere
#                                            (libraries from DIR/lib); needs the project's
#                                            libraries (Embree, TBB, OpenImageIO, ...) there.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

out="${OUT:-}"
log() { if [[ -n "$out" ]]; then tee -a "$out/$1"; else cat; fi; }
if [[ -n "$out" ]]; then mkdir -p "$out"; : > "$out/gpu_validate.txt"; : > "$out/cuda_tests.txt"; fi
{
  date -u
  nvidia-smi --query-gpu=name,memory.total,clocks.max.sm,driver_version --format=csv,noheader 2>&1 || true
  echo "host cores: $(nproc)"
} 2>&1 | log gpu_validate.txt

start=$SECONDS
if [[ "${1:-}" == "--prebuilt" ]]; then
  dir=$(cd "${2:?--prebuilt DIR}" && pwd)
  export LD_LIBRARY_PATH="$dir/lib:/usr/local/cuda/lib64:${LD_LIBRARY_PATH:-}"
  tests="$dir/bin/cuda_tests"
  validate="$dir/bin/gpu_validate"
  export PENUMBRA_SOURCE_DIR="$root"
else
  build="${1:-build-gpu}"
  if ! cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPENUMBRA_CUDA=ON -DPENUMBRA_WERROR=OFF \
      -DCMAKE_CUDA_ARCHITECTURES=90 > "$build.configure.log" 2>&1; then
    tail -40 "$build.configure.log" | log gpu_validate.txt
    echo "configure failed: the project needs Embree, TBB, GLM, OpenImageIO, spdlog, fmt, GTest ... on this machine" | log gpu_validate.txt
    exit 1
  fi
  ninja -C "$build" -j16 cuda_tests gpu_validate 2>&1 | tail -30 | log gpu_validate.txt
  if [[ ${PIPESTATUS[0]} -ne 0 ]]; then echo "build failed" | log gpu_validate.txt; exit 1; fi
  tests="$build/tests/cuda_tests"
  validate="$build/tools/gpu_validate"
fi
echo "build: $((SECONDS - start)) s" | log gpu_validate.txt

"$tests" 2>&1 | log cuda_tests.txt |
  grep -E "^\[  (PASSED|FAILED|SKIPPED) |^\[       OK \]|^\[  FAILED  \]|Failure|rays|storage:" | log gpu_validate.txt
tests_rc=${PIPESTATUS[0]}
echo "cuda_tests exit status: $tests_rc ($((SECONDS - start)) s)" | log gpu_validate.txt

"$validate" 2>&1 | log gpu_validate.txt
validate_rc=${PIPESTATUS[0]}
echo "gpu_validate exit status: $validate_rc ($((SECONDS - start)) s in all)" | log gpu_validate.txt
[[ $tests_rc -eq 0 && $validate_rc -eq 0 ]]
