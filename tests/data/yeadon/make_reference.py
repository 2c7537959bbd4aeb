"""What yeadon 2.0.1 computes for the measurement and configuration files of this directory.

Run in the peer harness's venv (``benches/peers/run`` makes it; yeadon 2.0.1 comes with
BicycleParameters 1.5.2):

    benches/peers/.venv/bin/python tests/data/yeadon/make_reference.py

writes ``reference.json`` next to this script, read by ``tests/reference/human.rs``. Floats
are written with ``repr`` precision (JSON numbers that read back to the same doubles).

The cases:

* every rider of BicycleParameters (``riders/*YeadonMeas.txt``) in yeadon's zero
  configuration with each of its three density sets, with each configuration file
  BicycleParameters ships for that rider (``riders/<Rider><Bicycle>YeadonCFG.txt``) and each
  density set, in the configuration of yeadon's own regression test that turns every joint
  (``crazy``), and without the symmetrization of the limbs;
* yeadon's sample measurements (``samples/*.txt``) likewise;
* the numbers yeadon's own tests assert (``yeadon/tests/test_human.py`` of yeadon 2.0.1,
  with their tolerances), and the messages of its input-error tests.

Two behaviours of yeadon 2.0.1 that the script works around, so that every case is what the
files say:

* ``Human.scale_human_by_mass`` (called when the measurement file gives ``totalmass``)
  multiplies the densities of the class attribute ``Human.segmental_densities``, so that
  every later ``Human`` starts from scaled densities; the script restores the published
  densities before each case.
* ``Human(measurements, "file")`` reads a configuration file without rebuilding the
  segments, so the properties it returns are those of the zero configuration; the script
  applies configuration files with ``Human.set_CFG_from_file``, which rebuilds them.
* After scaling the densities to a measured mass, ``scale_human_by_mass`` checks
  ``round(measured, 2) == round(mass, 2)``, which fails when the measured mass lies on a
  half hundredth (78.745 kg: 78.75 against the model's 78.74499999999999 rounded to 78.74)
  and raises although the scaling succeeded. The script's ``Human`` lets that one check pass
  when the two masses agree to 1e-12 relative, and marks the case
  (``"yeadon_rounding_check": "failed"``).
"""

import copy
import glob
import json
import os
import platform
import sys

import numpy as np
import yaml
import yeadon
from yeadon import human as hum

HERE = os.path.dirname(os.path.abspath(__file__))
DENSITIES = copy.deepcopy(hum.Human.segmental_densities)
DENSITY_SETS = ["Dempster", "Chandler", "Clauser"]
SEGMENTS = ["P", "T", "C", "A1", "A2", "B1", "B2", "J1", "J2", "K1", "K2"]

# The configuration of yeadon's test_crazy_CFG_regression: every joint turned.
CRAZY = {
    "somersault": 0.20 * np.pi,
    "tilt": 0.10 * np.pi,
    "twist": 0.30 * np.pi,
    "PTsagittalFlexion": 0.35 * np.pi,
    "PTbending": -0.18 * np.pi,
    "TCspinalTorsion": -0.08 * np.pi,
    "TCsagittalSpinalFlexion": 0.13 * np.pi,
    "CA1extension": -0.42 * np.pi,
    "CA1adduction": 0.19 * np.pi,
    "CA1rotation": 0.38 * np.pi,
    "CB1extension": -0.13 * np.pi,
    "CB1abduction": 0.32 * np.pi,
    "CB1rotation": 0.48 * np.pi,
    "A1A2extension": -0.45 * np.pi,
    "B1B2extension": -0.31 * np.pi,
    "PJ1extension": 0.26 * np.pi,
    "PJ1adduction": 0.37 * np.pi,
    "PK1extension": -0.21 * np.pi,
    "PK1abduction": 0.29 * np.pi,
    "J1J2flexion": 0.23 * np.pi,
    "K1K2flexion": 0.41 * np.pi,
}


def rel(path):
    return os.path.relpath(path, HERE).replace(os.sep, "/")


def vector(v):
    return [float(x) for x in np.asarray(v).ravel()]


def matrix(m):
    return [[float(x) for x in row] for row in np.asarray(m)]


class Human(hum.Human):
    """yeadon's Human, but for its rounding check after scaling to a measured mass."""

    def scale_human_by_mass(self, measmass):
        try:
            super().scale_human_by_mass(measmass)
        except Exception as e:
            if "did not succeed" not in str(e) or abs(self.mass - measmass) > 1e-12 * measmass:
                raise
            self.rounding_check_failed = True


def human(measurements, configuration=None, density_set="Dempster", symmetric=True):
    """A yeadon Human from a measurement file, in the zero configuration, a configuration
    file's (a path) or a dict's."""
    hum.Human.segmental_densities = copy.deepcopy(DENSITIES)
    h = Human(measurements, symmetric=symmetric, density_set=density_set)
    if isinstance(configuration, str):
        h.set_CFG_from_file(configuration)
    elif configuration is not None:
        h.set_CFG_dict(dict(configuration))
    return h


def properties(h, solids=False):
    out = {
        "mass": float(h.mass),
        "center_of_mass": vector(h.center_of_mass),
        "inertia": matrix(h.inertia),
        "segments": {},
    }
    for name in SEGMENTS:
        s = getattr(h, name)
        out["segments"][name] = {
            "mass": float(s.mass),
            "center_of_mass": vector(s.center_of_mass),
            "inertia": matrix(s.inertia),
            "pos": vector(s.pos),
            "end_pos": vector(s.end_pos),
            "rot_mat": matrix(s.rot_mat),
        }
    if solids:
        out["solids"] = {}
        for s in h._s + h._a_solids + h._b_solids + h._j_solids + h._k_solids:
            out["solids"][s.label.split(":")[0]] = {
                "mass": float(s.mass),
                "center_of_mass": vector(s.center_of_mass),
                "inertia": matrix(s.inertia),
                "pos": vector(s.pos),
                "end_pos": vector(s.end_pos),
            }
    return out


def case(name, measurements, configuration, density_set, symmetric=True, solids=False):
    h = human(measurements, configuration, density_set, symmetric)
    out = {
        "name": name,
        "measurements": rel(measurements),
        "configuration_file": rel(configuration) if isinstance(configuration, str) else None,
        "configuration": {k: float(v) for k, v in h.CFG.items()},
        "density_set": density_set,
        "symmetric": symmetric,
        "measured_mass": float(h.meas_mass) if h.meas_mass > 0 else None,
    }
    if getattr(h, "rounding_check_failed", False):
        out["yeadon_rounding_check"] = "failed"
    out.update(properties(h, solids))
    return out


def configuration_files(rider):
    return sorted(glob.glob(os.path.join(HERE, "riders", rider + "*YeadonCFG.txt")))


def cases():
    out = []
    riders = sorted(
        os.path.basename(p)[: -len("YeadonMeas.txt")]
        for p in glob.glob(os.path.join(HERE, "riders", "*YeadonMeas.txt"))
    )
    people = [("riders", r, os.path.join(HERE, "riders", r + "YeadonMeas.txt")) for r in riders]
    for sample in ["male1", "male2", "male3", "male4", "female1"]:
        people.append(("samples", sample, os.path.join(HERE, "samples", sample + ".txt")))
    people.append(
        ("samples", "male1_scale", os.path.join(HERE, "samples", "tests", "male1_scale.txt"))
    )
    for kind, who, meas in people:
        for d in DENSITY_SETS:
            out.append(case(f"{who}/zero/{d}", meas, None, d, solids=(who == "Jason" and d == "Dempster")))
            for cfg in configuration_files(who) if kind == "riders" else []:
                label = os.path.basename(cfg)[len(who) : -len("YeadonCFG.txt")]
                out.append(case(f"{who}/{label}/{d}", meas, cfg, d))
        out.append(case(f"{who}/crazy/Dempster", meas, CRAZY, "Dempster", solids=(who == "Jason")))
        out.append(case(f"{who}/zero/Dempster/asymmetric", meas, None, "Dempster", symmetric=False))
        out.append(
            case(f"{who}/crazy/Dempster/asymmetric", meas, CRAZY, "Dempster", symmetric=False)
        )
    return out


def yeadon_tests():
    """The values yeadon 2.0.1's tests (yeadon/tests/test_human.py) assert, as they assert
    them: ``decimal`` for numpy's assert_almost_equal (|a - b| < 1.5 10^-decimal), ``atol`` and
    ``rtol`` for assert_allclose."""
    male1 = "samples/male1.txt"
    out = [
        {
            "test": "test_init_default_cfg",
            "measurements": male1,
            "density_set": "Dempster",
            "mass": 58.200488588422544,
            "mass_decimal": 7,
            "inertia_diagonal": [9.63093850, 9.99497872, 5.45117742e-01],
            "center_of_mass": [0.0, 0.0, 1.19967938e-02],
            "atol": 1e-15,
            "rtol": 1e-7,
        },
        {
            "test": "test_density_set",
            "measurements": male1,
            "density_set": "Chandler",
            "mass": 54.639701113740323,
            "mass_decimal": 7,
            "inertia_diagonal": [9.26910316, 9.61346162, 0.512454528],
            "center_of_mass": [0.0, 0.0, 2.08057425e-03],
            "atol": 1e-15,
            "rtol": 1e-7,
        },
        {
            "test": "test_density_set",
            "measurements": male1,
            "density_set": "Clauser",
            "mass": 59.061501074879487,
            "mass_decimal": 7,
            "inertia_diagonal": [9.6382444, 10.002298, 0.550455953],
            "center_of_mass": [0.0, 0.0, 0.0176605046],
            "atol": 1e-15,
            "rtol": 1e-7,
        },
        {
            "test": "test_crazy_CFG_regression",
            "measurements": male1,
            "density_set": "Dempster",
            "configuration": CRAZY,
            "mass": 58.2004885884,
            "mass_decimal": 7,
            "center_of_mass": [-0.04602766, -0.17716871, -0.05332974],
            "center_of_mass_rtol": 1e-7,
            "inertia": [
                [2.89276755, 0.43049026, -0.80508996],
                [0.43049026, 4.37335248, 0.17229662],
                [-0.80508996, 0.17229662, 4.13153827],
            ],
            "atol": 1e-6,
            "rtol": 1e-7,
        },
        {
            "test": "test_segment_pos",
            "measurements": male1,
            "density_set": "Dempster",
            "segment_z": {
                "A1.pos": 0.472,
                "A1.end_pos": 0.2085,
                "B1.pos": 0.472,
                "B1.end_pos": 0.2085,
                "J2.pos": -0.424,
                "J2.end_pos": -1.02,
            },
            "decimal": 7,
        },
        {
            "test": "test_scale_human_by_mass",
            "measurements": "samples/tests/male1_scale.txt",
            "density_set": "Dempster",
            "mass": 100.0,
            "note": "yeadon asserts h2.mass == 100 exactly",
        },
    ]
    # Check them against this yeadon, so that the file records values that hold.
    for t in out:
        h = human(os.path.join(HERE, t["measurements"]), t.get("configuration"), t["density_set"])
        if "mass" in t:
            assert abs(h.mass - t["mass"]) < 1.5 * 10 ** -t.get("mass_decimal", 7), t
        if "inertia_diagonal" in t:
            np.testing.assert_allclose(h.inertia, np.diag(t["inertia_diagonal"]), atol=t["atol"], rtol=t["rtol"])
        if "inertia" in t:
            np.testing.assert_allclose(h.inertia, t["inertia"], atol=t["atol"], rtol=t["rtol"])
        if "center_of_mass" in t:
            np.testing.assert_allclose(
                h.center_of_mass.ravel(), t["center_of_mass"], atol=t.get("atol", 0), rtol=t.get("center_of_mass_rtol", 1e-7)
            )
        for key, z in t.get("segment_z", {}).items():
            seg, attr = key.split(".")
            assert abs(getattr(getattr(h, seg), attr)[2, 0] - z) < 1.5e-7, key
    return out


def error_messages():
    """yeadon's message for each of its bad input files (yeadon/tests/test_human.py's
    test_read_measurements and test_read_CFG): the key the message names."""
    out = []
    for name, meas, cfg in [
        ("male1_badkey", "samples/tests/male1_badkey.txt", None),
        ("male1_badval", "samples/tests/male1_badval.txt", None),
        ("male1_mcf", "samples/tests/male1_mcf.txt", None),
        ("male1_missingkey", "samples/tests/male1_missingkey.txt", None),
        ("CFG_badkey", "samples/male1.txt", "samples/tests/CFG_badkey.txt"),
        ("CFG_badval", "samples/male1.txt", "samples/tests/CFG_badval.txt"),
        ("CFG_missingkey", "samples/male1.txt", "samples/tests/CFG_missingkey.txt"),
    ]:
        hum.Human.segmental_densities = copy.deepcopy(DENSITIES)
        try:
            hum.Human(os.path.join(HERE, meas), os.path.join(HERE, cfg) if cfg else None)
        except Exception as e:  # yeadon raises ValueError and bare Exception
            out.append({"file": name, "measurements": meas, "configuration": cfg, "yeadon": str(e)})
        else:
            raise AssertionError(f"yeadon accepted {name}")
    return out


def dumps(data):
    """JSON with one line per top-level key and per item of a top-level list (a case per
    line), compact within."""

    def compact(v):
        return json.dumps(v, separators=(",", ":"))

    lines = []
    for key, value in data.items():
        if isinstance(value, list):
            items = ",\n  ".join(compact(v) for v in value)
            lines.append(f"{compact(key)}:[\n  {items}\n ]")
        else:
            lines.append(f"{compact(key)}:{compact(value)}")
    return "{\n " + ",\n ".join(lines) + "\n}\n"


def main():
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        data = {
            "about": (
                "yeadon 2.0.1's mass (kg), mass centre (m, from the centre of the Ls0 stadium) "
                "and inertia (kg m^2, about the mass centre) of the whole body and of each "
                "segment, in yeadon's global frame (x left, y back, z up), for the files of "
                "this directory; written by make_reference.py."
            ),
            "versions": {
                "yeadon": yeadon.__version__,
                "numpy": np.__version__,
                "pyyaml": yaml.__version__,
                "python": platform.python_version(),
            },
            "densities": DENSITIES,
            "cases": cases(),
            "yeadon_tests": yeadon_tests(),
            "errors": error_messages(),
        }
        data["warnings"] = sorted({str(w.message).strip() for w in caught})
    hum.Human.segmental_densities = copy.deepcopy(DENSITIES)
    path = os.path.join(HERE, "reference.json")
    with open(path, "w") as f:
        f.write(dumps(data))
    print(f"wrote {rel(path)}: {len(data['cases'])} cases, {len(data['warnings'])} warnings", file=sys.stderr)
    for w in data["warnings"]:
        print("  warning:", w.splitlines()[0], file=sys.stderr)


if __name__ == "__main__":
    main()
