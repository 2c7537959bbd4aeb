"""Reference numbers for BicycleParameters' seating of a Yeadon rider on a measured bicycle.

For every rider/bicycle pair for which BicycleParameters ships a yeadon configuration file
(`data/riders/<Rider>/RawData/<Rider><Bicycle>YeadonCFG.txt`, copied unchanged into
../../yeadon/riders/ with the riders' `<Rider>YeadonMeas.txt`), this script lets BicycleParameters
seat the rider exactly as a user would:

    bike = bicycleparameters.Bicycle(bicycle, pathToData=<tmp>, forceRawCalc=True)
    bike.add_rider(rider, reCalc=True)

on a temporary data directory holding `bicycles/<Bicycle>/` (from ../measured/raw/bicycles/,
the repository's measurement files) and `riders/<Rider>/` (from ../../yeadon/riders/), and records in
reference.json, per pair:

- `bicycle_before` / `bicycle_after`: the 26 benchmark parameters (nominal value and
  standard deviation; the rider itself carries none) before and after add_rider, and the
  parameters outside the 26 (`extra_before` / `extra_after`: Gyro's flywheel D, and the `yB`
  that add_rider adds); `changed` / `added` list what add_rider changed;
- `rider`: the rider as BicycleParameters stores it (`bike.riderPar['Benchmark']`: mB, xB,
  yB, zB, IBxx, IBxz, IByy, IBzz in the benchmark frame, about the rider's mass centre) and
  the rider's whole 3 x 3 tensor in that frame (its xy and yz products are dropped);
- `joint_angles`: the 21 yeadon configuration variables after seating (radians), and the
  10 unknowns of the solver;
- `human`: yeadon's Human (mass, mass centre and inertia about it, yeadon's frame) as read
  from the files (only the CFG file's somersault set) and after seating, the 95 measurements
  after unit conversion and left/right averaging, the measured total mass, and every
  segment after seating (mass, base and end positions, rotation matrix, mass centre,
  inertia);
- `intermediates`: the points and residuals of intermediates.py (SEATING_SPEC.md), fsolve's
  report, where yeadon's model puts hands and feet, the combination recomputed by hand;
- `solver_tolerance_effect`: the rider recomputed at the Newton-polished root, i.e. how much
  fsolve's stopping tolerance moves the results;
- `with_correct_segment_rotation`: the rider and the rear frame after, had yeadon rotated each
  segment's own inertia into its frame with R I R^T (R = the segment's rot_mat, local -> global)
  instead of yeadon 2.0.1's R^T I R (SEATING_SPEC.md section 9);
- `stored`: the difference to the rider parameter file the repository stores for that pair
  (`data/riders/Jason/Parameters/Jason<Bicycle>Benchmark.txt`, copied into stored/), if any;
- `warnings` / `yeadon_printed`: what scipy warned and yeadon printed (e.g. joint angles out
  of yeadon's bounds), and, for a pair BicycleParameters cannot seat, `failure`: the exact
  exception.

Every float is written with Python's repr (shortest string that round-trips). A second run
writes a byte-identical file. `--time` instead times add_rider(reCalc=True) and its parts
(median of repeated runs) and prints the figures (they go into README.md, not the JSON).

Run it in the peer harness's venv:

    benches/peers/.venv/bin/python tests/data/bicycleparameters/riders/make_reference.py [--time]
"""

import contextlib
import io
import json
import os
import pathlib
import platform
import statistics
import sys
import tempfile
import time
import traceback
import warnings

os.environ.setdefault("MPLBACKEND", "Agg")

import numpy as np  # noqa: E402
import scipy  # noqa: E402
import uncertainties  # noqa: E402
from uncertainties import UFloat  # noqa: E402
from uncertainties.core import Variable  # noqa: E402

# Same device as ../measured/make_reference.py: uncertainties' matrix code (used when the
# bicycle is computed from its measurements) sums derivative terms in the order of a set of
# Variables hashed by id(); hashing a Variable by its creation number makes the last bits of
# the standard deviations reproducible from run to run (and changes nothing else).
_VARIABLE_SERIAL = {}
_VARIABLES_KEPT = []
_variable_init = Variable.__init__


def _serial_init(self, *args, **kwargs):
    _VARIABLE_SERIAL[id(self)] = len(_VARIABLES_KEPT)
    _VARIABLES_KEPT.append(self)
    _variable_init(self, *args, **kwargs)


Variable.__init__ = _serial_init
Variable.__hash__ = lambda self: _VARIABLE_SERIAL[id(self)]

import bicycleparameters  # noqa: E402
import yeadon  # noqa: E402
from bicycleparameters import inertia as bpinertia  # noqa: E402
from bicycleparameters import io as bpio  # noqa: E402
from bicycleparameters import rider as bprider  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import intermediates as im  # noqa: E402

HERE = im.HERE
OUT = HERE / "reference.json"
STORED = HERE / "stored"

SOURCE_REPOSITORY = "https://github.com/moorepants/BicycleParameters"
SOURCE_COMMIT = "e061bc9c827787b32602144e2a3d7b841eeae734"

BENCHMARK = ["w", "c", "lam", "g", "rR", "mR", "IRxx", "IRyy", "xB", "zB", "mB", "IBxx",
             "IByy", "IBzz", "IBxz", "xH", "zH", "mH", "IHxx", "IHyy", "IHzz", "IHxz",
             "rF", "mF", "IFxx", "IFyy"]
RIDER_KEYS = ["mB", "xB", "yB", "zB", "IBxx", "IBxz", "IByy", "IBzz"]

# riders of data/riders/ that have measurements but no configuration file (not seatable)
RIDERS_WITHOUT_CFG = ["Aurelia", "Chris", "Mont"]

warnings.filterwarnings("ignore", message="Using UFloat objects with std_dev==0")


def nom(x):
    return float(x.nominal_value) if isinstance(x, UFloat) else float(x)


def std(x):
    return float(x.std_dev) if isinstance(x, UFloat) else 0.0


def uval(x):
    return {"nominal": nom(x), "std": std(x)}


def pairs():
    """(rider, bicycle) for every <Rider><Bicycle>YeadonCFG.txt in ../../yeadon/riders/."""
    out = []
    riders = sorted(f.name[:-len("YeadonMeas.txt")] for f in im.RIDERS.glob("*YeadonMeas.txt"))
    for f in sorted(im.RIDERS.glob("*YeadonCFG.txt")):
        n = f.name
        r = next(r for r in riders if n.startswith(r))
        out.append((r, n[len(r):-len("YeadonCFG.txt")]))
    return out


def failure_record(exc):
    tb = traceback.extract_tb(exc.__traceback__)
    frames = []
    for fr in tb:
        fn = pathlib.Path(fr.filename)
        for pkg in ("bicycleparameters", "yeadon", "scipy"):
            if pkg in fn.parts:
                frames.append(f"{pkg}/{fn.name}:{fr.lineno} {fr.name}")
    return {"error": f"{type(exc).__name__}: {exc}", "type": type(exc).__name__,
            "traceback_in_packages": frames}


def stored_comparison(rider, bicycle, rp):
    path = STORED / f"{rider}{bicycle}Benchmark.txt"
    if not path.exists():
        return None
    st = bpio.load_parameter_text_file(str(path))
    diffs = {k: {"stored": uval(st[k]), "nominal_difference": nom(rp[k]) - nom(st[k])}
             for k in RIDER_KEYS if k in st}
    return {"file": f"stored/{path.name}", "parameters": diffs,
            "max_abs_nominal_difference": max(abs(d["nominal_difference"])
                                              for d in diffs.values())}


def rider_at(human_meas_path, cfg_path, cfg, mp, bp):
    """The rider (benchmark frame) for a given configuration, computed the package's way."""
    im.fresh_densities()
    with contextlib.redirect_stdout(io.StringIO()):
        h = yeadon.Human(human_meas_path, cfg_path)
        h.set_CFG_dict(cfg)
    o = im.bike_points(mp, bp)["seat_yeadon_origin"]
    c = im.to_bike(h.center_of_mass, o)
    I = h.inertia_transformed(rotmat=im.ROT)
    return {"mB": float(h.mass), "xB": float(c[0]), "yB": float(c[1]), "zB": float(c[2]),
            "IBxx": float(I[0, 0]), "IBxz": float(I[2, 0]), "IByy": float(I[1, 1]),
            "IBzz": float(I[2, 2])}


def run_pair(r, b, tmp):
    data = im.build_data_dir(tmp, r, b)
    meas = os.path.join(data, "riders", r, "RawData", f"{r}YeadonMeas.txt")
    cfgf = os.path.join(data, "riders", r, "RawData", f"{r}{b}YeadonCFG.txt")
    rec = {"rider": r, "bicycle": b,
           "files": {"yeadon_measurements": f"../../yeadon/riders/{r}YeadonMeas.txt",
                     "yeadon_configuration": f"../../yeadon/riders/{r}{b}YeadonCFG.txt",
                     "bicycle_measurements":
                         f"../measured/raw/bicycles/{b}/RawData/{b}Measured.txt"}}
    try:
        run = im.run_bp(data, r, b)
    except Exception as exc:  # noqa: BLE001 - the failure is the data we want
        rec["status"] = "fails"
        rec["failure"] = failure_record(exc)
        return rec
    bike = run["bike"]
    before, after = run["before"], bike.parameters["Benchmark"]
    rp = bike.riderPar["Benchmark"]
    human = bike.human
    rec["status"] = "seats"
    rec["converged"] = run["fsolve"]["ier"] == 1
    rec["yeadon_printed"] = [ln for ln in run["stdout_add_rider"].splitlines()
                             if "Joint angle" in ln or "failed" in ln]
    rec["bicycle_before"] = {k: uval(before[k]) for k in BENCHMARK}
    rec["bicycle_after"] = {k: uval(after[k]) for k in BENCHMARK}
    rec["extra_before"] = {k: uval(before[k]) for k in sorted(before) if k not in BENCHMARK}
    rec["extra_after"] = {k: uval(after[k]) for k in sorted(after) if k not in BENCHMARK}
    rec["changed"] = sorted(k for k in before if (nom(before[k]), std(before[k])) !=
                            (nom(after[k]), std(after[k])))
    rec["added"] = sorted(k for k in after if k not in before)
    rec["rider"] = {k: nom(rp[k]) for k in RIDER_KEYS}
    rec["rider_tensor_bike_frame"] = im.mat(human.inertia_transformed(rotmat=im.ROT))
    rec["rider_com_bike_frame"] = [nom(rp["xB"]), nom(rp["yB"]), nom(rp["zB"])]

    # the same pair once more without the fsolve capture: nothing may change
    with tempfile.TemporaryDirectory() as tmp2:
        plain = im.run_bp(im.build_data_dir(tmp2, r, b), r, b, capture=False)
    prp = plain["bike"].riderPar["Benchmark"]
    # (fsolve only warns when full_output is off, so the warnings come from this plain run)
    rec["warnings"] = plain["warnings"]
    rec["capture_changes_nothing"] = all(
        repr(nom(prp[k])) == repr(nom(rp[k])) for k in RIDER_KEYS) and all(
        repr(nom(plain["bike"].parameters["Benchmark"][k])) == repr(nom(after[k]))
        for k in BENCHMARK)

    x = run["fsolve"]["x"]
    rec["joint_angles"] = {
        "cfg": {k: float(human.CFG[k]) for k in yeadon.Human.CFGnames},
        "solver_unknowns": dict(zip(im.UNKNOWNS, im.vec(x))),
    }
    im.fresh_densities()
    with contextlib.redirect_stdout(io.StringIO()):
        h0 = yeadon.Human(meas, cfgf)
    rec["human"] = {
        "measured_total_mass": float(h0.meas_mass),
        "meas": {k: float(h0.meas[k]) for k in yeadon.Human.measnames},
        "from_files": dict(im.human_record(h0), cfg={k: float(h0.CFG[k])
                                                      for k in yeadon.Human.CFGnames}),
        "seated": im.human_record(human),
        "seated_segments": im.segment_records(human),
    }
    inter = im.intermediates(run, r)
    inter["combination_by_hand"] = im.combination_by_hand(before, rp)
    inter["combination_by_hand_max_abs_difference"] = max(
        abs(inter["combination_by_hand"][k] - nom(after[k]))
        for k in ["mB", "xB", "zB", "IBxx", "IBxz", "IByy", "IBzz"])
    rec["intermediates"] = inter

    # how far fsolve's stopping point is from the exact root, in the results
    mp, bp = inter["inputs"]["measured"], inter["inputs"]["benchmark"]
    xp = np.array(inter["solver"]["newton_polished_root"])
    polished_ok = bool(max(abs(v) for v in inter["solver"]["newton_polished_residuals"]) < 1e-12)
    cfg = dict(human.CFG)
    for name, idx in [("PJ1extension", 0), ("J1J2flexion", 1), ("CA1extension", 2),
                      ("CA1adduction", 3), ("CA1rotation", 4), ("A1A2extension", 5)]:
        cfg[name] = float(xp[idx])
    cfg.update(PK1extension=cfg["PJ1extension"], K1K2flexion=cfg["J1J2flexion"],
               CB1extension=cfg["CA1extension"], CB1abduction=-cfg["CA1adduction"],
               CB1rotation=-cfg["CA1rotation"], B1B2extension=cfg["A1A2extension"])
    at_root = rider_at(meas, cfgf, cfg, mp, bp)
    rec["solver_tolerance_effect"] = {
        "polished_is_a_root": polished_ok,
        "polished": ("the exact root next to fsolve's answer" if polished_ok else
                     "no root: the least-squares point (damped Gauss-Newton) next to "
                     "fsolve's answer"),
        "max_abs_angle_difference": float(np.max(np.abs(x[:6] - xp[:6]))),
        "rider_at_polished_root": at_root,
        "rider_minus_rider_at_polished_root": {k: nom(rp[k]) - at_root[k] for k in RIDER_KEYS},
    }
    # yeadon 2.0.1 rotates each segment's own inertia with R^T I R instead of R I R^T
    rc = inter["segment_rotation_check"]
    rp_c = dict({k: nom(rp[k]) for k in RIDER_KEYS}, **rc["rider_correct_rotation"])
    comb_c = im.combination_by_hand(before, rp_c)
    rec["with_correct_segment_rotation"] = {
        "rider": rp_c,
        "rear_frame_after": {k: comb_c[k] for k in ["mB", "xB", "zB", "IBxx", "IBxz", "IByy",
                                                     "IBzz"]},
        "rear_frame_after_package_minus_correct": {
            k: nom(after[k]) - comb_c[k] for k in ["IBxx", "IBxz", "IByy", "IBzz"]},
    }
    rec["stored"] = stored_comparison(r, b, rp)
    return rec


def rotation_invariance_demo(rider="Jason", somersault=0.5):
    """Jason's Human in yeadon's default configuration and rotated as a whole by the
    somersault alone: the mass centre turns with R = R_x(somersault), the inertia should
    become R I0 R^T but does not (yeadon's segment inertias are rotated with R^T I R)."""
    meas = str(im.RIDERS / f"{rider}YeadonMeas.txt")
    im.fresh_densities()
    with contextlib.redirect_stdout(io.StringIO()):
        h = yeadon.Human(meas)
    I0, c0 = h.inertia.copy(), h.center_of_mass.copy()
    cfg = dict(h.CFG)
    cfg["somersault"] = somersault
    h.set_CFG_dict(cfg)
    R = im.rx(somersault)
    im.fresh_densities()
    return {"rider": rider, "somersault": somersault,
            "inertia_at_zero": im.mat(I0), "inertia_rotated_yeadon": im.mat(h.inertia),
            "R_I0_RT": im.mat(R @ I0 @ R.T),
            "com_rotated_yeadon": im.vec(h.center_of_mass), "R_c0": im.vec(R @ c0),
            "inertia_correct_rotation": im.mat(im.whole_body_inertia(h, correct=True))}


def density_history_demo(rider="Charlie", bicycle="Rigidcl", n=4):
    """yeadon.Human built n times in a row in one process, from fresh densities: the class
    densities drift with each scaling, and the constructor's round(mass, 2) check fails on
    some builds (Charlie's totalmass is 78.745 kg, on a rounding boundary)."""
    meas = str(im.RIDERS / f"{rider}YeadonMeas.txt")
    cfgf = str(im.RIDERS / f"{rider}{bicycle}YeadonCFG.txt")
    im.fresh_densities()
    out = []
    for _ in range(n):
        try:
            with contextlib.redirect_stdout(io.StringIO()):
                h = yeadon.Human(meas, cfgf)
            out.append({"mass": float(h.mass), "error": None})
        except Exception as exc:  # noqa: BLE001
            out.append({"mass": None, "error": f"{type(exc).__name__}: {exc}"})
        out[-1]["dempster_thigh_density_after"] = float(
            yeadon.Human.segmental_densities["Dempster"]["thigh"])
    im.fresh_densities()
    return {"rider": rider, "measured_total_mass": 78.745, "builds": out,
            "pristine_dempster_thigh_density": float(
                im.PRISTINE_DENSITIES["Dempster"]["thigh"])}


# ---------------------------------------------------------------------------------------
# timing (printed only)


def median_time(fn, n):
    ts = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), min(ts)


def time_pairs(n=15):
    print(f"median (min) of {n} runs, ms; {platform.processor() or platform.machine()}, "
          f"Python {platform.python_version()}")
    print(f"{'pair':22s} {'add_rider':>16s} {'Human()':>16s} {'fsolve':>16s} "
          f"{'set_CFG_dict':>16s} {'combine':>16s}")
    for r, b in pairs():
        with tempfile.TemporaryDirectory() as tmp:
            data = im.build_data_dir(tmp, r, b)
            try:
                run = im.run_bp(data, r, b)
            except Exception as exc:  # noqa: BLE001
                print(f"{r}+{b}: fails ({exc})")
                continue
            bike = run["bike"]
            before = run["before"]
            meas = os.path.join(data, "riders", r, "RawData", f"{r}YeadonMeas.txt")
            cfgf = os.path.join(data, "riders", r, "RawData", f"{r}{b}YeadonCFG.txt")
            func, x0 = run["fsolve"]["func"], run["fsolve"]["x0"]
            human = bike.human
            cfg = dict(human.CFG)
            rp = bike.riderPar["Benchmark"]

            def add():
                im.fresh_densities()
                bike.hasRider = False
                bike.parameters["Benchmark"] = dict(before)
                bike.add_rider(r, reCalc=True)

            with contextlib.redirect_stdout(io.StringIO()), warnings.catch_warnings():
                warnings.simplefilter("ignore")
                t_add = median_time(add, n)
                t_h = median_time(lambda: (im.fresh_densities(), yeadon.Human(meas, cfgf)), n)
                t_f = median_time(lambda: bprider.fsolve(func, x0), n)
                t_c = median_time(lambda: human.set_CFG_dict(dict(cfg)), n)
                t_k = median_time(lambda: bpinertia.combine_bike_rider(dict(before), rp), n)
        cells = " ".join(f"{1e3 * m:8.2f} ({1e3 * mn:5.2f})" for m, mn in
                         (t_add, t_h, t_f, t_c, t_k))
        print(f"{r + '+' + b:22s} {cells}")


# ---------------------------------------------------------------------------------------


def main_():
    recs = {}
    for r, b in pairs():
        with tempfile.TemporaryDirectory() as tmp:
            recs[f"{r}+{b}"] = run_pair(r, b, tmp)
    doc = {
        "source": (f"BicycleParameters' rider files (data/riders/*/RawData/*Yeadon*.txt) and "
                   f"bicycle measurement files (data/bicycles/*/RawData/*Measured.txt) of "
                   f"{SOURCE_REPOSITORY} at commit {SOURCE_COMMIT}, BSD-2-Clause, licence in "
                   "LICENSE.txt; computed by BicycleParameters itself: Bicycle(bicycle, "
                   "pathToData=<tmp copy>, forceRawCalc=True).add_rider(rider, reCalc=True)"),
        "written_by": "tests/data/bicycleparameters/riders/make_reference.py",
        "spec": "SEATING_SPEC.md (repository root)",
        "versions": {
            "python": platform.python_version(),
            "bicycleparameters": bicycleparameters.__version__,
            "yeadon": yeadon.__version__,
            "uncertainties": uncertainties.__version__,
            "numpy": np.__version__,
            "scipy": scipy.__version__,
            "source_commit": SOURCE_COMMIT,
        },
        "frames": {
            "benchmark": "x forward, y right, z down; origin at the rear wheel contact point",
            "yeadon": ("x to the rider's left, y backward, z up (for somersault 0); origin "
                       "at the bottom centre of the pelvis (centre of the Ls0 stadium), "
                       "which BicycleParameters puts at the seat point"),
            "rotation": "v_benchmark = ROT v_yeadon, ROT = [[0,-1,0],[-1,0,0],[0,0,-1]]",
        },
        "units": "SI (m, kg, rad; kg m^2 for inertias, about each body's mass centre)",
        "benchmark_order": BENCHMARK,
        "rider_keys": RIDER_KEYS,
        "solver_unknowns": im.UNKNOWNS,
        "pairs": list(recs),
        "seats": [k for k, v in recs.items() if v["status"] == "seats"],
        "seats_without_convergence": [k for k, v in recs.items()
                                      if v["status"] == "seats" and not v["converged"]],
        "fails": {k: v["failure"]["error"] for k, v in recs.items() if v["status"] == "fails"},
        "riders_without_configuration_file": RIDERS_WITHOUT_CFG,
        "yeadon_density_history": density_history_demo(),
        "yeadon_segment_rotation": rotation_invariance_demo(),
        "results": recs,
    }
    text = json.dumps(doc, indent=1, allow_nan=False) + "\n"
    OUT.write_text(text)
    print(f"wrote {OUT} ({len(text)} bytes): seats {doc['seats']}, not converged "
          f"{doc['seats_without_convergence']}, fails {doc['fails']}")


if __name__ == "__main__":
    if sys.argv[1:] == ["--time"]:
        time_pairs()
    elif sys.argv[1:]:
        sys.exit("usage: make_reference.py [--time]")
    else:
        main_()
