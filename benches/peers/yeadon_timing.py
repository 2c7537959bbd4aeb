"""Time yeadon 2.0.1's ``Human`` on BicycleParameters' rider Jason in his configuration on
the Rigid bicycle, the peer of ``cargo bench -p bike-benches --bench human``:

* from parsed inputs: ``Human(measurements_dict, CFG_dict)`` (yeadon builds the solids and
  segments in the zero configuration, then again in the given one; a dictionary carries no
  measured mass, so nothing is scaled), against ours ``human/jason_rigid_from_parsed``
  (which also scales the densities to the measured mass);
* from the files: ``Human(measurement_file)`` (PyYAML parse, build, scale to the measured
  mass, build again) and ``set_CFG_from_file`` (parse, rebuild the segments), against ours
  ``human/jason_rigid_from_text``.

Run in the peer harness's venv:

    benches/peers/.venv/bin/python benches/peers/yeadon_timing.py [--runs 200]

prints the median, the best and the count of the runs of each (wall time, one process).
"""

import argparse
import copy
import os
import statistics
import time
import warnings

import yeadon
from yeadon import human as hum

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
RIDERS = os.path.join(ROOT, "tests", "data", "yeadon", "riders")
MEAS = os.path.join(RIDERS, "JasonYeadonMeas.txt")
CFG = os.path.join(RIDERS, "JasonRigidYeadonCFG.txt")
DENSITIES = copy.deepcopy(hum.Human.segmental_densities)


def fresh():
    # scale_human_by_mass scales the class's densities; start each run from the published.
    hum.Human.segmental_densities = copy.deepcopy(DENSITIES)


def times(f, runs):
    out = []
    for _ in range(runs):
        fresh()
        t = time.perf_counter()
        f()
        out.append(time.perf_counter() - t)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=200)
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    fresh()
    h = hum.Human(MEAS)
    h.set_CFG_from_file(CFG)
    meas, cfg = dict(h.meas), dict(h.CFG)

    def from_files():
        g = hum.Human(MEAS)
        g.set_CFG_from_file(CFG)
        return g.inertia

    rows = [
        ("Human(dict, CFG dict)", times(lambda: hum.Human(dict(meas), dict(cfg)).inertia, args.runs)),
        ("Human(file) + set_CFG_from_file", times(from_files, args.runs)),
    ]
    print(f"yeadon {yeadon.__version__}, Jason on the Rigid, {args.runs} runs each")
    for label, t in rows:
        print(f"  {label}: median {statistics.median(t) * 1e3:.3f} ms, best {min(t) * 1e3:.3f} ms")


if __name__ == "__main__":
    main()
