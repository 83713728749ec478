#!/usr/bin/env bash
# Renders every shipped scene with every integrator into one folder of PFM
# files, so that two builds can be compared bit for bit (`cmp` each pair):
# the check that a refactoring left every image as it was. The GPU
# renderer's integrators (raycast, whitted) are rendered by its host backend
# too (PENUMBRA_GPU_BACKEND=host), as NAME-INTEGRATOR-gpuhost.pfm; the scenes
# it refuses (CSG, image textures) say so in their .log.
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
  for integrator in raycast whitted; do
    PENUMBRA_GPU_BACKEND=host "$penumbra" render "$scene" -o "$out/$name-$integrator-gpuhost.pfm" \
      --integrator "$integrator" --device cuda --gpus 2 --resolution 128x96 --spp 4 -q "$@" \
      2> "$out/$name-$integrator-gpuhost.log" || true
  done
done
echo "rendered $(ls "$out"/*.pfm | wc -l) images into $out"
