#!/usr/bin/env bash
# Compares two kiln binaries on the same drums at the same time: each runs `kiln bench` on one
# core (LP_NUM_THREADS=1, taskset), side by side, then again with the cores swapped; prints
# NEW/OLD per case for both rounds and their geometric mean, which cancels a difference
# between the cores. On a shared VM the speed of the whole machine drifts by ±20-30 % over
# seconds, which two runs one after the other cannot tell from a change; two runs at once see
# the same drift.
#   bash scripts/ab_bench.sh OLD_KILN NEW_KILN [cases] [settle] [steps]
# e.g. git worktree add ../old HEAD~1 && (cd ../old && cargo build --release) &&
#      bash scripts/ab_bench.sh ../old/target/release/kiln target/release/kiln d40,d40adhesion
set -euo pipefail
old=${1:?usage: ab_bench.sh OLD_KILN NEW_KILN [cases] [settle] [steps]}
new=${2:?usage: ab_bench.sh OLD_KILN NEW_KILN [cases] [settle] [steps]}
cases=${3:-d40,d40heat,d40adhesion}
settle=${4:-10000}
steps=${5:-5000}
command -v taskset >/dev/null || { echo "ab_bench.sh needs taskset (util-linux)" >&2; exit 2; }
[ "$(nproc)" -ge 2 ] || { echo "ab_bench.sh needs two cores" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rates() { awk '$1 ~ /^d[0-9]/ && $7 ~ /e/ { print $1, $7 }'; }
for round in 1 2; do
    if [ "$round" = 1 ]; then c_old=0; c_new=1; else c_old=1; c_new=0; fi
    LP_NUM_THREADS=1 taskset -c "$c_old" "$old" bench --cases "$cases" --settle "$settle" \
        --steps "$steps" 2>/dev/null | rates > "$work/old$round" &
    LP_NUM_THREADS=1 taskset -c "$c_new" "$new" bench --cases "$cases" --settle "$settle" \
        --steps "$steps" 2>/dev/null | rates > "$work/new$round" &
    wait
done
python3 - "$work" <<'PY'
import math, sys
w = sys.argv[1]
def read(name):
    return {c: float(v) for c, v in (l.split() for l in open(f"{w}/{name}"))}
o1, n1, o2, n2 = (read(x) for x in ("old1", "new1", "old2", "new2"))
print(f"{'case':<14} {'old p-steps/s':>14} {'new p-steps/s':>14} {'round 1':>8} {'round 2':>8} {'new/old':>8}")
for case in o1:
    r1, r2 = n1[case] / o1[case], n2[case] / o2[case]
    print(f"{case:<14} {math.sqrt(o1[case] * o2[case]):>14.3e} {math.sqrt(n1[case] * n2[case]):>14.3e}"
          f" {r1:>8.3f} {r2:>8.3f} {math.sqrt(r1 * r2):>8.3f}")
print("(one core each; the figures of two-core runs are about 1.7 times these)")
PY
