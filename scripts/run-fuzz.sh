#!/usr/bin/env bash
# Builds the libFuzzer harnesses (preset fuzz: clang, ASan + UBSan) and runs each for SECONDS
# on its seed corpus fuzz/corpus/<parser>/ (new inputs go to build-fuzz/fuzz-out/<parser>/corpus,
# the seeds are never changed). A finding is a crash, a sanitizer report, a leak, an exception
# other than the library's InputError/ComputeError, an input taking over 10 s or 2 GB; its input
# is saved in build-fuzz/fuzz-out/<parser>/ and the log is printed.
# Usage: scripts/run-fuzz.sh SECONDS [--report] [PARSER...]
#   Each harness stops at its first finding, the others still run; exits non-zero on any
#   finding. --report: each harness goes on after its findings for the whole time (libFuzzer's
#   fork mode), keeps all their inputs, and the script lists them and exits 0.
#   PARSER: lammps_data native_packing checkpoint progress_file study_config run_config
#   (default: all).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ $# -lt 1 ] || ! [[ "$1" =~ ^[0-9]+$ ]]; then
  echo "usage: scripts/run-fuzz.sh SECONDS [--report] [PARSER...]" >&2
  exit 2
fi
seconds="$1"
shift
report=0
parsers=()
for a in "$@"; do
  if [ "$a" = "--report" ]; then report=1; else parsers+=("$a"); fi
done
[ ${#parsers[@]} -eq 0 ] &&
  parsers=(lammps_data native_packing lammps_dump checkpoint progress_file study_config run_config)

"$root/scripts/install-deps.sh" --fuzz
cmake --preset fuzz -S "$root" >/dev/null
cmake --build --preset fuzz
bin="$root/build-fuzz/fuzz"
out_root="$root/build-fuzz/fuzz-out"

findings=()
for p in "${parsers[@]}"; do
  exe="$bin/fuzz_$p"
  seeds="$root/fuzz/corpus/$p"
  if [ ! -x "$exe" ] || [ ! -d "$seeds" ]; then
    echo "run-fuzz: unknown parser '$p'" >&2
    exit 2
  fi
  out="$out_root/$p"
  mkdir -p "$out/corpus" "$out/tmp"
  rm -f "$out"/crash-* "$out"/leak-* "$out"/timeout-* "$out"/oom-* "$out"/slow-unit-*
  extra=()
  [ -f "$root/fuzz/dict/$p.dict" ] && extra+=(-dict="$root/fuzz/dict/$p.dict")
  [ $report -eq 1 ] && extra+=(-fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1)
  echo "== fuzz $p: ${seconds} s =="
  status=0
  TMPDIR="$out/tmp" "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$out/" "${extra[@]}" "$out/corpus" "$seeds" \
    >"$out/log" 2>&1 || status=$?
  # the last status line: executions, coverage (cov: edges, ft: features), corpus
  grep -E '^#[0-9]+' "$out/log" | tail -n 1 || true
  grep -E '^stat::number_of_executed_units' "$out/log" || true
  artifacts="$(ls "$out"/crash-* "$out"/leak-* "$out"/timeout-* "$out"/oom-* 2>/dev/null || true)"
  if [ $status -ne 0 ] || [ -n "$artifacts" ]; then
    echo "run-fuzz: $p: FINDING (exit $status), log $out/log, inputs:" $artifacts
    grep -E 'ERROR: |runtime error|terminate called|SUMMARY' "$out/log" | head -n 5 || true
    findings+=("$p")
  fi
  rm -rf "$out/tmp"
done

if [ ${#findings[@]} -gt 0 ]; then
  echo "run-fuzz: findings in: ${findings[*]}"
  [ $report -eq 1 ] || exit 1
else
  echo "run-fuzz: no findings (${#parsers[@]} parsers, ${seconds} s each)"
fi
