#!/usr/bin/env bash
# clang-format and clang-tidy over the sources, with the repository's .clang-format and
# .clang-tidy; prints every finding and exits non-zero when there is one. Needs a configured
# build folder for the compile commands (default build/, e.g. after scripts/run-tests.sh).
# Usage: scripts/run-lint.sh [build-dir]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
cd "$root"
if [[ ! -f "$build/compile_commands.json" ]]; then
  echo "run-lint: no $build/compile_commands.json (configure the build first)" >&2
  exit 2
fi
status=0
mapfile -t sources < <(git ls-files '*.cpp' '*.hpp')
clang-format --dry-run -Werror "${sources[@]}" || status=1
findings="$(git ls-files 'src/*.cpp' 'apps/*.cpp' |
  xargs -P "$(nproc)" -I{} sh -c 'clang-tidy -p "$1" --quiet "$2" 2>/dev/null || true' sh "$build" {} |
  grep -E 'warning:|error:' || true)"
if [[ -n "$findings" ]]; then
  echo "$findings"
  status=1
fi
exit $status
