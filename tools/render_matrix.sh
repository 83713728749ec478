#!/usr/bin/env bash
# Renders every shipped scene with every integrator into one folder of PFM
# files, so that two builds can be compared bit for bit (`cmp` each pair):
# the check that a refactoring left every image as it was.
#   tools/render_matrix.sh PENUMBRA_BINARY OUT_DIR [extra render flags...]
set -euo pipefail
penumbra=${1:?usage: tools/render_matrix.sh PENUMBRA_BINARY OUT_DIR [flags...]}
out=${2:?usage: tools/render_matrix.sh PENUMBRA_BINARY OUT_DIR [flags...]}
shift 2
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
mkdir -p "$out"
for scene in "$root"/scenes/*.json; do
  [[ $(basename "$scene") == penumbra.schema.json ]] && continue
  name=$(basename "$scene" .json)
  for integrator in raycast whitted path radiosity hybrid; do
    "$penumbra" render "$scene" -o "$out/$name-$integrator.pfm" --integrator "$integrator" \
      --resolution 128x96 --spp 4 --threads 2 -q "$@" 2> "$out/$name-$integrator.log"
  done
done
echo "rendered $(ls "$out"/*.pfm | wc -l) images into $out"
