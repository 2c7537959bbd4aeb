"""The uncertainty of measured bicycles through Python: Browser's bench measurement file
(BicycleParameters' ``BrowserMeasured.txt``) gives the parameters' standard deviations and
covariance that BicycleParameters 1.5.2 computes (tests/data/bicycleparameters/measured/
reference.json), σ of the eigenvalues and critical speeds by first order and by Monte Carlo,
the budget of the critical speeds, and the ±σ bands of the eigenvalue plot."""

import json
import pathlib
import pickle
import warnings

import numpy as np
import pytest

import bikedyn
from bikedyn import Bicycle

ROOT = pathlib.Path(__file__).resolve().parents[3]
DATA = ROOT / "tests" / "data" / "bicycleparameters"
MEASURED = DATA / "measured"
BROWSER = MEASURED / "raw" / "bicycles" / "Browser" / "RawData" / "BrowserMeasured.txt"
SILVER = MEASURED / "raw" / "bicycles" / "Silver" / "RawData" / "SilverMeasured.txt"
STATED = DATA / "text" / "BrowserBenchmark.txt"
SPEEDS = np.linspace(0.0, 10.0, 1001)


def quietly(path):
    """A bicycle read from ``path`` without its warnings (a bench file's note, and Browser's
    rear frame, whose principal moments break the triangle inequality within their error)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", bikedyn.FileWarning)
        warnings.simplefilter("ignore", bikedyn.ParameterWarning)
        return Bicycle.from_file(path)


@pytest.fixture(scope="module")
def browser():
    return quietly(BROWSER)


@pytest.fixture(scope="module")
def reference():
    return json.loads((MEASURED / "reference.json").read_text())


def test_a_measured_file_loads_with_its_uncertainty():
    with pytest.warns(bikedyn.FileWarning, match="bench measurements"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", bikedyn.ParameterWarning)
            bike = Bicycle.from_file(BROWSER)
    assert bike.name == "Browser"
    assert bike.uncertainty_basis == "the bench measurements' standard deviations, carried exactly"
    assert Bicycle.benchmark().uncertainty_basis is None


def test_sigma_is_bicycleparameters(browser, reference):
    expected = reference["bicycles"]["Browser"]["benchmark"]
    sigma = browser.sigma()
    assert list(sigma) == reference["benchmark_order"] == list(browser.parameters)
    for key, value in expected.items():
        assert browser.parameters[key] == pytest.approx(value["nominal"], rel=1e-8, abs=1e-12), key
        assert sigma[key] == pytest.approx(value["std"], rel=1e-8, abs=1e-15), key


def test_covariance_is_symmetric_positive_semidefinite(browser, reference):
    c = browser.covariance()
    assert c["keys"] == reference["benchmark_order"]
    m = c["matrix"]
    assert m.shape == (26, 26) and m.dtype == np.float64
    np.testing.assert_array_equal(m, m.T)
    eigenvalues = np.linalg.eigvalsh(m)
    assert eigenvalues.min() >= -1e-12 * eigenvalues.max()
    sigma = np.array(list(browser.sigma().values()))
    np.testing.assert_allclose(np.diag(m), sigma**2, rtol=1e-14, atol=0.0)
    # The correlations BicycleParameters carries (its covariance matrix, benchmark order).
    expected = np.array(reference["bicycles"]["Browser"]["covariance"])
    np.testing.assert_allclose(m, expected, rtol=0.0, atol=1e-8 * np.abs(expected).max())


def test_stated_sigma_is_the_file_s(tmp_path):
    bike = quietly(STATED)
    assert bike.uncertainty_basis.startswith("the parameters' standard deviations as the file states")
    assert bike.sigma()["w"] == pytest.approx(0.002, rel=1e-15)
    assert bike.sigma()["c"] == pytest.approx(0.00169464113488, rel=1e-15)
    m = bike.covariance()["matrix"]
    np.testing.assert_array_equal(m, np.diag(np.diag(m)))


def test_critical_speed_sigma_first_order_agrees_with_monte_carlo(browser):
    first = browser.critical_speeds(uncertainty="first-order")
    mc = browser.critical_speeds(uncertainty="monte-carlo", samples=2000, seed=1)
    for what in ("weave_speed", "capsize_speed"):
        assert first[what] == mc[what] == browser.critical_speeds()[what]
        s1, s2 = first[f"{what}_sigma"], mc[f"{what}_sigma"]
        assert 0.01 < s1 < 0.2, (what, s1)
        assert s2 == pytest.approx(s1, rel=0.10), what
        lo, hi = mc[f"{what}_interval"]
        assert lo < first[what] < hi
        # About ±1.96 σ for a normal spread.
        assert (hi - lo) / (2 * s2) == pytest.approx(1.96, rel=0.15), what
        assert f"{what}_interval" not in first
    assert mc["samples"] == 2000 and mc["invalid_samples"] == 0
    # The same seed, the same numbers.
    again = browser.critical_speeds(uncertainty="monte-carlo", samples=2000, seed=1)
    assert again["weave_speed_sigma"] == mc["weave_speed_sigma"]


def test_eigenvalues_with_uncertainty_return_sigma(browser):
    plain = browser.eigenvalues(SPEEDS)
    ev, sigma = browser.eigenvalues(SPEEDS, uncertainty="first-order")
    np.testing.assert_array_equal(ev, plain)
    assert sigma.shape == (len(SPEEDS), 4, 2) and sigma.dtype == np.float64
    finite = sigma[np.isfinite(sigma)]
    assert finite.size > 0.99 * sigma.size and (finite >= 0).all()
    # A real eigenvalue has an exact imaginary part.
    real = np.isfinite(sigma[..., 1]) & (plain.imag == 0)
    assert (sigma[..., 1][real] == 0).all()
    ev_mc, sigma_mc = browser.eigenvalues([3.0, 6.0, 8.0], uncertainty="monte-carlo", samples=2000)
    _, sigma_fo = browser.eigenvalues([3.0, 6.0, 8.0], uncertainty="first-order")
    np.testing.assert_array_equal(ev_mc, browser.eigenvalues([3.0, 6.0, 8.0]))
    big = sigma_fo > 1e-3
    np.testing.assert_allclose(sigma_mc[big], sigma_fo[big], rtol=0.15)


def test_budget_shares_sum_to_one(browser):
    budget = browser.budget()
    measurements = set(open(BROWSER).read().split())  # the file's keys are among its words
    for what in ("weave_speed", "capsize_speed"):
        shares = budget[what]
        assert shares, what
        values = [s for _, s in shares]
        assert sum(values) == pytest.approx(1.0, abs=1e-12), what
        assert values == sorted(values, reverse=True) and all(0 < s <= 1 for s in values)
        assert all(name in measurements for name, _ in shares), shares
    # The shares split the first-order variance of the critical speed.
    assert browser.budget(SPEEDS) == budget


def test_a_bad_measured_file_raises_input_error():
    # Silver's file has no `dF` (BicycleParameters fails on it with KeyError: 'dF').
    with pytest.raises(bikedyn.InputError, match="dF") as e:
        Bicycle.from_file(SILVER)
    assert not isinstance(e.value, bikedyn.ParameterError)
    assert isinstance(e.value, ValueError)


def test_a_bad_measurement_value_raises_input_error(tmp_path):
    text = BROWSER.read_text().splitlines()
    bad = [("mR = -3.11+/-0.02" if line.startswith("mR ") else line) for line in text]
    assert bad != text
    path = tmp_path / "BadMeasured.txt"
    path.write_text("\n".join(bad) + "\n")
    with pytest.raises(bikedyn.InputError, match="mR"):
        quietly(path)


def test_without_uncertainty_it_says_so(browser):
    bike = Bicycle.benchmark()
    for call in (bike.sigma, bike.covariance, bike.budget,
                 lambda: bike.critical_speeds(uncertainty="first-order"),
                 lambda: bike.eigenvalues([5.0], uncertainty="monte-carlo")):
        with pytest.raises(bikedyn.InputError, match="no uncertainty"):
            call()
    with pytest.raises(bikedyn.InputError, match="`uncertainty` must be"):
        browser.eigenvalues([5.0], uncertainty="second-order")
    with pytest.raises(bikedyn.InputError, match="`uncertainty` must be"):
        browser.critical_speeds(uncertainty=1)
    with pytest.raises(bikedyn.InputError, match="settings of uncertainty='monte-carlo'"):
        browser.critical_speeds(samples=100)
    with pytest.raises(bikedyn.InputError, match="settings of uncertainty='monte-carlo'"):
        browser.eigenvalues([5.0], uncertainty="first-order", seed=3)
    with pytest.raises(bikedyn.InputError, match="`samples` must be"):
        browser.critical_speeds(uncertainty="monte-carlo", samples=-1)
    with pytest.raises(bikedyn.InputError, match="at least 2 samples"):
        browser.critical_speeds(uncertainty="monte-carlo", samples=1)
    # Without `uncertainty` the results are as before.
    assert isinstance(browser.eigenvalues([5.0]), np.ndarray)
    assert "weave_speed_sigma" not in browser.critical_speeds()


def test_pickle_keeps_the_uncertainty(browser):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", bikedyn.ParameterWarning)
        copy = pickle.loads(pickle.dumps(browser))
    assert copy == browser
    assert copy.sigma() == browser.sigma()
    assert copy.uncertainty_basis == browser.uncertainty_basis


def test_eigenvalue_plot_draws_sigma_bands(browser):
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    from matplotlib.collections import PolyCollection

    from bikedyn import plot

    v = np.linspace(0.0, 10.0, 101)
    ax = plot.eigenvalues(browser, v, uncertainty="first-order")
    bands = [c for c in ax.collections if isinstance(c, PolyCollection)]
    assert len(bands) == 4
    ev, sigma = browser.eigenvalues(v, uncertainty="first-order")
    # Each band runs from Re λ − σ to Re λ + σ of its column.
    for k, band in enumerate(bands):
        y = np.concatenate([path.vertices[:, 1] for path in band.get_paths()])
        inside = np.isfinite(sigma[:, k, 0])
        assert y.min() == pytest.approx(np.min((ev[:, k].real - sigma[:, k, 0])[inside]))
        assert y.max() == pytest.approx(np.max((ev[:, k].real + sigma[:, k, 0])[inside]))
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    c = browser.critical_speeds(v, uncertainty="first-order")
    assert "±1σ of the real parts (first-order)" in labels
    assert f"weave speed {c['weave_speed']:.4f} ± {c['weave_speed_sigma']:.4f} m/s" in labels
    # Without uncertainty, no bands.
    assert not [c for c in plot.eigenvalues(browser, v).collections if isinstance(c, PolyCollection)]


def test_plot_with_monte_carlo_draws_the_run_s_sigma(browser):
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.collections import PolyCollection

    from bikedyn import plot

    v = np.linspace(3.0, 6.0, 61)
    ax = plot.eigenvalues(browser, v, uncertainty="monte-carlo", samples=300, seed=2)
    run = browser.monte_carlo(v, samples=300, seed=2)
    ev = browser.eigenvalues(v)
    bands = [c for c in ax.collections if isinstance(c, PolyCollection)]
    assert len(bands) == 4
    for k, band in enumerate(bands):
        y = np.concatenate([path.vertices[:, 1] for path in band.get_paths()])
        s = run["eigenvalue_sigmas"][:, k, 0]
        assert y.max() == pytest.approx(np.max(ev[:, k].real + s))
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    c = browser.critical_speeds(v)
    assert f"weave speed {c['weave_speed']:.4f} ± {run['weave_speed_sigma']:.4f} m/s" in labels
