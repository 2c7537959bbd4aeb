"""Moore (2006) on a road bike: the weave speed against trail, from frame dimensions.

    python examples/python/design_sweep.py
"""

import numpy as np

from bikedyn.geometry import Design

bike = Design.road_bike().bicycle("road")
trail = np.linspace(0.03, 0.09, 7)
s = bike.sweep({"trail": trail}, speeds=np.linspace(0.0, 12.0, 121))
for c, weave, capsize in zip(trail, s["weave_speed"], s["capsize_speed"]):
    print(f"trail {c * 1000:5.1f} mm: weave {weave:6.3f} m/s, capsize {capsize:6.3f} m/s")
assert np.all(np.diff(s["weave_speed"]) > 0), "the weave speed rises with trail"
