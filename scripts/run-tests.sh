#!/usr/bin/env bash
# Install dependencies, build granmod (Release) and run every test through ctest.
# Usage: scripts/run-tests.sh [extra ctest arguments]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
cmake --preset release -S "$root" >/dev/null
cmake --build --preset release
ctest --preset release "$@"
