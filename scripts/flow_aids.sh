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
source scripts/kiln_binary.sh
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

python3 - "$out" <<'EOF'
import json, pathlib, sys
out = pathlib.Path(sys.argv[1])
lines = ["chapter 5 comparisons; the reference: hopper 24 deg host, 19 deg with aids D;",
         "tumbler 49 deg host, 34-35 deg with 25 % aids", ""]
for name in ["hopper_free", "hopper_host", "hopper_aid_D25", "tumbler_host", "tumbler_aid_E25"]:
    f = out / name / "summary.json"
    if not f.exists():
        lines.append(f"{name:<16} not run"); continue
    s = json.loads(f.read_text())
    if s["discharged"] is not None:
        angle = (f"static angle {s['static_angle_deg']:.1f} deg" if s["static_angle_deg"] is not None
                 else f"no slope: a face of at least {s['heap_face_deg']:.0f} deg" if s["heap_face_deg"] is not None
                 else "no heap")
        what = f"{angle}; {100 * s['discharged']:.1f} % discharged"
    else:
        what = f"dynamic angle {s['dynamic_angle_deg']:.1f} deg (sd {s['dynamic_angle_sd_deg']:.1f}) over {s['revolutions']:.2f} revolutions"
    lines.append(f"{name:<16} {what}; {s['simulated_s']:.2f} s simulated, {s['wall_s'] / 60:.0f} min wall")
text = "\n".join(lines) + "\n"
(out / "summary.txt").write_text(text)
print(text, end="")
EOF
