#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) with clang-14 under ASan + UBSan
# in build-fuzz/, replays every regression input and the seed corpus, then
# fuzzes each target for SECONDS (default 20; 0 only replays). Limits per
# input: 1 s, no single allocation over 512 MB, and 2048 MB of RSS in all
# (ASan's shadow and quarantine count; see
# tests/fuzz/NOTES.md). New inputs go to build-fuzz/corpus/TARGET, crashes,
# leaks, timeouts and out-of-memory inputs to build-fuzz/findings/TARGET;
# the exit status is non-zero when there is any finding.
#
#   tools/fuzz.sh [SECONDS] [TARGET...]      targets: scene mesh pfm (default all)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
seconds=${1:-20}
shift || true
targets=("$@")
((${#targets[@]})) || targets=(scene mesh pfm)

build=build-fuzz
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
  -DPENUMBRA_FUZZ=ON -DPENUMBRA_BUILD_TESTS=OFF -DPENUMBRA_BUILD_BENCHMARKS=OFF -DPENUMBRA_CUDA=OFF \
  -DPENUMBRA_OPENIMAGEIO=OFF -DPENUMBRA_PYTHON=OFF >/dev/null
ninja -C "$build" "${targets[@]/#/fuzz_}"

# The scene dictionary is every quoted name of the loader's own tables.
dict="$build/scene.dict"
grep -oh '"[a-z_0-9/]*"' engine/scene_loader_keys.h engine/setting_names.h | sort -u > "$dict"

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:symbolize=1
export LSAN_OPTIONS=suppressions=$root/tests/sanitizers/lsan.supp
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
findings=0
for target in "${targets[@]}"; do
  corpus="$build/corpus/$target" found="$build/findings/$target"
  rm -rf "$found"
  mkdir -p "$corpus" "$found"
  args=(-timeout=1 -rss_limit_mb=2048 -malloc_limit_mb=512 -artifact_prefix="$found/")
  [[ $target == scene ]] && args+=(-dict="$dict")
  regressions=tests/fuzz/regressions/$target
  if [[ -d $regressions ]] && compgen -G "$regressions/*" >/dev/null; then
    "$build/tests/fuzz/fuzz_$target" "${args[@]}" "$regressions"/* >"$found/replay.log" 2>&1 ||
      { echo "fuzz_$target: a regression input fails again (log: $found/replay.log)"; findings=$((findings + 1)); }
  fi
  if ((seconds > 0)); then
    "$build/tests/fuzz/fuzz_$target" "${args[@]}" -max_total_time="$seconds" -print_final_stats=1 \
      "$corpus" "tests/fuzz/corpus/$target" >"$found/run.log" 2>&1 ||
      { echo "fuzz_$target: finding (log: $found/run.log)"; findings=$((findings + 1)); }
  else
    "$build/tests/fuzz/fuzz_$target" "${args[@]}" -runs=0 "tests/fuzz/corpus/$target" >"$found/run.log" 2>&1 ||
      { echo "fuzz_$target: a seed input fails (log: $found/run.log)"; findings=$((findings + 1)); }
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$found/run.log" | grep -o '[0-9]*$' || true)
  cov=$(grep -o 'cov: [0-9]*' "$found/run.log" | tail -1 || true)
  echo "fuzz_$target: ${runs:-?} executions, ${cov:-cov ?}, $(ls "$found" | grep -c -v '\.log$' || true) findings"
done
exit $((findings > 0))
