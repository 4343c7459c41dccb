"""fathom.run and fathom.Sim: the same run as `fathom run`, bit for bit; errors as the CLI's."""

import csv
import subprocess

import numpy as np
import pytest

import fathom


def read_csv(path):
    """The CSV's columns as float arrays (empty cells NaN), and the controller column."""
    with open(path) as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    cols = {}
    for j, name in enumerate(header):
        if name == "controller":
            cols[name] = np.array([r[j] for r in body], dtype=str)
        else:
            cols[name] = np.array([float(r[j]) if r[j] else np.nan for r in body])
    return cols


def cli_run(fathom_bin, root, scene, tmp_path, *extra):
    out = tmp_path / "run.csv"
    subprocess.run(
        [str(fathom_bin), "run", str(scene), "--csv", str(out), "-o", str(tmp_path / "r.rrd"),
         "--metrics", str(tmp_path / "m.json"), "--quiet", *extra],
        cwd=root, check=True,
    )
    return read_csv(out)


def assert_same_columns(got, expected):
    assert list(got) == list(expected)
    for name, col in expected.items():
        if name == "controller":
            assert np.array_equal(got[name], col)
        else:
            assert np.array_equal(got[name], col, equal_nan=True), name


@pytest.mark.parametrize(
    "scene", ["scenes/demo.toml", "scenes/missions/otter_heading.toml",
              "scenes/paper/steering_nominal.toml", "scenes/missions/bluerov2_landing.toml"])
def test_run_equals_the_cli_bit_for_bit(fathom_bin, root, tmp_path, scene):
    expected = cli_run(fathom_bin, root, root / scene, tmp_path, "--duration", "30")
    result = fathom.run(root / scene, duration=30)
    if "landing" in scene:  # a responding world: the contact wrench is a column too
        assert np.min(result.signals["contact_Z"]) < -100.0
    assert result.ok and result.metrics["complete"]
    assert_same_columns(result.signals, expected)
    import json
    with open(tmp_path / "m.json") as f:
        assert result.metrics == json.load(f)


def test_sim_left_alone_is_the_cli_run(fathom_bin, root, tmp_path):
    """Stepped from Python with nothing overridden, a Sim is `fathom run`'s first set."""
    scene = root / "scenes" / "missions" / "remus100_heading_depth.toml"
    expected = cli_run(fathom_bin, root, scene, tmp_path, "--duration", "20")
    first = expected["controller"] == expected["controller"][0]
    sim = fathom.Sim(scene, duration=20)
    n = 0
    while not sim.done:
        sim.step()
        n += 1
    assert n == sim.total_steps and sim.t == 20.0
    got = sim.signals
    for name, col in expected.items():
        if name != "controller":
            assert np.array_equal(got[name], col[first], equal_nan=True), name
    # In blocks of steps, the same again.
    block = fathom.Sim(scene, duration=20)
    while not block.done:
        block.step(steps=7)
    for name, col in got.items():
        assert np.array_equal(block.signals[name], col, equal_nan=True)


def test_sim_with_a_changed_initial_state_is_the_cli_run_of_the_edited_scene(
        fathom_bin, root, tmp_path):
    """`reset(initial=...)` and `duration=` change the plan, not a copy of the scene: the run
    equals `fathom run` of the scene file edited the same way, bit for bit."""
    text = (root / "scenes" / "demo.toml").read_text()
    edited = text.replace("initial = { z = 10.0 }", "initial = { z = 12.0, psi_deg = 20.0 }")
    assert edited != text
    path = tmp_path / "edited.toml"
    path.write_text(edited)
    expected = cli_run(fathom_bin, root, path, tmp_path, "--duration", "15")
    first = expected["controller"] == expected["controller"][0]
    sim = fathom.Sim(root / "scenes" / "demo.toml", duration=15)
    sim.reset(initial={"psi_deg": 20.0, "z": 12.0})
    assert sim.initial == {"z": 12.0, "psi_deg": 20.0}
    while not sim.done:
        sim.step(steps=100)
    for name, col in expected.items():
        if name != "controller":
            assert np.array_equal(sim.signals[name], col[first], equal_nan=True), name


def test_driving_a_fin_and_a_command(root):
    scene = root / "scenes" / "demo.toml"
    sim = fathom.Sim(scene, drive=["steering"])
    assert "steering" in sim.channels and "n_com_rpm" in sim.channels
    assert sim.limit("steering") == pytest.approx(np.deg2rad(20.0))
    for _ in range(500):
        sim.step([0.1])  # rudder to port for 5 s
    assert sim.observation()["steering_u"] == pytest.approx(0.1)
    assert sim.state[sim.state_names.index("psi")] < -0.05  # MSS: +delta_r turns to port
    with pytest.raises(ValueError, match=r"commands must have shape \(1,\)"):
        sim.step([0.1, 0.2])
    with pytest.raises(ValueError, match="no channel `rudder`"):
        sim.step({"rudder": 0.1})
    sim.reset()
    assert sim.t == 0.0 and len(sim.signals["t"]) == 0


def test_reset_initial_and_seed(root):
    sim = fathom.Sim(root / "scenes" / "demo.toml")
    assert sim.initial == {"z": 10.0}
    sim.reset(initial={"psi_deg": 20.0, "z": 12.0})
    obs = sim.observation()
    assert obs["vehicle_psi"] == pytest.approx(np.deg2rad(20.0))
    assert obs["vehicle_z"] == 12.0
    with pytest.raises(ValueError, match="no initial-state key `depth`"):
        sim.reset(initial={"depth": 3.0})
    with pytest.raises(ValueError, match="must be finite"):
        sim.reset(initial={"z": float("nan")})


def test_seeded_scene_draws_follow_the_seed(root):
    """A scene with random draws (a sweep's uncertainty) differs across seeds, not within."""
    text = (root / "scenes" / "demo.toml").read_text().replace(
        "[output]", "[environment]\nuncertainty = { percent = 20.0, pattern = \"random\", seed = 1 }\n\n[output]")

    def final_psi(seed):
        return fathom.run(text, duration=15, seed=seed).signals["vehicle_psi"][-1]

    assert final_psi(3) == final_psi(3)
    assert final_psi(3) != final_psi(4)


def test_scene_errors_are_the_clis(fathom_bin, root, tmp_path):
    scene = tmp_path / "typo.toml"
    text = (root / "scenes" / "demo.toml").read_text().replace("control_period", "control_perod")
    scene.write_text(text)
    with pytest.raises(fathom.SceneError) as e:
        fathom.run(scene)
    assert isinstance(e.value, ValueError)
    line = next(i for i, l in enumerate(text.splitlines(), 1) if "control_perod" in l)
    assert e.value.line == line and str(e.value).startswith(f"{scene}:{line}:")
    cli = subprocess.run([str(fathom_bin), "run", str(scene)], capture_output=True, text=True)
    assert cli.returncode == 2
    assert str(e.value) in cli.stderr
    # A scene whose controller cannot be designed: located like the CLI's too.
    bad = text.replace("control_perod", "control_period").replace("tau = 0.25", "tau = -1.0", 1)
    with pytest.raises(fathom.SceneError, match=r"tau"):
        fathom.Sim(bad)
    with pytest.raises(fathom.SceneError, match="cannot read the scene file"):
        fathom.run(tmp_path / "missing.toml")


def test_recording_written_whole(root, tmp_path):
    rrd = tmp_path / "out" / "demo.rrd"
    result = fathom.run(root / "scenes" / "demo.toml", duration=5, recording=rrd)
    assert result.recording == str(rrd) and rrd.stat().st_size > 10_000
    assert not list(rrd.parent.glob("*.tmp"))


def test_to_pandas(root):
    pd = pytest.importorskip("pandas")
    df = fathom.run(root / "scenes" / "demo.toml", duration=2).to_pandas()
    assert isinstance(df, pd.DataFrame) and df["t"].iloc[-1] == 2.0
