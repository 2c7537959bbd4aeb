"""Other parameter sets: Moore's (PyDy's published numbers for the benchmark) and the lean and
steer notes' quantities, both round-tripping to the benchmark parameters."""

import pytest

import bikedyn
from bikedyn import Bicycle

# PyDy's Carvallo-Whipple example: the benchmark in Moore's set.
PYDY = {
    "d1": 0.9534570696121849, "d2": 0.2676445084476887, "d3": 0.03207142672761929,
    "l1": 0.4707271515135145, "l2": -0.47792881146460797, "l3": -0.00597083392418685,
    "l4": -0.3699518200282974, "ic11": 7.178169776497895, "ic22": 11.0,
    "ic31": 3.8225535938357873, "ic33": 4.821830223502103, "ie11": 0.05841337700152972,
    "ie22": 0.06, "ie31": 0.009119225261946298, "ie33": 0.007586622998470264,
    "mc": 85.0, "md": 2.0, "me": 4.0, "mf": 3.0, "id11": 0.0603, "id22": 0.12,
    "if11": 0.1405, "if22": 0.28, "rf": 0.35, "rr": 0.3, "g": 9.81,
}


def test_moore_set_is_pydys_and_round_trips():
    bike = Bicycle.benchmark()
    m = bike.moore_parameters()
    assert set(m) == set(PYDY)
    for k, v in PYDY.items():
        assert m[k] == pytest.approx(v, rel=4e-15, abs=4e-15), k
    back = Bicycle.from_moore_parameters(PYDY, name="from PyDy")
    for k, v in bike.parameters.items():
        assert back.parameters[k] == pytest.approx(v, rel=1e-12, abs=1e-12), k
    assert back.name == "from PyDy"


def test_whole_bicycle_round_trips():
    bike = Bicycle.benchmark()
    q = bike.whole_bicycle()
    assert q["mT"] == 94.0 and len(q["IT"]) == 4
    assert q["angular_momentum_per_speed"] == pytest.approx([0.12 / 0.3, 0.28 / 0.35])
    back = Bicycle.from_whole_bicycle(q)
    for k, v in bike.parameters.items():
        assert back.parameters[k] == pytest.approx(v, rel=1e-12, abs=1e-12), k


def test_bad_sets_raise_value_errors():
    bad = dict(PYDY)
    del bad["d1"]
    with pytest.raises(bikedyn.InputError, match="d1"):
        Bicycle.from_moore_parameters(bad)
    with pytest.raises(ValueError):
        Bicycle.from_moore_parameters({**PYDY, "rr": 5.0})
    with pytest.raises(ValueError, match="finite"):
        Bicycle.from_moore_parameters({**PYDY, "d2": float("nan")})
