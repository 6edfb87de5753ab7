#!/usr/bin/env bash
# Issue 17's throughput comparison: 16 variants of scenarios/drum_small.toml (4 rotation rates
# x 4 friction coefficients, settled 0.15 s, then REVOLUTIONS turns) run by `kiln sweep` as
# replicas of one GPU state, and the same 16 one after another (`--separately`), in the same
# invocation; prints each mode's wall time and particle-steps/s, and checks that both gave the
# same stats.csv for every variant.
#   bash scripts/sweep_bench.sh [OUT]       REVOLUTIONS=0.05 by default (the issue's baseline)
#   DIAMETER_D=8 LENGTH_D=3 REVOLUTIONS=0.02 bash scripts/sweep_bench.sh    (95-particle drums)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/sweep_bench}
revolutions=${REVOLUTIONS:-0.05}
diameter=${DIAMETER_D:-20}
length=${LENGTH_D:-4}
source "$(dirname "$0")/kiln_binary.sh"
mkdir -p "$out"
sed -e "s/^revolutions = 0.25/revolutions = $revolutions/" -e 's/^at = \[0.15, 0.65\]/at = [0.15]/' \
    -e "s/^diameter_d = 20 /diameter_d = $diameter /" -e "s/^length_d = 4/length_d = $length/" \
    scenarios/drum_small.toml > "$out/drum_small_sweep.toml"
cat >> "$out/drum_small_sweep.toml" <<'TOML'

[sweep.grid]
"container.rpm" = [20, 25, 30, 35]
"material.bead.friction" = [0.2, 0.3, 0.4, 0.5]
TOML
for mode in replicas separately; do
    rm -rf "$out/$mode"
    flag=$([ "$mode" = separately ] && echo --separately || true)
    echo "== $mode"
    "$kiln" sweep "$out/drum_small_sweep.toml" --out "$out/$mode" $flag --quiet 2>/dev/null \
        | grep -E '^(sweep|collected)'
done
same=0
for d in "$out"/replicas/drum_small_*/; do
    v=$(basename "$d")
    if cmp -s "$d/stats.csv" "$out/separately/$v/stats.csv"; then same=$((same + 1)); else echo "differs: $v"; fi
done
echo "stats.csv identical in both modes: $same of 16 variants"
