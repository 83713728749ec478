#!/usr/bin/env bash
# ctest's "package" test: install the built tree into a fresh prefix, move the
# prefix (the package must be relocatable), check that no installed file names
# the build or source tree, then configure, build and run tests/package/
# against it with find_package(Penumbra), and check that docs/embedding.md
# shows the examples as they are.
#   tests/package/run.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
source=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cmake --install "$build" --prefix "$work/staged" >/dev/null
mv "$work/staged" "$work/prefix"
prefix=$work/prefix
# Debug information names the sources by design (a debugger opens them from
# there); what the package reads or prints at run time must not.
leaks=()
while IFS= read -r file; do
  probe=$file
  if objcopy --strip-debug "$file" "$work/stripped" 2>/dev/null; then probe=$work/stripped; fi
  if grep -qF -e "$build" -e "$source" "$probe"; then leaks+=("$file"); fi
done < <(grep -rlF -e "$build" -e "$source" "$prefix" || true)
if ((${#leaks[@]})); then
  printf '%s\n' "${leaks[@]}" >&2
  echo "package: the files above name the build or source tree; the package must be relocatable" >&2
  exit 1
fi

"$source/tools/check_embedding_doc.sh" "$source"

cmake -S "$source/tests/package" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" ${CMAKE_CXX_COMPILER_LAUNCHER:+-DCMAKE_CXX_COMPILER_LAUNCHER=$CMAKE_CXX_COMPILER_LAUNCHER} >/dev/null
cmake --build "$work/consumer" >/dev/null
scenes=$prefix/share/penumbra/scenes
"$work/consumer/package_check" "$scenes/cornell-box.json"
"$work/consumer/render_file" "$scenes/cornell-box.json"
"$work/consumer/build_scene"
"$work/consumer/solve_radiosity" "$scenes/cornell-box.json"
# The installed CLI finds its OpenImageIO plugin in the moved prefix.
"$prefix/bin/penumbra" render "$scenes/cornell-box.json" --resolution 16x16 --spp 1 --integrator path -q -o "$work/cli.png"
test -s "$work/cli.png"
# The Python module, when built, is installed into the prefix's site-packages and imports from there.
module=$(find "$prefix" -path '*-packages/penumbra*.so' | head -n 1)
if [[ -n "$module" ]]; then
  PYTHONPATH=$(dirname "$module") /usr/bin/python3 -c \
    "import penumbra, sys; s = penumbra.load_file(sys.argv[1], ['camera.resolution=[8,8]', 'render.integrator=raycast']); assert penumbra.render(s)['image'].shape == (8, 8, 3)" \
    "$scenes/cornell-box.json"
fi
echo "package: installed, relocated, found by find_package(Penumbra) and run"
