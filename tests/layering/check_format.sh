#!/usr/bin/env bash
# Fail when a git-tracked C++ source drifts from the repository's .clang-format.
# Usage: check_format.sh [REPO_ROOT]   (default: two levels above this script)
# CLANG_FORMAT overrides the binary (the style is pinned to clang-format 14:
# other versions format some constructs differently).
# Exit status: 0 clean, 1 drifting files, 2 cannot run.
set -u -o pipefail

root="${1:-$(dirname "${BASH_SOURCE[0]}")/../..}"
cd "$root" || { echo "check_format: cannot enter $root" >&2; exit 2; }
clang_format="${CLANG_FORMAT:-clang-format}"

if ! command -v "$clang_format" >/dev/null; then
  echo "check_format: $clang_format not found (install Debian's clang-format, version 14)" >&2
  exit 2
fi
if [[ ! -f .clang-format ]]; then
  echo "check_format: no .clang-format in $(pwd)" >&2
  exit 2
fi
# A broken .clang-format would otherwise make every file "drift".
if ! "$clang_format" --style=file --dump-config --assume-filename="$PWD/x.cpp" >/dev/null; then
  echo "check_format: $clang_format cannot read $(pwd)/.clang-format" >&2
  exit 2
fi
version=$("$clang_format" --version | grep -oE '[0-9]+\.[0-9]+\.[0-9]+' | head -n1)
[[ "$version" == 14.* ]] ||
  echo "check_format: note: clang-format $version, the style is pinned to 14"

# In git pathspecs '*' also matches '/', so core/*.cpp covers every subfolder.
specs=()
for dir in core drivers widgets app tests bench tools; do
  specs+=("$dir/*.cpp" "$dir/*.hpp" "$dir/*.h")
done
if ! files=$(git ls-files -- "${specs[@]}"); then
  echo "check_format: git ls-files failed in $(pwd)" >&2
  exit 2
fi

total=0 drifting=0 first_warnings=""
while IFS= read -r file; do
  [[ -f "$file" ]] || continue  # tracked but deleted in the working tree
  total=$((total + 1))
  if ! warnings=$("$clang_format" --style=file --dry-run --Werror "$file" 2>&1); then
    drifting=$((drifting + 1))
    echo "format: $file drifts from .clang-format (run: clang-format -i $file)"
    # Keep the output short: the first warnings only, not every file's diff.
    [[ -n "$first_warnings" ]] || first_warnings=$(head -n 3 <<<"$warnings")
  fi
done <<<"$files"

if ((drifting)); then
  echo "first warnings:"
  sed 's/^/  /' <<<"$first_warnings"
  echo "check_format: $drifting of $total files drift from .clang-format (clang-format $version)"
  exit 1
fi
echo "check_format: $total files, 0 drift from .clang-format (clang-format $version)"
