"""Riders through Python: a Yeadon rider (``Rider.from_yeadon``) against yeadon 2.0.1, seated
on Browser (``Bicycle.with_rider``) against BicycleParameters' ``add_rider``, the refusals,
and the leaning-rider model (``RiderLeanModel``) against BicycleParameters' state space."""

import json
import pathlib
import pickle
import warnings

import numpy as np
import pytest

import bikedyn
from bikedyn import Bicycle, Rider, RiderLeanModel

DATA = pathlib.Path(__file__).resolve().parents[3] / "tests" / "data"
YEADON = DATA / "yeadon"
RIDERS = YEADON / "riders"
JASON = RIDERS / "JasonYeadonMeas.txt"
JASON_BROWSER = RIDERS / "JasonBrowserYeadonCFG.txt"
BENCH = DATA / "bicycleparameters" / "measured" / "raw" / "bicycles"
BROWSER = BENCH / "Browser" / "RawData" / "BrowserMeasured.txt"
STRATOS = BENCH / "Stratos" / "RawData" / "StratosMeasured.txt"
LEAN = DATA / "bicycleparameters" / "yaml" / "mooreriderlean2012-browserjason.yml"


def read(path):
    """A bench bicycle without its notes and warnings."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", bikedyn.FileWarning)
        warnings.simplefilter("ignore", bikedyn.ParameterWarning)
        return Bicycle.from_file(path)


def yeadon_case(name):
    cases = json.loads((YEADON / "reference.json").read_text())["cases"]
    return next(c for c in cases if c["name"] == name)


@pytest.mark.parametrize("name, configuration", [
    ("Jason/zero/Dempster", None),
    ("Jason/Browser/Dempster", JASON_BROWSER),
])
def test_rider_agrees_with_yeadon(name, configuration):
    case = yeadon_case(name)
    rider = Rider.from_yeadon(JASON, configuration, formulas="yeadon")
    assert rider.label == "Jason"
    assert rider.mass == pytest.approx(case["mass"], abs=1e-10)
    np.testing.assert_allclose(rider.center_of_mass, case["center_of_mass"], rtol=0, atol=1e-10)
    np.testing.assert_allclose(rider.inertia, case["inertia"], rtol=0, atol=1e-10)
    assert rider.center_of_mass.shape == (3,) and rider.inertia.shape == (3, 3)
    for key, value in case["configuration"].items():
        assert rider.joint_angles[key] == pytest.approx(value, abs=1e-15)
    assert len(rider.joint_angles) == 21


def test_exact_formulas_differ_from_yeadon_s():
    exact = Rider.from_yeadon(JASON, JASON_BROWSER)
    yeadon = Rider.from_yeadon(JASON, JASON_BROWSER, formulas="yeadon")
    assert exact.mass == pytest.approx(yeadon.mass, rel=1e-12)
    assert np.abs(exact.inertia - yeadon.inertia).max() > 1e-6
    np.testing.assert_allclose(exact.inertia, exact.inertia.T, rtol=0, atol=1e-14)


def test_rider_options_by_name():
    dempster = Rider.from_yeadon(JASON)
    chandler = Rider.from_yeadon(JASON, density="chandler")
    # The measured mass scales every density: the same mass, another distribution.
    assert chandler.mass == pytest.approx(dempster.mass, rel=1e-12)
    with pytest.raises(bikedyn.InputError, match="chandler"):
        Rider.from_yeadon(JASON, density="lead")
    with pytest.raises(bikedyn.InputError, match="yeadon"):
        Rider.from_yeadon(JASON, formulas="approximate")
    with pytest.raises(bikedyn.ParameterError, match="/nonexistent/meas.txt"):
        Rider.from_yeadon("/nonexistent/meas.txt")


def test_with_rider_agrees_with_bicycleparameters():
    reference = json.loads((DATA / "bicycleparameters" / "riders" / "reference.json").read_text())
    case = reference["results"]["Jason+Browser"]
    rider = Rider.from_yeadon(JASON, JASON_BROWSER, formulas="yeadon")
    browser = read(BROWSER)
    assert browser.rider is None
    seated = browser.with_rider(rider)
    after = seated.parameters
    for key, value in case["bicycle_after"].items():
        assert after[key] == pytest.approx(value["nominal"], abs=1e-8), key
    r = seated.rider
    assert r is not None and r["label"] == "Jason"
    expected = case["rider"]
    assert r["mass"] == pytest.approx(expected["mB"], abs=1e-8)
    np.testing.assert_allclose(r["center_of_mass"], [expected["xB"], expected["yB"], expected["zB"]],
                               rtol=0, atol=1e-8)
    np.testing.assert_allclose(r["inertia"][[0, 1, 2, 0], [0, 1, 2, 2]],
                               [expected["IBxx"], expected["IByy"], expected["IBzz"], expected["IBxz"]],
                               rtol=0, atol=1e-8)
    for key, value in case["joint_angles"]["solver_unknowns"].items():
        if key in r["joint_angles"]:
            assert r["joint_angles"][key] == pytest.approx(value, abs=1e-6), key
    assert r["residual"] < 1e-12 and r["newton_steps"] >= 0
    # The bench uncertainty carried through: the rear frame's mass gains nothing uncertain.
    sigma = seated.sigma()
    assert sigma["mB"] == pytest.approx(browser.sigma()["mB"], rel=1e-12)


def test_a_rider_out_of_reach_is_refused():
    rider = Rider.from_yeadon(JASON, RIDERS / "JasonStratosYeadonCFG.txt", formulas="yeadon")
    with pytest.raises(bikedyn.InputError, match="reach"):
        read(STRATOS).with_rider(rider)


def test_a_bicycle_without_bench_measurements_cannot_seat_a_rider():
    rider = Rider.from_yeadon(JASON, JASON_BROWSER)
    with pytest.raises(bikedyn.InputError, match="Measured.txt"):
        Bicycle.benchmark().with_rider(rider)
    with pytest.raises(bikedyn.InputError, match="already has a rider"):
        read(BROWSER).with_rider(rider).with_rider(rider)


def test_riders_and_seated_bicycles_pickle():
    rider = Rider.from_yeadon(JASON, JASON_BROWSER, density="clauser", formulas="yeadon")
    back = pickle.loads(pickle.dumps(rider))
    assert back.label == rider.label and back.mass == rider.mass
    np.testing.assert_array_equal(back.inertia, rider.inertia)
    assert back.joint_angles == rider.joint_angles
    seated = read(BROWSER).with_rider(rider)
    with warnings.catch_warnings():
        # Browser's rear frame, rebuilt from its file, warns again (as on reading it).
        warnings.simplefilter("ignore", bikedyn.ParameterWarning)
        again = pickle.loads(pickle.dumps(seated))
    assert again == seated and again.parameters == seated.parameters
    assert again.rider is not None and again.rider["joint_angles"] == seated.rider["joint_angles"]
    assert again.sigma() == seated.sigma()


def lean_reference():
    return json.loads((DATA / "bicycleparameters" / "rider_lean" / "reference.json").read_text())


def test_rider_lean_state_space_agrees_with_bicycleparameters():
    reference = lean_reference()
    model = RiderLeanModel.from_file(LEAN)
    assert model.state_names == reference["states"]
    assert model.input_names == reference["inputs"]
    free = next(j for j in reference["joints"] if j["name"] == "free")
    for k, speed in enumerate(reference["speeds"]):
        a, b = model.state_space(speed)
        assert a.shape == (12, 12) and b.shape == (12, 3)
        np.testing.assert_allclose(a, free["a"][k], rtol=0, atol=1e-10)
        np.testing.assert_allclose(b, free["b"][k], rtol=0, atol=1e-10)


def test_rider_lean_eigenvalues_and_critical_speeds():
    model = RiderLeanModel.from_file(LEAN)
    speeds = np.linspace(0.0, 10.0, 11)
    values = model.eigenvalues(speeds)
    assert values.shape == (11, 6) and values.dtype == np.complex128
    a, _ = model.state_space(5.0)
    expected = np.linalg.eigvals(a)
    for value in values[5]:
        assert np.abs(expected - value).min() < 1e-8
    c = model.critical_speeds()
    assert set(c) == {"weave_speed", "capsize_speed", "stable_speed_ranges", "stability_changes"}
    with pytest.raises(bikedyn.InputError, match="increasing"):
        model.critical_speeds([2.0, 1.0])
    back = pickle.loads(pickle.dumps(model))
    np.testing.assert_array_equal(back.state_space(3.0)[0], model.state_space(3.0)[0])
