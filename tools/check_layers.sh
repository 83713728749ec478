#!/usr/bin/env bash
# The layers of the engine, written once here: for each library folder, the
# library folders whose headers it may include ("folder/name.h", from the
# repository root). Its CMake target links exactly those penumbra:: targets,
# PUBLIC where one of its headers includes the folder and PRIVATE where only
# its sources do. This script fails on an #include of a folder that is not
# listed, on a listed folder that nothing includes, and on a CMakeLists.txt
# whose penumbra:: links (or their PUBLIC/PRIVATE) differ from what is included.
# tools/ may include every library folder; no library includes tools/ or tests/.
#   tools/check_layers.sh [SOURCE_DIR]    (ctest runs it as the test "layers")
set -euo pipefail
root=${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}
cd "$root"

#   engine <- csg, shading <- raytrace, cuda <- radiosity <- validation, api <- tools
# validation/ is linked by tests and tools only: no library folder may include it.
# api/ is the public API: its installed header includes nothing of ours, so
# it links every folder PRIVATE; its other headers are its sources' own.
declare -A layers=(
  [engine]=""
  [csg]="engine"
  [shading]="engine"
  [raytrace]="engine csg shading"
  [cuda]="engine shading"
  [radiosity]="engine csg raytrace cuda"
  [validation]="engine cuda radiosity"
  [api]="engine raytrace cuda radiosity"
)
order=(engine csg shading raytrace cuda radiosity validation api)
# Folders whose only public headers are these (the rest count as sources).
declare -A public_headers=(
  [api]="api/penumbra.h"
)
failures=0
fail() {
  echo "layers: $*" >&2
  failures=$((failures + 1))
}

# "folder" for every `#include "folder/..."` in the files given, one a line, sorted.
included_folders() {
  [[ $# -eq 0 ]] && return 0
  sed -nE 's@^[[:space:]]*#[[:space:]]*include[[:space:]]*"([^/"]+)/.*@\1@p' "$@" | sort -u
}

# The penumbra:: targets a CMakeLists.txt links, as "name PUBLIC" or "name PRIVATE":
# the keyword is the nearest PUBLIC/PUBLIC_DEPS/INTERFACE or PRIVATE/PRIVATE_DEPS before it.
linked_targets() {
  sed 's/#.*//' "$1" | tr -s ' \t()\n' '\n' | awk -v self="$2" '
    $0 == "PUBLIC" || $0 == "PUBLIC_DEPS" || $0 == "INTERFACE" { mode = "PUBLIC"; next }
    $0 == "PRIVATE" || $0 == "PRIVATE_DEPS" { mode = "PRIVATE"; next }
    /^penumbra::[a-z_]+$/ { name = substr($0, 11); if (name != self) print name, mode }' | sort -u
}

for folder in "${order[@]}"; do
  if [[ ! -f "$folder/CMakeLists.txt" ]]; then
    fail "$folder/ is in the graph but has no CMakeLists.txt"
    continue
  fi
  allowed=" $folder ${layers[$folder]} "
  mapfile -t headers < <(find "$folder" -name '*.h' | sort)
  mapfile -t sources < <(find "$folder" \( -name '*.cpp' -o -name '*.cu' -o -name '*.cuh' \) | sort)
  if [[ -n "${public_headers[$folder]:-}" ]]; then
    read -ra public <<<"${public_headers[$folder]}"
    for h in "${headers[@]}"; do [[ " ${public[*]} " == *" $h "* ]] || sources+=("$h"); done
    headers=("${public[@]}")
    for h in "${public[@]}"; do
      grep -qE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' "$h" &&
        fail "$h is installed for users and includes a header of ours; it must stand alone"
    done
  fi

  # Every include names a folder of the layer's list.
  while IFS=: read -r file line text; do
    [[ "$text" =~ \"([^\"]*)\" ]] && inc=${BASH_REMATCH[1]}
    dir=${inc%%/*}
    if [[ "$inc" != */* ]]; then
      fail "$file:$line includes \"$inc\": library code includes \"folder/name.h\" from the repository root"
    elif [[ "$allowed" != *" $dir "* ]]; then
      fail "$file:$line includes \"$inc\", but $folder/ may include only from: ${layers[$folder]:-(nothing but itself)}" \
        "(tools/check_layers.sh holds the graph; a new edge goes there and into $folder/CMakeLists.txt)"
    fi
  done < <(grep -nHE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' /dev/null "${headers[@]}" "${sources[@]}" || true)

  # Its target links exactly the folders it includes: PUBLIC those its headers include.
  declare -A want=()
  for dep in $(included_folders "${sources[@]}"); do [[ "$dep" != "$folder" ]] && want[$dep]=PRIVATE; done
  for dep in $(included_folders "${headers[@]}"); do [[ "$dep" != "$folder" ]] && want[$dep]=PUBLIC; done
  for dep in ${layers[$folder]}; do
    [[ -n "${want[$dep]:-}" ]] || fail "$folder/ may include $dep/ but includes nothing of it: drop the edge from tools/check_layers.sh and $folder/CMakeLists.txt"
  done
  declare -A have=()
  while read -r dep mode; do
    [[ -n "$dep" ]] && have[$dep]=$mode
  done < <(linked_targets "$folder/CMakeLists.txt" "$folder")
  for dep in "${!want[@]}"; do
    if [[ -z "${have[$dep]:-}" ]]; then
      fail "$folder/CMakeLists.txt does not link penumbra::$dep, which $folder/ includes (${want[$dep]} is wanted)"
    elif [[ "${have[$dep]}" != "${want[$dep]}" ]]; then
      fail "$folder/CMakeLists.txt links penumbra::$dep ${have[$dep]}; it should be ${want[$dep]}" \
        "($( [[ ${want[$dep]} == PUBLIC ]] && echo "a header includes it" || echo "only sources include it"))"
    fi
  done
  for dep in "${!have[@]}"; do
    [[ -n "${want[$dep]:-}" ]] || fail "$folder/CMakeLists.txt links penumbra::$dep, which $folder/ does not include"
  done
  unset want have
done

# tools/ sits above every library; nothing below includes tools/ or tests/ (checked above).
while IFS=: read -r file line text; do
  [[ "$text" =~ \"([^\"]*)\" ]] && inc=${BASH_REMATCH[1]}
  dir=${inc%%/*}
  [[ "$inc" != */* || "$dir" == tools || -n "${layers[$dir]+x}" ]] ||
    fail "$file:$line includes \"$inc\", which is no library folder"
done < <(grep -rnHE --include='*.h' --include='*.cpp' --include='*.cu' '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' tools || true)

if ((failures > 0)); then
  echo "layers: $failures problem(s); the allowed graph is at the top of tools/check_layers.sh" >&2
  exit 1
fi
echo "layers: ${order[*]} and tools include only what they may, and link what they include"
