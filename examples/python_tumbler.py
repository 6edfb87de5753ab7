"""A short tumbler run from Python, its Intensity of Segregation against revolutions.

    bash python/test.sh                      # once: builds the module into target/python-venv
    target/python-venv/bin/pip install matplotlib
    target/python-venv/bin/python examples/python_tumbler.py [REVOLUTIONS]

Runs scenarios/drum_small.toml (two sizes, left/right, 30 rpm) for REVOLUTIONS (default 0.25:
about a minute on two CPU cores through lavapipe) into out/python_tumbler, then plots
mixing.csv as out/python_tumbler/is_vs_revolutions.png and prints where the bed ended.
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import kiln

revolutions = float(sys.argv[1]) if len(sys.argv) > 1 else 0.25
scenario = kiln.Scenario.load("scenarios/drum_small.toml")
scenario.update({"time.revolutions": revolutions, "output.image": []})
print(f"{scenario.name} on {kiln.adapter()}, {revolutions} revolutions")

out = "out/python_tumbler"
summary = kiln.run(scenario, out=out)
print(
    f"{summary['steps']} steps, {summary['particles']} particles, "
    f"{summary['particle_steps_per_s']:.3g} particle-steps/s"
)

mixing = np.genfromtxt(f"{out}/mixing.csv", delimiter=",", names=True)
fig, ax = plt.subplots(figsize=(6, 4), dpi=150)
ax.plot(mixing["revolutions"], mixing["intensity_of_segregation"], marker="o", ms=3)
ax.set_xlabel("revolutions")
ax.set_ylabel("Intensity of Segregation (eq. 2.43)")
ax.set_title(f"{scenario.name}: IS of the small beads, 30 rpm")
ax.set_ylim(0, 1)
ax.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(f"{out}/is_vs_revolutions.png")
print(f"IS {mixing['intensity_of_segregation'][-1]:.3f} at the end -> {out}/is_vs_revolutions.png")

# The final state, read back into a simulation: the small beads' centre of mass.
sim = kiln.Simulation(scenario, state=f"{out}/state.json")
x, species = sim.positions(), sim.species()
for k, name in enumerate(sim.species_names):
    centre = x[species == k].mean(axis=0)
    print(f"{name}: {np.count_nonzero(species == k)} beads, centre ({centre[0]:.4f}, {centre[1]:.4f}) m")
