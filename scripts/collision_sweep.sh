#!/usr/bin/env bash
# Oblique impacts of the reference's collision tests (section 2.1.1.3, Fig. 6): elastic-plastic
# spheres at 15, 30, 45, 60 and 75 degrees and 0.5 m/s, with and without adhesion
# (Gamma = 0.2 J/m2; base scene scenarios/collision_oblique_adhesive.toml), each writing its
# force history (collision.csv, collision.png, collision_forces.png) under out/collision_sweep/.
#   bash scripts/collision_sweep.sh
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
source "$(dirname "$0")/kiln_binary.sh"
for gamma in 0.0 0.2; do
  for angle in 15 30 45 60 75; do
    name="oblique_${angle}deg_gamma${gamma}"
    sed -e "s/^name = \"collision_oblique_adhesive\"/name = \"$name\"/" \
        -e "s/^surface_energy = 0.2/surface_energy = $gamma/" \
        -e "s/^angle_deg = 30/angle_deg = $angle/" \
        "$here/scenarios/collision_oblique_adhesive.toml" > "$work/$name.toml"
    "$kiln" run "$work/$name.toml" --quiet --output "$here/out/collision_sweep/$name" 2>/dev/null | grep -E "^done" | sed "s/^/$name: /"
  done
done
echo "force histories in $here/out/collision_sweep/"
