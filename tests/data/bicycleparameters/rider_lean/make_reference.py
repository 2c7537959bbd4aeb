"""Reference numbers for Moore's (2012) leaning-rider bicycle, computed by BicycleParameters.

BicycleParameters 1.5.2 implements the leaning-rider extension of Moore's dissertation
("Human Control of a Bicycle", UC Davis 2012, chapter "Extensions of the Whipple Model",
section "Leaning rider extension") as `MooreRiderLean2012Model`, whose linear equations are
the SymPy transcription of the dissertation's Autolev derivation
(`src/extensions/lean/RiderLean.al` of the repository moorepants/dissertation). This script
takes its parameter set `mooreriderlean2012_browser_jason` (Jason sitting on the Browser,
upper body G free to lean relative to the rear frame C about a horizontal axis fixed in C)
and writes:

- `../yaml/mooreriderlean2012-browserjason.yml`: the set as `ParameterSet.to_yaml` writes it
  (top-level `parameterization: MooreRiderLean2012`, the 37 keys under `values:`), read back
  here with BicycleParameters' own reader (`_from_yaml`) to check that it round-trips;
- `reference.json`: for two lean joints, the set's own (free joint, `k9 = c9 = 0`) and the
  passive joint of the dissertation's second figure (`k9 = 128 N m/rad`, `c9 = 50 N m s/rad`,
  `src/extensions/lean/riderlean.py`), the state and input matrices
  `MooreRiderLean2012Model(set).form_state_space_matrices(v=..., k9=..., c9=...)` (12 states
  `[q1, q2, q3, q4, q6, q7, q8, q9, u4, u6, u7, u9]`, 3 inputs `[T4, T7, T9]`) at the
  speeds below, and the eigenvalues of each `A` (numpy's LAPACK), with the package versions.

Run it in the peer harness's venv (benches/peers/run makes it):

    benches/peers/.venv/bin/python tests/data/bicycleparameters/rider_lean/make_reference.py

Read by `tests/reference/rider_lean.rs`.
"""

import json
import pathlib
import platform

import bicycleparameters
import numpy as np
from bicycleparameters.models import MooreRiderLean2012Model
from bicycleparameters.parameter_dicts import mooreriderlean2012_browser_jason
from bicycleparameters.parameter_sets import MooreRiderLean2012ParameterSet

HERE = pathlib.Path(__file__).resolve().parent
YAML = HERE.parent / "yaml" / "mooreriderlean2012-browserjason.yml"
SPEEDS = [0.0, 1.0, 2.5, 4.0, 5.5, 8.0, 10.0]
JOINTS = [
    {"name": "free", "k9": 0.0, "c9": 0.0},
    {"name": "passive", "k9": 128.0, "c9": 50.0},
]


def main():
    par_set = MooreRiderLean2012ParameterSet(mooreriderlean2012_browser_jason)
    par_set.to_yaml(str(YAML))
    back = MooreRiderLean2012ParameterSet._from_yaml(str(YAML))
    assert back.parameters == par_set.parameters, "the YAML set reads back unchanged"
    model = MooreRiderLean2012Model(back)
    out = {
        "source": "BicycleParameters %s (https://github.com/moorepants/BicycleParameters, "
                  "BSD-2-Clause): MooreRiderLean2012Model(MooreRiderLean2012ParameterSet("
                  "mooreriderlean2012_browser_jason)).form_state_space_matrices, "
                  "tests/data/bicycleparameters/rider_lean/make_reference.py"
                  % bicycleparameters.__version__,
        "versions": {
            "bicycleparameters": bicycleparameters.__version__,
            "numpy": np.__version__,
            "python": platform.python_version(),
        },
        "file": "yaml/" + YAML.name,
        "parameters": dict(back.parameters),
        "states": MooreRiderLean2012Model.state_vars,
        "inputs": MooreRiderLean2012Model.input_vars,
        "speeds": SPEEDS,
        "joints": [],
    }
    for joint in JOINTS:
        entry = dict(joint, a=[], b=[], eigenvalues=[])
        for v in SPEEDS:
            a, b = model.form_state_space_matrices(v=v, k9=joint["k9"], c9=joint["c9"])
            entry["a"].append(a.tolist())
            entry["b"].append(b.tolist())
            ev = np.linalg.eigvals(a)
            entry["eigenvalues"].append([[float(z.real), float(z.imag)] for z in ev])
        out["joints"].append(entry)
    (HERE / "reference.json").write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
