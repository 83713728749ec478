#!/usr/bin/env bash
# docs/embedding.md shows the example programs verbatim: each code block that
# follows a line "<!-- example: PATH -->" must equal the file PATH (from the
# repository root), and every file of tests/package/examples/ must be shown.
# tests/package/run.sh compiles and runs those files, so the document's code works.
#   tools/check_embedding_doc.sh [SOURCE_DIR]
set -euo pipefail
root=${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}
doc=$root/docs/embedding.md
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# Each block's text into $work/N, and its path into $work/N.path.
awk -v out="$work" '
  /^<!-- example: .* -->$/ { path = $3; next }
  /^```/ && inside { inside = 0; close(file); next }
  /^```/ && path != "" { inside = 1; n++; file = out "/" n; print path > (file ".path"); close(file ".path"); printf "" > file; path = ""; next }
  inside { print > file }' "$doc"
failures=0
shown=" "
for path_file in "$work"/*.path; do
  [[ -e "$path_file" ]] || break
  path=$(cat "$path_file")
  shown+="$path "
  if ! diff -u "$root/$path" "${path_file%.path}" >&2; then
    echo "embedding doc: the block after <!-- example: $path --> differs from the file (above); copy the file into the document" >&2
    failures=$((failures + 1))
  fi
done
for f in "$root"/tests/package/examples/*.cpp; do
  rel=${f#"$root/"}
  [[ "$shown" == *" $rel "* ]] || { echo "embedding doc: $rel is not shown in docs/embedding.md" >&2; failures=$((failures + 1)); }
done
((failures == 0)) || exit 1
echo "embedding doc: its examples are the files tests/package/ compiles"
