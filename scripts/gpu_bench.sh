#!/usr/bin/env bash
# The speed and memory measurement as one command, for a machine with a real GPU (it runs on
# lavapipe too, slowly): kiln bench on the peers' drums and on drums of about 10⁶ and 10⁷ free
# particles, plain and with the full model (adhesion + heat). Prints the adapter, particle-steps
# per second, pairs and device bytes per particle, and each pass's time for the small drums;
# under each case the cost model's bytes and flops per particle-step (src/gpu/cost.rs) and, for
# a GPU whose bandwidth kiln knows (or KILN_GPU_BANDWIDTH=<GB/s>), the throughput it predicts,
# to read beside the measured one.
#   bash scripts/gpu_bench.sh [settle_steps] [timed_steps]
# Defaults: the peers' protocol (20000 settling steps at rest, 5000 timed at 5 rpm).
# KILN=path/to/kiln uses that binary instead of building one.
set -euo pipefail
settle=${1:-20000}
steps=${2:-5000}
cd "$(dirname "$0")/.."
source scripts/kiln_binary.sh
"$kiln" info
"$kiln" bench --cases d40,d40full,d80l16 --settle "$settle" --steps "$steps" --profile
"$kiln" bench --cases d240l40,d240l40full,d520l80,d520l80full --settle "$settle" --steps "$steps"
