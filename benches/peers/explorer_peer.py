"""The peer of the explorer's slider update: BicycleParameters' Dash app callback
(`bicycleparameters/app.py`, `plot_update`) recomputes, on every change, the bicycle from its
text file, the plotly geometry figure and the plotly eigenvalue figure (numpy per speed).
This times that work for 1,001 speeds (0 to 10 m/s, the explorer's grid) without Dash's
request handling, in the peer harness's venv (with plotly installed):

    benches/peers/.venv/bin/pip install plotly
    benches/peers/.venv/bin/python benches/peers/explorer_peer.py
"""

import os
import statistics
import time

import bicycleparameters as bp
import numpy as np

DATA = os.path.join(os.path.dirname(bp.__file__), "app-data")


def callback(speeds):
    bike = bp.Bicycle("Benchmark", pathToData=DATA)
    geometry = bike._plot_bicycle_geometry_plotly(show=False, centerOfMass=True, inertiaEllipse=False)
    eigen = bike._plot_eigenvalues_vs_speed_plotly(speeds, show=False, stability_region=True)
    return geometry, eigen


def main():
    speeds = np.linspace(0.0, 10.0, 1001)
    callback(speeds)
    times = []
    for _ in range(15):
        t = time.perf_counter()
        callback(speeds)
        times.append((time.perf_counter() - t) * 1e3)
    times.sort()
    print(f"BicycleParameters {bp.__version__} app callback, 1,001 speeds: "
          f"median {statistics.median(times):.1f} ms, p95 {times[int(0.95 * (len(times) - 1))]:.1f} ms")


if __name__ == "__main__":
    main()
