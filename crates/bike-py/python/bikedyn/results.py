"""The dicts the methods of :class:`bikedyn.Bicycle` return, key by key, as
:class:`typing.TypedDict` classes: for annotating code that reads them
(``def weave(c: bikedyn.results.CriticalSpeedsDict) -> float``) and for type checkers,
which check every key read against them. Keys that only some calls return are declared in a
``total=False`` subclass. The dicts themselves are plain ``dict`` objects."""

from __future__ import annotations

from typing import TYPE_CHECKING, Optional, TypedDict

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
    from ._bikedyn import Simulation

__all__ = [
    "ContactForcesDict",
    "SeatedRiderDict",
    "LeanCriticalSpeedsDict",
    "DesignDict",
    "StabilityChangeDict",
    "CoalescenceDict",
    "CriticalSpeedsDict",
    "CovarianceDict",
    "BudgetDict",
    "MonteCarloDict",
    "AccelerationsDict",
    "LinearizationDict",
    "SweepDict",
    "SteadyTurnDict",
    "FamilyEndDict",
    "SpecialPointDict",
    "FamilyPointsDict",
    "CircularFamilyDict",
    "SteerTorqueMapDict",
    "BasinDict",
    "DisturbanceToleranceDict",
    "OptimalManoeuvreDict",
    "InputWorkDict",
    "RidingSupportDict",
    "HopfPointDict",
    "OrbitStateDict",
    "PeriodicOrbitDict",
    "OrbitBranchPointDict",
    "PeriodicOrbitsDict",
    "WholeBicycleDict",
]

# The forces of the ground on the wheels, N, each (3,) (x forward, y right, z down).
class ContactForcesDict(TypedDict):
    rear: npt.NDArray[np.float64]
    front: npt.NDArray[np.float64]

# Design.to_dict: every field of a design (m, rad, kg, kg/m, m/s²; pairs as lists).
class DesignDict(TypedDict):
    wheelbase: float
    head_angle: float
    fork_offset: float
    rear_wheel_diameter: float
    front_wheel_diameter: float
    tyre_width: float
    chainstay: float
    bottom_bracket_drop: float
    seat_tube_angle: float
    seat_tube_length: float
    head_tube_length: float
    fork_length: float
    handlebar: list[float]
    handlebar_width: float
    tube_density: float
    tube_radius: float
    fork_mass: float
    handlebar_mass: float
    rim_mass: list[float]
    hub_mass: list[float]
    rider_height: float
    rider_mass: float
    g: float

# An element of CriticalSpeedsDict["stability_changes"]: one mode changing stability.
class StabilityChangeDict(TypedDict):
    speed: float
    mode: str
    crossing: str
    becomes_stable: bool
    frequency: float

# An element of CriticalSpeedsDict["coalescences"]: two real eigenvalues meeting.
class CoalescenceDict(TypedDict):
    speed: float
    value: float
    mode: str
    real_to_complex: bool

# The keys of CriticalSpeedsDict that every call returns.
class _CriticalSpeedsRequiredDict(TypedDict):
    weave_speed: float
    capsize_speed: float
    stable_speed_ranges: list[tuple[Optional[float], Optional[float]]]
    stability_changes: list[StabilityChangeDict]
    coalescences: list[CoalescenceDict]

# Bicycle.critical_speeds: weave and capsize speeds, stable ranges, changes, double roots;
# with `uncertainty`, the speeds' standard deviations (m/s, NaN where there is no such
# speed), and for "monte-carlo" their 2.5 % and 97.5 % quantiles (m/s) and the sample counts.
class CriticalSpeedsDict(_CriticalSpeedsRequiredDict, total=False):
    weave_speed_sigma: float
    capsize_speed_sigma: float
    weave_speed_interval: tuple[float, float]
    capsize_speed_interval: tuple[float, float]
    samples: int
    invalid_samples: int

# Bicycle.covariance: the 26 parameter names and their covariance matrix (26, 26), SI units.
class CovarianceDict(TypedDict):
    keys: list[str]
    matrix: npt.NDArray[np.float64]

# Bicycle.budget: (input, share of the variance) of each critical speed, largest first.
class BudgetDict(TypedDict):
    weave_speed: list[tuple[str, float]]
    capsize_speed: list[tuple[str, float]]

# Bicycle.monte_carlo and Bicycle.monte_carlo_merge: a Monte Carlo run over the bench
# measurements (m/s, 1/s; NaN where a speed is missing).
class MonteCarloDict(TypedDict):
    weave_speed_sigma: float
    capsize_speed_sigma: float
    weave_speed_interval: tuple[float, float]
    capsize_speed_interval: tuple[float, float]
    samples: int
    invalid_samples: int
    eigenvalue_sigmas: npt.NDArray[np.float64]

# The keys of AccelerationsDict that every method returns.
class _AccelerationsRequiredDict(TypedDict):
    q: npt.NDArray[np.float64]
    u: npt.NDArray[np.float64]
    udot: npt.NDArray[np.float64]
    pitch: float
    lean_acceleration: float
    steer_acceleration: float
    rear_wheel_acceleration: float
    yaw_rate: float
    pitch_rate: float
    front_wheel_rate: float
    energy: float

# Bicycle.accelerations: the state, its accelerations, energy (contact forces: not Lagrange).
class AccelerationsDict(_AccelerationsRequiredDict, total=False):
    contact_forces: ContactForcesDict

# Bicycle.linearize: the canonical matrices, the state space (A, B) and the pitch.
class LinearizationDict(TypedDict):
    M: npt.NDArray[np.float64]
    C1: npt.NDArray[np.float64]
    K0: npt.NDArray[np.float64]
    K2: npt.NDArray[np.float64]
    A: npt.NDArray[np.float64]
    B: npt.NDArray[np.float64]
    pitch: float

# Bicycle.sweep: eigenvalues and critical speeds over a grid of parameters.
class SweepDict(TypedDict):
    keys: list[str]
    values: npt.NDArray[np.float64]
    eigenvalues: npt.NDArray[np.complex128]
    weave_speed: npt.NDArray[np.float64]
    capsize_speed: npt.NDArray[np.float64]
    errors: list[Optional[str]]

# Bicycle.steady_turn: one steady circular motion (the keys of ``bike turns solve``).
class SteadyTurnDict(TypedDict):
    lean: float
    steer: float
    pitch: float
    rear_wheel_rate: float
    front_wheel_rate: float
    yaw_rate: float
    speed: float
    front_contact_speed: float
    radius_rear_contact: float
    radius_rear_wheel_centre: float
    radius_front_contact: float
    lean_torque: float
    steer_torque: float
    handlebar: str
    stable: bool
    eigenvalues: npt.NDArray[np.complex128]
    contact_forces: ContactForcesDict
    friction: npt.NDArray[np.float64]

# An element of CircularFamilyDict["ends"]: where and why a family of turns ends.
class FamilyEndDict(TypedDict):
    label: str
    reason: str
    lean: float
    steer: float
    speed: Optional[float]
    radius_rear_wheel_centre: Optional[float]

# An element of CircularFamilyDict["special_points"]: a notable steady turn of a family.
class SpecialPointDict(SteadyTurnDict):
    kind: str
    index: int

# CircularFamilyDict["points"]: the turns of a family as arrays over its points.
class FamilyPointsDict(TypedDict):
    lean: npt.NDArray[np.float64]
    steer: npt.NDArray[np.float64]
    pitch: npt.NDArray[np.float64]
    speed: npt.NDArray[np.float64]
    front_contact_speed: npt.NDArray[np.float64]
    rear_wheel_rate: npt.NDArray[np.float64]
    front_wheel_rate: npt.NDArray[np.float64]
    yaw_rate: npt.NDArray[np.float64]
    radius_rear_contact: npt.NDArray[np.float64]
    radius_rear_wheel_centre: npt.NDArray[np.float64]
    radius_front_contact: npt.NDArray[np.float64]
    lean_torque: npt.NDArray[np.float64]
    steer_torque: npt.NDArray[np.float64]
    stable: npt.NDArray[np.bool_]
    eigenvalues: npt.NDArray[np.complex128]

# An element of Bicycle.circular_families: one family of hands-free steady turns.
class CircularFamilyDict(TypedDict):
    label: str
    handlebar: str
    ends: list[FamilyEndDict]
    special_points: list[SpecialPointDict]
    points: FamilyPointsDict

# Bicycle.steer_torque_map: rider-held turns over a grid of speeds and radii.
class SteerTorqueMapDict(TypedDict):
    speeds: npt.NDArray[np.float64]
    radii: npt.NDArray[np.float64]
    lean: npt.NDArray[np.float64]
    steer: npt.NDArray[np.float64]
    steer_torque: npt.NDArray[np.float64]
    found: npt.NDArray[np.bool_]
    stable: npt.NDArray[np.bool_]

# Bicycle.basin: the outcome at each grid point and the refined boundary.
class BasinDict(TypedDict):
    speed: float
    vary: list[str]
    values: npt.NDArray[np.float64]
    recovered: npt.NDArray[np.bool_]
    end_reason: list[str]
    end_time: npt.NDArray[np.float64]
    detail: list[str | None]
    boundary: npt.NDArray[np.float64]
    boundary_inside: npt.NDArray[np.float64]
    boundary_outside: npt.NDArray[np.float64]

# Bicycle.disturbance_tolerance: the largest recovered perturbation at each speed.
class DisturbanceToleranceDict(TypedDict):
    perturbation: str
    speeds: npt.NDArray[np.float64]
    tolerance: npt.NDArray[np.float64]
    fails_at: npt.NDArray[np.float64]

# The keys of OptimalManoeuvreDict that every manoeuvre returns.
class _OptimalManoeuvreRequiredDict(TypedDict):
    converged: bool
    iterations: int
    objective: float
    max_constraint_violation: float
    stationarity: float
    complementarity: float
    duration: float
    time: npt.NDArray[np.float64]
    x: npt.NDArray[np.float64]
    y: npt.NDArray[np.float64]
    yaw: npt.NDArray[np.float64]
    lean: npt.NDArray[np.float64]
    steer: npt.NDArray[np.float64]
    lean_rate: npt.NDArray[np.float64]
    steer_rate: npt.NDArray[np.float64]
    rear_wheel_rate: npt.NDArray[np.float64]
    steer_torque: npt.NDArray[np.float64]

# Bicycle.optimize_lane_change, Bicycle.optimize_path: the solver's report and the nodes.
class OptimalManoeuvreDict(_OptimalManoeuvreRequiredDict, total=False):
    drive_torque: npt.NDArray[np.float64]

# RidingSupportDict["work"]: the work of each input torque over the ride, J.
class InputWorkDict(TypedDict):
    lean: float
    steer: float
    drive: float

# Bicycle.riding_support: the controlled ride, its effort and the pushes survived.
class RidingSupportDict(TypedDict):
    end_reason: str
    final_speed: float
    time_to_cruise: Optional[float]
    peak_steer_torque: float
    rms_steer_torque: float
    peak_steer_power: float
    work: InputWorkDict
    uncontrolled_end_reason: str
    uncontrolled_end_time: float
    lowest_held_speed: Optional[float]
    lowest_hands_free_speed: Optional[float]
    speeds: npt.NDArray[np.float64]
    controlled: npt.NDArray[np.float64]
    hands_free: npt.NDArray[np.float64]
    ride: Simulation

# PeriodicOrbitsDict["hopf"]: the Hopf point of straight running at the weave speed.
class HopfPointDict(TypedDict):
    handlebar: str
    speed: float
    frequency: float
    period: float
    energy: float
    first_lyapunov_coefficient: float
    criticality: str

# PeriodicOrbitDict["state"]: the state where lean crosses zero upwards.
class OrbitStateDict(TypedDict):
    lean: float
    steer: float
    lean_rate: float
    steer_rate: float
    rear_wheel_rate: float
    speed: float

# Bicycle.periodic_orbit_from, an element of PeriodicOrbitsDict["orbits"]: one orbit.
class PeriodicOrbitDict(TypedDict):
    period: float
    energy: float
    mean_speed: float
    lean_amplitude: float
    steer_amplitude: float
    unfolding: float
    stable: bool
    floquet_multipliers: npt.NDArray[np.complex128]
    state: OrbitStateDict
    time: npt.NDArray[np.float64]
    states: npt.NDArray[np.float64]

# An element of PeriodicOrbitsDict["points"]: a fold or stability change of the branch.
class OrbitBranchPointDict(TypedDict):
    kind: str
    index: int
    mean_speed: float
    energy: float
    period: float
    lean_amplitude: float
    multiplier: Optional[complex]
    stable_after: bool
    located: bool

# Bicycle.periodic_orbits: the Hopf point, the orbits, the notable points (pseudo-arclength
# only; empty on energy levels) and how the branch ended.
class PeriodicOrbitsDict(TypedDict):
    hopf: HopfPointDict
    orbits: list[PeriodicOrbitDict]
    points: list[OrbitBranchPointDict]
    end: str

# Bicycle.whole_bicycle: the lean and steer equations notes' quantities (pairs as lists).
class WholeBicycleDict(TypedDict):
    w: float
    c: float
    lam: float
    g: float
    mT: float
    xT: float
    zT: float
    IT: list[float]
    mA: float
    xA: float
    zA: float
    IA: list[float]
    uA: float
    IAll: float
    rR: float
    rF: float
    wheel_mass: list[float]
    wheel_diametral_inertia: list[float]
    wheel_polar_inertia: list[float]
    angular_momentum_per_speed: list[float]

# Bicycle.rider: the rider seated on a bicycle (Bicycle.with_rider), in the benchmark axes
# (x forward, y right, z down, origin at the rear contact point), and the seating's solution.
class SeatedRiderDict(TypedDict):
    label: str
    mass: float
    center_of_mass: npt.NDArray[np.float64]
    inertia: npt.NDArray[np.float64]
    joint_angles: dict[str, float]
    residual: float
    newton_steps: int

# RiderLeanModel.critical_speeds: weave and capsize speeds, stable ranges and changes of the
# bicycle with a leaning rider (six modes; no double roots).
class LeanCriticalSpeedsDict(TypedDict):
    weave_speed: float
    capsize_speed: float
    stable_speed_ranges: list[tuple[Optional[float], Optional[float]]]
    stability_changes: list[StabilityChangeDict]
