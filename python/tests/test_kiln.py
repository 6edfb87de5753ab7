"""The kiln Python module against kiln itself: scenarios validated by its loader, a run that
writes what `kiln run` writes, and a simulation stepped from Python that lands on the same
state as the run, bit for bit."""

import json
import math

import numpy as np
import pytest

import kiln

DRUM = """
name = "py_drum"
[[material]]
name = "bead"
young = 1.0e7
poisson = 0.3
density = 1000.0
friction = 0.35
damping = 5.0e-5
[[species]]
name = "small"
material = "bead"
radius = 0.001
[[species]]
name = "large"
material = "bead"
radius = 0.0015
[container]
kind = "tumbler"
shape = "circle"
diameter_d = 10
length_d = 3
rpm = 30.0
[fill]
level = 0.5
arrangement = "left_right"
[time]
dt = 1.0e-5
settle = 0.0
duration = 0.01
stats_interval = 0.001
"""


@pytest.fixture
def scenario(tmp_path):
    path = tmp_path / "py_drum.toml"
    path.write_text(DRUM)
    return kiln.Scenario.load(path)


def test_keys_are_set_checked_and_written_back(scenario):
    scenario.set("container.rpm", 10).set("material.bead.friction", 0.5)
    scenario.set("fill.arrangement", "mixed")
    text = scenario.to_toml()
    assert "rpm = 10" in text and "friction = 0.5" in text and '"mixed"' in text
    assert scenario.sets == [
        "container.rpm = 10",
        "material.bead.friction = 0.5",
        'fill.arrangement = "mixed"',
    ]
    with pytest.raises(ValueError, match="friction"):
        scenario.set("material.bead.friction", -1.0)
    # A refused value changes nothing.
    assert "friction = 0.5" in scenario.to_toml()
    with pytest.raises(ValueError, match="colour"):
        scenario.set("container.colour", 3)
    with pytest.raises(TypeError):
        scenario.set("container.rpm", object())
    with pytest.raises(ValueError, match="rpm"):
        scenario.set("container.rpm", {"a": 1})
    # Keys that only make sense together: an image at 0.009 s outlives a run cut to 0.005 s
    # set alone, and not set with it.
    scenario.set("output.image", [{"name": "late", "at": [0.009]}])
    with pytest.raises(ValueError, match="within the run"):
        scenario.set("time.duration", 0.005)
    scenario.update({"time.duration": 0.005, "output.image": []})
    assert "duration = 0.005" in scenario.to_toml()


def test_a_missing_file_is_an_error_naming_it(tmp_path):
    with pytest.raises(ValueError, match="nowhere.toml"):
        kiln.Scenario.load(tmp_path / "nowhere.toml")


def test_a_simulation_hands_out_its_arrays(scenario):
    sim = kiln.Simulation(scenario)
    n = sim.particles
    assert n > 50 and sim.step == 0
    x0 = sim.positions()
    sim.advance(3000)
    assert sim.step == 3000 and math.isclose(sim.time, 3000 * 1e-5)
    x = sim.positions()
    assert x.shape == (n, 3) and x.dtype == np.float64 and np.isfinite(x).all()
    assert not np.array_equal(x, x0), "the bed moved under gravity"
    for a in (sim.velocities(), sim.spins()):
        assert a.shape == (n, 3) and np.isfinite(a).all()
    q = sim.orientations()
    assert q.shape == (n, 4) and np.allclose(np.linalg.norm(q, axis=1), 1.0)
    species = sim.species()
    assert species.shape == (n,) and set(np.unique(species)) == {0, 1}
    assert sim.species_names == ["small", "large"]
    radii = sim.radii()
    assert np.allclose(radii[species == 0], 0.001) and np.allclose(radii[species == 1], 0.0015)
    stats = sim.stats()
    assert stats["step"] == 3000 and stats["contacts"] > 0
    with pytest.raises(ValueError, match="no \\[heat\\]"):
        sim.temperatures()
    # Copies: changing one changes nothing on the GPU.
    x[:] = 0.0
    assert np.isfinite(sim.positions()).all() and sim.positions().any()


def test_a_run_and_a_stepped_simulation_end_on_the_same_state(scenario, tmp_path):
    out = tmp_path / "run"
    summary = kiln.run(scenario, out=out, progress=False)
    assert summary["complete"] and summary["steps"] == 1000
    assert summary == kiln.read_summary(out)
    assert (out / "stats.csv").exists() and (out / "state.json").exists()

    sim = kiln.Simulation(scenario)
    sim.advance(1000)
    ran = kiln.Simulation(scenario, state=out / "state.json")
    assert ran.step == 1000
    assert np.array_equal(sim.positions(), ran.positions())
    assert np.array_equal(sim.velocities(), ran.velocities())

    # A state written from Python reads back whole, and `kiln run` resumes from it.
    saved = tmp_path / "at1000.json"
    sim.write_state(saved)
    back = kiln.Simulation(scenario, state=saved)
    assert np.array_equal(back.positions(), sim.positions())
    state = json.loads(saved.read_text().rsplit(',"checksum"', 1)[0] + "}")
    assert state["state"]["step"] == 1000


def test_heated_scenes_give_temperatures(tmp_path):
    path = tmp_path / "hot.toml"
    path.write_text(
        DRUM.replace('damping = 5.0e-5', 'damping = 5.0e-5\nconductivity = 1.0\nheat_capacity = 800.0')
        + "[heat]\nwall_temperature = 400.0\ninitial_temperature = 300.0\n"
    )
    sim = kiln.Simulation(kiln.Scenario.load(path))
    sim.advance(200)
    t = sim.temperatures()
    assert t.shape == (sim.particles,) and (t >= 300.0).all() and (t <= 400.0).all()
    assert sim.stats()["mean_temperature_K"] >= 300.0


def test_the_key_reference_is_kilns():
    assert "## [[material]]" in kiln.keys() and "`young`" in kiln.keys()
    assert "lavapipe" in kiln.adapter().lower() or kiln.adapter()


def test_meshio_reads_a_vtu_frame(scenario, tmp_path):
    import meshio

    text = DRUM + '\n[[output.vtk]]\nname = "bed"\nat = [0.01]\nformat = "vtu"\n'
    path = tmp_path / "vtu.toml"
    path.write_text(text)
    out = tmp_path / "vtu"
    kiln.run(kiln.Scenario.load(path), out=out, progress=False)
    frame = meshio.read(out / "bed_00001000.vtu")
    ran = kiln.Simulation(scenario, state=out / "state.json")
    assert frame.points.shape == (ran.particles, 3)
    assert np.array_equal(frame.points, ran.positions())
    assert np.array_equal(frame.point_data["radius"], ran.radii())
    assert "bed_00001000.vtu" in (out / "bed.pvd").read_text()


def test_the_summary_is_what_kiln_run_writes(scenario, tmp_path):
    import os
    import subprocess

    binary = os.environ.get("KILN") or os.path.join(
        os.path.dirname(__file__), "..", "..", "target", "release", "kiln"
    )
    if not os.path.exists(binary):
        pytest.fail(f"no kiln binary at {binary} (cargo build --release, or KILN=...)")
    scenario.set("container.rpm", 60)
    from_python = kiln.run(scenario, out=tmp_path / "py", progress=False)
    subprocess.run(
        [binary, "run", str(tmp_path / "py_drum.toml"),
         "--set", "container.rpm=60", "--quiet", "--output", str(tmp_path / "cli")],
        check=True,
        capture_output=True,
    )
    from_cli = kiln.read_summary(tmp_path / "cli")
    assert from_python["asymptotic_is"] is not None
    for key in ("asymptotic_is", "k_mix", "steps", "particles", "complete"):
        assert from_python[key] == from_cli[key], key
