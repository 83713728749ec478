#!/usr/bin/env bash
# The one device-machine run for the CUDA back end: the CUDA
# unit tests, tools/gpu_bench/gpu_validate (GPU traversal against Embree ray
# by ray, the device Jacobi against a double CPU Jacobi, GPU form factors,
# forced multi-GPU splits: one table), tools/gpu_bench/wavefront_bench (GPU
# renderer against the CPU renderer), and the CLI's --device cuda paths
# against --device cpu on the shipped scenes (PSNR of the images, the
# radiosity solutions' difference). Writes $OUT/gpu_validate.txt (tables and
# a digest of the tests) and $OUT/cuda_tests.txt (the full test log) when
# OUT is set.
#
#   tools/gpu_validate.sh [build-dir]        build on the device machine (default build-gpu;
#                                            -Werror off there: its compilers may warn anew)
#   tools/gpu_validate.sh --prebuilt DIR     run DIR/bin/* made by tools/gpu_bundle.sh
#                                            (libraries from DIR/lib)
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
export NCCL_NVLS_ENABLE=0  # never NVLink multicast (device/KINDS.md)

out="${OUT:-}"
log() { if [[ -n "$out" ]]; then tee -a "$out/$1"; else cat; fi; }
if [[ -n "$out" ]]; then mkdir -p "$out"; : > "$out/gpu_validate.txt"; : > "$out/cuda_tests.txt"; fi
{
  date -u
  nvidia-smi --query-gpu=name,memory.total,clocks.max.sm,driver_version --format=csv,noheader 2>&1 || true
  echo "host cores: $(nproc)"
} 2>&1 | log gpu_validate.txt

start=$SECONDS
libpath=""
if [[ "${1:-}" == "--prebuilt" ]]; then
  dir=$(cd "${2:?--prebuilt DIR}" && pwd)
  # The binaries find scenes/ under the source path they were built in.
  src=$(cat "$dir/source_dir" 2>/dev/null || true)
  if [[ -n "$src" && ! -e "$src" ]]; then mkdir -p "$(dirname "$src")" && ln -s "$root" "$src"; fi
  # cuBLAS and NCCL come from the machine's Python packages.
  pylibs=$(python3 -c "
import importlib, os
for name in ('nvidia.cublas', 'nvidia.nccl', 'nvidia.cu13'):
    try:
        m = importlib.import_module(name)
        for p in m.__path__: print(os.path.join(p, 'lib'))
    except Exception: pass" 2>/dev/null | paste -sd:)
  libpath="$dir/lib:/usr/local/cuda/lib64:$pylibs"
  bin="$dir/bin"
  export PENUMBRA_SOURCE_DIR="$root"
else
  build="${1:-build-gpu}"
  if ! cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPENUMBRA_CUDA=ON -DPENUMBRA_WERROR=OFF \
      -DCMAKE_CUDA_ARCHITECTURES=90 > "$build.configure.log" 2>&1; then
    tail -40 "$build.configure.log" | log gpu_validate.txt
    echo "configure failed: the project needs Embree, TBB, GLM, OpenImageIO, spdlog, fmt, GTest ... on this machine" | log gpu_validate.txt
    exit 1
  fi
  ninja -C "$build" -j16 penumbra cuda_tests gpu_validate wavefront_bench 2>&1 | tail -30 | log gpu_validate.txt
  if [[ ${PIPESTATUS[0]} -ne 0 ]]; then echo "build failed" | log gpu_validate.txt; exit 1; fi
  mkdir -p "$build/bin-links"
  for b in tools/penumbra tests/cuda_tests tools/gpu_validate tools/wavefront_bench; do ln -sf "$PWD/$build/$b" "$build/bin-links/"; done
  bin="$build/bin-links"
fi
echo "build: $((SECONDS - start)) s" | log gpu_validate.txt
ours() { LD_LIBRARY_PATH="$libpath${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" "$@"; }
ours ldd "$bin/cuda_tests" | grep "not found" | log gpu_validate.txt
failures=0

ours "$bin/cuda_tests" 2>&1 | log cuda_tests.txt |
  grep -E "^\[  (PASSED|FAILED|SKIPPED) |^\[  FAILED  \]|Failure|rays|storage:|PSNR|error" | log gpu_validate.txt
rc=${PIPESTATUS[0]}; [[ $rc -eq 0 ]] || failures=$((failures + 1))
echo "cuda_tests exit status: $rc ($((SECONDS - start)) s)" | log gpu_validate.txt

for program in gpu_validate wavefront_bench; do
  ours "$bin/$program" 2>&1 | log gpu_validate.txt
  rc=${PIPESTATUS[0]}; [[ $rc -eq 0 ]] || failures=$((failures + 1))
  echo "$program exit status: $rc ($((SECONDS - start)) s)" | log gpu_validate.txt
done

# The command line, --device cuda against --device cpu, full-size images.
work=$(mktemp -d)
{
  echo
  echo "CLI: penumbra render --device cuda vs --device cpu (same seed; PSNR on [0,1]-clamped radiance)"
  printf '%-26s %10s %10s %10s %9s %12s\n' "scene/integrator" "cpu s" "gpu s" "speed-up" "PSNR dB" "GPU Mrays/s"
} | log gpu_validate.txt
for scene in cornell-box whitted cornell-glass; do
  for integrator in raycast whitted; do
    name="$scene-$integrator"
    for device in cpu cuda; do
      ours "$bin/penumbra" render "scenes/$scene.json" --integrator "$integrator" --spp 16 --device "$device" -q \
        -o "$work/$name-$device.pfm" --stats "$work/$name-$device.json" > "$work/$name-$device.log" 2>&1 ||
        { echo "$name --device $device failed: $(tail -3 "$work/$name-$device.log")" | log gpu_validate.txt; failures=$((failures + 1)); }
    done
    python3 - "$work/$name" "$name" "$root/tools" <<'PY' 2>&1 | log gpu_validate.txt || failures=$((failures + 1))
import json, sys
import numpy as np
base, name = sys.argv[1], sys.argv[2]
sys.path.insert(0, sys.argv[3])
from stats_json import flatten, read_pfm
cpu, gpu = read_pfm(base + '-cpu.pfm'), read_pfm(base + '-cuda.pfm')
mse = float(np.mean((np.clip(cpu, 0, 1) - np.clip(gpu, 0, 1)) ** 2))
psnr = float('inf') if mse == 0 else 10 * np.log10(1 / mse)
sc, sg = flatten(json.load(open(base + '-cpu.json'))), flatten(json.load(open(base + '-cuda.json')))
rate = sg.get('rays.mrays_per_second', float('nan'))
print(f"{name:<26} {sc['render.seconds']:10.3f} {sg['render.seconds']:10.3f} "
      f"{sc['render.seconds'] / sg['render.seconds']:10.1f} {psnr:9.1f} {rate:12.1f}")
sys.exit(0 if psnr >= 40 else 1)
PY
  done
done

{
  echo
  echo "CLI: penumbra radiosity scenes/cornell-box.json, --device cuda vs --device cpu (Jacobi, raycast form factors)"
} | log gpu_validate.txt
for device in cpu cuda; do
  for precision in float half bf16; do
    [[ $device == cpu && $precision != float ]] && continue
    tag="$device-$precision"
    extra=(); [[ $device == cuda ]] && extra=(--matrix-precision "$precision")
    ours "$bin/penumbra" radiosity scenes/cornell-box.json --device "$device" --solver jacobi --form-factors raycast \
      --tolerance 1e-7 "${extra[@]}" -q --patches "$work/$tag.csv" --stats "$work/$tag.json" > "$work/$tag.log" 2>&1 ||
      { echo "radiosity $tag failed: $(tail -3 "$work/$tag.log")" | log gpu_validate.txt; failures=$((failures + 1)); }
  done
done
python3 - "$work" "$root/tools" <<'PY' 2>&1 | log gpu_validate.txt
import csv, json, math, sys
work = sys.argv[1]
sys.path.insert(0, sys.argv[2])
from stats_json import flatten
def radiosity(tag):
    with open(f"{work}/{tag}.csv") as f:
        rows = list(csv.DictReader(f))
    keys = [k for k in rows[0] if k.startswith('b_')]
    return [[float(r[k]) for k in keys] for r in rows]
ref = radiosity('cpu-float')
print(f"{'run':<12} {'rel. L2 vs cpu':>15} {'ms/iteration':>13} {'GB/s':>8} {'exchange':>10}")
for tag in ('cpu-float', 'cuda-float', 'cuda-half', 'cuda-bf16'):
    try:
        b = radiosity(tag); s = flatten(json.load(open(f"{work}/{tag}.json")))
    except Exception as e:
        print(f"{tag:<12} missing ({e})"); continue
    num = sum((x - y) ** 2 for r, q in zip(b, ref) for x, y in zip(r, q))
    den = sum(y ** 2 for q in ref for y in q)
    print(f"{tag:<12} {math.sqrt(num / den):15.2e} {s.get('gpu.ms_per_iteration', float('nan')):13.4f} "
          f"{s.get('gpu.matrix_bytes_per_second', float('nan')) / 1e9:8.1f} {str(s.get('gpu.exchange', '-')):>10}")
PY
rm -rf "$work"

# Where the traversal kernels' time goes on the 1M mesh (the shadow rays'
# aim): Nsight Compute, where the machine has it and lets us read counters
# (PENUMBRA_SKIP_NCU=1 skips it, for a short run).
ncu_bin=$(command -v ncu || ls /usr/local/cuda/bin/ncu /opt/nvidia/nsight-compute/*/ncu 2>/dev/null | head -1)
{ echo; echo "Nsight Compute, persistent traversal kernels on sphere-1M (primary, shadow, diffuse): ${ncu_bin:-not on this machine}"; } |
  log gpu_validate.txt
if [[ -n "$ncu_bin" && -z "${PENUMBRA_SKIP_NCU:-}" ]]; then
  ours timeout 300 "$ncu_bin" --clock-control none --section SpeedOfLight --section Occupancy --section WarpStateStats \
    --section MemoryWorkloadAnalysis --section SchedulerStats --section LaunchStats -k regex:persistentTrace \
    "$bin/gpu_validate" --profile > "${out:-/tmp}/ncu.txt" 2>&1
  echo "ncu exit status: $? (full report in ncu.txt)" | log gpu_validate.txt
  grep -E "profile |Duration|Memory Throughput|Compute \(SM\) Throughput|L1/TEX Hit|L2 Hit|Achieved Occupancy|Issued Warp|No Eligible|Registers Per|ERR_|==ERROR==|==WARNING==" \
    "${out:-/tmp}/ncu.txt" | head -80 | log gpu_validate.txt
fi
echo "failures: $failures ($((SECONDS - start)) s in all)" | log gpu_validate.txt
[[ $failures -eq 0 ]]
