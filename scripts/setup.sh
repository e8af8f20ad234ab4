#!/usr/bin/env bash
# Installs every system package the studio needs from Debian's archive, then
# configures and builds. Idempotent and non-interactive; safe to run again.
# Usage: scripts/setup.sh [build-dir]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${1:-$here/build}"

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

mapfile -t packages < <(grep -v '^\s*#' "$here/scripts/debian-packages.txt" | tr ' ' '\n' | sed '/^$/d')
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -q
  "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#packages[@]} Debian packages already installed"
fi

# Node.js and npm for the Parquet tests' independent reader (DuckDB, tests/core/parquet): from
# Debian only when the machine has no npm yet (a machine with another Node.js build keeps it).
if ! command -v npm >/dev/null; then
  echo "setup: installing nodejs and npm from Debian"
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -q
  "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends nodejs npm
fi
if [ ! -d "$here/tests/core/parquet/node_modules/@duckdb/node-api" ]; then
  echo "setup: installing the DuckDB reader for the Parquet tests (npm ci)"
  (cd "$here/tests/core/parquet" && npm ci --no-audit --no-fund)
fi

generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  cmake -S "$here" -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo
fi
cmake --build "$build_dir" -j2
echo "setup: built into $build_dir"
