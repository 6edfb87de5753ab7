#!/usr/bin/env bash
# Runs scenarios/drum_heated.toml at several fill levels, rotation rates and conductivities
# (chapter 6's study, Tables 8-10) and prints h_T, k_mix, Pe and Nu for each.
#   bash scripts/heating_sweep.sh [rotation seconds] [settle seconds]
# Default 0.5 s of rotation after 0.2 s of settling per case (about a minute each on lavapipe);
# the reference's values need several revolutions (tens of seconds of drum time).
set -euo pipefail
rotate=${1:-0.5}
settle=${2:-0.2}
here=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
source "$(dirname "$0")/kiln_binary.sh"
for k in 1.0 1000.0; do
  for fill in 0.5 0.25; do
    for rpm in 5 18; do
      name="heat_k${k%.*}_f${fill}_rpm${rpm}"
      sed -e "s/^name = \"drum_heated\"/name = \"$name\"/" \
          -e "s/^conductivity = 1.0 /conductivity = $k /" \
          -e "s/^level = 0.5/level = $fill/" \
          -e "s/^rpm = 10/rpm = $rpm/" \
          -e "s/^settle = 0.2/settle = $settle/" \
          -e "s/^revolutions = 0.25/duration = $rotate/" \
          -e "/^\[\[output.image\]\]/,\$d" \
          -e "s|^\[output\]||" \
          "$here/scenarios/drum_heated.toml" > "$work/$name.toml"
      echo "== $name (k = $k W/mK, f = $fill, $rpm rpm, $rotate s rotating)"
      "$kiln" run "$work/$name.toml" --quiet --output "$work/$name" 2>/dev/null | grep -E "^(done|heating|mixing|wall contacts)" || true
    done
  done
done
