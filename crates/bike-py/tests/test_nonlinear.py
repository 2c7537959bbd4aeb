"""The nonlinear model from Python: Basu-Mandal Table 1, static forces, linearization."""

import json
import math
import pathlib
import subprocess

import numpy as np
import pytest

import bikedyn
from bikedyn import Bicycle

ROOT = pathlib.Path(__file__).resolve().parents[3]
KEYS = ["x", "y", "z", "theta", "psi", "phi", "psi_f", "beta_r", "beta_f"]


@pytest.fixture(scope="module")
def table1():
    data = json.loads((ROOT / "tests" / "data" / "basu-mandal-2007.json").read_text())
    return data["table1"]


def test_basu_mandal_table_1(table1):
    bike = Bicycle.benchmark()
    p = bike.parameters
    q_bm = [table1["q"][k] for k in KEYS]
    qd_bm = [table1["q_dot"][k] for k in KEYS]
    qdd_bm = np.array([table1["q_ddot"][k] for k in KEYS])
    q, u, _ = bikedyn.from_basu_mandal(q_bm, qd_bm, lam=p["lam"], rR=p["rR"])
    assert abs(bike.pitch(q[3], q[5]) - q[4]) < 1e-11
    for method in ["newton-euler", "lagrange"]:
        a = bike.accelerations((q, u), method=method)
        _, _, ours = bikedyn.to_basu_mandal(a["q"], a["u"], a["udot"], lam=p["lam"], rR=p["rR"])
        np.testing.assert_allclose(ours, qdd_bm, rtol=1e-11, atol=0)


def test_static_normal_forces(meijaard2007):
    ref = meijaard2007["static_normal_forces_upright"]
    f = Bicycle.benchmark().contact_forces({})
    assert abs(-f["rear"][2] - ref["rear_N"]) < 1e-9 * ref["rear_N"]
    assert abs(-f["front"][2] - ref["front_N"]) < 1e-9 * ref["front_N"]


def test_linearization_equals_canonical_and_cli(bike_bin):
    bike = Bicycle.benchmark()
    canonical = bike.canonical()
    for method in ["newton-euler", "lagrange"]:
        lin = bike.linearize(3.0, method=method)
        for key in ["M", "C1", "K0", "K2"]:
            np.testing.assert_allclose(lin[key], canonical[key], rtol=1e-10, atol=1e-12)
        a, _ = bike.state_space(3.0)
        np.testing.assert_allclose(lin["A"], a, rtol=1e-10, atol=1e-10)
    rev = bike.linearize(2.0, handlebar="reversed")
    out = subprocess.run(
        [str(bike_bin), "linearize", "--speed", "2", "--handlebar", "reversed", "--format", "json"],
        check=True, capture_output=True, text=True,
    ).stdout
    cli = json.loads(out)
    np.testing.assert_array_equal(rev["A"], np.array(cli["A"]))
    assert rev["pitch"] == cli["pitch"]


def test_accelerations_match_the_cli(bike_bin):
    bike = Bicycle.benchmark()
    a = bike.accelerations(
        {"lean": 0.3, "steer": -0.2, "lean_rate": 0.5, "rear_wheel_rate": -12.0}, torques=(-1.0, 2.0)
    )
    out = subprocess.run(
        [str(bike_bin), "accel", "--lean", "0.3", "--steer", "-0.2", "--lean-rate", "0.5",
         "--rear-wheel-rate", "-12", "--lean-torque", "-1", "--steer-torque", "2", "--format", "json"],
        check=True, capture_output=True, text=True,
    ).stdout
    cli = json.loads(out)
    for key in ["pitch", "lean_acceleration", "steer_acceleration", "rear_wheel_acceleration",
                "yaw_rate", "energy"]:
        assert a[key] == cli[key], key
    np.testing.assert_array_equal(a["contact_forces"]["rear"], cli["contact_forces"]["rear"])


def test_state_and_conversions_round_trip():
    bike = Bicycle.benchmark()
    q, u = bike.state(lean=0.2, steer=0.1, steer_rate=0.3, rear_wheel_rate=-8.0)
    lam = bike.parameters["lam"]
    m = bikedyn.to_moore(q, u, lam=lam)
    back = bikedyn.from_moore(*m, lam=lam)
    np.testing.assert_allclose(back[0], q, atol=1e-15)
    np.testing.assert_allclose(back[1], u, atol=1e-15)
    assert m[0][4] == pytest.approx(q[4] + lam)


def test_bad_states_raise_value_errors():
    bike = Bicycle.benchmark()
    with pytest.raises(bikedyn.StateError, match="no contact configuration"):
        bike.accelerations({"lean": 1.7})
    with pytest.raises(ValueError, match="lean_rate"):
        bike.accelerations({"lean_rate": math.nan})
    with pytest.raises(ValueError, match="unknown state key"):
        bike.accelerations({"speed": 3.0})
    q, u = bike.state(lean=0.2, rear_wheel_rate=-8.0)
    u = u.copy()
    u[2] += 1.0
    with pytest.raises(bikedyn.StateError, match="rolling constraints"):
        bike.accelerations((q, u))
    with pytest.raises(ValueError, match="method"):
        bike.accelerations({}, method="kane")
    with pytest.raises(ValueError, match="handlebar"):
        bike.linearize(1.0, handlebar="sideways")
    with pytest.raises(TypeError):
        bike.accelerations([1, 2, 3])


def test_simulate_matches_the_cli(bike_bin):
    bike = Bicycle.benchmark()
    run = bike.simulate(4.6, lean_rate=0.5, duration=3.0, steer_torque="pulse:0.5:0.2:1.0")
    out = subprocess.run(
        [str(bike_bin), "sim", "--speed", "4.6", "--lean-rate", "0.5", "--duration", "3",
         "--steer-torque", "pulse:0.5:0.2:1.0", "--format", "json"],
        check=True, capture_output=True, text=True,
    ).stdout
    cli = json.loads(out)
    assert run["end_reason"] == cli["end_reason"] == "end_time"
    assert run["q"][-1, 3] == cli["final"]["lean"]
    assert run["steps"] == cli["steps"]
    assert run["inputs"][60, 1] == 1.0 and run["inputs"][100, 1] == 0.0


def test_simulate_bad_options():
    bike = Bicycle.benchmark()
    with pytest.raises(ValueError, match="torque signal"):
        bike.simulate(4.0, steer_torque="wobble")
    with pytest.raises(ValueError, match="duration"):
        bike.simulate(4.0, duration=-1.0)
    with pytest.raises(bikedyn.StateError):
        bike.simulate(4.0, lean=2.0)
