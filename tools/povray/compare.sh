#!/usr/bin/env bash
# Penumbra's Whitted tracer against POV-Ray 3.7 on the same Cornell box with a
# mirror and a glass sphere, both on the same number of threads, resolution,
# samples per pixel (16), trace depth (8) and area-light samples (4 per point).
# Prints a markdown table with the wall-clock times and their ratio.
#
#   tools/povray/compare.sh [PENUMBRA_BINARY] [THREADS] [SIZE]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
penumbra=${1:-$root/build/tools/penumbra}
threads=${2:-2}
size=${3:-512}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

if ! command -v povray >/dev/null; then
  echo "compare.sh: installing povray" >&2
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO=sudo
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends povray >/dev/null
fi

now() { date +%s.%N; }

# Penumbra: 16 stratified samples, max depth 8, 4 shadow rays per area light per hit.
python3 - "$root/scenes/cornell-glass.json" "$work/scene.json" "$size" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["camera"]["resolution"] = [int(sys.argv[3])] * 2
json.dump(s, open(sys.argv[2], "w"))
PY
t0=$(now)
"$penumbra" render "$work/scene.json" -o "$work/penumbra.png" --integrator whitted --spp 16 --max-depth 8 \
  --light-samples 4 --threads "$threads" --stats "$work/penumbra.json" -q
t1=$(now)

# POV-Ray: non-adaptive supersampling with threshold 0 samples every pixel on a
# jittered 4 x 4 grid (+AM1 +A0.0 +R4 +J); max_trace_level 9 = primary + 8.
povray +I"$here/cornell-glass.pov" +O"$work/povray.png" +FN +W"$size" +H"$size" +AM1 +A0.0 +R4 +J -D -V \
  +WT"$threads" +Q9 -GA >"$work/povray.log" 2>&1 || { cat "$work/povray.log" >&2; exit 1; }
t2=$(now)

python3 - "$t0" "$t1" "$t2" "$work/penumbra.json" "$threads" "$size" <<'PY'
import json, sys
t0, t1, t2 = (float(v) for v in sys.argv[1:4])
stats = json.load(open(sys.argv[4]))
ours, pov = t1 - t0, t2 - t1
print(f"cornell-glass {sys.argv[6]}x{sys.argv[6]}, 16 spp, depth 8, 4 area-light samples, {sys.argv[5]} threads\n")
print("| renderer | wall seconds | render seconds | Mrays/s |")
print("|---|---:|---:|---:|")
print(f"| penumbra whitted | {ours:.2f} | {stats['render']['seconds']:.2f} | {stats['rays']['mrays_per_second']:.2f} |")
print(f"| POV-Ray 3.7 | {pov:.2f} | | |")
print(f"\nPOV-Ray / Penumbra wall-time ratio: {pov / ours:.2f}")
PY
