"""Every public method answers a bad argument with a bikedyn error (a ValueError or
RuntimeError subclass) whose message names the argument, and nothing else: no crash, no
silent acceptance, no message about something else."""

import numpy as np
import pytest

import bikedyn
from bikedyn import Bicycle
from bikedyn.geometry import Design

BIKE = Bicycle.benchmark()
ROAD = Design.road_bike()
Q, U = BIKE.state(lean=0.1, rear_wheel_rate=-15.0)
P = BIKE.parameters
NAN = float("nan")

# (call, exception class, text the message must hold: the argument or what it names)
CASES = {
    "preset unknown": (lambda: Bicycle.preset("penny-farthing"), bikedyn.ParameterError, "penny-farthing"),
    "preset of a file": (lambda: Bicycle.preset("mine.toml"), bikedyn.ParameterError, "Bicycle.from_file"),
    "from_file missing": (lambda: Bicycle.from_file("/nonexistent/bike.toml"), bikedyn.ParameterError, "/nonexistent/bike.toml"),
    "from_dict negative": (lambda: Bicycle.from_dict({**P, "mR": -1.0}), bikedyn.ParameterError, "`mR`"),
    "from_dict text": (lambda: Bicycle.from_dict({**P, "w": "long"}), bikedyn.ParameterError, "`w`"),
    "from_dict key": (lambda: Bicycle.from_dict({**P, 3: 1.0}), bikedyn.InputError, "keys"),
    "state_space nan": (lambda: BIKE.state_space(NAN), bikedyn.InputError, "speed"),
    "state_space twice": (lambda: BIKE.state_space(1.0, v=2.0), bikedyn.InputError, "`speed`"),
    "state_space none": (lambda: BIKE.state_space(), bikedyn.InputError, "`speed`"),
    "eigen inf": (lambda: BIKE.eigen(float("inf")), bikedyn.InputError, "speed"),
    "eigenvalues text": (lambda: BIKE.eigenvalues("fast"), bikedyn.InputError, "`speeds`"),
    "eigenvalues 2-D": (lambda: BIKE.eigenvalues(np.zeros((2, 2))), bikedyn.InputError, "`speeds`"),
    "eigenvalues nan": (lambda: BIKE.eigenvalues([1.0, NAN]), bikedyn.InputError, "speed"),
    "modes empty": (lambda: BIKE.modes([]), bikedyn.InputError, "speeds"),
    "critical descending": (lambda: BIKE.critical_speeds([2.0, 1.0]), bikedyn.InputError, "increasing"),
    "eigenvalues uncertainty": (lambda: BIKE.eigenvalues([5.0], uncertainty="exact"), bikedyn.InputError, "`uncertainty`"),
    "critical samples": (lambda: BIKE.critical_speeds(samples=100), bikedyn.InputError, "`samples`"),
    # The benchmark has no uncertainty: the message says so.
    "critical uncertainty": (lambda: BIKE.critical_speeds(uncertainty="first-order"), bikedyn.InputError, "no uncertainty"),
    "sigma": (lambda: BIKE.sigma(), bikedyn.InputError, "no uncertainty"),
    "covariance": (lambda: BIKE.covariance(), bikedyn.InputError, "no uncertainty"),
    "budget": (lambda: BIKE.budget([4.0, 5.0]), bikedyn.InputError, "no uncertainty"),
    "monte carlo without uncertainty": (lambda: BIKE.monte_carlo([4.0, 5.0], samples=10), bikedyn.InputError, "no uncertainty"),
    "monte carlo one sample": (lambda: _measured().monte_carlo([4.0, 5.0], samples=1), bikedyn.InputError, "at least 2 samples"),
    "monte carlo part without uncertainty": (lambda: BIKE.monte_carlo_part([4.0], samples=10, chunks=(0, 1)), bikedyn.InputError, "no uncertainty"),
    "monte carlo merge repeated": (lambda: _measured().monte_carlo_merge([4.0], [_measured().monte_carlo_part([4.0], samples=10, chunks=(0, 1))] * 2), bikedyn.InputError, "given twice"),
    "monte carlo chunks negative": (lambda: Bicycle.monte_carlo_chunks(-1), bikedyn.InputError, "`samples`"),
    "pitch flat": (lambda: BIKE.pitch(2.0, 0.0), bikedyn.StateError, "lean"),
    "state unknown": (lambda: BIKE.state(lean_angle=0.1), bikedyn.InputError, "`lean_angle`"),
    "state text": (lambda: BIKE.state(lean="a"), bikedyn.InputError, "`lean`"),
    "state nan": (lambda: BIKE.state(lean=NAN), bikedyn.StateError, "lean"),
    "accelerations method": (lambda: BIKE.accelerations({}, method="x"), bikedyn.InputError, "`method`"),
    "torques length": (lambda: BIKE.accelerations({}, torques=[1, 2, 3, 4]), bikedyn.InputError, "(2,) (lean, steer) or (3,) (lean, steer, drive), got (4,)"),
    "torque table nan": (lambda: BIKE.simulate(5.0, steer_torque=np.array([[0.0, 1.0], [1.0, NAN]])), bikedyn.InputError, "`steer_torque[3]` must be finite"),
    "state speed twice": (lambda: BIKE.state(speed=5.0, rear_wheel_rate=-10.0), bikedyn.InputError, "`speed` or `rear_wheel_rate`"),
    "state speed nan": (lambda: BIKE.state(speed=NAN), bikedyn.InputError, "speed"),
    # The name is reported as typed, not as rewritten for the lookup.
    "method as typed": (lambda: BIKE.accelerations({}, method="newton_eul"), bikedyn.InputError, '"newton_eul"'),
    "accelerations torques": (lambda: BIKE.accelerations({}, torques=(1.0, 2.0, 3.0)), bikedyn.InputError, "`torques`"),
    "accelerations torque nan": (lambda: BIKE.accelerations({}, torques=[NAN, 0.0]), bikedyn.InputError, "`torques[0]`"),
    "accelerations state": (lambda: BIKE.accelerations([1, 2, 3]), bikedyn.InputError, "`state`"),
    "accelerations q": (lambda: BIKE.accelerations((Q[:7], U)), bikedyn.InputError, "`q`"),
    "batch rows": (lambda: BIKE.accelerations_batch(np.zeros((2, 8)), np.zeros((3, 8))), bikedyn.InputError, "`q` and `u`"),
    "batch columns": (lambda: BIKE.accelerations_batch(np.zeros((2, 7)), np.zeros((2, 8))), bikedyn.InputError, "`q`"),
    "batch text": (lambda: BIKE.accelerations_batch([["a"] * 8], [U]), bikedyn.InputError, "`q`"),
    "batch torques": (lambda: BIKE.accelerations_batch([Q, Q], [U, U], torques=np.zeros((3, 2))), bikedyn.InputError, "`torques`"),
    "batch method": (lambda: BIKE.accelerations_batch([Q], [U], method="euler"), bikedyn.InputError, "`method`"),
    "batch inconsistent": (lambda: BIKE.accelerations_batch([Q, Q], [U, U + [0, 1, 0, 0, 0, 0, 0, 0]]), bikedyn.StateError, "state 1"),
    "contact_forces torques": (lambda: BIKE.contact_forces({}, torques="none"), bikedyn.InputError, "`torques`"),
    "energy state": (lambda: BIKE.energy({"velocity": 3.0}), bikedyn.InputError, "`velocity`"),
    "linearize handlebar": (lambda: BIKE.linearize(5, handlebar="back"), bikedyn.InputError, "`handlebar`"),
    "linearize method": (lambda: BIKE.linearize(5, method="x"), bikedyn.InputError, "`method`"),
    "simulate speed": (lambda: BIKE.simulate(NAN), bikedyn.InputError, "speed"),
    # A number given as text is named with what came instead (pyo3's own TypeError is not).
    "simulate speed text": (lambda: BIKE.simulate("fast"), bikedyn.InputError, "`speed` must be a real number, got a str 'fast'"),
    "simulate duration text": (lambda: BIKE.simulate(5, duration="long"), bikedyn.InputError, "`duration`"),
    "simulate cruise none": (lambda: BIKE.simulate(5, cruise_gain=None), bikedyn.InputError, "`cruise_gain`"),
    "pitch text": (lambda: BIKE.pitch("0.1", 0.0), bikedyn.InputError, "`lean`"),
    "eigen text": (lambda: BIKE.eigen("5"), bikedyn.InputError, "`speed`"),
    "steady_turn radius text": (lambda: BIKE.steady_turn("big"), bikedyn.InputError, "`radius`"),
    "optimize_lane_change shift list": (lambda: BIKE.optimize_lane_change(shift=[1.0]), bikedyn.InputError, "`shift`"),
    "optimize_lane_change weight text": (lambda: BIKE.optimize_lane_change(effort_weight="1"), bikedyn.InputError, "`effort_weight`"),
    "simulate torque nan": (lambda: BIKE.simulate(5, steer_torque=NAN), bikedyn.InputError, "`steer_torque`"),
    "simulate torque inf": (lambda: BIKE.simulate(5, lean_torque=float("inf")), bikedyn.InputError, "`lean_torque`"),
    "simulate signal": (lambda: BIKE.simulate(5, steer_torque="square:1"), bikedyn.InputError, "`steer_torque`"),
    "simulate csv missing": (lambda: BIKE.simulate(5, steer_torque="csv:/nonexistent.csv"), bikedyn.InputError, "/nonexistent.csv"),
    "simulate table order": (lambda: BIKE.simulate(5, steer_torque=[[1.0, 0.0], [0.5, 1.0]]), bikedyn.InputError, "`steer_torque`"),
    "simulate controller": (lambda: BIKE.simulate(5, controller="pid"), bikedyn.InputError, "`controller`"),
    "optimize_lane_change nodes": (lambda: BIKE.optimize_lane_change(nodes=5), bikedyn.InputError, "at least 10 nodes"),
    "optimize_lane_change objective": (lambda: BIKE.optimize_lane_change(objective="speed"), bikedyn.InputError, "`objective`"),
    "optimize_lane_change bound": (lambda: BIKE.optimize_lane_change(max_steer_torque=0.0), bikedyn.InputError, "infeasible bound"),
    "optimize_lane_change weight": (lambda: BIKE.optimize_lane_change(effort_weight=-1.0), bikedyn.InputError, "effort weight"),
    "optimize_path doubles back": (lambda: BIKE.optimize_path([[0, 0], [5, 0], [2, 0.5]]), bikedyn.InputError, "not a function of arc length"),
    "optimize_path repeated point": (lambda: BIKE.optimize_path([[0, 0], [1, 0], [1, 0]]), bikedyn.InputError, "coincide"),
    "optimize_path shape": (lambda: BIKE.optimize_path([0.0, 1.0, 2.0]), bikedyn.InputError, "`path`"),
    "optimize_path no tracking": (lambda: BIKE.optimize_path([[0, 0], [20, 0]], tracking_weight=0.0), bikedyn.InputError, "tracking weight"),
    "simulate cruise": (lambda: BIKE.simulate(5, cruise_speed=NAN), bikedyn.InputError, "cruise speed"),
    "riding_support hold push": (lambda: BIKE.riding_support(hold_push=-1.0, speeds=[1.0]), bikedyn.InputError, "hold push"),
    "riding_support start speed": (lambda: BIKE.riding_support(start_speed=NAN), bikedyn.InputError, "start_speed"),
    "simulate drive torque": (lambda: BIKE.simulate(5, drive_torque="ramp:2:1:3"), bikedyn.InputError, "`drive_torque`"),
    "accelerations torques": (lambda: BIKE.accelerations({"rear_wheel_rate": -10.0}, torques=[1.0]), bikedyn.InputError, "shape (2,)"),
    "simulate duration": (lambda: BIKE.simulate(5, duration=-1.0), bikedyn.InputError, "duration"),
    "simulate rate": (lambda: BIKE.simulate(5, rate=0.0), bikedyn.InputError, "rate"),
    "simulate rtol": (lambda: BIKE.simulate(5, rtol=-1.0), bikedyn.InputError, "rtol"),
    "simulate lean": (lambda: BIKE.simulate(5, lean=NAN), bikedyn.StateError, "lean"),
    "sweep key": (lambda: BIKE.sweep({"spokes": [1.0]}), bikedyn.InputError, "spokes"),
    "sweep values": (lambda: BIKE.sweep({"c": "wide"}), bikedyn.InputError, "vary[\"c\"]"),
    "sweep size": (lambda: BIKE.sweep({"c": np.linspace(0, 1, 5000), "w": np.linspace(1, 2, 5000)}), bikedyn.InputError, "limit"),
    "sweep same quantity": (lambda: ROAD.bicycle().sweep({"trail": [0.05, 0.06], "c": [0.05]}), bikedyn.InputError, "`trail` and `c`"),
    "sweep speeds": (lambda: BIKE.sweep({"c": [0.08]}, speeds="fast"), bikedyn.InputError, "`speeds`"),
    "steady_turn radius unused": (lambda: BIKE.steady_turn(4.0, zero_gravity=True), bikedyn.InputError, "`radius`"),
    "steady_turn speed unused": (lambda: BIKE.steady_turn(4.0, speed=3), bikedyn.InputError, "`speed`"),
    "steady_turn handlebar": (lambda: BIKE.steady_turn(4.0, handlebar="up"), bikedyn.InputError, "`handlebar`"),
    "steady_turn no radius": (lambda: BIKE.steady_turn(), bikedyn.InputError, "radius"),
    "steady_turn radius nan": (lambda: BIKE.steady_turn(NAN), bikedyn.InputError, "`radius`"),
    "steady_turn guesses": (lambda: BIKE.steady_turn(4, lean_guess=3, steer_guess=3), bikedyn.NumericalError, "guesses"),
    "families min_points": (lambda: BIKE.circular_families(min_points=-1), bikedyn.InputError, "`min_points`"),
    "families max_step": (lambda: BIKE.circular_families(max_step=1e-9), bikedyn.InputError, "max_step"),
    "torque map speed": (lambda: BIKE.steer_torque_map([0.0], [5.0]), bikedyn.InputError, "`speeds`"),
    "torque map radius": (lambda: BIKE.steer_torque_map([3.0], [0.0]), bikedyn.InputError, "`radii`"),
    "torque map text": (lambda: BIKE.steer_torque_map("slow", [5.0]), bikedyn.InputError, "`speeds`"),
    "basin perturbation": (lambda: BIKE.basin(5.0, {"yaw": [0.0]}), bikedyn.InputError, "`vary`"),
    "basin speed": (lambda: BIKE.basin(-1.0, {"lean": [0.0]}), bikedyn.InputError, "speed"),
    "basin duration": (lambda: BIKE.basin(5.0, {"lean": [0.0]}, duration=NAN), bikedyn.InputError, "`duration`"),
    "disturbance_tolerance speeds": (lambda: BIKE.disturbance_tolerance([0.0]), bikedyn.InputError, "speed"),
    "disturbance_tolerance max": (lambda: BIKE.disturbance_tolerance([5.0], max_value=0.0), bikedyn.InputError, "largest perturbation"),
    "periodic_orbits step": (lambda: BIKE.periodic_orbits(step=-0.1), bikedyn.InputError, "step"),
    "periodic_orbits continuation": (lambda: BIKE.periodic_orbits(continuation="pseudo"), bikedyn.InputError, "continuation"),
    "periodic_orbits direction": (lambda: BIKE.periodic_orbits(direction="sideways"), bikedyn.InputError, "direction"),
    "periodic_orbits start": (lambda: BIKE.periodic_orbits(start={"period": 2.0}), bikedyn.InputError, "start"),
    "periodic_orbits start states": (lambda: BIKE.periodic_orbits(start={"period": 2.0, "time": [0, 1], "states": [[0, 0, 0, 0]]}), bikedyn.InputError, "start['states']"),
    "periodic_orbits start period": (lambda: BIKE.periodic_orbits(start={"period": 0.5, "time": [0, 0.2, 0.4, 0.6], "states": [[0, 0, 0, 0, -15]] * 4}), bikedyn.InputError, "period"),
    "periodic_orbit_from run": (lambda: BIKE.periodic_orbit_from(BIKE.simulate(5, duration=0.5)), bikedyn.InputError, "full period"),
    "periodic_orbit_from intervals": (lambda: BIKE.periodic_orbit_from(BIKE.simulate(5, duration=0.5), intervals=2), bikedyn.InputError, "intervals"),
    "from_moore_parameters": (lambda: Bicycle.from_moore_parameters({**BIKE.moore_parameters(), "rf": NAN}), bikedyn.InputError, "`rf`"),
    "from_whole_bicycle": (lambda: Bicycle.from_whole_bicycle({"w": 1.0}), bikedyn.InputError, "missing"),
    "to_moore nan": (lambda: bikedyn.to_moore(Q * NAN, lam=0.3), bikedyn.InputError, "`q[0]`"),
    "to_moore lam": (lambda: bikedyn.to_moore(Q, lam=2.0), bikedyn.InputError, "`lam`"),
    "from_moore u": (lambda: bikedyn.from_moore(Q, U[:3], lam=0.3), bikedyn.InputError, "`u`"),
    "to_basu_mandal rR": (lambda: bikedyn.to_basu_mandal(Q, lam=0.3, rR=-0.3), bikedyn.InputError, "`rR`"),
    "from_basu_mandal q": (lambda: bikedyn.from_basu_mandal(Q, lam=0.3, rR=0.3), bikedyn.InputError, "`q`"),
    "design preset": (lambda: Design.preset("bmx"), bikedyn.InputError, "bmx"),
    "design set key": (lambda: ROAD.set("foo", 1.0), bikedyn.InputError, "`foo`"),
    "design set value": (lambda: ROAD.set("trail", "long"), bikedyn.InputError, "`trail`"),
    "design rider mass": (lambda: ROAD.set("rider_mass", -10), bikedyn.ParameterError, "`rider_mass`"),
    "design rider height": (lambda: ROAD.set("rider_height", -1), bikedyn.ParameterError, "`rider_height`"),
    "design head angle": (lambda: ROAD.set("head_angle", "73 degrees"), bikedyn.InputError, "73 degrees"),
    "design from_dict": (lambda: Design.from_dict({"wheelbase": 1.0}), bikedyn.InputError, "missing"),
    "with_rider without bench": (lambda: BIKE.with_rider(_rider()), bikedyn.InputError, "Measured.txt"),
    "rider density": (lambda: bikedyn.Rider.from_yeadon(_riders() / "JasonYeadonMeas.txt", density="lead"), bikedyn.InputError, "`lead`"),
    "rider formulas": (lambda: bikedyn.Rider.from_yeadon(_riders() / "JasonYeadonMeas.txt", formulas="rough"), bikedyn.InputError, "`rough`"),
    "rider missing": (lambda: bikedyn.Rider.from_yeadon("/nonexistent/meas.txt"), bikedyn.ParameterError, "/nonexistent/meas.txt"),
    "rider lean missing": (lambda: bikedyn.RiderLeanModel.from_file("/nonexistent/lean.yml"), bikedyn.ParameterError, "/nonexistent/lean.yml"),
    "rider lean speed": (lambda: _lean().state_space(NAN), bikedyn.InputError, "speed"),
    "rider lean speed text": (lambda: _lean().state_space("fast"), bikedyn.InputError, "`speed`"),
    "rider lean eigenvalues": (lambda: _lean().eigenvalues("fast"), bikedyn.InputError, "`speeds`"),
    "rider lean critical": (lambda: _lean().critical_speeds([2.0, 1.0]), bikedyn.InputError, "increasing"),
}


def _riders():
    import pathlib

    return pathlib.Path(__file__).parents[3] / "tests/data/yeadon/riders"


def _rider():
    return bikedyn.Rider.from_yeadon(_riders() / "JasonYeadonMeas.txt", _riders() / "JasonBrowserYeadonCFG.txt")


def _lean():
    import pathlib

    return bikedyn.RiderLeanModel.from_file(
        pathlib.Path(__file__).parents[3] / "tests/data/bicycleparameters/yaml/mooreriderlean2012-browserjason.yml")


def _measured():
    import pathlib

    root = pathlib.Path(__file__).parents[3] / "tests/data/bicycleparameters/measured/raw/bicycles"
    return Bicycle.from_file(str(root / "Browser/RawData/BrowserMeasured.txt"))


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_argument_raises_a_bikedyn_error_naming_it(name):
    call, cls, text = CASES[name]
    with pytest.raises(cls) as info:
        call()
    error = info.value
    assert isinstance(error, (ValueError, RuntimeError))
    assert type(error).__module__ == "bikedyn", type(error)
    assert text in str(error), str(error)


def test_every_public_method_is_in_the_table():
    """Each method and function that takes arguments has at least one case above."""
    source = open(__file__).read()
    public = [
        f"{cls.__name__}.{name}"
        for cls in (Bicycle, Design, bikedyn.Rider, bikedyn.RiderLeanModel)
        for name in dir(cls)
        if not name.startswith("_") and callable(getattr(cls, name))
    ]
    takes_nothing = {
        "Bicycle.benchmark", "Bicycle.canonical", "Bicycle.moore_parameters",
        "Bicycle.whole_bicycle", "Bicycle.to_toml", "Bicycle.to_json",
        "Design.road_bike", "Design.to_dict", "Design.parameters", "Design.bicycle",
    }
    missing = [
        name for name in public
        if name not in takes_nothing and f".{name.split('.')[1]}(" not in source
    ]
    assert not missing, missing


def test_a_write_error_is_an_os_error_naming_the_path():
    run = BIKE.simulate(4.6, duration=0.1)
    with pytest.raises(OSError, match="/nonexistent/dir/run.mcap"):
        run.to_mcap("/nonexistent/dir/run.mcap")
