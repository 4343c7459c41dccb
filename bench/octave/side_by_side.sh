#!/usr/bin/env bash
# fathom eval against MSS npsauv.m under GNU Octave, per row, on the same machine
# (docs/PERFORMANCE.md, "fathom eval against MSS").
#   bench/octave/side_by_side.sh MSS_DIR [ROWS]
# MSS_DIR: an extracted copy of cybergalactic/MSS (outside this repository). ROWS (100000):
# the rows fathom evaluates; Octave evaluates a fifth of them (its per-row time is flat).
set -euo pipefail
cd "$(dirname "$0")/../.."
mss="$1"; rows="${2:-100000}"
bin="${FATHOM_BIN:-${CARGO_TARGET_DIR:-target}/release/fathom}"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
# The reference rows, each value scaled by 1 + 0.01 u (u uniform in [-0.5, 0.5), seeded).
python3 - "$work" "$rows" <<'PY'
import csv, random, sys
random.seed(1)
work, n = sys.argv[1], int(sys.argv[2])
rows = list(csv.reader(open("tests/reference/npsauv_xdot.csv")))
k = rows[0].index("xdot_u")
for name, count in (("all", n), ("fifth", n // 5)):
    with open(f"{work}/{name}.csv", "w") as f:
        f.write(",".join(rows[0][:k]) + "\n")
        for i in range(count):
            r = rows[1 + i % (len(rows) - 1)]
            f.write(",".join(repr(float(x) * (1 + 0.01 * (random.random() - 0.5))) for x in r[:k]) + "\n")
PY
best() { # best wall time of 5 runs of "$@" (s)
  local b=1e9 t
  for _ in 1 2 3 4 5; do
    t=$( { /usr/bin/time -f "%e" "$@" > "$work/out.csv"; } 2>&1 | tail -1 )
    b=$(python3 -c "print(min($b, $t))")
  done
  echo "$b"
}
t2=$(best "$bin" eval --vehicle nps-auv2 --input "$work/all.csv")
t1=$(RAYON_NUM_THREADS=1 best "$bin" eval --vehicle nps-auv2 --input "$work/all.csv")
start=$(date +%s.%N)
octave --no-gui -q bench/octave/eval_npsauv.m "$mss" "$work/fifth.csv" "$work/octave.csv"
oct=$(python3 -c "import time; print(time.time() - $start)")
python3 - "$rows" "$t1" "$t2" "$oct" <<'PY'
import sys
n, t1, t2, oc = int(sys.argv[1]), *map(float, sys.argv[2:])
mss = oc / (n // 5) * 1e6
for name, t in (("1 thread", t1), ("2 threads", t2)):
    us = t / n * 1e6
    print(f"fathom eval, {name}: {t:.3f} s for {n} rows = {us:.2f} us per row: {mss / us:.0f} times MSS")
print(f"MSS npsauv.m under Octave, end to end: {oc:.2f} s for {n // 5} rows = {mss:.1f} us per row")
PY
