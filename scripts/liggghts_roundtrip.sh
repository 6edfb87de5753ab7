#!/usr/bin/env bash
# A bed across codes: LIGGGHTS settles the peers' 40 d drum (bench/peers' input), kiln starts
# a run from its write_data file and from its custom dump (fill.file), and LIGGGHTS runs from
# the data file kiln exports of that run's end (kiln export --lammps-data, read_data).
#   bash scripts/liggghts_roundtrip.sh [OUT]        (needs liggghts: Debian's package)
set -euo pipefail
cd "$(dirname "$0")/.."
out=$(realpath -m "${1:-out/liggghts_roundtrip}")
source scripts/kiln_binary.sh
peers_in=$(realpath ../shared/peers/in.drum.liggghts)
make_data=$(realpath ../shared/peers/make_drum_data.py)
command -v liggghts >/dev/null || { echo "liggghts is not installed (apt-get install liggghts)" >&2; exit 2; }
mkdir -p "$out"
python3 "$make_data" 40 "$out/drum40.data" >/dev/null
cat > "$out/in.settle" <<IN
include $peers_in
write_data $out/settled.data
dump d1 all custom 1 $out/settled.dump id type x y z vx vy vz omegax omegay omegaz radius
run 0
IN
(cd "$out" && liggghts -in in.settle -var data drum40.data -var R 0.08 -var nsettle 20000 \
    -var nprod 0 -log settle.log | grep BENCH_END)
for f in settled.data settled.dump; do
    "$kiln" run scenarios/drum_peer_d40.toml --quiet --output "$out/kiln_from_${f/./_}" \
        --set fill.file="\"$out/$f\"" --set time.settle=0.0 --set time.duration=0.05
done
# kiln's drum wall is particles the bed nests between: LIGGGHTS' smooth cylinder takes the
# radius the bed reaches (printed by the export), not the 0.08 m of the drum's wall centres.
reach=$("$kiln" export "$out/kiln_from_settled_data/state.json" --lammps-data "$out/kiln_end.data" \
    | tee /dev/stderr | sed -n 's/^the bed reaches \([0-9.]*\) m.*/\1/p')
(cd "$out" && liggghts -in "$peers_in" -var data kiln_end.data -var R "$reach" \
    -var nsettle 1000 -var nprod 1000 -log from_kiln.log | grep -E "velocities|BENCH_END")
