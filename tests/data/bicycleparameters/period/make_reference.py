"""A real pendulum record and BicycleParameters' own period fitted to it.

The record is the one sample pendulum file BicycleParameters ships,
`bicycleparameters/tests/sample_data/BrowserForkCompoundFirst1.mat` (the fork of the
Browserins bicycle swinging as a compound pendulum, its rate gyro's output in volts, 30 s at
1000 Hz). The installed package's copy is used; its SHA-256 is checked against the copy in
the repository at commit e061bc9c827787b32602144e2a3d7b841eeae734.

This script

1. reads the .mat file with `bicycleparameters.io.load_pendulum_mat_file`;
2. cuts it as BicycleParameters' pipeline does for a record with a sample rate
   (`period.get_period_from_truncated` -> `period.select_good_data(data, 0.1)`: from the
   largest deviation from the mean to the last sample more than 10 % of it above the mean);
3. writes that cut record to `BrowserForkCompoundFirst1.csv`: a header line and the columns
   time in seconds (`i / 1000`, written `%.3f`, as `get_period` builds it) and the rate in
   volts written `%.6f` (the gyro's data are quantized in steps of 5.08e-3 V, so the
   rounding, at most 5e-7 V, changes nothing; it keeps the file at about 0.5 MB);
4. reads the CSV back with numpy and calls BicycleParameters' period fit,
   `period.get_period(rate, time, plot_file)`, on exactly those numbers (the same doubles
   bike-core's `read_record` parses), capturing the parameters that its
   `scipy.optimize.leastsq` call returns (by wrapping `period.leastsq`);
5. refits from there with tight tolerances and period.py's analytic Jacobian
   (`leastsq(..., Dfun=jac_fitfunc, ftol=1e-15, xtol=1e-15)`; with leastsq's default
   forward-difference Jacobian the refit stops 2.5e-10 (relative period) short), to show
   how far the default tolerances (1.49e-8) leave BicycleParameters from the least squares
   optimum, which bounds the agreement one can ask of an independent fit; the
   period's sigma at the tight optimum is computed both as period.py does (the
   uncertainties package with independent omega_n and zeta, i.e. the diagonal of the
   covariance only) and with the full 5 x 5 covariance;
6. also runs the whole pipeline on the .mat file (`get_period_from_truncated(data, 1000,
   ...)`), which fits x = linspace(0, (n - 1) / 1000, n) and the unrounded voltages;

and writes everything to `reference.json` (floats as Python's repr, full precision). A
second run writes byte-identical files. Run it in the peer harness's venv:

    benches/peers/.venv/bin/python tests/data/bicycleparameters/period/make_reference.py
"""

import hashlib
import json
import math
import os
import platform
import tempfile

import numpy as np
import scipy
import scipy.optimize
import uncertainties

import bicycleparameters
from bicycleparameters import period
from bicycleparameters.io import load_pendulum_mat_file

HERE = os.path.dirname(os.path.abspath(__file__))
COMMIT = "e061bc9c827787b32602144e2a3d7b841eeae734"
SOURCE = "bicycleparameters/tests/sample_data/BrowserForkCompoundFirst1.mat"
SHA256 = "07ade1940805b00d972957fc9cf9ec649d0cade6af0c62486d8861a00a2c2b4f"
CSV = "BrowserForkCompoundFirst1.csv"


def period_sigma(p, sig, cov=None):
    """sigma of T = 2 pi / (omega_n sqrt(1 - zeta^2)) to first order."""
    zeta, wn = p[3], p[4]
    T = 2.0 * math.pi / (wn * math.sqrt(1.0 - zeta**2))
    dT = np.zeros(5)
    dT[4] = -T / wn
    dT[3] = T * zeta / (1.0 - zeta**2)
    if cov is None:
        return math.sqrt((dT[4] * sig[4]) ** 2 + (dT[3] * sig[3]) ** 2)
    return math.sqrt(dT @ cov @ dT)


def covariance(p, t, y):
    """As period.get_period: s^2 (J^T J)^-1 with s^2 = SSE / (n - 5)."""
    fit = fitfunc(p, t)
    _, sse, _, _ = period.fit_goodness(y, fit)
    s2 = sse / (len(y) - len(p))
    jac = period.jac_fitfunc(p, t)
    return s2 * np.linalg.inv(jac.T @ jac), float(np.sum((fit - y) ** 2))


def fitfunc(p, t):
    """period.get_period's (local) fit function."""
    b = np.exp(-p[3] * p[4] * t)
    c = p[1] * np.sin(p[4] * np.sqrt(1 - p[3] ** 2) * t)
    d = p[2] * np.cos(p[4] * np.sqrt(1 - p[3] ** 2) * t)
    return p[0] + b * (c + d)


def floats(a):
    return [float(v) for v in a]


def main():
    mat = os.path.join(os.path.dirname(bicycleparameters.__file__), "tests", "sample_data",
                       "BrowserForkCompoundFirst1.mat")
    with open(mat, "rb") as f:
        digest = hashlib.sha256(f.read()).hexdigest()
    assert digest == SHA256, f"{mat}: sha256 {digest}, expected {SHA256}"
    record = load_pendulum_mat_file(mat)
    rate_hz = int(record["ActualRate"])
    data = np.asarray(record["data"], dtype=float)
    cut = period.select_good_data(data, 0.1)
    start = int(np.argmax(np.abs(data - np.mean(data))))

    path = os.path.join(HERE, CSV)
    with open(path, "w", newline="\n") as f:
        f.write("time_s,rate_V\n")
        for i, v in enumerate(cut):
            f.write(f"{i / rate_hz:.3f},{v:.6f}\n")
    table = np.loadtxt(path, delimiter=",", skiprows=1)
    t, y = table[:, 0].copy(), table[:, 1].copy()

    captured = {}
    leastsq = period.leastsq

    def capture(func, x0, *args, **kwargs):
        out = leastsq(func, x0, *args, **kwargs)
        captured["p0"] = floats(x0)
        captured["p1"] = floats(out[0])
        captured["ier"] = int(out[1])
        return out

    with tempfile.TemporaryDirectory() as tmp:
        period.leastsq = capture
        try:
            T = period.get_period(y, t, os.path.join(tmp, "fit.png"))
        finally:
            period.leastsq = leastsq
        T_mat = period.get_period_from_truncated(data, rate_hz, os.path.join(tmp, "mat.png"))

    p1 = np.array(captured["p1"])
    cov1, ssr1 = covariance(p1, t, y)
    sig1 = np.sqrt(cov1.diagonal())

    errfunc = lambda p, t, y: fitfunc(p, t) - y  # noqa: E731
    jacobian = lambda p, t, y: period.jac_fitfunc(p, t)  # noqa: E731
    tight, ier = scipy.optimize.leastsq(errfunc, p1, args=(t, y), Dfun=jacobian, ftol=1e-15,
                                        xtol=1e-15, maxfev=100000)
    cov2, ssr2 = covariance(tight, t, y)
    sig2 = np.sqrt(cov2.diagonal())
    T2 = 2.0 * math.pi / (tight[4] * math.sqrt(1.0 - tight[3] ** 2))

    out = {
        "source": {
            "repository": "https://github.com/moorepants/BicycleParameters",
            "commit": COMMIT,
            "file": SOURCE,
            "sha256": SHA256,
            "bicycle": record["bicycle"],
            "part": record["part"],
            "pendulum": record["pendulum"],
            "sample_rate_hz": rate_hz,
            "samples": int(len(data)),
        },
        "record": {
            "file": CSV,
            "columns": ["time_s", "rate_V"],
            "first_sample": start,
            "samples": int(len(t)),
            "cut": "period.select_good_data(data, 0.1)",
        },
        "bicycleparameters": {
            "call": "period.get_period(rate, time, plot_file) on the CSV's numbers",
            "period": T.nominal_value,
            "period_sigma": T.std_dev,
            "parameter_names": ["A", "B", "C", "zeta", "omega_n"],
            "initial_guess": captured["p0"],
            "parameters": captured["p1"],
            "parameter_sigmas": floats(sig1),
            "leastsq_ier": captured["ier"],
            "ssr": ssr1,
        },
        "pipeline_on_mat": {
            "call": "period.get_period_from_truncated(data, 1000, plot_file) on the .mat",
            "period": T_mat.nominal_value,
            "period_sigma": T_mat.std_dev,
        },
        "tight_optimum": {
            "call": "scipy.optimize.leastsq from the parameters above, Dfun = "
                    "period.jac_fitfunc, ftol = xtol = 1e-15",
            "period": T2,
            "period_sigma": period_sigma(tight, sig2),
            "period_sigma_full_covariance": period_sigma(tight, sig2, cov2),
            "parameters": floats(tight),
            "parameter_sigmas": floats(sig2),
            "leastsq_ier": int(ier),
            "ssr": ssr2,
            "residual_rms": math.sqrt(ssr2 / len(t)),
            "bicycleparameters_period_relative_offset": (T.nominal_value - T2) / T2,
        },
        "versions": {
            "python": platform.python_version(),
            "bicycleparameters": bicycleparameters.__version__,
            "numpy": np.__version__,
            "scipy": scipy.__version__,
            "uncertainties": uncertainties.__version__,
        },
    }
    with open(os.path.join(HERE, "reference.json"), "w", newline="\n") as f:
        json.dump(out, f, indent=2)
        f.write("\n")


if __name__ == "__main__":
    main()
