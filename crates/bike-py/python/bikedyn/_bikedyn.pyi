"""Type stubs of the compiled module ``bikedyn._bikedyn``."""

from os import PathLike
from typing import Any, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str
PRESETS: list[str]

class ParameterError(ValueError):
    """Invalid bicycle parameters or parameter file."""

class InputError(ValueError):
    """A request that cannot be carried out as given (e.g. a bad speed grid)."""

class NumericalError(RuntimeError):
    """A numerical method failed on valid input."""

Speeds = Union[float, Sequence[float], npt.NDArray[np.float64]]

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
        """The benchmark bicycle of Meijaard et al. (2007), Table 1 (``lam = pi/10``)."""
    @staticmethod
    def preset(name: str) -> Bicycle:
        """A preset by name (see ``bikedyn.PRESETS``)."""
    @staticmethod
    def from_file(path: Union[str, PathLike[str]]) -> Bicycle:
        """Read a parameter file: TOML, JSON or BicycleParameters text (``key = value+/-sigma``).

        Raises
        ------
        ParameterError
            Unreadable file, unknown or missing keys, or parameters that fail validation.
        """
    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> Bicycle:
        """From the 26 benchmark keys (floats) and an optional ``name``.

        Raises
        ------
        ParameterError
            Unknown or missing keys, non-numbers, or parameters that fail validation.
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
        """Canonical matrices ``M, C1, K0, K2`` (2x2) from the closed forms of the benchmark paper."""
    def state_space(
        self, v: float
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """``(A, B)`` at speed ``v`` (m/s): state ``[phi, delta, phi_dot, delta_dot]``, inputs ``[T_phi, T_delta]``."""
    def eigen(
        self, v: float
    ) -> tuple[npt.NDArray[np.complex128], npt.NDArray[np.complex128]]:
        """Eigenvalues (4,) and unit eigenvectors (4, 4), ``vectors[:, i]`` for ``values[i]``."""
    def eigenvalues(self, speeds: Speeds) -> npt.NDArray[np.complex128]:
        """Eigenvalues (1/s) at each speed, shape ``(n, 4)``, columns followed continuously.

        Examples
        --------
        >>> import numpy as np
        >>> from bikedyn import Bicycle
        >>> ev = Bicycle.benchmark().eigenvalues(np.linspace(0, 10, 11))
        >>> ev.shape, ev.dtype
        ((11, 4), dtype('complex128'))
        """
    def modes(self, speeds: Speeds) -> list[list[str]]:
        """Mode label (``weave``, ``capsize``, ``caster``) of each column at each speed."""
    def critical_speeds(self, speeds: Optional[Speeds] = None) -> dict[str, Any]:
        """Weave and capsize speeds (m/s), stable speed ranges, stability changes and double roots.

        The speed range defaults to 0 to 10 m/s in steps of 0.01 m/s; critical speeds are
        refined to 1e-13 m/s within it.

        Examples
        --------
        >>> from bikedyn import Bicycle
        >>> c = Bicycle.benchmark().critical_speeds()
        >>> [round(x, 4) for x in c["stable_speed_ranges"][0]]
        [4.2924, 6.0243]
        """
    def __reduce__(self) -> tuple[Any, ...]: ...
