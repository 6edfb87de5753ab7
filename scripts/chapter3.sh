#!/usr/bin/env bash
# Chapter 3's binary mixtures at the reference's own drum and lengths (section 3.2: 28 d x 4 d,
# periodic, 5 rpm, Table 4's beads, left/right start): for each case its free-flowing and its
# adhesive run, stepped together as replicas of one GPU state by `kiln study`, then the
# predicted state (eqs. 3.2-3.3) beside the simulated asymptotic IS and the reference's.
#
#   bash scripts/chapter3.sh [OUT]
#
# OUT defaults to out/chapter3 (a study folder per case). Run it again after a kill or a reboot
# and every unfinished case resumes from its last checkpoint; a case asked for more revolutions
# than it ran goes on from its final state. A finished case's results (each run's summary.json,
# mixing.csv and closing lines; study.csv, is.png, snapshots.png) are copied to RESULTS
# (default docs/studies/chapter3, committed), and a case kept there is done. Environment:
#   CASES="b e i" (default) one case per region of the phase diagram: b mixed (size only),
#                e segregated (small, dense and sticky), i size and density competing (mixed)
#   REVOLUTIONS=5 (default) revolutions after settling (the reference: b 14, e 5, h/i 6-7)
#   RESULTS=dir  where finished cases are kept (default docs/studies/chapter3)
#   PARK=1       run nothing: park each unfinished run's latest state (gzipped, with its
#                stats.csv and wall_time.csv) in RESULTS/case_<c>/<run>/parked, to be committed;
#                a later run of the script, in any clone, resumes from it.
# Checkpoints every 0.6 s simulated (0.05 revolutions), so the two runs of a case always stop
# at the same step and resume as replicas again. On lavapipe (2 cores) case b's two runs take
# about 40 minutes a revolution: longer than a sitting, hence PARK; on a GPU, minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/chapter3}
cases=${CASES:-b e i}
revolutions=${REVOLUTIONS:-5}
results=${RESULTS:-docs/studies/chapter3}
source scripts/kiln_binary.sh
runs=(free-flowing adhesive)

# A run is finished when it completed the revolutions now asked for.
finished() {
    [ -f "$1" ] && python3 - "$1" "$revolutions" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
sys.exit(0 if s["complete"] and (s["revolutions"] or 0) >= 0.999 * float(sys.argv[2]) else 1)
EOF
}

for c in $cases; do
    scenario=scenarios/mixing/case_$c.toml
    [ -f "$scenario" ] || { echo "no $scenario (cases a-i)" >&2; exit 2; }
    folder=$out/case_$c
    kept=$results/case_$c
    done_all=1
    for run in "${runs[@]}"; do finished "$kept/$run/summary.json" || done_all=; done
    if [ -n "$done_all" ]; then
        echo "== case $c: kept in $kept"
        rm -rf "$kept"/*/parked
        continue
    fi
    for run in "${runs[@]}"; do
        dir=$folder/$run
        parked=$kept/$run/parked
        if [ -n "${PARK:-}" ]; then
            # The later of the last checkpoint and the state an interrupted run wrote.
            latest="$dir/checkpoint.json"
            if [ -f "$dir/state.json" ] && { [ ! -f "$latest" ] || [ "$dir/state.json" -nt "$latest" ]; }; then
                latest="$dir/state.json"
            fi
            if [ -f "$latest" ]; then
                mkdir -p "$parked"
                gzip -9c "$latest" > "$parked/checkpoint.json.gz.new"
                mv "$parked/checkpoint.json.gz.new" "$parked/checkpoint.json.gz"
                for f in stats.csv wall_time.csv; do cp "$dir/$f" "$parked/"; done
                echo "== case $c $run: parked at step $(tail -n 1 "$dir/wall_time.csv" | cut -d, -f1) in $parked"
            fi
            continue
        fi
        if [ ! -f "$dir/checkpoint.json" ] && [ ! -f "$dir/state.json" ] \
            && [ -f "$parked/checkpoint.json.gz" ]; then
            mkdir -p "$dir"
            gunzip -c "$parked/checkpoint.json.gz" > "$dir/checkpoint.json"
            for f in stats.csv wall_time.csv; do cp "$parked/$f" "$dir/"; done
            echo "== case $c $run: resumes from the checkpoint parked in $parked"
        fi
    done
    [ -n "${PARK:-}" ] && continue
    mkdir -p "$folder"
    echo "== case $c: $revolutions revolutions -> $folder"
    status=0
    "$kiln" study "$scenario" --out "$folder" --cases free-flowing,adhesive --quiet \
        --set "time.revolutions=$revolutions" --set output.checkpoint_every=0.6 \
        2>&1 | tee -a "$folder.log" || status=$?
    # tee's status hides kiln's: the summaries say whether the runs finished.
    for run in "${runs[@]}"; do
        finished "$folder/$run/summary.json" || { [ "$status" -ne 0 ] || status=1; }
    done
    if [ "$status" -ne 0 ]; then
        echo "case $c stopped; see $folder.log, and run again to go on" >&2
        exit "$status"
    fi
    mkdir -p "$kept"
    for f in study.csv is.png snapshots.png; do cp "$folder/$f" "$kept/"; done
    for run in "${runs[@]}"; do
        mkdir -p "$kept/$run"
        rm -rf "$kept/$run/parked"
        for f in summary.json mixing.csv; do cp "$folder/$run/$f" "$kept/$run/"; done
    done
    awk '/^study:/ { last = "" } { last = last $0 "\n" } END { printf "%s", last }' \
        "$folder.log" > "$kept/run.txt"
done
