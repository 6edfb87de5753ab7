#!/usr/bin/env python3
"""Wall-side conductance of a heated, half-full tumbler's state: the sum over the free
particles' open contacts with wall particles of Hc = 2 k_s a (eq. 2.33, times the scene's
wall_conductance_ratio), over the wetted wall area A_T of eq. 6.3. It bounds h_T from above
where the particles touching the wall are near the bed's mean temperature, and equals it when
the wall contacts are the bottleneck.

    python3 scripts/wall_conductance.py out/chapter6/circle_glass_18rpm_f0.5_stated/state.json

Contact radii are Hertz's, a = sqrt(R* delta): the elastic, non-adhesive contacts of chapter 6's
drums (a scene with yield or adhesion is refused).
"""
import json
import math
import sys
import tomllib


def main(path):
    state_file = json.load(open(path))
    scene = tomllib.loads(state_file["scenario"])
    container, fill = scene["container"], scene.get("fill", {})
    if container.get("kind") != "tumbler" or abs(fill.get("level", 0.5) - 0.5) > 1e-9:
        sys.exit(f"{path}: expected a half-full tumbler")
    materials = scene["material"]
    if len(materials) != 1 or "yield_stress" in materials[0] or "surface_energy" in materials[0]:
        sys.exit(f"{path}: expected one elastic, non-adhesive material (Hertz contact radii)")
    k = materials[0]["conductivity"] * scene["heat"].get("wall_conductance_ratio", 1.0)
    d = 2.0 * max(s["radius"] for s in scene["species"])
    major, length = container["diameter_d"] * d, container["length_d"] * d
    shape = container.get("shape", "circle")
    if shape == "square":
        wetted = 2.0 * major  # the floor and half of each side
    else:
        a, b = major / 2, major / 2 * container.get("aspect", 1.0)
        # Half the perimeter (Ramanujan's second approximation).
        h = ((a - b) / (a + b)) ** 2
        wetted = math.pi * (a + b) * (1 + 3 * h / (10 + math.sqrt(4 - 3 * h))) / 2
    area = wetted * length

    p = state_file["state"]["particles"]
    n, x, r = p["n_free"], p["position"], p["radius"]
    conductance, touching = 0.0, 0
    for c in state_file["state"]["contacts"]:
        i, j = c["i"], c["j"]
        if j < n:
            continue
        dz = x[i][2] - x[j][2]
        dz -= length * round(dz / length)  # periodic axis
        gap = math.sqrt((x[i][0] - x[j][0]) ** 2 + (x[i][1] - x[j][1]) ** 2 + dz * dz)
        overlap = r[i] + r[j] - gap
        if overlap > 0:
            conductance += 2.0 * k * math.sqrt(r[i] * r[j] / (r[i] + r[j]) * overlap)
            touching += 1
    print(f"{touching} wall contacts open, wetted area {area:.4g} m2: "
          f"wall conductance {conductance / area:.3g} W/(m2 K)")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
