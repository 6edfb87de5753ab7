#!/usr/bin/env bash
# The sweep baseline of issue 17: 16 variants of scenarios/drum_small.toml (4 rotation rates x
# 4 friction coefficients, 0.05 revolutions after settling) run one after another by
# `kiln sweep`; prints the wall time and the particle-steps/s over all of them.
#   bash scripts/sweep_bench.sh [OUT]     (about 8 minutes on lavapipe, 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/sweep_bench}
cargo build --release --quiet
mkdir -p "$out"
sed -e 's/^revolutions = 0.25/revolutions = 0.05/' -e 's/^at = \[0.15, 0.65\]/at = [0.15]/' \
    scenarios/drum_small.toml > "$out/drum_small_sweep.toml"
cat >> "$out/drum_small_sweep.toml" <<'TOML'

[sweep.grid]
"container.rpm" = [20, 25, 30, 35]
"material.bead.friction" = [0.2, 0.3, 0.4, 0.5]
TOML
rm -rf "$out/sweep"
target/release/kiln sweep "$out/drum_small_sweep.toml" --out "$out/sweep" --quiet 2>/dev/null \
    | grep -E '^(sweep|collected)'
