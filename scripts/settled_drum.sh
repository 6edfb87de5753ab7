#!/usr/bin/env bash
# A settled large drum without settling it whole: the peers' drum (scenarios/drum_peer_d40.toml,
# 4 mm beads, dt 1e-5 s) is settled as a short periodic slice, the slice's bed is laid COPIES
# times along the axis (`kiln export --repeat-axial`: by periodicity the settled bed of the long
# drum), and the long drum turns STEPS steps at 5 rpm, its throughput printed.
#
#   bash scripts/settled_drum.sh [OUT]
#
# OUT defaults to out/settled_drum. Environment (defaults: a drum of about 10^6 particles):
#   DIAMETER_D=240   the drum's diameter in particle diameters
#   SLICE_D=4        the slice's length (even: a tumbler's alternate wall rows must repeat)
#   COPIES=10        slices laid end to end (the long drum: SLICE_D x COPIES long)
#   SETTLE_STEPS=20000  steps the slice settles with the drum at rest
#   STEPS=300        rotating steps of the long drum
#   KILN=path        a built kiln (default: cargo build --release)
# The slice's settling is the cost: 104 000 particles x 20 000 steps at 240 d, about 35 minutes
# on lavapipe (2 cores) against some six hours for the whole drum. Run it again after a kill
# and the slice resumes from its last checkpoint.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/settled_drum}
diameter=${DIAMETER_D:-240}
slice=${SLICE_D:-4}
copies=${COPIES:-10}
settle_steps=${SETTLE_STEPS:-20000}
steps=${STEPS:-300}
source scripts/kiln_binary.sh
scenario=scenarios/drum_peer_d40.toml
dt=1e-5 # the scenario's
seconds() { python3 -c "print($1 * $dt)"; }
mkdir -p "$out"

echo "slice: ${diameter} d x ${slice} d, settling ${settle_steps} steps"
"$kiln" run "$scenario" --set "container.diameter_d=$diameter" --set "container.length_d=$slice" \
    --set "time.settle=$(seconds "$settle_steps")" --set "time.duration=$(seconds 1000)" \
    --stop-at-step "$settle_steps" --output "$out/slice" --continue --quiet
python3 - "$out/slice/stats.csv" <<'EOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
last = rows[-1]
keys = [k for k in last if k.startswith("kinetic")]
print("slice settled: step", last["step"], ", ".join(f"{k} {float(last[k]):.3e} J" for k in keys))
EOF

"$kiln" export "$out/slice/state.json" --csv "$out/bed.csv" --repeat-axial "$copies"
length=$((slice * copies))
echo "long drum: ${diameter} d x ${length} d from $out/bed.csv, ${steps} rotating steps"
"$kiln" run "$scenario" --set "container.diameter_d=$diameter" --set "container.length_d=$length" \
    --set "fill.file=$(realpath -m "$out/bed.csv")" --set time.settle=0 \
    --set "time.duration=$(seconds "$steps")" --output "$out/long" --quiet
