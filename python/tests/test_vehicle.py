"""fathom.Vehicle: the registry, MSS agreement of the vectorised xdot, trim, linearization."""

import csv

import numpy as np
import pytest

import fathom


def reference_rows(path, states, commands):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    x = np.array([[float(r[s]) for s in states] for r in rows])
    u = np.array([[float(r[c]) for c in commands] for r in rows])
    cur = np.array([[float(r["Vc"]), float(r["betaVc"]), float(r["w_c"])] for r in rows])
    xdot = np.array([[float(r["xdot_" + s]) for s in states] for r in rows])
    return x, u, cur, xdot


def test_registry_lists_every_vehicle():
    names = [n for n, _ in fathom.vehicle_names()]
    assert names == ["nps-auv2", "remus100", "otter", "file"]
    for n in names:
        v = fathom.Vehicle(n)
        assert v.name == n
        assert len(v.state_names) >= 12 and v.state_names[:6] == ["u", "v", "w", "p", "q", "r"]


@pytest.mark.parametrize("name", ["remus100", "nps-auv2"])
def test_xdot_rows_equal_mss(root, name):
    """The (N, n) call reproduces MSS (Octave) row by row, as the Rust reference tests do."""
    v = fathom.Vehicle(name)
    ref = {"remus100": "remus100_xdot.csv", "nps-auv2": "npsauv_xdot.csv"}[name]
    with open(root / "tests" / "reference" / ref) as f:
        header = f.readline().strip().split(",")
    states = [s for s in v.state_names if s in header]
    assert states == v.state_names, "the reference names every state"
    x, u, cur, expected = reference_rows(root / "tests" / "reference" / ref, states, v.command_names)
    got = v.xdot(x, u, current=cur)
    assert got.shape == x.shape
    scale = np.maximum(1.0, np.abs(expected))
    assert np.max(np.abs(got - expected) / scale) < 1e-9
    # Row by row gives the same numbers, bit for bit.
    for i in range(0, len(x), 97):
        assert np.array_equal(v.xdot(x[i], u[i], current=cur[i]), got[i])


def test_xdot_broadcasts_one_command_and_checks_shapes():
    v = fathom.Vehicle("remus100")
    t = v.trim(1.5)
    x = np.tile(t["x"], (5, 1))
    assert np.array_equal(v.xdot(x, t["u"]), np.tile(v.xdot(t["x"], t["u"]), (5, 1)))
    with pytest.raises(ValueError, match=r"x must have shape \(12,\) or \(N, 12\), got \[3\]"):
        v.xdot(np.zeros(3), t["u"])
    with pytest.raises(ValueError, match=r"u has 2 rows for 5 states"):
        v.xdot(x, np.zeros((2, 3)))
    with pytest.raises(ValueError, match="row 1"):
        bad = x.copy()
        bad[1, 0] = np.nan
        v.xdot(bad, t["u"])


def test_trim_is_an_equilibrium_and_linearize_matches_it():
    v = fathom.Vehicle("nps-auv2")
    t = v.trim(1.2)
    xdot = v.xdot(t["x"], t["u"])
    assert np.max(np.abs(xdot[[0, 1, 2, 3, 4, 5]])) < 1e-8
    assert abs(xdot[6] - 1.2) < 1e-9  # x_dot = u straight ahead
    lin = v.linearize(1.2)
    assert lin["A"].shape == (12, 12) and lin["B"].shape == (12, len(lin["inputs"]))
    s = lin["steering"]
    assert s["states"] == ["v", "r", "psi"] and s["output"] == "psi"
    # The steering block is the A sub-block at the states' indices.
    idx = [lin["states"].index(n) for n in s["states"]]
    assert np.array_equal(s["A"], lin["A"][np.ix_(idx, idx)])
    assert lin["paper"] is not None and lin["paper"]["diving"]["states"] == ["q", "theta", "z"]
    assert fathom.Vehicle("otter").linearize(1.0)["diving"] is None


def test_parameters_by_scene_name_with_the_scene_checks():
    heavy = fathom.Vehicle("nps-auv2", weight=54468.0)
    assert heavy.params["weight"] == 54468.0
    assert heavy.trim(1.2)["theta"] > 0.05  # nose up to carry the extra weight
    with pytest.raises(ValueError, match="has no parameter `Z_ww`"):
        fathom.Vehicle("remus100", Z_ww=1.0)
    with pytest.raises(ValueError, match="no vehicle `nps-auv3`"):
        fathom.Vehicle("nps-auv3")
    with pytest.raises(ValueError, match="physics"):
        fathom.Vehicle("remus100", physics="exact")
    assert fathom.Vehicle("remus100", physics="corrected").name == "remus100"


def test_file_vehicle_from_its_file(root, tmp_path):
    shipped = root / "vehicles" / "bluerov2_heavy.toml"
    v = fathom.Vehicle("file", file=shipped)
    assert np.array_equal(v.mass_matrix(), fathom.Vehicle("file").mass_matrix())
    text = shipped.read_text()
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace("[rigid_body]", "[rigid_bdy]", 1))
    with pytest.raises(fathom.SceneError) as e:
        fathom.Vehicle("file", file=bad)
    assert e.value.path == str(bad) and e.value.line is not None
    assert str(e.value).startswith(f"{bad}:{e.value.line}:")
    with pytest.raises(ValueError, match="file= is for the \"file\" vehicle"):
        fathom.Vehicle("remus100", file=root / "vehicles" / "bluerov2_heavy.toml")
