#!/usr/bin/env bash
# Runs one peer drum (LIGGGHTS, the inputs in bench/peers) and kiln's bench on the same drum, one
# after the other on the same machine, and prints both throughputs and their ratio.
#   bash scripts/peer_bench.sh [d40|d80|d80l16] [nsettle] [nprod] [ranks]
# Defaults follow the peers' protocol for D40 (30000 settling steps, 100000 timed) on 2 MPI
# ranks. Needs `liggghts` and `mpirun` (Debian: apt-get install liggghts openmpi-bin).
set -euo pipefail
case_name=${1:-d40}
nsettle=${2:-30000}
nprod=${3:-100000}
ranks=${4:-2}
here=$(cd "$(dirname "$0")/.." && pwd)
source "$here/scripts/kiln_binary.sh"
peers=${PEERS:-$here/bench/peers}
length=4
case $case_name in
    d40) dd=40; radius=0.08 ;;
    d80) dd=80; radius=0.16 ;;
    d80l16) dd=80; radius=0.16; length=16 ;;
    *) echo "unknown case $case_name (d40, d80 or d80l16)" >&2; exit 2 ;;
esac
command -v liggghts >/dev/null || { echo "liggghts is not installed (apt-get install liggghts openmpi-bin)" >&2; exit 2; }
work=$(mktemp -d)
cd "$work"
python3 "$peers/make_drum_data.py" "$dd" drum.data 0.5 "$length" >/dev/null
mpirun --allow-run-as-root -np "$ranks" liggghts -in "$peers/in.drum.liggghts" -var data drum.data -var R "$radius" \
    -var nsettle "$nsettle" -var nprod "$nprod" -log peer.log > peer.out
loop=$(grep "^Loop time" peer.out | tail -1)
peer_rate=$(python3 -c "
import re, sys
m = re.search(r'Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms', sys.argv[1])
print(float(m.group(3)) * int(m.group(2)) / float(m.group(1)))" "$loop")
echo "LIGGGHTS ($ranks ranks): $loop"
echo "LIGGGHTS: $(printf '%.3e' "$peer_rate") particle-steps/s"
kiln_line=$("$kiln" bench --cases "$case_name" --settle "$nsettle" --steps "$nprod" 2>/dev/null | grep "^$case_name ")
echo "kiln: $kiln_line"
kiln_rate=$(echo "$kiln_line" | awk '{print $7}')
python3 -c "print('ratio kiln / LIGGGHTS = %.2f' % ($kiln_rate / $peer_rate))"
