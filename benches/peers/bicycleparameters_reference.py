"""Reference numbers for the measured bicycles of BicycleParameters, computed by BicycleParameters.

Reads every parameter file copied into tests/data/bicycleparameters (its app-data text files
and its YAML parameter sets) the way BicycleParameters reads them, and writes, per file:

- the 26 benchmark parameters BicycleParameters takes from it (principal sets converted by
  its own `Moore2019ParameterSet.to_parameterization("Meijaard2007")`);
- the eigenvalues of its `Meijaard2007Model` state matrix at a few speeds;
- its weave and capsize speeds: the lowest speed in 0-10 m/s where a complex pair's real
  part falls through zero, and where a real eigenvalue rises through zero, each refined by
  SciPy's brentq on the real part of that eigenvalue (numpy eigenvalues).

Run it in the peer harness's venv (benches/peers/run makes it):

    benches/peers/.venv/bin/python benches/peers/bicycleparameters_reference.py

It rewrites tests/data/bicycleparameters/reference.json.
"""

import json
import os
import pathlib

import bicycleparameters
import numpy as np
import yaml
from bicycleparameters.io import load_parameter_text_file
from bicycleparameters.models import Meijaard2007Model
from bicycleparameters.parameter_sets import (Meijaard2007ParameterSet,
                                              Moore2019ParameterSet)
from scipy.optimize import brentq

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "bicycleparameters"
KEYS = ["w", "c", "lam", "g", "rR", "mR", "IRxx", "IRyy", "xB", "zB", "mB", "IBxx",
        "IByy", "IBzz", "IBxz", "xH", "zH", "mH", "IHxx", "IHyy", "IHzz", "IHxz", "rF",
        "mF", "IFxx", "IFyy"]
SPEEDS = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0]


def nominal(x):
    return float(getattr(x, "nominal_value", x))


def read(path):
    """Benchmark parameters (with v) as BicycleParameters reads the file."""
    if path.suffix == ".txt":
        raw = load_parameter_text_file(str(path))
        return {k: nominal(v) for k, v in raw.items()}, "text"
    with open(path) as f:
        doc = yaml.load(f, Loader=yaml.FullLoader)
    values = doc.get("values", doc)
    principal = doc.get("parameterization") == "principal" or "mD" in values
    if principal:
        values = {k: float(v) for k, v in values.items()}
        converted = Moore2019ParameterSet(values).to_parameterization("Meijaard2007")
        return {k: float(v) for k, v in converted.parameters.items()}, "principal"
    return {k: float(v) for k, v in values.items()}, "benchmark"


def main():
    out = {
        "source": "BicycleParameters %s (https://github.com/moorepants/BicycleParameters, "
                  "BSD-2-Clause): app-data text files and tests/parameter_sets YAML sets, "
                  "read and analysed by BicycleParameters itself "
                  "(benches/peers/bicycleparameters_reference.py)" % bicycleparameters.__version__,
        "speeds": SPEEDS,
        "bicycles": {},
    }
    # The Whipple-model sets; yaml/mooreriderlean2012-*.yml is the leaning-rider set of
    # tests/data/bicycleparameters/rider_lean/make_reference.py, another model.
    files = sorted((DATA / "text").glob("*.txt")) + sorted(
        p for p in (DATA / "yaml").glob("*.yml") if not p.name.startswith("mooreriderlean2012"))
    for path in files:
        par, kind = read(path)
        par.setdefault("v", 5.0)
        values = {k: par[k] for k in KEYS + ["v"]}
        model = Meijaard2007Model(Meijaard2007ParameterSet(values, True))

        def eig(v):
            a, _ = model.form_state_space_matrices(v=v)
            return np.linalg.eigvals(a)

        def is_complex(lam):
            return abs(lam.imag) > 1e-12 * (abs(lam.real) + abs(lam.imag))

        grid = np.linspace(0.0, 10.0, 1001)
        weave = capsize = None
        # Weave: the largest real part among complex eigenvalues falls through zero.
        for v0, v1 in zip(grid[:-1], grid[1:]):
            def pair(v):
                c = [l.real for l in eig(v) if is_complex(l)]
                return max(c) if c else None
            a, b = pair(v0), pair(v1)
            # At v = 0 a pair on the imaginary axis has a real part of round-off size:
            # no crossing there.
            if a is not None and b is not None and a > 1e-9 and b <= 0:
                weave = brentq(lambda v: pair(v), v0, v1, xtol=1e-15, rtol=1e-15)
                break
        # Capsize: above the weave speed, a real eigenvalue rises through zero.
        start = weave if weave is not None else 0.0
        for v0, v1 in zip(grid[:-1], grid[1:]):
            if v1 <= start:
                continue
            def real_max(v):
                r = [l.real for l in eig(v) if not is_complex(l)]
                return max(r) if r else None
            a, b = real_max(max(v0, start)), real_max(v1)
            if a is not None and b is not None and a < 0 <= b:
                capsize = brentq(lambda v: real_max(v), max(v0, start), v1,
                                 xtol=1e-15, rtol=1e-15)
                break
        eigenvalues = []
        for v in SPEEDS:
            ev = sorted(eig(v), key=lambda l: (-l.real, -l.imag))
            eigenvalues.append([[float(l.real), float(l.imag)] for l in ev])
        out["bicycles"][str(path.relative_to(DATA))] = {
            "read_as": kind,
            "parameters": {k: par[k] for k in KEYS},
            "eigenvalues": eigenvalues,
            "weave_speed": weave,
            "capsize_speed": capsize,
        }
    target = DATA / "reference.json"
    tmp = target.with_suffix(".tmp")
    with open(tmp, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    os.replace(tmp, target)
    print("wrote", target, "for", len(out["bicycles"]), "files")


if __name__ == "__main__":
    main()
