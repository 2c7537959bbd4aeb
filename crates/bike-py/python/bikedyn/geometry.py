"""Bicycles from the dimensions a frame builder uses.

``Design`` holds the wheel sizes, wheelbase, head angle, fork offset, tubes, handlebar and the
rider's height and mass (SI units, radians); ``Design.parameters()`` builds the four rigid
bodies from simple solids and returns the 26 benchmark parameters, and ``Design.bicycle()``
a :class:`bikedyn.Bicycle` whose ``sweep`` takes the geometric names of ``DESIGN_KEYS``.

Examples
--------
>>> from bikedyn.geometry import DESIGN_KEYS, Design
>>> "trail" in DESIGN_KEYS
True
>>> bike = Design.road_bike().bicycle("road")
>>> s = bike.sweep({"trail": [0.04, 0.08]})
>>> bool(s["weave_speed"][1] > s["weave_speed"][0])
True
"""

from ._bikedyn import DESIGN_KEYS, Design

__all__ = ["DESIGN_KEYS", "Design"]
