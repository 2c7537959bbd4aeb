"""Bicycle.basin and Bicycle.disturbance_tolerance: the arrays, the CLI's JSON, the mirror
symmetry, and a basin split over a Dask LocalCluster equal to one process's."""

import json
import subprocess

import numpy as np
import pytest
from dask.distributed import Client, LocalCluster

import bikedyn
from bikedyn import Bicycle

BIKE = Bicycle.benchmark()


def test_basin_arrays_match_the_cli(bike_bin):
    lean = np.radians([-4.0, 0.0, 4.0])
    rate = np.array([-2.0, -1.0, 0.0, 1.0, 2.0])
    b = BIKE.basin(5.0, {"lean": lean, "lean_rate": rate}, rays=8, bisections=6)
    assert b["vary"] == ["lean", "lean_rate"] and b["values"].shape == (15, 2)
    assert b["recovered"].dtype == bool and len(b["end_reason"]) == 15
    assert b["boundary"].shape == b["boundary_inside"].shape == b["boundary_outside"].shape
    out = subprocess.run(
        [str(bike_bin), "basin", "--speed", "5", "--vary", "lean=-4deg:4deg:4deg",
         "--vary", "lean_rate=-2:2:1", "--format", "json"],
        capture_output=True, text=True, check=True,
    )
    cli = json.loads(out.stdout)
    np.testing.assert_allclose(b["values"], [p["values"] for p in cli["points"]], rtol=0, atol=1e-15)
    assert list(b["recovered"]) == [p["recovered"] for p in cli["points"]]
    assert b["end_reason"] == [p["end_reason"] for p in cli["points"]]
    np.testing.assert_array_equal(b["end_time"], [p["end_time"] for p in cli["points"]])


def test_mirror_symmetry_of_the_basin():
    b = BIKE.basin(5.5, {"steer": [-0.05, 0.0, 0.05], "steer_rate": [-3.0, 0.0, 3.0]}, rays=0)
    assert b["end_reason"] == b["end_reason"][::-1]
    np.testing.assert_allclose(b["end_time"], b["end_time"][::-1], atol=0.06)


def test_disturbance_tolerance_agrees_with_the_basin_boundary():
    t = BIKE.disturbance_tolerance([5.0], max_value=3.0, bisections=10)
    b = BIKE.basin(5.0, {"lean_rate": np.linspace(-3, 3, 13)}, bisections=10)
    positive = b["boundary"][b["boundary"][:, 0] > 0, 0]
    assert t["tolerance"][0] <= positive[0] + 3 / 1024 and positive[0] <= t["fails_at"][0] + 3 / 1024
    # The largest recovering push is back within the recovery tolerance (0.01) at the end of
    # a plain 20 s run.
    run = BIKE.simulate(5.0, lean_rate=float(t["tolerance"][0]), duration=20.0, rate=20.0)
    assert np.abs(run.q[-20:, [3, 5]]).max() < 1e-2 and np.abs(run.u[-20:, [3, 5]]).max() < 1e-2


def test_bad_basin_arguments():
    with pytest.raises(bikedyn.InputError, match="`vary`"):
        BIKE.basin(5.0, {"lean_angle": [0.0]})
    with pytest.raises(bikedyn.InputError, match="increase"):
        BIKE.basin(5.0, {"lean": [0.1, 0.0]})
    with pytest.raises(bikedyn.InputError, match="`rays`"):
        BIKE.basin(5.0, {"lean": [0.0]}, rays=-1)
    with pytest.raises(bikedyn.InputError, match="`perturbation`"):
        BIKE.disturbance_tolerance([5.0], perturbation="yaw")
    with pytest.raises(bikedyn.ParameterError):
        Bicycle.preset("two-mass-skate").basin(5.0, {"lean": [0.0]})


def test_a_basin_split_over_dask_workers_equals_one_process():
    lean = np.radians(np.linspace(-6, 6, 5))
    rate = np.linspace(-1.5, 1.5, 4)
    whole = BIKE.basin(5.0, {"lean": lean, "lean_rate": rate}, rays=0)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        parts = client.gather(client.map(
            lambda chunk: BIKE.basin(5.0, {"lean": chunk, "lean_rate": rate}, rays=0),
            np.array_split(lean, 2),
        ))
    np.testing.assert_array_equal(np.concatenate([p["values"] for p in parts]), whole["values"])
    np.testing.assert_array_equal(np.concatenate([p["end_time"] for p in parts]), whole["end_time"])
    assert sum((p["end_reason"] for p in parts), []) == whole["end_reason"]


def test_periodic_orbits_match_the_cli_and_the_simulator(bike_bin):
    o = BIKE.periodic_orbits(max_orbits=3, step=0.05)
    out = subprocess.run(
        [str(bike_bin), "orbits", "--max-orbits", "3", "--step", "0.05", "--format", "json"],
        capture_output=True, text=True, check=True,
    )
    cli = json.loads(out.stdout)
    assert cli["hopf"]["criticality"] == o["hopf"]["criticality"] == "supercritical"
    assert cli["hopf"]["first_lyapunov_coefficient"] == o["hopf"]["first_lyapunov_coefficient"]
    assert len(cli["orbits"]) == len(o["orbits"]) == 3
    for a, b in zip(o["orbits"], cli["orbits"]):
        assert a["period"] == b["period"] and a["state"] == b["state"]
        np.testing.assert_array_equal(a["floquet_multipliers"], [complex(*m) for m in b["floquet_multipliers"]])
    # One period of the simulator from an orbit's state returns to it.
    first = o["orbits"][1]
    s = first["state"]
    run = BIKE.simulate(s["speed"], lean=s["lean"], steer=s["steer"], lean_rate=s["lean_rate"],
                        steer_rate=s["steer_rate"], duration=first["period"], rate=1.0,
                        rtol=1e-12, atol=1e-12, contact_forces=False)
    np.testing.assert_allclose(run.q[-1, [3, 5]], [s["lean"], s["steer"]], atol=1e-8)
    np.testing.assert_allclose(run.u[-1, [3, 5]], [s["lean_rate"], s["steer_rate"]], atol=1e-8)
    assert first["states"].shape == (40, 5) and first["time"][0] == 0.0
    with pytest.raises(bikedyn.InputError, match="`handlebar`"):
        BIKE.periodic_orbits(handlebar="up")
    with pytest.raises(bikedyn.InputError, match="`max_orbits`"):
        BIKE.periodic_orbits(max_orbits=-1)


def test_arclength_branches_match_the_cli(bike_bin):
    o = BIKE.periodic_orbits(max_orbits=14, continuation="arclength")
    out = subprocess.run(
        [str(bike_bin), "orbits", "--max-orbits", "14", "--continuation", "arclength", "--format", "json"],
        capture_output=True, text=True, check=True,
    )
    cli = json.loads(out.stdout)
    assert o["end"] == cli["end"] == "max-orbits"
    assert [a["period"] for a in o["orbits"]] == [b["period"] for b in cli["orbits"]]
    assert len(o["points"]) == len(cli["points"]) >= 1
    for a, b in zip(o["points"], cli["points"]):
        assert a["kind"] == b["kind"] and a["index"] == b["index"] and a["energy"] == b["energy"]
        assert a["multiplier"] == complex(*b["multiplier"])
        for key in ("mean_speed", "period", "lean_amplitude", "located"):
            assert a[key] == b[key]
        # Located between the two orbits it lies between, on the unit circle.
        assert a["located"] and abs(a["multiplier"] - 1) < 1e-2
        before, after = o["orbits"][a["index"] - 1], o["orbits"][a["index"]]
        assert min(before["period"], after["period"]) < a["period"] < max(before["period"], after["period"])
    # The loss of stability: the orbit before is stable, the one after is not.
    first = o["points"][0]
    assert first["kind"] == "cyclic-fold"
    assert o["orbits"][first["index"] - 1]["stable"] and not o["orbits"][first["index"]]["stable"]
    # Continuation in energy gives no points, and says how it ended: all found, or stopped
    # past the fold in energy near 3.48 m/s.
    levels = BIKE.periodic_orbits(max_orbits=2)
    assert levels["points"] == [] and levels["end"] == "max-orbits"
    short = BIKE.periodic_orbits(max_orbits=100)
    assert short["end"] == "no-convergence" and len(short["orbits"]) < 100


def test_the_adaptive_mesh_switch_matches_the_cli(bike_bin):
    """`adaptive_mesh=True` is `bike orbits --adaptive-mesh`: on a coarse mesh the adapted
    orbits differ from the equal-mesh ones (the mesh moved) and equal the CLI's."""
    args = dict(max_orbits=12, step=0.05, intervals=10)
    adapted = BIKE.periodic_orbits(adaptive_mesh=True, **args)
    equal = BIKE.periodic_orbits(**args)
    out = subprocess.run(
        [str(bike_bin), "orbits", "--max-orbits", "12", "--step", "0.05", "--intervals", "10",
         "--adaptive-mesh", "--format", "json"],
        capture_output=True, text=True, check=True,
    )
    cli = json.loads(out.stdout)
    assert [a["period"] for a in adapted["orbits"]] == [b["period"] for b in cli["orbits"]]
    moved = [a["time"] for a in adapted["orbits"]][-1]
    assert np.ptp(np.diff(moved)) > 1e-3 * moved[1]
    assert adapted["orbits"][-1]["period"] != equal["orbits"][-1]["period"]
    with pytest.raises(TypeError):
        BIKE.periodic_orbits(adaptive_mesh="yes")


def test_orbits_mcap_reads_back(bike_bin, tmp_path):
    """`bike orbits --output X.mcap`: the branch and the Hopf point as the JSON has them, and
    one period of the chosen orbits played one after another, each returning to its start
    with constant energy (the simulator's check of the collocation, as the file holds it)."""
    from mcap.reader import make_reader

    args = ["orbits", "--max-orbits", "6", "--step", "0.05"]
    cli = json.loads(subprocess.run([str(bike_bin), *args, "--format", "json"],
                                    capture_output=True, text=True, check=True).stdout)
    path = tmp_path / "orbits.mcap"
    subprocess.run([str(bike_bin), *args, "--mcap-orbits", "3", "--output", str(path)],
                   check=True, capture_output=True)
    assert [p.name for p in tmp_path.iterdir()] == ["orbits.mcap"]
    topics = {}
    with path.open("rb") as f:
        reader = make_reader(f)
        for schema, channel, message in reader.iter_messages():
            body = json.loads(message.data) if channel.message_encoding == "json" else None
            topics.setdefault(channel.topic, []).append((message.log_time, body))
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
    assert "parameters" in meta["bike"] and meta["bike"]["orbits"] == "6"
    [(_, hopf)] = topics["/orbits/hopf"]
    assert hopf["speed"] == cli["hopf"]["speed"] and hopf["criticality"] == "supercritical"
    branch = [b for _, b in topics["/orbits/branch"]]
    assert [b["period"] for b in branch] == [o["period"] for o in cli["orbits"]]
    assert [b["stable"] for b in branch] == [o["stable"] for o in cli["orbits"]]
    played = [b for _, b in topics["/orbits/orbit"]]
    assert [p["index"] for p in played] == [0, 3, 5]  # evenly spaced, first and last
    states = [b for _, b in topics["/bicycle/state"]]
    assert len(topics["/tf"]) == len(states) == len(topics["/bicycle/contact_forces"])
    assert len(topics["/scene"]) == 1
    times = [t for t, _ in topics["/bicycle/state"]]
    assert times == sorted(times)
    start = 0.0
    for p in played:
        assert p["start_time"] == pytest.approx(start, abs=1e-12)
        o = cli["orbits"][p["index"]]
        run = [s for s in states if s["orbit"] == p["index"]]
        assert len(run) == int(o["period"] * 100) + 2  # 100 Hz and the end of the period
        assert run[0]["time"] == pytest.approx(start, abs=1e-12) and run[0]["orbit_time"] == 0.0
        assert run[-1]["orbit_time"] == o["period"]
        for key in ["lean", "steer", "lean_rate", "steer_rate"]:
            assert run[0][key] == o["state"][key]
            assert abs(run[-1][key] - o["state"][key]) < 1e-8, key
        energy = np.array([s["energy"] for s in run])
        assert np.abs(energy - o["energy"]).max() < 1e-10 * o["energy"]
        start += o["period"] + 0.5
    # No file at all for a refused request.
    bad = subprocess.run([str(bike_bin), *args, "--mcap-orbits", "0", "--output",
                          str(tmp_path / "no.mcap")], capture_output=True, text=True)
    assert bad.returncode == 2 and "--mcap-orbits" in bad.stderr
    assert not (tmp_path / "no.mcap").exists()


def test_a_branch_through_a_settled_run_matches_the_cli(bike_bin, tmp_path):
    """From a run that settled onto a weave oscillation to the branch through its orbit:
    Python's periodic_orbit_from + periodic_orbits(start=...) and `bike orbits --from run.csv`
    give the same orbits, the first of them the run's own orbit."""
    csv = tmp_path / "run.csv"
    subprocess.run([str(bike_bin), "sim", "--speed", "4.25", "--lean-rate", "0.3", "--duration", "300",
                    "--csv", str(csv)], check=True, capture_output=True)
    run = BIKE.simulate(4.25, lean_rate=0.3, duration=300, contact_forces=False)
    orbit = BIKE.periodic_orbit_from(run)
    ours = BIKE.periodic_orbits(start=orbit, max_orbits=3)
    cli = json.loads(subprocess.run([str(bike_bin), "orbits", "--from", str(csv), "--max-orbits", "3",
                                     "--format", "json"], check=True, capture_output=True, text=True).stdout)
    assert ours["end"] == cli["end"] == "max-orbits"
    assert [o["period"] for o in ours["orbits"]] == [o["period"] for o in cli["orbits"]]
    first = ours["orbits"][0]
    assert abs(first["period"] - orbit["period"]) < 1e-9 * orbit["period"]
    assert abs(first["energy"] - orbit["energy"]) < 1e-9 * orbit["energy"]
    # Down in energy by default, up on request.
    assert ours["orbits"][1]["energy"] < first["energy"]
    up = BIKE.periodic_orbits(start=orbit, max_orbits=2, direction="up")
    assert up["orbits"][1]["energy"] > first["energy"]
    bad = subprocess.run([str(bike_bin), "orbits", "--from", str(tmp_path / "missing.csv")],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "--from" in bad.stderr and len(bad.stderr.strip().splitlines()) == 1
