"""Eigenvalues against speed, critical speeds, and one hands-free steady turn.

    python examples/python/eigen_and_turns.py
"""

import numpy as np

import bikedyn

bike = bikedyn.Bicycle.benchmark()
speeds = np.linspace(0.0, 10.0, 1001)
ev = bike.eigenvalues(speeds)
c = bike.critical_speeds(speeds)
print(f"weave speed {c['weave_speed']:.6f} m/s, capsize speed {c['capsize_speed']:.6f} m/s")
print(f"largest real part at 5 m/s: {ev[500].real.max():.4f} 1/s")
assert abs(c["weave_speed"] - 4.29238253634111) < 1e-10

# Basu-Mandal et al. (2007), Table 2 no. 2: a hands-free turn of radius 2.26 m.
turn = bike.steady_turn(-2.2588798195, lean_guess=-0.3, steer_guess=-0.4)
print(
    f"turn: lean {turn['lean']:.6f} rad, steer {turn['steer']:.6f} rad, "
    f"speed {turn['speed']:.4f} m/s, stable {turn['stable']}"
)
assert abs(turn["steer_torque"]) < 1e-8
