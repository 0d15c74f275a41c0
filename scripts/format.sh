#!/usr/bin/env bash
# Formats pbtune's C++ sources with the repository's .clang-format (Debian: clang-format).
#   scripts/format.sh           rewrite the files in place
#   scripts/format.sh --check   change nothing; list the files that differ, exit 1 if any does
# Generated exports (build/) and the fuzz corpus are not C++ sources of the tree and are left out.
set -euo pipefail
cd "$(dirname "$0")/.."
clang_format=${CLANG_FORMAT:-clang-format}
command -v "$clang_format" >/dev/null || { echo "format.sh: $clang_format not found (apt-get install clang-format)" >&2; exit 2; }
mapfile -t files < <(git ls-files -- 'src/*.cpp' 'src/*.hpp' 'include/*.hpp' 'tests/*.cpp' 'tests/*.hpp' \
                                     'bench/*.cpp' 'bench/*.hpp')
case "${1:-}" in
  --check)
    bad=0
    for f in "${files[@]}"; do
      if ! "$clang_format" --style=file "$f" | cmp -s - "$f"; then echo "$f"; bad=1; fi
    done
    exit "$bad" ;;
  "") "$clang_format" --style=file -i "${files[@]}" ;;
  *) echo "usage: scripts/format.sh [--check]" >&2; exit 2 ;;
esac
