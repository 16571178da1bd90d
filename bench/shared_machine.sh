#!/bin/bash
# granmod run on a quiet and on a shared machine, side by side (issue 27): the wall time of the
# stepping loop (`--json` seconds) of a dense N-disk run on 1 thread, on 2 threads (explicit
# --threads 2, libgomp's default waiting), on the default thread count (no --threads: the run
# picks it from the idle CPU time, docs/dem.md "Threads on a shared machine") and on 2 threads
# with OMP_WAIT_POLICY=passive; each without and with a busy neighbour, started and bounded here
# (a busy loop on every CPU, or with NEIGHBOUR=granmod a `granmod run --threads 2` of the same
# packing).
# Interleaved: every repetition runs every case once. Prints the medians and each case's time over
# the 1-thread time of the same situation (target: at most 1.5 with a neighbour).
#
# usage: bench/shared_machine.sh [GRANMOD]   (default build/apps/granmod/granmod)
# environment: N (5000 disks), STEPS (2000), REPS (5), NEIGHBOUR (loop | granmod)
set -euo pipefail
GRANMOD=$(realpath "${1:-build/apps/granmod/granmod}")
N=${N:-5000}
STEPS=${STEPS:-2000}
REPS=${REPS:-5}
NEIGHBOUR=${NEIGHBOUR:-loop}
PY=/usr/bin/python3
CPUS=$(nproc)
work=$(mktemp -d)
neighbours=()
stop_neighbour() {
  for p in "${neighbours[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${neighbours[@]}"; do wait "$p" 2>/dev/null || true; done
  neighbours=()
}
trap 'stop_neighbour; rm -rf "$work"' EXIT

start_neighbour() {  # bounded: timeout ends it even if this script is killed
  if [ "$NEIGHBOUR" = granmod ]; then
    timeout 600 "$GRANMOD" run "$work/p.data" --steps 100000000 --threads 2 --quiet \
      -o "$work/neighbour.data" >/dev/null 2>&1 &
    neighbours+=($!)
  else
    for _ in $(seq "$CPUS"); do
      timeout 600 sh -c 'while :; do :; done' &
      neighbours+=($!)
    done
  fi
  sleep 0.5
}

echo "granmod: $GRANMOD ($("$GRANMOD" --version 2>/dev/null | head -1))"
echo "$CPUS CPUs; $N disks, $STEPS steps, $REPS repetitions, neighbour: $NEIGHBOUR"
"$GRANMOD" prepare -n "$N" -g 5 --seed 3 --force-tolerance 1e-4 --threads 1 --quiet \
  -o "$work/p.data" >/dev/null

cases=("1 thread|--threads 1" "2 threads|--threads 2" "default threads|"
  "2 threads, passive|--threads 2|OMP_WAIT_POLICY=passive")
: >"$work/times"
for rep in $(seq "$REPS"); do
  for situation in quiet busy; do
    [ "$situation" = busy ] && start_neighbour
    for c in "${cases[@]}"; do
      IFS='|' read -r name opts envs <<<"$c"
      # shellcheck disable=SC2086
      env -u OMP_NUM_THREADS -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT $envs "$GRANMOD" run \
        "$work/p.data" --steps "$STEPS" $opts --quiet -o "$work/out.data" \
        --json "$work/run.json" >/dev/null
      $PY -c 'import json,sys; r=json.load(open(sys.argv[1]))["run"];
print(sys.argv[2], sys.argv[3], r["seconds"], sep="|")' "$work/run.json" "$situation" "$name" \
        >>"$work/times"
    done
    [ "$situation" = busy ] && stop_neighbour
  done
  echo "repetition $rep of $REPS done" >&2
done

$PY - "$work/times" <<'EOF'
import statistics, sys
t = {}
for line in open(sys.argv[1]):
    s, name, sec = line.strip().split("|")
    t.setdefault((s, name), []).append(float(sec))
names = list(dict.fromkeys(n for _, n in t))
print(f"{'case':<20} {'quiet s':>9} {'/1 thread':>9} {'busy s':>9} {'/1 thread':>9}   (medians)")
for n in names:
    row = f"{n:<20}"
    for s in ("quiet", "busy"):
        m = statistics.median(t[(s, n)])
        row += f" {m:9.3f} {m / statistics.median(t[(s, '1 thread')]):9.2f}"
    print(row)
EOF
