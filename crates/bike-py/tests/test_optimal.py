"""The optimal lane change from Python: the CLI's numbers, a feasible optimum (the simulator
plays its torque back to the nodes), and its MCAP file read back with the mcap package."""

import json
import subprocess

import numpy as np
from mcap.reader import make_reader

from bikedyn import Bicycle


def test_the_lane_change_matches_the_cli_and_its_playback(bike_bin, tmp_path):
    bike = Bicycle.benchmark()
    lc = bike.optimize_lane_change(nodes=90)
    path = tmp_path / "lane-change.mcap"
    out = subprocess.run(
        [str(bike_bin), "optimize", "lane-change", "--nodes", "90", "--format", "json",
         "--output", str(path)],
        check=True, capture_output=True, text=True,
    ).stdout
    cli = json.loads(out)
    assert lc["converged"] and cli["converged"]
    assert lc["objective"] == cli["objective"] and lc["iterations"] == cli["iterations"]
    assert lc["stationarity"] < 1e-8 and lc["max_constraint_violation"] < 1e-8
    assert np.array_equal(lc["steer_torque"], [n["steer_torque"] for n in cli["nodes"]])
    assert abs(lc["y"][-1] - 1.0) < 1e-9 and abs(lc["yaw"][-1]) < 1e-9
    # Played back open loop (torque linear between nodes), the motion passes the nodes to the
    # trapezoidal rule's discretization error (about 2e-3 m in x on 90 nodes).
    table = np.column_stack([lc["time"], lc["steer_torque"]])
    run = bike.simulate(5.0, duration=lc["duration"], rate=89 / lc["duration"], steer_torque=table,
                        rtol=1e-12, atol=1e-12, contact_forces=False)
    assert run.q.shape[0] == 90
    assert np.abs(run.q[:, 1] - lc["y"]).max() < 5e-3
    assert np.abs(run.q[:, 3] - lc["lean"]).max() < 5e-3
    # The MCAP holds one state message per node, at the nodes' times.
    with open(path, "rb") as f:
        reader = make_reader(f)
        states = [json.loads(m.data) for _, c, m in reader.iter_messages(topics=["/bicycle/state"])]
    assert len(states) == 90
    assert abs(states[-1]["time"] - 3.6) < 1e-12


def test_path_following_matches_the_cli_and_the_time_objective_frees_the_duration(bike_bin, tmp_path):
    bike = Bicycle.benchmark()
    a = np.linspace(0.0, 1.2, 40)
    arc = np.column_stack([15 * np.sin(a), 15 * (1 - np.cos(a))])
    run = bike.optimize_path(arc, nodes=60)
    csv = tmp_path / "arc.csv"
    np.savetxt(csv, arc, delimiter=",", header="x,y", comments="")
    cli = json.loads(subprocess.run(
        [str(bike_bin), "optimize", "path", "--path", str(csv), "--nodes", "60", "--format", "json"],
        check=True, capture_output=True, text=True,
    ).stdout)
    assert run["converged"] and cli["converged"] and run["stationarity"] < 1e-8
    # The CSV's decimal text rounds the points, so the two agree to that rounding.
    assert abs(run["objective"] - cli["objective"]) < 1e-9 * abs(cli["objective"])
    # It starts along the spline's heading: the arc's tangent (0) to the natural end
    # condition's error (the first chord turns by 0.03 rad).
    assert abs(run["yaw"][0]) < 0.015 and "drive_torque" not in run
    # Starting upright it cannot turn in at once, but it ends close to the path's end.
    assert np.hypot(run["x"][-1] - arc[-1, 0], run["y"][-1] - arc[-1, 1]) < 0.5
    fast = bike.optimize_lane_change(nodes=40, objective="time")
    assert fast["converged"] and fast["duration"] < 3.6 and fast["drive_torque"].max() <= 10.0
    assert abs(fast["x"][-1] - 18.0) < 1e-9


def test_the_least_time_along_a_path_ends_at_its_end_sooner_and_matches_the_cli(bike_bin, tmp_path):
    bike = Bicycle.benchmark()
    a = np.linspace(0.0, 1.2, 40)
    arc = np.column_stack([15 * np.sin(a), 15 * (1 - np.cos(a))])
    fast = bike.optimize_path(arc, nodes=60, objective="time")
    csv = tmp_path / "arc.csv"
    np.savetxt(csv, arc, delimiter=",", header="x,y", comments="")
    cli = json.loads(subprocess.run(
        [str(bike_bin), "optimize", "path", "--path", str(csv), "--nodes", "60",
         "--objective", "time", "--format", "json"],
        check=True, capture_output=True, text=True,
    ).stdout)
    assert fast["converged"] and cli["converged"] and fast["stationarity"] < 1e-8
    assert abs(fast["objective"] - cli["objective"]) < 1e-9 * abs(cli["objective"])
    # The end point is a boundary condition (the spline's end is the last point).
    assert np.hypot(fast["x"][-1] - arc[-1, 0], fast["y"][-1] - arc[-1, 1]) < 1e-9
    # Under the drive it is sooner than cruising at 5 m/s takes (the arc is 18 m long),
    # with both torques within their default bounds of 10 N m.
    assert fast["duration"] < 18.0 / 5.0
    assert np.abs(fast["drive_torque"]).max() <= 10.0 and np.abs(fast["steer_torque"]).max() <= 10.0
