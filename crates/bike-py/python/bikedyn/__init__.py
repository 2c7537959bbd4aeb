"""bikedyn: dynamics of the Whipple-Carvallo bicycle.

Python front end of the Rust library ``bike-core``. Parameters use the symbols of
Meijaard, Papadopoulos, Ruina & Schwab (2007), "Linearized dynamics equations for the
balance and steer of a bicycle: a benchmark and review", Proc. R. Soc. A 463:1955-1982
(``w, c, lam, g, rR, mR, IRxx, ...``), in SI units and radians. The linear model is

    M q'' + v C1 q' + (g K0 + v**2 K2) q = f,   q = [phi, delta],  f = [T_phi, T_delta],

with state ``[phi, delta, phi_dot, delta_dot]`` for eigenanalysis.

Examples
--------
>>> import bikedyn
>>> bike = bikedyn.Bicycle.benchmark()
>>> c = bike.critical_speeds()
>>> round(c["weave_speed"], 6), round(c["capsize_speed"], 6)
(4.292383, 6.024262)
>>> bike.eigenvalues([0.0, 5.0]).shape
(2, 4)
>>> a = bike.accelerations({"lean": 0.1, "rear_wheel_rate": -15.0})
>>> round(a["lean_acceleration"], 6)
0.947397
"""

import collections.abc as _abc

from . import geometry, plot, results
from ._bikedyn import (
    DESIGN_KEYS,
    PRESETS,
    Bicycle,
    Design,
    FileWarning,
    InputError,
    MonteCarloPart,
    NumericalError,
    ParameterError,
    ParameterWarning,
    Rider,
    RiderLeanModel,
    Simulation,
    StateError,
    __version__,
    from_basu_mandal,
    from_moore,
    to_basu_mandal,
    to_moore,
)

__all__ = [
    "Bicycle",
    "Design",
    "DESIGN_KEYS",
    "FileWarning",
    "geometry",
    "plot",
    "results",
    "InputError",
    "MonteCarloPart",
    "NumericalError",
    "ParameterError",
    "ParameterWarning",
    "PRESETS",
    "Rider",
    "RiderLeanModel",
    "Simulation",
    "StateError",
    "from_basu_mandal",
    "from_moore",
    "to_basu_mandal",
    "to_moore",
    "__version__",
]

# A run is a read-only mapping of its items (``"q" in run``, ``dict(run)``).
_abc.Mapping.register(Simulation)
