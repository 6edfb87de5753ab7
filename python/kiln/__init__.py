"""kiln from Python.

    import kiln
    scenario = kiln.Scenario.load("scenarios/drum_small.toml").set("time.revolutions", 0.05)
    summary = kiln.run(scenario, out="out/drum_py")        # as `kiln run`; a dict
    sim = kiln.Simulation(scenario)                        # the initial fill on the GPU
    sim.advance(1000)
    x = sim.positions()                                    # numpy (n, 3), metres, a copy

Scenarios are validated by kiln's own loader on every change; errors name the key. Every key
a scenario takes: `kiln.keys()` (docs/SCENARIO.md). The GPU (or lavapipe, on a CPU) is opened
once per process.
"""

import json
import math
import os

from . import _kiln
from ._kiln import adapter, keys

__all__ = ["Scenario", "Simulation", "run", "read_summary", "adapter", "keys"]


def _literal(value):
    """A Python value as a TOML literal."""
    if hasattr(value, "item") and not isinstance(value, (list, tuple, str)):
        value = value.item()  # numpy scalars
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string: the same escapes
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_literal(v) for v in value) + "]"
    if isinstance(value, dict):  # an inline table (an array of them for [[output.image]])
        return "{" + ", ".join(f"{json.dumps(str(k))} = {_literal(v)}" for k, v in value.items()) + "}"
    raise TypeError(f"cannot write {type(value).__name__} {value!r} as a TOML value")


class Scenario:
    """A scenario file and the keys set on it (as `kiln run --set`)."""

    def __init__(self, inner):
        self._inner = inner

    @classmethod
    def load(cls, path):
        """Reads and validates the scenario at `path` (ValueError naming the key if bad)."""
        return cls(_kiln.Scenario.load(os.fspath(path)))

    def set(self, key, value):
        """Sets `key` (`"container.rpm"`, `"material.glass.friction"`,
        `"output.image[0].every"`) to `value` (number, string, bool or list); returns the
        scenario. A value the scenario refuses raises ValueError and changes nothing."""
        self._inner.set_literal(key, _literal(value))
        return self

    def update(self, values):
        """Sets every key of the dict `values` and validates once (for keys that only make
        sense together: `{"time.revolutions": 0.1, "output.image": []}`); returns the
        scenario. Nothing changes if the result is refused."""
        self._inner.set_literals([(k, _literal(v)) for k, v in values.items()])
        return self

    def to_toml(self):
        """The scenario as TOML, every key set."""
        return self._inner.to_toml()

    @property
    def name(self):
        return self._inner.name

    @property
    def output(self):
        """The output folder a run writes by default."""
        return self._inner.output

    @property
    def sets(self):
        """The keys set, as `--set` arguments."""
        return list(self._inner.sets)

    def __repr__(self):
        return repr(self._inner)


class Simulation(_kiln.Simulation):
    """A scenario's particles on the GPU: `Simulation(scenario)` from its initial fill, or
    `Simulation(scenario, state="out/x/state.json")` from a state file of it. `advance(n)`
    steps; `positions()`, `velocities()`, `spins()`, `orientations()`, `radii()`,
    `species()`, `temperatures()` copy the free particles' values out as numpy arrays (SI
    units); `stats()` is a dict of the `stats.csv` columns; `write_state(path)` writes a
    state file that `kiln run --resume`, `kiln render` and this class read."""

    def __new__(cls, scenario, state=None):
        return super().__new__(
            cls, scenario._inner, None if state is None else os.fspath(state)
        )


def read_summary(folder):
    """The `summary.json` of a run folder, as a dict."""
    with open(os.path.join(os.fspath(folder), "summary.json")) as f:
        return json.load(f)


def run(scenario, out=None, resume=False, progress=True):
    """Runs `scenario` as `kiln run` does into `out` (default: its output folder) and
    returns its `summary.json` as a dict. `resume=True` goes on from the folder's newest
    state. Ctrl-C stops it at its next batch, the state written, and raises
    KeyboardInterrupt."""
    text = _kiln.run(
        scenario._inner, None if out is None else os.fspath(out), resume, progress
    )
    return json.loads(text)
