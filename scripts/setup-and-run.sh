#!/usr/bin/env bash
# Install dependencies, build granmod (Release) and run the main job.
# Until `granmod study` exists the main job generates a packing and prints its description.
# Usage: scripts/setup-and-run.sh [OUTPUT_DIR]   (default: out/)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/out}"
"$root/scripts/install-deps.sh"
cmake --preset release -S "$root" >/dev/null
cmake --build --preset release
mkdir -p "$out"
gm="$root/build/apps/granmod/granmod"
"$gm" --version
"$gm" generate --particles 4000 --seed 1 -o "$out/gas.data"
"$gm" info "$out/gas.data" --json "$out/gas-info.json"
echo "results in $out"
