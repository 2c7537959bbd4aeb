"""Hands-free steady circular motions from Python: Basu-Mandal et al. (2007) Table 2 and 3,
the family structure, agreement with the CLI, and MCAP output read back with the mcap
package."""

import json
import math
import pathlib
import subprocess

import numpy as np
import pytest

import bikedyn
from bikedyn import Bicycle

ROOT = pathlib.Path(__file__).resolve().parents[3]


@pytest.fixture(scope="module")
def bm():
    return json.loads((ROOT / "tests" / "data" / "basu-mandal-2007.json").read_text())


@pytest.fixture(scope="module")
def families():
    return Bicycle.benchmark().circular_families()


def ours(row):
    """A Table 2 row in our coordinates (lean, steer positive right; z down)."""
    return (
        math.pi / 2 - row["roll_psi"],
        -row["steer_psi_f"],
        -row["rear_wheel_rate_beta_r_dot"],
        -row["R"],
    )


def test_table_2_and_3_from_the_radius(bm):
    bike = Bicycle.benchmark()
    eig = {r["no"]: r["eigenvalues"] for r in bm["table3"]["rows"]}
    for row in bm["table2"]["rows"]:
        lean, steer, rate, radius = ours(row)
        t = bike.steady_turn(radius, lean_guess=round(lean, 1), steer_guess=round(steer, 1))
        # Printed to 10 decimals.
        assert abs(t["lean"] - lean) < 1e-9
        assert abs(t["steer"] - steer) < 1e-9
        assert abs(t["rear_wheel_rate"] - rate) < 1e-9
        assert abs(t["lean_torque"]) < 1e-9 and abs(t["steer_torque"]) < 1e-9
        published = [complex(re, im) for re, im in eig[row["no"]]]
        got = [complex(x) for x in t["eigenvalues"]]
        # Printed to 9 decimals: each published eigenvalue has one of ours within 1e-7.
        assert max(min(abs(a - b) for b in got) for a in published) < 1e-7
        assert t["stable"] == (row["no"] in (6, 7))


def test_families_of_the_benchmark(families):
    assert [f["label"] for f in families] == ["B-A", "C-E", "F-K"]
    assert [[e["reason"] for e in f["ends"]] for f in families] == [
        ["capsize-bifurcation", "static-equilibrium"],
        ["capsize-bifurcation", "flat-limit"],
        ["flat-limit", "infinite-speed"],
    ]
    for f in families:
        p = f["points"]
        n = len(p["lean"])
        assert n >= 500
        assert p["eigenvalues"].shape == (n, 4) and p["stable"].dtype == bool
        assert np.max(np.abs(p["steer_torque"])) < 1e-9
        assert np.max(np.abs(p["lean_torque"])) < 1e-9
        # Stable turns only with the handlebar reversed (Figure 7).
        stable_steer = p["steer"][p["stable"]]
        assert np.all(np.abs(stable_steer) > math.pi / 2)
    # B and C speeds are the capsize speeds of straight running.
    assert abs(families[0]["ends"][0]["speed"] - 6.0243) < 5e-5
    assert abs(families[1]["ends"][0]["speed"] - 7.9008) < 5e-5


def test_zero_gravity_point_k(bm):
    k = bm["special_points"]["K_high_speed_limit"]
    t = Bicycle.benchmark().steady_turn(zero_gravity=True, speed=2.0)
    assert abs(t["lean"] - (math.pi / 2 - float(k["psi"]))) < 1e-9
    assert abs(t["steer"] + float(k["psi_f"])) < 1e-9
    assert abs(t["radius_rear_wheel_centre"] + float(k["R"])) < 1e-9
    assert abs(t["speed"] - 2.0) < 1e-12


def test_steer_torque_map_and_its_hands_free_zero(bm):
    bike = Bicycle.benchmark()
    lean, steer, _, radius = ours(bm["table2"]["rows"][1])
    free = bike.steady_turn(radius, lean_guess=lean, steer_guess=steer)
    m = bike.steer_torque_map([free["speed"]], [free["radius_rear_wheel_centre"], 5.0])
    assert m["found"].all()
    # The held turn at a hands-free motion's speed and radius needs no steer torque.
    assert abs(m["steer_torque"][0, 0]) < 1e-9
    assert abs(m["lean"][0, 0] - free["lean"]) < 1e-9
    assert abs(m["steer_torque"][0, 1]) > 1e-3


def test_python_matches_the_cli(bike_bin):
    out = subprocess.run(
        [str(bike_bin), "turns", "solve", "--radius", "13.8724247186", "--lean-guess", "0.4",
         "--steer-guess", "-3.1", "--format", "json"],
        check=True, capture_output=True, text=True,
    ).stdout
    cli = json.loads(out)
    py = Bicycle.benchmark().steady_turn(13.8724247186, lean_guess=0.4, steer_guess=-3.1)
    for key in ["lean", "steer", "pitch", "rear_wheel_rate", "yaw_rate", "speed"]:
        assert cli[key] == py[key], key
    assert [complex(*p) for p in cli["eigenvalues"]] == list(py["eigenvalues"])


def test_bad_input_raises_value_errors():
    bike = Bicycle.benchmark()
    with pytest.raises(bikedyn.InputError):
        bike.steady_turn()
    with pytest.raises(ValueError):
        bike.steady_turn(0.0)
    with pytest.raises(ValueError):
        bike.steady_turn(float("nan"), lean_guess=0.1)
    with pytest.raises(ValueError):
        bike.steady_turn(5.0, handlebar="sideways")
    with pytest.raises(ValueError):
        bike.steer_torque_map([-1.0], [5.0])
    with pytest.raises(ValueError):
        bike.circular_families(max_step=0.0)


def test_families_mcap_reads_back(bike_bin, tmp_path):
    from mcap.reader import make_reader

    path = tmp_path / "turns.mcap"
    subprocess.run(
        [str(bike_bin), "turns", "families", "--output", str(path)],
        check=True, capture_output=True,
    )
    assert [p.name for p in tmp_path.iterdir()] == ["turns.mcap"]
    counts = {}
    with path.open("rb") as f:
        reader = make_reader(f)
        for schema, channel, message in reader.iter_messages():
            assert schema.encoding == "jsonschema" and channel.message_encoding == "json"
            json.loads(schema.data)
            body = json.loads(message.data)
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
            if channel.topic == "/steady/families":
                assert {"label", "handlebar", "ends", "special_points"} <= set(body)
            else:
                assert {"family", "index", "lean", "steer", "speed", "eigenvalues"} <= set(body)
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
    assert counts["/steady/families"] == 3
    assert counts["/steady/points"] >= 1500
    assert "parameters" in meta["bike"] and "version" in meta["bike"]
