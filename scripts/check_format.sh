#!/usr/bin/env bash
# Check that the tracked C++ files under the paths of scripts/format_paths.txt follow .clang-format.
#   scripts/check_format.sh        exit 0 when every file is formatted; 1 and the list of the
#                                  files that differ otherwise; 77 when clang-format is missing
# CLANG_FORMAT=clang-format-15 picks another binary. Nothing is rewritten: to fix a file,
# run clang-format -i FILE (or git clang-format on the lines of a change).
set -uo pipefail
cd "$(dirname "$0")/.."

cf=${CLANG_FORMAT:-clang-format}
if ! command -v "$cf" >/dev/null 2>&1; then
  echo "check_format: '$cf' not found (Debian: apt-get install clang-format); skipped" >&2
  exit 77
fi
if ! git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  echo "check_format: not a git work tree, so there is no list of tracked files; skipped" >&2
  exit 77
fi

mapfile -t paths < <(grep -v '^#' scripts/format_paths.txt | grep -v '^$')
mapfile -t files < <(git ls-files -- "${paths[@]}" | grep -E '\.(hpp|cpp)$')
differ=()
for f in "${files[@]}"; do
  [ -f "$f" ] || continue  # deleted in the work tree, not yet in the index
  if ! "$cf" --dry-run --Werror "$f" >/dev/null 2>&1; then
    differ+=("$f")
  fi
done

if ((${#differ[@]})); then
  echo "check_format: ${#differ[@]} of ${#files[@]} files differ from .clang-format ($("$cf" --version)):" >&2
  printf '  %s\n' "${differ[@]}" >&2
  exit 1
fi
echo "check_format: ${#files[@]} files follow .clang-format"
