#!/usr/bin/env bash
# Chapter 5's comparisons, short: the static angle of repose of the host powder without
# adhesion, alone and with 25 % aids D in the hopper (the reference: host 24 degrees, with aids
# D 19 degrees; kiln repose fits each heap's slope), and the dynamic angle in the
# tumbler without and with 25 % aids E (49 and 34-35 degrees with 25 % aids; E steps at the
# largest dt of Table 7's tumbler aids). Each run goes to its own folder
# under OUT (default out/flow_aids); a summary is printed at the end and written to summary.txt.
# Extra arguments are passed to every run (e.g. --set time.revolutions=2 for the full length).
# Several hours on lavapipe; a kill is resumed by running the script again.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/flow_aids}
shift || true
# KILN: a kiln binary to use instead of building this checkout.
kiln=${KILN:-}
if [ -z "$kiln" ]; then
    cargo build --release --quiet
    kiln=target/release/kiln
fi
mkdir -p "$out"

run() { # name scenario [--set ...]
    local name=$1 scenario=$2
    shift 2
    local resume=()
    [ -f "$out/$name/state.json" ] && grep -q '"complete": *true' "$out/$name/state.json" && return 0
    [ -f "$out/$name/checkpoint.json" ] || [ -f "$out/$name/state.json" ] && resume=(--resume)
    echo "== $name"
    "$kiln" run "$scenario" --set "name=$name" --output "$out/$name" "${resume[@]}" "$@" \
        | tee "$out/$name.log"
}

aids=scenarios/flow_aids
run hopper_free "$aids/hopper_aid_D.toml" --set species.aid.area_share=0 \
    --set material.host.surface_energy=0 "$@"
run hopper_host "$aids/hopper_aid_D.toml" --set species.aid.area_share=0 "$@"
run hopper_aid_D25 "$aids/hopper_aid_D.toml" "$@"
# Random placement jams before it has placed a bed of 4 mm beads alone: a lattice, mixed.
run tumbler_host "$aids/tumbler_aid_E.toml" --set species.aid.area_share=0 \
    --set fill.placement=lattice "$@"
run tumbler_aid_E25 "$aids/tumbler_aid_E.toml" "$@"

{
    echo "chapter 5 comparisons (reference: hopper 24 deg host, 19 deg aid D; tumbler 49 deg host, 34-35 deg with 25 % aids)"
    for name in hopper_free hopper_host hopper_aid_D25; do
        printf '%-16s %s\n' "$name" "$("$kiln" repose "$out/$name/state.json" --out "$out/$name/heap.png" 2>/dev/null | head -1)"
    done
    for name in tumbler_host tumbler_aid_E25; do
        printf '%-16s %s\n' "$name" "$(grep -h -o 'dynamic angle [0-9.]* deg (sd [0-9.]* deg over [0-9]* samples, t = [^)]*)' "$out/$name.log" | head -1)"
    done
} | tee "$out/summary.txt"
