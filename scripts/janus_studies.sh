#!/usr/bin/env bash
# Chapter 4's Janus systems, predicted beside simulated, in a CPU-sized drum: for each system,
# its adhesive case (no Janus particles) and its Janus case run side by side (two processes),
# then `kiln study` prints the predicted states beside the asymptotic IS (mean over the last
# half revolution) and writes study.csv, is.png and snapshots.png.
#
#   bash scripts/janus_studies.sh [OUT]
#
# OUT defaults to out/janus_studies (a study folder per system). Run it again after a kill and
# every case resumes from its last checkpoint; finished cases are kept, and cases that finished
# with fewer revolutions than asked go on from their final states. Environment:
#   SYSTEMS="b e" (default) Table 5's systems: b an extractant, e a surfactant
#   REVOLUTIONS=2 (default) revolutions after settling; the reference runs 3-6
#   DIAMETER_D=16 LENGTH_D=3 (default) the drum, in particle diameters (the reference: 40 x 4)
#   SETTLE=seconds settling before the drum turns (default: each scenario's own)
#   START=segregated (default: the scenarios' left/right lattice) or mixed (random placement,
#         settled; the reference's "mixed start" column, folders system_<s>_mixed)
# The rotation rate is Froude-matched to the reference's 40 d drum at 5 rpm (Fr = w^2 R / g the
# same: 5 sqrt(40 / D) rpm, 7.91 rpm at 16 d), so the bed rolls as the reference's does. On
# lavapipe (2 cores) system b's two cases take about 25-30 minutes per revolution side by side
# (760 000 steps of 1e-5 s), system e's about 40 (1.16 million steps of 6.5e-6 s); system f's
# Janus case steps 3.5e-6 s (its light Janus particles), some 80 minutes a revolution.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/janus_studies}
systems=${SYSTEMS:-b e}
revolutions=${REVOLUTIONS:-2}
diameter=${DIAMETER_D:-16}
length=${LENGTH_D:-3}
source scripts/kiln_binary.sh
rpm=$(python3 -c "print(round(5 * (40 / $diameter) ** 0.5, 2))")
sets=(--set "container.diameter_d=$diameter" --set "container.length_d=$length"
      --set "container.rpm=$rpm" --set "time.revolutions=$revolutions"
      ${SETTLE:+--set "time.settle=$SETTLE"})
start=${START:-segregated}
case "$start" in
    segregated) suffix= ;;
    mixed) suffix=_mixed; sets+=(--set fill.arrangement=mixed --set fill.placement=random) ;;
    *) echo "START=$start: use segregated or mixed" >&2; exit 2 ;;
esac
for s in $systems; do
    scenario=scenarios/janus/system_$s.toml
    [ -f "$scenario" ] || { echo "no $scenario (systems a-f)" >&2; exit 2; }
    folder=$out/system_$s$suffix
    mkdir -p "$folder"
    echo "system $s ($start start): ${diameter} d x ${length} d at $rpm rpm, $revolutions revolutions -> $folder"
    pids=()
    for case in adhesive janus; do
        "$kiln" study "$scenario" "${sets[@]}" --out "$folder" --cases "$case" --quiet \
            > "$folder/$case.log" 2>&1 &
        pids+=($!)
    done
    status=0
    for pid in "${pids[@]}"; do wait "$pid" || status=$?; done
    if [ "$status" -ne 0 ]; then
        echo "system $s stopped (exit $status); see $folder/*.log, and run again to go on" >&2
        exit "$status"
    fi
    "$kiln" study "$scenario" "${sets[@]}" --out "$folder" --cases adhesive,janus --quiet \
        2>/dev/null
done
