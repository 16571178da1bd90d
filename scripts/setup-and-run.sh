#!/usr/bin/env bash
# Install dependencies, build granmod (Release) and run the main job: the paper's study on the
# default size (4,000 disks per packing), with figures and report in OUTPUT_DIR.
# Usage: scripts/setup-and-run.sh [OUTPUT_DIR]   (default: out/study)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/out/study}"
"$root/scripts/install-deps.sh"
cmake --preset release -S "$root" >/dev/null
cmake --build --preset release
"$root/build/apps/granmod/granmod" --version
"$root/build/apps/granmod/granmod" study -o "$out"
echo "report: $out/report.html (and $out/report.md)"
