"""Type stubs of the compiled module ``bikedyn._bikedyn``."""

from os import PathLike
from typing import (
    Any,
    Iterator,
    Literal,
    Mapping,
    Optional,
    Sequence,
    Union,
    final,
    overload,
)

import numpy as np
import numpy.typing as npt

__version__: str
__all__ = [
    "Bicycle",
    "Rider",
    "RiderLeanModel",
    "MonteCarloPart",
    "Simulation",
    "from_basu_mandal",
    "to_basu_mandal",
    "from_moore",
    "to_moore",
    "ParameterError",
    "InputError",
    "NumericalError",
    "StateError",
    "ParameterWarning",
    "FileWarning",
    "__version__",
    "PRESETS",
    "Design",
    "DESIGN_KEYS",
]
PRESETS: list[str]
DESIGN_KEYS: list[str]

class ParameterError(ValueError):
    """Invalid bicycle parameters or parameter file."""

class InputError(ValueError):
    """A request that cannot be carried out as given (e.g. a bad speed grid)."""

class StateError(ValueError):
    """A state of the nonlinear model that cannot be used (no contact, non-finite, inconsistent)."""

class NumericalError(RuntimeError):
    """A numerical method failed on valid input."""

class ParameterWarning(UserWarning):
    """Parameters no rigid body can have but the models accept: a body whose principal
    moments of inertia break the triangle inequality (measured bicycles do, within their
    measurement error). Make it an error with
    ``warnings.simplefilter("error", bikedyn.ParameterWarning)``."""

class FileWarning(UserWarning):
    """Something a parameter file held that was set aside or converted while reading it (a
    speed ``v``, bodies the benchmark model does not have, a principal parameterization)."""

_Speeds = npt.ArrayLike
_Vector = npt.ArrayLike
_Rows = npt.ArrayLike
_StateLike = Union[Mapping[str, float], tuple[_Vector, _Vector]]
_UncertaintyMethod = Literal["first-order", "monte-carlo"]
_Motion = tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]

from .results import (
    ContactForcesDict,
    DesignDict,
    StabilityChangeDict,
    CoalescenceDict,
    _CriticalSpeedsRequiredDict,
    CriticalSpeedsDict,
    CovarianceDict,
    BudgetDict,
    MonteCarloDict,
    _AccelerationsRequiredDict,
    AccelerationsDict,
    LinearizationDict,
    SweepDict,
    SteadyTurnDict,
    FamilyEndDict,
    SpecialPointDict,
    FamilyPointsDict,
    CircularFamilyDict,
    SteerTorqueMapDict,
    BasinDict,
    DisturbanceToleranceDict,
    _OptimalManoeuvreRequiredDict,
    OptimalManoeuvreDict,
    InputWorkDict,
    RidingSupportDict,
    HopfPointDict,
    OrbitStateDict,
    PeriodicOrbitDict,
    OrbitBranchPointDict,
    PeriodicOrbitsDict,
    WholeBicycleDict,
    SeatedRiderDict,
    LeanCriticalSpeedsDict,
)

def from_basu_mandal(
    q: _Vector, qdot: Optional[_Vector] = None, qddot: Optional[_Vector] = None, *, lam: float, rR: float
) -> _Motion:
    """Our ``(q, u, udot)`` (8 each) from Basu-Mandal et al.'s 9 coordinates and their derivatives.

    Their order is ``x, y, z, theta, psi, phi, psi_f, beta_r, beta_f`` (rear wheel centre,
    3-1-3 Euler angles from a flat reference, steer left positive, wheel angles).
    """

def to_basu_mandal(
    q: _Vector, u: Optional[_Vector] = None, udot: Optional[_Vector] = None, *, lam: float, rR: float
) -> _Motion:
    """Basu-Mandal et al.'s 9 coordinates, rates and accelerations from ours."""

def from_moore(
    q: _Vector, u: Optional[_Vector] = None, udot: Optional[_Vector] = None, *, lam: float
) -> _Motion:
    """Ours from Moore's ``q1..q8`` (``q5 = pitch + lam``) and derivatives.

    Examples
    --------
    >>> import bikedyn
    >>> bike = bikedyn.Bicycle.benchmark()
    >>> q, u = bike.state(lean=0.1, rear_wheel_rate=-10.0)
    >>> lam = bike.parameters["lam"]
    >>> qm, um, _ = bikedyn.to_moore(q, u, lam=lam)
    >>> bool(abs(qm[4] - (q[4] + lam)) < 1e-15)
    True
    >>> back, _, _ = bikedyn.from_moore(qm, um, lam=lam)
    >>> bool(abs(back - q).max() < 1e-15)
    True
    """

def to_moore(
    q: _Vector, u: Optional[_Vector] = None, udot: Optional[_Vector] = None, *, lam: float
) -> _Motion:
    """Moore's ``q1..q8`` and derivatives from ours."""

@final
class Simulation:
    """A simulated run: samples as numpy arrays, the end reason, and MCAP export.

    A run is an immutable value and a read-only mapping (registered as a
    :class:`collections.abc.Mapping`): its items are its attributes by name (``run["q"]``,
    ``"q" in run``, ``dict(run)``, ``run.keys()``), then the state's channels by the names of
    the columns of ``q`` (``run["lean"]`` is ``run.q[:, 3]``: ``x, y, yaw, lean, pitch, steer,
    rear_wheel, front_wheel``) and of ``u``, each with ``_rate`` (``run["yaw_rate"]`` is
    ``run.u[:, 2]``). Time is ``run["time"]``. It pickles (the bicycle, the samples exactly
    and the options travel along) and ``copy.copy`` returns the run itself.

    Examples
    --------
    >>> import pickle
    >>> from bikedyn import Bicycle
    >>> run = Bicycle.benchmark().simulate(4.6, lean_rate=0.5, duration=0.5)
    >>> "q" in run, len(run), run.keys()[:3]
    (True, 31, ['time', 'q', 'u'])
    >>> bool((run["lean"] == run.q[:, 3]).all()), bool((run["yaw_rate"] == run.u[:, 2]).all())
    (True, True)
    >>> pickle.loads(pickle.dumps(run)) == run
    True
    """

    @property
    def time(self) -> npt.NDArray[np.float64]:
        """Sample times, s, shape (n,)."""
    @property
    def q(self) -> npt.NDArray[np.float64]:
        """Coordinates ``[x, y, yaw, lean, pitch, steer, rear_wheel, front_wheel]``, shape (n, 8)."""
    @property
    def u(self) -> npt.NDArray[np.float64]:
        """Rates of the coordinates, shape (n, 8)."""
    @property
    def energy(self) -> npt.NDArray[np.float64]:
        """Total energy, J, shape (n,)."""
    @property
    def speed(self) -> npt.NDArray[np.float64]:
        """Forward speed of the rear contact, m/s, shape (n,)."""
    @property
    def inputs(self) -> npt.NDArray[np.float64]:
        """Input torques ``[T_phi, T_delta, T_d]`` (lean, steer, drive), N m, shape (n, 3)."""
    @property
    def work(self) -> npt.NDArray[np.float64]:
        """Work ``[lean, steer, drive]`` done by each input torque since the start, J, shape (n, 3)
        (zero hands free)."""
    @property
    def contact_forces(self) -> npt.NDArray[np.float64]:
        """Ground forces on the wheels, N, shape (n, 2, 3) (rear, front; x forward, y right, z down);
        shape (0, 2, 3) when the run was made with ``contact_forces=False``."""
    @property
    def end_reason(self) -> str:
        """``end_time``, ``fell``, ``wheel_lift``, ``no_contact`` (events located on the steps), ``interrupted``, or a numerical failure: ``singular_partition``, ``step_too_small``, ``too_many_steps``."""
    @property
    def end_time(self) -> float:
        """When the run ended, s."""
    @property
    def steps(self) -> int:
        """Accepted integrator steps."""
    @property
    def rejected_steps(self) -> int:
        """Rejected integrator steps."""
    @property
    def evaluations(self) -> int:
        """Right-hand side evaluations of the integrator."""
    @property
    def energy_drift(self) -> float:
        """Largest ``|E(t) - E(0) - W(t)| / |E(0)|`` over the samples (``W`` the inputs' work)."""
    @property
    def max_constraint_residual(self) -> float:
        """Largest constraint residual over the samples."""
    def __getitem__(self, key: str, /) -> Any: ...
    def __contains__(self, key: object, /) -> bool: ...
    def __len__(self) -> int: ...
    def __iter__(self) -> Iterator[str]: ...
    def __eq__(self, other: object, /) -> bool: ...
    def __copy__(self) -> Simulation: ...
    def __deepcopy__(self, memo: Any, /) -> Simulation: ...
    def __reduce__(self) -> tuple[Any, ...]: ...
    def keys(self) -> list[str]:
        """The names of the items: the attributes, then the channels of ``q`` and of ``u``."""
    def values(self) -> list[Any]:
        """The values of the items, in the order of :meth:`keys`."""
    def items(self) -> list[tuple[str, Any]]:
        """``(name, value)`` pairs, in the order of :meth:`keys`."""
    def get(self, key: str, default: Any = None) -> Any:
        """The item ``key``, or ``default`` where there is none."""
    def to_mcap(self, path: Union[str, PathLike[str]]) -> None:
        """Write the run as an MCAP file that opens in Foxglove (written to a temporary name, then renamed).

        Channels ``/bicycle/state``, ``/bicycle/contact_forces``, ``/bicycle/inputs`` (JSON),
        ``/tf`` (``foxglove.FrameTransforms``) and ``/scene`` (``foxglove.SceneUpdate``).

        Examples
        --------
        >>> import os, tempfile
        >>> from bikedyn import Bicycle
        >>> run = Bicycle.benchmark().simulate(4.6, lean_rate=0.5, duration=0.5)
        >>> path = os.path.join(tempfile.mkdtemp(), "run.mcap")
        >>> run.to_mcap(path)
        >>> os.path.getsize(path) > 0
        True
        """

@final
class Design:
    """A bicycle and rider by the dimensions a frame builder uses (SI units, radians).

    Examples
    --------
    >>> from bikedyn.geometry import Design
    >>> d = Design.road_bike().set("trail", 0.06)
    >>> round(d.trail, 12)
    0.06
    >>> round(d.parameters()["c"], 12)
    0.06
    """
    @staticmethod
    def road_bike() -> Design:
        """A road bicycle (56 cm frame, 700x25c wheels) with a 1.80 m, 75 kg rider.

        Examples
        --------
        >>> from bikedyn.geometry import Design
        >>> round(Design.road_bike().trail, 4)
        0.0557
        """
    @staticmethod
    def preset(name: str) -> Design:
        """A design by preset name (``road-bike``)."""
    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> Design:
        """From a dict of every field (see :meth:`to_dict`)."""
    def to_dict(self) -> DesignDict:
        """Every field as a dict (SI units, radians)."""
    def set(self, key: str, value: Union[float, str]) -> Design:
        """The design with one of ``DESIGN_KEYS`` set (``trail`` through the fork offset,
        ``head_angle`` keeping the trail, ...); ``head_angle`` in radians, or degrees as a
        string (``"73deg"``).

        Examples
        --------
        >>> from bikedyn.geometry import Design
        >>> Design.road_bike().set("head_angle", "72deg")
        Design(wheelbase=0.99 m, head_angle=72deg, trail=0.05566937992818822 m)
        """
    @property
    def trail(self) -> float:
        """Trail (m)."""
    @property
    def steer_axis_tilt(self) -> float:
        """Steer axis tilt from vertical (rad)."""
    def parameters(self) -> dict[str, float]:
        """The 26 benchmark parameters of the design (parallel-axis sums of its solids)."""
    def bicycle(self, name: Optional[str] = None) -> Bicycle:
        """The bicycle of the design; it keeps the design, so its ``sweep`` takes geometric names.

        Examples
        --------
        >>> from bikedyn.geometry import Design
        >>> bike = Design.road_bike().bicycle("road")
        >>> round(bike.critical_speeds()["weave_speed"], 4)
        5.1477
        """
    def __reduce__(self) -> tuple[Any, ...]: ...

@final
class MonteCarloPart:
    """A piece of a Monte Carlo run (:meth:`Bicycle.monte_carlo_part`): the statistics of
    its chunks of samples, picklable exactly, merged by :meth:`Bicycle.monte_carlo_merge`."""
    @property
    def chunks(self) -> list[int]:
        """The indices of the chunks it holds, increasing."""
    def __reduce__(self) -> tuple[Any, ...]: ...

@final
class Rider:
    """A person by Yeadon's (1990) inertia model: 40 solids built from 95 body measurements,
    placed by 21 joint angles, their densities scaled to a measured mass where the file
    gives one. Read with :meth:`from_yeadon`; seated on a bicycle with
    :meth:`Bicycle.with_rider`. Picklable (it keeps its files' texts)."""

    @staticmethod
    def from_yeadon(
        measurements: Union[str, PathLike[str]],
        configuration: Optional[Union[str, PathLike[str]]] = None,
        *,
        density: Literal["dempster", "chandler", "clauser"] = "dempster",
        formulas: Literal["exact", "yeadon"] = "exact",
    ) -> Rider:
        """The rider of a yeadon measurement file (``<Name>YeadonMeas.txt``) and, optionally,
        a configuration file of joint angles (``<Name><Bicycle>YeadonCFG.txt``; all angles
        zero without one), with the densities of ``density`` (Dempster 1955, Chandler et al.
        1975 or Clauser et al. 1969) and the limbs averaged left and right, as yeadon's
        ``Human(meas, CFG)``. The label is the measurement file's stem.

        ``formulas="exact"`` (the default) computes the exact mass geometry of the model's
        shapes; ``formulas="yeadon"`` reproduces yeadon 2.0.1 (and so BicycleParameters) to
        rounding, with its four departures from its own shapes: a stadium solid's ``Ix``
        takes the rectangle's second moment along the long axis instead of across it; a
        truncated cone (upper arms, forearms, thighs, shanks) has its mass centre measured
        from the wrong end; the inertias of turned segments are turned the opposite way (the
        products of inertia get the wrong sign); and the right arm is built from the left
        arm's stadia (which matters only for unaveraged limbs).

        Raises
        ------
        ParameterError
            A file that cannot be read, an unknown, missing or invalid measurement, or a
            joint angle outside yeadon's range.
        InputError
            An unknown ``density`` or ``formulas``.
        """
    @property
    def label(self) -> str:
        """A name for people: the measurement file's stem (``JasonYeadonMeas``)."""
    @property
    def mass(self) -> float:
        """The body's mass, kg."""
    @property
    def center_of_mass(self) -> npt.NDArray[np.float64]:
        """The body's mass centre (3,), m, in yeadon's frame (origin at the centre of the
        pelvis's ``Ls0`` stadium, x to the left, y back, z up)."""
    @property
    def inertia(self) -> npt.NDArray[np.float64]:
        """The body's inertia tensor (3, 3) about its mass centre, kg m², in yeadon's frame."""
    @property
    def joint_angles(self) -> dict[str, float]:
        """The 21 joint angles of its configuration by yeadon's names (``somersault``,
        ``CA1extension``, ``J1J2flexion``, ...), rad."""
    def __reduce__(self) -> tuple[Any, ...]: ...

@final
class RiderLeanModel:
    """Moore's (2012) linear bicycle with a rider whose upper body leans on a hinge in the
    rear frame (BicycleParameters' ``MooreRiderLean2012Model``): 12 states
    (:attr:`state_names`, BicycleParameters' order) and 3 inputs, the roll, steer and lean
    torques (:attr:`input_names`). Read with :meth:`from_file`; picklable."""

    @staticmethod
    def from_file(path: Union[str, PathLike[str]]) -> RiderLeanModel:
        """The model of a BicycleParameters ``MooreRiderLean2012`` parameter file (YAML).

        Raises
        ------
        ParameterError
            A file that cannot be read, or parameters missing, unknown or invalid.
        """
    @property
    def state_names(self) -> list[str]:
        """The 12 states' names: ``q1, q2, q3, q4, q6, q7, q8, q9, u4, u6, u7, u9``."""
    @property
    def input_names(self) -> list[str]:
        """The 3 inputs' names: ``T4, T7, T9`` (roll, steer and lean torques, N m)."""
    def state_space(
        self, speed: float
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """``(A, B)`` at forward ``speed`` (m/s): ``A`` (12, 12), ``B`` (12, 3), states and
        inputs in the order of :attr:`state_names` and :attr:`input_names`."""
    def eigenvalues(self, speeds: _Speeds) -> npt.NDArray[np.complex128]:
        """Eigenvalues (n, 6) of the six dynamic states (roll, steer and lean and their
        rates) at each of ``speeds`` (m/s); the other six states' are zero."""
    def critical_speeds(self, speeds: Optional[_Speeds] = None) -> LeanCriticalSpeedsDict:
        """Weave and capsize speeds (m/s; NaN where the grid holds none), the stable speed
        ranges (``(from, to)``, ``None`` where still stable at the grid's end) and the
        stability changes, as :meth:`Bicycle.critical_speeds` gives them for the Whipple
        model; the speeds default to 0 to 10 m/s in steps of 0.01 m/s."""
    def __reduce__(self) -> tuple[Any, ...]: ...

@final
class Bicycle:
    """A validated benchmark parameter set and its linear model.

    Examples
    --------
    >>> from bikedyn import Bicycle
    >>> bike = Bicycle.benchmark()
    >>> bike.parameters["w"]
    1.02
    """

    @staticmethod
    def benchmark() -> Bicycle:
        """The benchmark bicycle of Meijaard et al. (2007), Table 1 (``lam = pi/10``).

        Examples
        --------
        >>> from bikedyn import Bicycle
        >>> p = Bicycle.benchmark().parameters
        >>> p["w"], p["c"], p["mB"]
        (1.02, 0.08, 85.0)
        """
    @staticmethod
    def preset(name: str) -> Bicycle:
        """A preset by name (see ``bikedyn.PRESETS``).

        Raises
        ------
        ParameterError
            An unknown name; the message lists the presets.

        Examples
        --------
        >>> from bikedyn import Bicycle
        >>> Bicycle.preset("two-mass-skate").parameters["rR"]
        0.0
        """
    @staticmethod
    def from_file(path: Union[str, PathLike[str]]) -> Bicycle:
        """Read a parameter file: TOML, JSON, BicycleParameters text (``key = value+/-sigma``),
        a BicycleParameters YAML set (``parameterization: benchmark`` or ``principal``), or a
        BicycleParameters bench measurement file (``<Name>Measured.txt``: periods, angles,
        masses and lengths, from which the 26 parameters are computed as BicycleParameters
        computes them, Moore 2012).

        Keys the benchmark model does not use (a speed ``v``, other bodies) are set aside
        with a :class:`FileWarning`; redundant keys (``IRzz``, ``yB``, ...) must equal what
        the model assumes.

        A file that gives standard deviations (a bench measurement file, or parameters
        written ``value+/-sigma``) gives the bicycle an uncertainty: see
        :attr:`uncertainty_basis`, :meth:`sigma`, :meth:`covariance`, :meth:`budget` and the
        ``uncertainty`` argument of :meth:`eigenvalues` and :meth:`critical_speeds`. A pickle
        of such a bicycle holds the file's text, so the uncertainty survives it.

        Raises
        ------
        ParameterError
            Unreadable file, unknown, missing or repeated keys, redundant keys that disagree,
            or parameters that fail validation.
        InputError
            A bench measurement file with a measurement missing, not finite or out of range
            (the message names its key, e.g. ``dF``), measurements that determine nothing,
            or a pendulum record from which no period can be fitted.

        Warns
        -----
        ParameterWarning
            A body's principal moments break the triangle inequality.
        FileWarning
            Keys were set aside, the set was converted, or it was computed from bench
            measurements.

        Examples
        --------
        >>> import os, tempfile
        >>> from bikedyn import Bicycle
        >>> path = os.path.join(tempfile.mkdtemp(), "bike.toml")
        >>> with open(path, "w") as f:
        ...     _ = f.write(Bicycle.benchmark().to_toml())
        >>> Bicycle.from_file(path).parameters == Bicycle.benchmark().parameters
        True
        """
    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> Bicycle:
        """From the 26 benchmark keys (floats) and an optional ``name``.

        Raises
        ------
        ParameterError
            Unknown or missing keys, non-numbers, or parameters that fail validation.

        Examples
        --------
        >>> import bikedyn
        >>> p = bikedyn.Bicycle.benchmark().parameters
        >>> bikedyn.Bicycle.from_dict({**p, "c": 0.1, "name": "more trail"}).name
        'more trail'
        >>> try:
        ...     bikedyn.Bicycle.from_dict({**p, "mR": -2.0})
        ... except bikedyn.ParameterError as e:
        ...     print(e)
        parameter `mR` must not be negative, got -2
        """
    @property
    def name(self) -> Optional[str]:
        """Name of the bicycle, or None."""
    @property
    def parameters(self) -> dict[str, float]:
        """The 26 benchmark parameters (SI units, radians)."""
    def to_toml(self) -> str:
        """TOML text of the parameters."""
    def to_json(self) -> str:
        """JSON text of the parameters."""
    def canonical(self) -> dict[str, npt.NDArray[np.float64]]:
        """Canonical matrices ``M, C1, K0, K2`` (2x2) from the closed forms of the benchmark paper.

        Examples
        --------
        >>> from bikedyn import Bicycle
        >>> m = Bicycle.benchmark().canonical()
        >>> [round(float(x), 8) for x in m["M"].ravel()]
        [80.81722, 2.31941332, 2.31941332, 0.29784188]
        """
    def state_space(
        self, speed: Optional[float] = None, *, v: Optional[float] = None
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """``(A, B)`` at forward ``speed`` (m/s): state ``[phi, delta, phi_dot, delta_dot]``, inputs ``[T_phi, T_delta]``.

        ``speed`` is required; ``v`` is its old name, accepted with a
        :class:`DeprecationWarning` for one release.

        Examples
        --------
        >>> from bikedyn import Bicycle
        >>> A, B = Bicycle.benchmark().state_space(5.0)
        >>> A.shape, B.shape, float(A[0, 2])
        ((4, 4), (4, 2), 1.0)
        """
    def eigen(
        self, speed: Optional[float] = None, *, v: Optional[float] = None
    ) -> tuple[npt.NDArray[np.complex128], npt.NDArray[np.complex128]]:
        """Eigenvalues (4,; 1/s) and unit eigenvectors (4, 4) at forward ``speed`` (m/s), ``vectors[:, i]`` for ``values[i]``.

        ``speed`` is required; ``v`` is its old name, accepted with a
        :class:`DeprecationWarning` for one release.

        Examples
        --------
        >>> import numpy as np
        >>> from bikedyn import Bicycle
        >>> bike = Bicycle.benchmark()
        >>> values, vectors = bike.eigen(5.0)
        >>> A, _ = bike.state_space(5.0)
        >>> bool(np.allclose(A @ vectors, vectors * values, atol=1e-12))
        True
        """
    @overload
    def eigenvalues(
        self,
        speeds: _Speeds,
        *,
        uncertainty: None = None,
        samples: None = None,
        seed: None = None,
    ) -> npt.NDArray[np.complex128]:
        """Eigenvalues (1/s) at each speed (m/s), shape ``(n, 4)``, columns followed continuously.

        ``speeds`` is a number or any 1-D array-like of numbers. Column ``k`` follows one
        branch over the speeds (see :meth:`modes` for its label); a Ctrl-C stops a long sweep
        with ``KeyboardInterrupt``.

        With ``uncertainty`` (a bicycle read from a file that gives standard deviations, see
        :meth:`from_file`), returns the tuple ``(eigenvalues, sigma)``: ``sigma`` of shape
        ``(n, 4, 2)`` holds the standard deviations (1/s) of the real part
        (``sigma[..., 0]``) and the imaginary part (``sigma[..., 1]``) of each eigenvalue,
        NaN where not finite (a double eigenvalue, where first order has no derivative).
        ``"first-order"`` carries the parameters' covariance through the exact derivatives
        of the eigenvalues; ``"monte-carlo"`` draws ``samples`` (default 10,000) sets of the
        inputs from their normal distributions with ``seed`` (default 0; the same seed gives
        the same numbers) and gives the sample standard deviations. ``samples`` and ``seed``
        are for ``"monte-carlo"`` only.

        Raises
        ------
        InputError
            An ``uncertainty`` for a bicycle without one, an unknown method, or fewer than 2
            samples.

        Examples
        --------
        >>> import numpy as np
        >>> from bikedyn import Bicycle
        >>> ev = Bicycle.benchmark().eigenvalues(np.linspace(0, 10, 11))
        >>> ev.shape, ev.dtype
        ((11, 4), dtype('complex128'))
        """
    @overload
    def eigenvalues(
        self,
        speeds: _Speeds,
        *,
        uncertainty: _UncertaintyMethod,
        samples: Optional[int] = None,
        seed: Optional[int] = None,
    ) -> tuple[npt.NDArray[np.complex128], npt.NDArray[np.float64]]: ...
    def modes(self, speeds: _Speeds) -> list[list[str]]:
        """Mode label of each column at each speed: ``weave``, ``capsize``, ``caster``, or,
        where eigenvalues of two modes have merged into one complex pair, the pair's label
        (``capsize-caster``, ``weave-capsize``, ``weave-caster``) for both members.

        Examples
        --------
        >>> from bikedyn import Bicycle
        >>> Bicycle.benchmark().modes([5.0])
        [['weave', 'weave', 'capsize', 'caster']]
        """
    def critical_speeds(
        self,
        speeds: Optional[_Speeds] = None,
        *,
        uncertainty: Optional[_UncertaintyMethod] = None,
        samples: Optional[int] = None,
        seed: Optional[int] = None,
    ) -> CriticalSpeedsDict:
        """Weave and capsize speeds (m/s), stable speed ranges, stability changes and double roots.

        The speed range defaults to 0 to 10 m/s in steps of 0.01 m/s; critical speeds are
        refined to 1e-13 m/s within it; a critical speed the grid does not hold is NaN (as in
        :meth:`sweep`). Each stable range is a tuple ``(from, to)`` whose end
        is ``None`` where the bicycle is still stable at the end of the speed grid (the range
        extends at least that far). Negative speeds (riding backwards) mirror the forward
        eigenvalues; the weave and capsize speeds are forward speeds.

        With ``uncertainty`` (a bicycle read from a file that gives standard deviations, see
        :meth:`from_file`), the dict also holds ``weave_speed_sigma`` and
        ``capsize_speed_sigma``, their standard deviations (m/s; NaN where there is no such
        speed). ``"first-order"`` takes them from the exact derivatives of the critical
        speeds (implicit function theorem); ``"monte-carlo"`` from ``samples`` (default
        10,000) sets of the inputs drawn with ``seed`` (default 0), and adds
        ``weave_speed_interval`` and ``capsize_speed_interval`` (the 2.5 % and 97.5 %
        quantiles over the samples, m/s), ``samples`` and ``invalid_samples`` (samples whose
        parameters are no valid bicycle, left out). The key names are those of ``bike eig
        --uncertainty``'s JSON.

        Raises
        ------
        InputError
            An ``uncertainty`` for a bicycle without one, an unknown method, or fewer than 2
            samples.
        NumericalError
            First order at a critical speed where the crossing only touches the axis (no
            derivative).

        Examples
        --------
        >>> from bikedyn import Bicycle
        >>> c = Bicycle.benchmark().critical_speeds()
        >>> [round(x, 4) for x in c["stable_speed_ranges"][0]]
        [4.2924, 6.0243]
        """
    @property
    def uncertainty_basis(self) -> Optional[str]:
        """What the bicycle's standard deviations rest on (bench measurements carried
        exactly, or the parameters' own as a file states them), or None for a bicycle without
        uncertainty (presets, dicts, files without standard deviations)."""
    def sigma(self) -> dict[str, float]:
        """Standard deviations of the 26 parameters (SI units, radians; zero for an exact
        one), keyed as :attr:`parameters`: the square roots of the diagonal of
        :meth:`covariance`.

        Raises
        ------
        InputError
            A bicycle without uncertainty (see :attr:`uncertainty_basis`).

        Examples
        --------
        >>> import os, tempfile
        >>> from bikedyn import Bicycle
        >>> path = os.path.join(tempfile.mkdtemp(), "bike.txt")
        >>> p = {**Bicycle.benchmark().parameters, "w": "1.02+/-0.002"}
        >>> with open(path, "w") as f:
        ...     for k, v in p.items():
        ...         print(f"{k} = {v}", file=f)
        >>> Bicycle.from_file(path).sigma()["w"]
        0.002
        """
    def covariance(self) -> CovarianceDict:
        """Covariance of the 26 parameters: ``keys`` (the parameter names, in the order of
        the benchmark paper's Table 1) and ``matrix`` (26, 26), SI units (m², kg m², ...).

        From bench measurements it is ``J diag(sigma_u**2) J.T``, with ``J`` the exact
        Jacobian of the parameters with respect to the measurements, so parameters computed
        from the same measurements are correlated; stated standard deviations give a
        diagonal matrix.

        Raises
        ------
        InputError
            A bicycle without uncertainty (see :attr:`uncertainty_basis`).
        """
    def budget(self, speeds: Optional[_Speeds] = None) -> BudgetDict:
        """The uncertainty budget of the weave and capsize speeds, first order: for each,
        a list of ``(input, share)``, the share of the speed's variance that each uncertain
        input (a bench measurement such as ``TcB1`` or ``dF``, or a parameter with a stated
        standard deviation) contributes, largest first; the shares sum to 1, inputs of no
        share left out. An empty list where there is no such speed in ``speeds`` (m/s,
        default 0 to 10 in steps of 0.01, as :meth:`critical_speeds`).

        Raises
        ------
        InputError
            A bicycle without uncertainty (see :attr:`uncertainty_basis`).
        NumericalError
            A critical speed where the crossing only touches the axis (no derivative).
        """
    @staticmethod
    def monte_carlo_chunks(samples: int) -> int:
        """The number of chunks (of 250 samples each) of a Monte Carlo run of ``samples``
        samples: the units in which :meth:`monte_carlo_part` splits a run."""
    def monte_carlo(
        self, speeds: Optional[_Speeds] = None, *, samples: int = 10000, seed: int = 0
    ) -> MonteCarloDict:
        """A Monte Carlo run over the bicycle's uncertain inputs (the bench measurements, or
        the stated parameter standard deviations): ``samples`` draws from their normal
        distributions, each sample's weave and capsize speeds and eigenvalues at ``speeds``
        (m/s, default 0 to 10 in steps of 0.01). Gives the sample standard deviations of the
        critical speeds (m/s) and of the eigenvalues' real and imaginary parts
        (``eigenvalue_sigmas``, (n, 4, 2), 1/s, the columns of :meth:`eigenvalues`), the
        2.5 % and 97.5 % quantiles of the critical speeds, and the sample counts. Sample ``i``
        draws from a stream of its own (the ``seed``, stream ``i``), so the same seed gives
        the same numbers, and a run split with :meth:`monte_carlo_part` and merged with
        :meth:`monte_carlo_merge` gives them bit for bit.

        Raises
        ------
        InputError
            A bicycle without uncertainty, or fewer than 2 samples.
        """
    def monte_carlo_part(
        self, speeds: _Speeds, *, samples: int, seed: int = 0, chunks: tuple[int, int]
    ) -> MonteCarloPart:
        """The chunks ``chunks[0]`` up to (not including) ``chunks[1]`` of a Monte Carlo run of
        ``samples`` samples (see :meth:`monte_carlo_chunks`): a piece of a run split over
        processes or machines (a Dask cluster), to be merged with :meth:`monte_carlo_merge`.

        Raises
        ------
        InputError
            A bicycle without uncertainty, or fewer than 2 samples.
        """
    def monte_carlo_merge(
        self, speeds: _Speeds, parts: Sequence[MonteCarloPart]
    ) -> MonteCarloDict:
        """The run that the pieces ``parts`` of :meth:`monte_carlo_part` make together, as
        :meth:`monte_carlo` gives it: merged chunk by chunk in sample order, so that it is the
        same bit for bit as one run over all their chunks.

        Raises
        ------
        InputError
            A bicycle without uncertainty, parts of other speeds, or a chunk given twice.
        """
    def pitch(self, lean: float, steer: float) -> float:
        """Pitch (rad) that puts the front wheel on the ground at ``lean``, ``steer`` (rad).

        Raises
        ------
        StateError
            No contact configuration (for instance lean beyond the flat limit).

        Examples
        --------
        >>> from bikedyn import Bicycle
        >>> bike = Bicycle.benchmark()
        >>> bike.pitch(0.0, 0.0)
        0.0
        >>> bike.pitch(0.2, 0.4) < 0.0
        True
        """
    def state(self, **quantities: float) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Complete a state from independent quantities (``lean, steer, lean_rate, steer_rate,
        rear_wheel_rate, yaw, x, y, rear_wheel, front_wheel``): returns ``(q, u)``.
        ``speed``, the forward speed of the rear contact (m/s), may stand in for
        ``rear_wheel_rate`` (``-speed / rR``), as in :meth:`simulate`; not both.

        Coordinates ``q = [x, y, yaw, lean, pitch, steer, rear_wheel, front_wheel]`` and
        ``u = dq/dt``; pitch from the holonomic constraint, the other rates from the rolling
        constraints.

        Examples
        --------
        >>> from bikedyn import Bicycle
        >>> q, u = Bicycle.benchmark().state(lean=0.1, rear_wheel_rate=-10.0)
        >>> q.shape, round(float(u[0]), 6)
        ((8,), 3.0)
        >>> q, u = Bicycle.benchmark().state(lean=0.1, speed=3.0)
        >>> round(float(u[6]), 6)
        -10.0
        """
    def accelerations(
        self,
        state: _StateLike,
        torques: Optional[_Vector] = None,
        method: str = "newton-euler",
    ) -> AccelerationsDict:
        """Accelerations of the nonlinear model (``method`` ``"newton-euler"``, ``"lagrange"`` or
        ``"kane"``).

        ``state`` is a dict of independent quantities (see :meth:`state`) or a ``(q, u)`` pair
        that satisfies the constraints; ``torques`` is ``(T_phi, T_delta)`` or ``(T_phi, T_delta,
        T_d)`` (lean, steer, drive) in N m. Returns
        ``q, u, udot`` arrays, the named accelerations and rates, ``energy`` and, with
        Newton-Euler or Kane, ``contact_forces``.

        Raises
        ------
        StateError
            No contact configuration, non-finite values, or speeds violating the constraints.
        InputError
            An unknown quantity or method, or torques that are not 2 or 3 numbers.

        Examples
        --------
        >>> import numpy as np
        >>> from bikedyn import Bicycle
        >>> bike = Bicycle.benchmark()
        >>> state = {"lean": 0.1, "rear_wheel_rate": -15.0}
        >>> pushed = bike.accelerations(state, torques=[0.0, 1.0])    # any pair: list, array
        >>> same = bike.accelerations(state, torques=np.array([0, 1]), method="kane")
        >>> bool(abs(pushed["steer_acceleration"] - same["steer_acceleration"]) < 1e-9)
        True
        """
    def accelerations_batch(
        self,
        q: npt.ArrayLike,
        u: npt.ArrayLike,
        torques: Optional[npt.ArrayLike] = None,
        method: str = "kane",
    ) -> npt.NDArray[np.float64]:
        """Accelerations ``udot`` (shape (n, 8)) at ``n`` consistent states at once.

        ``q`` and ``u`` are array-likes of numbers of shape (n, 8) (each row as in
        :meth:`state`; any numeric dtype, converted to float64); ``torques`` is None,
        one pair ``(T_phi, T_delta)`` or triple ``(T_phi, T_delta, T_d)`` for all states, or
        shape (n, 2) or (n, 3), in N m. ``method`` is
        ``"kane"`` (the fast path, default), ``"newton-euler"`` or ``"lagrange"``. The GIL is
        released while the states are evaluated.

        Raises
        ------
        StateError
            A state that is not consistent; the message names its row.
        InputError
            Shapes other than (n, 8) and (n, 2) or (n, 3), or entries that are not finite numbers.

        Examples
        --------
        >>> import numpy as np
        >>> from bikedyn import Bicycle
        >>> bike = Bicycle.benchmark()
        >>> q, u = bike.state(lean=0.1, steer=0.2, rear_wheel_rate=-15.0)
        >>> udot = bike.accelerations_batch(np.array([q, q]), np.array([u, u]))
        >>> one = bike.accelerations((q, u), method="lagrange")["udot"]
        >>> udot.shape, bool(np.allclose(udot[1], one, rtol=1e-9, atol=1e-9))
        ((2, 8), True)
        """
    def contact_forces(
        self, state: _StateLike, torques: Optional[_Vector] = None
    ) -> dict[str, npt.NDArray[np.float64]]:
        """Forces of the ground on the wheels (N, x forward, y right, z down): ``rear``, ``front``.

        Examples
        --------
        >>> from bikedyn import Bicycle
        >>> bike = Bicycle.benchmark()
        >>> f = bike.contact_forces({})
        >>> total = f["rear"][2] + f["front"][2]    # standing still: the weight, upwards
        >>> weight = sum(bike.parameters[k] for k in ("mR", "mB", "mH", "mF")) * 9.81
        >>> bool(abs(total + weight) < 1e-9)
        True
        """
    def energy(self, state: _StateLike) -> float:
        """Total energy ``T + V`` (J), potential energy zero with the mass centres on the ground.

        Examples
        --------
        >>> from bikedyn import Bicycle
        >>> bike = Bicycle.benchmark()
        >>> moving = bike.energy({"rear_wheel_rate": -10.0})
        >>> moving > bike.energy({})
        True
        """
    def linearize(
        self,
        speed: Optional[float] = None,
        handlebar: str = "forward",
        method: str = "newton-euler",
        *,
        v: Optional[float] = None,
    ) -> LinearizationDict:
        """Exact linearization about upright straight running at forward ``speed`` (m/s): ``M, C1, K0, K2, A, B, pitch``.

        ``handlebar`` is ``"forward"`` or ``"reversed"`` (the handlebar turned through pi),
        ``method`` ``"newton-euler"``, ``"lagrange"`` or ``"kane"`` (dual numbers through the
        chosen equations). ``speed`` is required; ``v`` is its old name, accepted with a
        :class:`DeprecationWarning` for one release.

        Examples
        --------
        >>> import numpy as np
        >>> from bikedyn import Bicycle
        >>> bike = Bicycle.benchmark()
        >>> lin = bike.linearize(5.0)
        >>> bool(np.allclose(lin["K2"], bike.canonical()["K2"], rtol=1e-10, atol=1e-9))
        True
        """
    def simulate(
        self,
        speed: float,
        lean: float = 0.0,
        steer: float = 0.0,
        lean_rate: float = 0.0,
        steer_rate: float = 0.0,
        duration: float = 10.0,
        rate: float = 100.0,
        steer_torque: Optional[Union[float, str, npt.ArrayLike]] = None,
        lean_torque: Optional[Union[float, str, npt.ArrayLike]] = None,
        drive_torque: Optional[Union[float, str, npt.ArrayLike]] = None,
        cruise_speed: Optional[float] = None,
        cruise_gain: float = 20.0,
        cruise_max_torque: float = 15.0,
        controller: str = "none",
        rtol: float = 1e-10,
        atol: float = 1e-12,
        contact_forces: bool = True,
        sample_thread: bool = False,
    ) -> Simulation:
        """Simulate the nonlinear bicycle from upright-ish initial conditions.

        ``speed`` (m/s) is the forward speed of the rear contact; angles in rad, rates in
        rad/s, ``duration`` in s, ``rate`` (samples per second) in Hz. Torques (N m) are
        numbers, signal strings (``"step:START:VALUE"``, ``"ramp:START:END:VALUE"``,
        ``"pulse:START:DURATION:VALUE"``, ``"sine:AMPLITUDE:FREQUENCY[:PHASE]"``), a table
        ``"csv:PATH"`` of ``time,value`` rows, or an array of such rows (shape (n, 2)),
        linearly interpolated and held at the ends. ``drive_torque`` acts on the rear wheel
        (reaction on the rear frame): positive drives forward, negative brakes.
        ``cruise_speed`` (m/s) adds a speed-holding drive torque ``cruise_gain`` (N m per
        m/s) times the speed error, limited to ``±cruise_max_torque`` (N m).
        ``controller`` is ``"none"``, ``"lqr"`` (designed at ``speed``), ``"scheduled"``
        (steer-torque LQR gains scheduled in the current forward speed, for runs whose speed
        changes) or ``"gains:K11,...,K24"``. ``contact_forces=False`` skips the contact forces at the
        samples (from Kane's accelerations in closed form, about a third of a run's cost; the
        ``contact_forces`` array is then empty). The samples are at multiples of ``1/rate``
        and at the end time. ``sample_thread=True`` records them on a second thread while this
        one integrates: the same run bit for bit, in about the time of the integration alone
        (as ``bike sim`` runs); worth it for one long run with a core to spare, not inside a
        pool of workers that keeps every core busy already. Returns a :class:`Simulation`.

        A Ctrl-C ends the run where it is and returns it, its ``end_reason``
        ``"interrupted"``.

        Examples
        --------
        >>> from bikedyn import Bicycle
        >>> run = Bicycle.benchmark().simulate(4.6, lean_rate=0.5, duration=2.0)
        >>> run["end_reason"], run["q"].shape, bool(run["energy_drift"] < 1e-10)
        ('end_time', (201, 8), True)
        """
    def sweep(
        self, vary: Mapping[str, _Vector], speeds: Optional[_Vector] = None
    ) -> SweepDict:
        """Sweep one or two benchmark parameters (``{"c": [...], "lam": [...]}``).

        Returns ``keys``, ``values`` (n, n_keys), ``eigenvalues`` (n, n_speeds, 4; 1/s),
        ``weave_speed`` and ``capsize_speed`` (n,; m/s, NaN where none) and ``errors``. The
        default speeds are 0 to 10 m/s in steps of 0.1; critical speeds are refined
        regardless. At most 20,000,000 bicycles x speeds; on a designed bicycle, keys that fix
        the same quantity (``trail`` and ``c``, ``head_angle`` and ``lam``, ...) are refused.
        A Ctrl-C stops the sweep with ``KeyboardInterrupt``.

        Examples
        --------
        >>> import numpy as np
        >>> from bikedyn import Bicycle
        >>> s = Bicycle.benchmark().sweep({"c": np.linspace(0.04, 0.12, 3)})
        >>> s["eigenvalues"].shape, bool(np.all(np.diff(s["weave_speed"]) > 0))
        ((3, 101, 4), True)

        A bicycle built from its design also takes the geometric names of ``DESIGN_KEYS``
        (Moore 2006: a larger front wheel lowers the weave speed):

        >>> road = Bicycle.preset("road-bike")
        >>> s = road.sweep({"front_wheel_diameter": [0.6, 0.7]})
        >>> bool(s["weave_speed"][1] < s["weave_speed"][0])
        True
        """
    def steady_turn(
        self,
        radius: Optional[float] = None,
        lean_guess: Optional[float] = None,
        steer_guess: Optional[float] = None,
        handlebar: Optional[str] = None,
        zero_gravity: bool = False,
        speed: Optional[float] = None,
    ) -> SteadyTurnDict:
        """The hands-free steady turn whose rear wheel centre runs on a circle of ``radius``
        (m, positive for a turn to the right).

        Newton's method from the guesses (rad) when any is given; otherwise the turn is looked
        up on the families (the one leaning least, on ``handlebar`` ``"forward"`` or
        ``"reversed"`` if given). With ``zero_gravity=True`` it is the infinite-speed limit K
        at rear contact ``speed`` (m/s, default 1), and ``radius`` and ``handlebar`` are not
        taken; ``speed`` is taken only then. Keys: ``lean, steer, pitch`` (rad), ``handlebar``,
        ``rear_wheel_rate, front_wheel_rate, yaw_rate`` (rad/s), ``speed,
        front_contact_speed`` (m/s), ``radius_rear_contact, radius_rear_wheel_centre,
        radius_front_contact`` (m), ``lean_torque, steer_torque`` (N m, zero to 1e-9),
        ``eigenvalues`` (4, complex, 1/s), ``stable``, ``contact_forces`` (``rear``,
        ``front``: N, x forward, y right, z down) and ``friction`` (needed at each wheel).

        Examples
        --------
        >>> from bikedyn import Bicycle
        >>> t = Bicycle.benchmark().steady_turn(-2.2588798195, lean_guess=-0.3, steer_guess=-0.4)
        >>> round(t["rear_wheel_rate"], 9), t["stable"]
        (-10.389925891, False)
        """
    def circular_families(
        self, max_step: float = 0.01, min_points: int = 500
    ) -> list[CircularFamilyDict]:
        """Every family of hands-free steady turns (Basu-Mandal et al. 2007), one of each
        mirror pair, found by a scan of the lean-steer torus and continuation.

        Each family has ``label`` (its two end letters, e.g. ``"B-A"``), ``handlebar``
        (``"forward"``, ``"reversed"`` or ``"mixed"``), ``ends`` (two dicts: ``label``,
        ``reason``, ``lean``, ``steer``, ``speed``, ``radius_rear_wheel_centre``; None where
        unbounded), ``special_points`` (upright, pivot, folds, stability changes: turn dicts
        with ``kind`` and ``index``) and ``points``, a dict of numpy arrays over the points
        (the keys of :meth:`steady_turn`, ``stable`` as booleans, ``eigenvalues`` (n, 4)).

        ``max_step`` (rad, in [0.001, 0.2]) is the largest continuation step in (lean, steer);
        ``min_points`` (at most 1,000,000) the fewest points per family, reached by inserting
        corrected points between the traced ones. For finer families raise ``min_points``:
        the three families of the benchmark come out the same. A Ctrl-C stops the search
        with ``KeyboardInterrupt``.

        Examples
        --------
        >>> from bikedyn import Bicycle
        >>> fams = Bicycle.benchmark().circular_families()
        >>> [f["label"] for f in fams], [f["handlebar"] for f in fams]
        (['B-A', 'C-E', 'F-K'], ['forward', 'reversed', 'mixed'])
        """
    def steer_torque_map(
        self, speeds: _Vector, radii: _Vector
    ) -> SteerTorqueMapDict:
        """Rider-held steady turns: at each rear contact speed (m/s) and rear wheel centre
        radius (m, positive right), the turn balanced in lean with the steer held, and the
        steer torque (N m) that holds it.

        Returns ``speeds``, ``radii``, and ``lean``, ``steer``, ``steer_torque``, ``found``,
        ``stable`` shaped (n_speeds, n_radii); NaN where no turn was found. Speeds must be
        positive, radii nonzero, at most 10,000,000 turns.

        Examples
        --------
        >>> from bikedyn import Bicycle
        >>> m = Bicycle.benchmark().steer_torque_map([3.0, 5.0], [5.0, -10.0])
        >>> m["steer_torque"].shape, bool(m["found"].all())
        ((2, 2), True)
        """
    def basin(
        self,
        speed: float,
        vary: Mapping[str, _Vector],
        duration: float = 20.0,
        tolerance: float = 1e-2,
        settle_time: float = 1.0,
        rays: int = 32,
        bisections: int = 12,
    ) -> BasinDict:
        """The basin of attraction of upright straight running at forward ``speed`` (m/s):
        which perturbations of it the hands-free nonlinear bicycle recovers from.

        ``vary`` holds one or two perturbations, each a name (``lean``, ``steer`` in rad,
        ``lean_rate``, ``steer_rate`` in rad/s) and its increasing values; every grid point is
        simulated for up to ``duration`` s (in parallel) and ends ``recovered`` (lean, steer
        and their rates below ``tolerance`` for ``settle_time`` s at a speed where straight
        running is linearly stable), ``fell``, ``wheel_lift``, ``no_contact`` (these three
        located on the integrator's steps, as ``simulate`` finds them), ``periodic`` (at the
        horizon, settled onto a periodic motion), ``time_limit`` or ``failed`` (a numerical
        failure). The boundary is refined by ``bisections`` halvings along ``rays`` rays
        from the origin (two in 1-D). Returns ``speed``, ``vary`` (the names), ``values``
        (n, k), ``recovered`` (n,), ``end_reason`` (n strings), ``end_time`` (n,; s),
        ``detail`` (n strings or None: which wheel lifted; for ``failed``, which failure and
        the state where it happened) and ``boundary``, ``boundary_inside``, ``boundary_outside`` (m, k): the refined boundary
        points and the two ends of their final brackets (the inside recovers, the outside
        does not). A Ctrl-C stops it with ``KeyboardInterrupt``.

        Examples
        --------
        >>> from bikedyn import Bicycle
        >>> b = Bicycle.benchmark().basin(5.0, {"lean_rate": [-0.5, 0.0, 0.5, 2.0]}, bisections=4)
        >>> b["end_reason"][:3], bool(b["recovered"][3])
        (['recovered', 'recovered', 'recovered'], False)
        >>> bool(0.5 < b["boundary"][0, 0] < 2.0)
        True
        """
    def disturbance_tolerance(
        self,
        speeds: _Speeds,
        perturbation: str = "lean_rate",
        max_value: float = 3.0,
        duration: float = 20.0,
        tolerance: float = 1e-2,
        settle_time: float = 1.0,
        bisections: int = 12,
    ) -> DisturbanceToleranceDict:
        """The disturbance tolerance against speed: at each forward speed (m/s) the largest
        value of ``perturbation`` (``lean``, ``steer``: rad; ``lean_rate``, ``steer_rate``:
        rad/s) in ``(0, max_value]`` from which the hands-free bicycle recovers (as in
        :meth:`basin`), by ``bisections`` halvings.

        Returns ``perturbation``, ``speeds``, ``tolerance`` (the largest value found to
        recover; 0 where none tried does) and ``fails_at`` (the smallest found not to; NaN
        where even ``max_value`` recovers). A Ctrl-C stops it with ``KeyboardInterrupt``.

        Examples
        --------
        >>> from bikedyn import Bicycle
        >>> t = Bicycle.benchmark().disturbance_tolerance([3.0, 5.0], max_value=2.0, bisections=4)
        >>> float(t["tolerance"][0]), bool(t["tolerance"][1] > 0.5)
        (0.0, True)
        """
    def optimize_lane_change(
        self,
        speed: float = 5.0,
        shift: float = 1.0,
        length: float = 18.0,
        nodes: int = 180,
        objective: str = "effort",
        effort_weight: Optional[float] = None,
        tracking_weight: Optional[float] = None,
        time_weight: Optional[float] = None,
        drive: bool = False,
        max_steer_torque: Optional[float] = None,
        max_drive_torque: Optional[float] = None,
        max_lean: Optional[float] = None,
        collocation: str = "trapezoidal",
    ) -> OptimalManoeuvreDict:
        """The optimal lane change (the keys of ``bike optimize lane-change --format json``):
        from upright straight running at ``speed`` (m/s) to upright straight running shifted
        ``shift`` m to the right after ``length`` m (duration ``length / speed``), by
        trapezoidal direct collocation on ``nodes`` nodes (a primal-dual interior point on the
        KKT conditions with exact derivatives).

        ``objective`` sets the weights' defaults: ``"effort"`` minimizes ``∫ T_delta² dt``;
        ``"tracking"`` the squared distance to the quintic lane-change path plus ``0.01 ∫
        T_delta² dt``; ``"time"`` the duration (free, ending at ``x = length``) with the drive
        torque as a second input, both torques bounded by 10 N m. ``effort_weight`` (per N² m²
        s), ``tracking_weight`` (per m² s) and ``time_weight`` (per s) override them;
        ``drive`` adds the drive torque; ``max_steer_torque``, ``max_drive_torque`` (N m) and
        ``max_lean`` (rad) bound the magnitudes. ``collocation="backward-euler"`` uses the
        first-order rule ``x_{k+1} - x_k = h f_{k+1}`` (opty's default) instead of the
        trapezoidal one.

        Returns ``converged``, ``iterations``, ``objective``, ``max_constraint_violation``,
        ``stationarity``, ``complementarity``, ``duration`` (s) and, at the nodes, the arrays
        ``time`` (s), ``x``, ``y``, ``yaw``, ``lean``, ``steer``, ``lean_rate``, ``steer_rate``,
        ``rear_wheel_rate``, ``steer_torque`` (N m) and, with the drive, ``drive_torque``
        (N m); when it did not converge, the solver's last iterate with ``converged`` False.

        Raises
        ------
        InputError
            Fewer than 10 nodes, a speed or length that is not positive, an unknown
            objective, a negative weight, a bound that is not positive.

        Examples
        --------
        >>> from bikedyn import Bicycle
        >>> lc = Bicycle.benchmark().optimize_lane_change(nodes=60)
        >>> lc["converged"], bool(abs(lc["y"][-1] - 1.0) < 1e-9), lc["steer_torque"].shape
        (True, True, (60,))
        >>> fast = Bicycle.benchmark().optimize_lane_change(nodes=40, objective="time")
        >>> bool(fast["duration"] < 3.6), bool(fast["drive_torque"].max() <= 10.0)
        (True, True)
        """
    def optimize_path(
        self,
        path: _Rows,
        speed: float = 5.0,
        nodes: int = 180,
        objective: str = "tracking",
        effort_weight: Optional[float] = None,
        tracking_weight: Optional[float] = None,
        time_weight: Optional[float] = None,
        drive: bool = False,
        max_steer_torque: Optional[float] = None,
        max_drive_torque: Optional[float] = None,
        max_lean: Optional[float] = None,
    ) -> OptimalManoeuvreDict:
        """The optimal following of ``path`` (the keys of ``bike optimize path --format
        json``): an (n, 2) array-like of ``x, y`` points (m), interpolated by a natural cubic
        spline in arc length; from upright straight running at ``speed`` (m/s) at its first
        point along its heading, for the time its length takes at that speed, minimizing the
        squared distance of the rear contact to the path plus ``0.01 ∫ T_delta² dt`` (the
        weights and bounds as in ``optimize_lane_change``, with a tracking weight of 1 under
        every objective; it must be positive). With ``objective="time"`` (or a positive
        ``time_weight``) the duration is free and the rear contact ends at the path's last
        point: the least time along the path under the drive torque.

        Raises
        ------
        InputError
            A path that is not a function of arc length (repeated points, a turn back of more
            than 90°), fewer than 2 points, not of shape (n, 2); the bad inputs of
            ``optimize_lane_change``.

        Examples
        --------
        >>> import numpy as np
        >>> from bikedyn import Bicycle
        >>> a = np.linspace(0.0, 1.2, 40)
        >>> arc = np.column_stack([15 * np.sin(a), 15 * (1 - np.cos(a))])
        >>> run = Bicycle.benchmark().optimize_path(arc, nodes=60)
        >>> run["converged"], run["time"].shape
        (True, (60,))
        """
    def riding_support(
        self,
        start_speed: float = 1.0,
        start_lean: float = 0.05,
        cruise_speed: float = 5.0,
        max_drive_torque: float = 15.0,
        duration: float = 20.0,
        speeds: Optional[_Speeds] = None,
        hold_push: float = 0.2,
    ) -> RidingSupportDict:
        """Riding support (the keys of ``bike support --format json``): a ``duration`` s ride
        from ``start_speed`` (m/s) leaning ``start_lean`` (rad) under a drive that brings the
        bicycle to ``cruise_speed`` (m/s, at most ``max_drive_torque`` N m) and the
        gain-scheduled steer LQR (``simulate(controller="scheduled")``), the same start
        without the controller, and at each of ``speeds`` (m/s; default 0.25 to 8 in steps of
        0.25) the largest lean-rate push (rad/s, up to 5) recovered from with the controller
        and hands free.

        Returns ``end_reason``, ``final_speed``, ``time_to_cruise`` (s, within 1 %; None if
        never), ``peak_steer_torque``, ``rms_steer_torque`` (N m), ``peak_steer_power`` (W),
        ``work`` (``lean``, ``steer``, ``drive``; J), ``uncontrolled_end_reason`` and
        ``uncontrolled_end_time``, ``lowest_held_speed`` (the lowest of the fastest run of
        speeds that survive a ``hold_push`` rad/s push; m/s), ``lowest_hands_free_speed``,
        the arrays ``speeds``, ``controlled`` and ``hands_free``, and the ride as a
        :class:`Simulation` under ``ride``. A Ctrl-C stops it with ``KeyboardInterrupt``.

        Examples
        --------
        >>> from bikedyn import Bicycle
        >>> s = Bicycle.benchmark().riding_support(speeds=[1.0, 5.0])
        >>> s["end_reason"], s["uncontrolled_end_reason"] != "end_time", s["ride"].speed.shape
        ('end_time', True, (2001,))
        """
    def periodic_orbits(
        self,
        handlebar: str = "forward",
        max_orbits: int = 20,
        step: float = 0.02,
        intervals: int = 40,
        continuation: str = "energy",
        start: Optional[Mapping[str, Any]] = None,
        direction: str = "down",
        adaptive_mesh: bool = False,
    ) -> PeriodicOrbitsDict:
        """The Hopf point of straight running at the weave speed and the periodic weave
        motions born there (the keys of ``bike orbits --format json``).

        ``hopf`` holds ``speed`` (m/s), ``frequency`` (rad/s), ``period`` (s), ``energy`` (J),
        ``first_lyapunov_coefficient`` (on the energy level, from exact third derivatives)
        and ``criticality`` (``"subcritical"``, ``"supercritical"`` or ``"degenerate"``).
        ``orbits`` lists up to ``max_orbits`` orbits on the energy levels of straight running
        ``step``, ``2 step``, ... m/s from the weave speed (on the side where they exist), by
        collocation at Gauss points (degree 4, ``intervals`` mesh intervals) with the energy
        unfolding of Munoz-Almaraz et al. (2003); each has ``period`` (s), ``energy`` (J),
        ``mean_speed`` (m/s), ``lean_amplitude`` and ``steer_amplitude`` (rad),
        ``unfolding`` (zero for a true orbit), ``floquet_multipliers`` (5 complex: the two
        trivial ones, 1, first), ``stable``, ``state`` (where lean crosses zero upwards:
        ``lean, steer, lean_rate, steer_rate, rear_wheel_rate`` and ``speed``), ``time``
        and ``states`` (the mesh points over a period, (n, 5)). ``adaptive_mesh=True`` moves
        the mesh points orbit by orbit to equidistribute the collocation error, as ``bike
        orbits --adaptive-mesh`` does (the number of intervals stays).

        On energy levels the branch stops at a fold in energy, where the next level holds no
        orbit nearby: ``end`` says how it ended (``"max-orbits"`` when all were found,
        ``"no-convergence"`` there, ``"standstill"``), and ``points`` is empty.

        ``continuation="arclength"`` follows the branch by pseudo-arclength instead (``step``
        the first arclength step, m/s), round folds in energy, and lists ``points`` (each
        ``kind``: ``"energy-fold"``, ``"cyclic-fold"``, ``"period-doubling"`` or ``"torus"``;
        ``index`` of the orbit just past it; ``mean_speed`` (m/s), ``energy`` (J), ``period``
        (s) and ``lean_amplitude`` (rad) of the orbit at the point, located where its test
        function is zero, ``located`` False where it lies midway instead; the crossing
        ``multiplier`` (complex, or None for an energy fold), ``stable_after``) and
        ``end`` (``"max-orbits"``, ``"step-too-small"``, ``"period-diverges"``,
        ``"no-contact"``, ``"flat-limit"`` or ``"standstill"``).

        ``start``, an orbit (a dict with ``time``, ``states`` and ``period``, as
        :meth:`periodic_orbit_from` returns, or an element of ``orbits``), follows the branch
        through that orbit instead, by pseudo-arclength (``points`` and ``end`` too), first
        towards lower (``direction="down"``) or higher (``"up"``) energy; its first orbit is
        ``start`` converged on this mesh, and ``hopf`` is still the bicycle's Hopf point.

        Examples
        --------
        >>> from bikedyn import Bicycle
        >>> o = Bicycle.benchmark().periodic_orbits(max_orbits=2)
        >>> o["hopf"]["criticality"], round(o["hopf"]["frequency"], 9)
        ('supercritical', 3.435033849)
        >>> first = o["orbits"][0]
        >>> bool(abs(first["unfolding"]) < 1e-10 and first["stable"])
        True
        """
    def periodic_orbit_from(
        self, run: Simulation, handlebar: str = "forward", intervals: int = 40
    ) -> PeriodicOrbitDict:
        """The periodic orbit near an approximately periodic run, for example one that has
        settled onto a weave oscillation: the last full period of ``run`` between two upward
        zero crossings of lean gives the first guess (period, states, and the energy level:
        the mean energy of its samples), then Newton's method on the collocation system of
        :meth:`periodic_orbits`. Returns one orbit with the keys of an element of
        ``periodic_orbits()["orbits"]``. Refused (``InputError``) when the run holds no full
        period; ``NumericalError`` when Newton's method does not converge.

        Examples
        --------
        >>> from bikedyn import Bicycle
        >>> bike = Bicycle.benchmark()
        >>> run = bike.simulate(4.25, lean_rate=0.3, duration=300, contact_forces=False)
        >>> o = bike.periodic_orbit_from(run)
        >>> bool(abs(o["unfolding"]) < 1e-10 and o["stable"]), round(o["period"], 4)
        (True, 1.848)
        """
    def moore_parameters(self) -> dict[str, float]:
        """Moore's (2012) parameter set of this bicycle, as used by SymPy and PyDy: ``rf, rr,
        d1, d2, d3, l1..l4, mc, md, me, mf, id11, id22, if11, if22, ic11, ic22, ic33, ic31,
        ie11, ie22, ie33, ie31, g`` (m, kg, kg m², m/s²; frame inertias in axes turned by the
        steer axis tilt). ``d3`` is the fork offset.

        Examples
        --------
        >>> from bikedyn import Bicycle
        >>> m = Bicycle.benchmark().moore_parameters()
        >>> round(m["d1"], 10), round(m["l2"], 10)
        (0.9534570696, -0.4779288115)
        """
    @staticmethod
    def from_moore_parameters(d: Mapping[str, float], name: Optional[str] = None) -> Bicycle:
        """The bicycle of a Moore parameter set (the steer axis tilt follows from ``d1, d2,
        d3, rr, rf``); the inverse of :meth:`moore_parameters`.

        Examples
        --------
        >>> from bikedyn import Bicycle
        >>> bike = Bicycle.benchmark()
        >>> back = Bicycle.from_moore_parameters(bike.moore_parameters())
        >>> max(abs(back.parameters[k] - v) for k, v in bike.parameters.items()) < 1e-12
        True
        """
    def with_rider(self, rider: Rider) -> Bicycle:
        """A new bicycle with ``rider`` seated on this one and added to its rear frame, as
        BicycleParameters' ``Bicycle.add_rider`` adds one: the hips on the seat post's top,
        the heels on the bottom bracket, the thumbs on the grips, the elbows' axes level
        (the joint angles solved, the torso's lean kept from the rider's configuration). The
        bicycle's uncertainty is carried through (the rider taken as exact); what the seating
        solved is :attr:`rider`.

        Raises
        ------
        InputError
            A bicycle without bench measurements (only a bicycle read from a
            BicycleParameters bench file ``<Name>Measured.txt`` can seat a rider), a bicycle
            that already has a rider, or a rider who cannot reach the seat, pedals or grips.
        """
    @property
    def rider(self) -> Optional[SeatedRiderDict]:
        """The rider seated by :meth:`with_rider`, or None: ``label``; ``mass`` (kg),
        ``center_of_mass`` (3,) (m) and ``inertia`` (3, 3) about it (kg m²) in the
        benchmark axes (x forward, y right, z down, origin at the rear contact point);
        ``joint_angles``, the seated posture's 21 angles by yeadon's names (rad);
        ``residual``, the seating equations' largest residual (m), and ``newton_steps``."""
    def whole_bicycle(self) -> WholeBicycleDict:
        """The lean and steer equations notes' quantities: ``w, c, lam, g``; the whole bicycle
        ``mT, xT, zT`` and ``IT`` (``[xx, yy, zz, xz]`` about its mass centre); the front
        assembly ``mA, xA, zA, IA``, its offset ahead of the steer axis ``uA`` and inertia
        about that axis ``IAll``; the wheels ``rR, rF``, ``wheel_mass``,
        ``wheel_diametral_inertia``, ``wheel_polar_inertia`` and
        ``angular_momentum_per_speed`` (``[IRyy/rR, IFyy/rF]``, kg m) — each ``[rear, front]``.

        Examples
        --------
        >>> from bikedyn import Bicycle
        >>> q = Bicycle.benchmark().whole_bicycle()
        >>> q["mT"], round(q["xT"], 10)
        (94.0, 0.3421276596)
        """
    @staticmethod
    def from_whole_bicycle(d: Mapping[str, Any], name: Optional[str] = None) -> Bicycle:
        """The bicycle of the notes' quantities (``uA``, ``IAll`` and the angular momenta are
        derived and not read); the inverse of :meth:`whole_bicycle`."""
    def __reduce__(self) -> tuple[Any, ...]: ...
