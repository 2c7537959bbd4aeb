"""bikedyn.geometry: designs, their parameters, and geometric sweeps from Python."""

import pickle

import numpy as np
import pytest

import bikedyn
from bikedyn.geometry import DESIGN_KEYS, Design


def test_design_parameters_equal_the_road_bike_preset():
    # The preset is built from the same design in the core: the same numbers.
    assert Design.road_bike().parameters() == bikedyn.Bicycle.preset("road-bike").parameters


def test_design_dict_round_trip_and_pickle():
    d = Design.road_bike().set("head_angle", np.radians(72.0))
    assert Design.from_dict(d.to_dict()) == d
    assert pickle.loads(pickle.dumps(d)) == d
    bike = d.bicycle("mine")
    back = pickle.loads(pickle.dumps(bike))
    assert back.parameters == bike.parameters
    # The unpickled bicycle keeps its design: geometric sweeps still work.
    s = back.sweep({"trail": [0.05, 0.06]}, speeds=np.linspace(0, 10, 51))
    assert s["eigenvalues"].shape == (2, 51, 4)


def test_geometric_sweep_shapes_and_moore_trend():
    bike = bikedyn.Bicycle.preset("road-bike")
    trail = np.linspace(0.03, 0.09, 4)
    s = bike.sweep({"trail": trail, "wheelbase": [0.98, 1.02]}, speeds=np.linspace(0, 10, 21))
    assert s["keys"] == ["trail", "wheelbase"]
    assert s["eigenvalues"].shape == (8, 21, 4)
    # Moore (2006): the weave speed rises with trail (at either wheelbase).
    w = s["weave_speed"].reshape(4, 2)
    assert np.all(np.diff(w, axis=0) > 0)
    # The swept trail equals the parameter c of the rebuilt design.
    assert Design.road_bike().set("trail", 0.05).parameters()["c"] == pytest.approx(0.05, abs=1e-12)


def test_bad_geometric_input_raises():
    with pytest.raises(bikedyn.InputError, match="geometric name"):
        bikedyn.Bicycle.benchmark().sweep({"trail": [0.05]})
    with pytest.raises(bikedyn.InputError, match="unknown geometric name"):
        Design.road_bike().set("top_tube", 0.55)
    with pytest.raises(bikedyn.InputError, match="unknown field"):
        Design.from_dict({**Design.road_bike().to_dict(), "colour": 1.0})
    with pytest.raises(bikedyn.InputError, match="missing field"):
        Design.from_dict({"wheelbase": 1.0})
    with pytest.raises(bikedyn.ParameterError, match="bottom_bracket_drop"):
        # A frame that cannot close: the bottom bracket dropped below the chainstay's reach.
        Design.from_dict({**Design.road_bike().to_dict(), "bottom_bracket_drop": 0.5}).parameters()
    assert set(DESIGN_KEYS) >= {"trail", "head_angle", "wheelbase", "front_wheel_diameter"}
