"""segflux: particle-size segregation with asymmetric flux functions (Gajjar & Gray 2014).

The same concepts as the Rust library and the command line::

    import segflux
    flux = segflux.Flux.family("cubic", gamma=0.9)        # or Flux.load("my.ron", g=0.6)
    flux = segflux.Flux.from_formula("phi*(1-phi)*(1-g*phi)^2", g=0.6)
    a = flux.analyse()        # .scale .phi_max .convex .inflections .phi_c .phi_d
    sol = flux.graded(psi_a=0.5, sr=0.5)      # flux.homogeneous(phi0=0.5, sr=0.5)
    sol.regime                # the JSON regime names
    sol.points                # {"A": (xi, psi), ...}
    sol.phi(xi, psi)          # numpy arrays, broadcast; same values as the CLI's --at

Every error raised by the package is a subclass of :class:`SegfluxError`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, List, Optional, Tuple

import numpy as np

from . import _native
from ._native import (
    FamilyError,
    FluxError,
    NotCoveredError,
    NumericalError,
    ParameterError,
    SegfluxError,
    SimulationError,
)

__all__ = [
    "Analysis",
    "FamilyError",
    "Flux",
    "FluxError",
    "NotCoveredError",
    "NumericalError",
    "ParameterError",
    "SegfluxError",
    "SimulationError",
    "Simulation",
    "Solution",
    "Wave",
    "simulate",
]


def _floats(x, name: str) -> np.ndarray:
    """x as a float64 array; NaN or infinite values are a ParameterError."""
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise ParameterError(f"{name} is not an array of numbers: {e}") from None
    if not np.all(np.isfinite(a)):
        raise ParameterError(f"{name} contains NaN or infinite values")
    return a


@dataclass(frozen=True)
class Analysis:
    """The key concentrations of section 3 of the paper."""

    scale: float
    """The factor A that makes max F = 1/4."""
    phi_max: float
    """Where F is largest."""
    f_max: float
    """max F (1/4 for a normalised family)."""
    convex: bool
    """-S_r F'' > 0 on (0, 1): no inflection point."""
    inflections: Tuple[float, ...]
    """Every point in (0, 1) where F'' changes sign, ascending."""
    phi_inf: Optional[float]
    """The single inflection point (3.5) of the paper's class, or None."""
    phi_c: Optional[float]
    """phi_crit = 1°, the image point of 1 (3.3), or None."""
    phi_d: Optional[float]
    """phi_D, whose image point is 1 (3.9), or None."""


@dataclass(frozen=True)
class Wave:
    """A wave of an exact solution: its name in the paper, kind and sampled path."""

    name: str
    kind: str
    """``shock``, ``semi-shock`` or ``fan-edge``."""
    xi: np.ndarray
    psi: np.ndarray


class Flux:
    """A flux family member F(phi) with exact derivatives, validated and analysed."""

    __slots__ = ("_native",)

    def __init__(self, native: "_native.NativeFlux"):
        self._native = native

    @staticmethod
    def family(name: str, **parameters: float) -> "Flux":
        """A built-in family (``quadratic``, ``cubic``, ``quartic``, ``logarithmic``, ...)
        with parameter values, e.g. ``Flux.family("cubic", gamma=0.9)``."""
        return Flux(_native.NativeFlux.load(name, parameters))

    @staticmethod
    def load(path: str, **parameters: float) -> "Flux":
        """A family from a RON file (the format of ``fluxes/``), with parameter values."""
        return Flux(_native.NativeFlux.load(str(path), parameters))

    @staticmethod
    def from_formula(
        formula: str, normalise: bool = True, name: str = "formula", **parameters: float
    ) -> "Flux":
        """A family from a formula in ``phi``; each keyword is a parameter and its value,
        e.g. ``Flux.from_formula("phi*(1-phi)*(1-g*phi)^2", g=0.6)``. Normalised to
        max F = 1/4 unless ``normalise=False``."""
        return Flux(_native.NativeFlux.from_formula(formula, parameters, normalise, name))

    @property
    def name(self) -> str:
        """E.g. ``cubic(gamma=0.9)``."""
        return self._native.name

    @property
    def family_name(self) -> str:
        """The family, e.g. ``cubic``."""
        return self._native.family

    @property
    def parameters(self) -> Dict[str, float]:
        """The parameter values."""
        return dict(self._native.parameters)

    def __repr__(self) -> str:
        return f"segflux.Flux({self.name})"

    def analyse(self) -> Analysis:
        """The analysis of section 3 (computed once, when the flux was made)."""
        d = self._native.analysis()
        d["inflections"] = tuple(d["inflections"])
        return Analysis(**d)

    def f(self, phi, derivative: int = 0) -> np.ndarray:
        """F(phi) (derivative=0), F'(phi) (1) or F''(phi) (2), vectorised."""
        if derivative not in (0, 1, 2):
            raise ParameterError("derivative must be 0, 1 or 2")
        a = _floats(phi, "phi")
        flat = np.ascontiguousarray(a.ravel())
        return self._native.eval(flat, derivative).reshape(a.shape)

    def image_point(self, phi: float) -> Optional[float]:
        """The image point phi° of phi (3.6), or None where none exists in [0, 1]."""
        return self._native.image_point(float(phi))

    def homogeneous(self, phi0: float, sr: float) -> "Solution":
        """The exact solution for homogeneous inflow phi0 (section 5)."""
        return Solution(self._native.homogeneous(float(phi0), float(sr)))

    def graded(self, psi_a: float, sr: float) -> "Solution":
        """The exact solution for normally graded inflow with the jump at psi_a (section 6)."""
        return Solution(self._native.graded(float(psi_a), float(sr)))


class Solution:
    """An exact solution together with its flux: evaluate it anywhere."""

    __slots__ = ("_native",)

    def __init__(self, native: "_native.NativeSolution"):
        self._native = native

    @property
    def regime(self) -> str:
        """``three-shock``, ``semi-shock``, ``fan`` (homogeneous) or ``convex``,
        ``non-convex``, ``non-convex-semi-shock`` (graded)."""
        return self._native.regime

    @property
    def problem(self) -> str:
        """``homogeneous`` or ``graded``."""
        return self._native.problem

    @property
    def points(self) -> Dict[str, Tuple[float, float]]:
        """The key points that exist: {"A": (xi, psi), ...}."""
        return {n: (x, p) for n, x, p in self._native.points()}

    @property
    def quantities(self) -> Dict[str, Optional[float]]:
        """phi0/psi_a, sr and xi_f, image, phi_fan (homogeneous) or phi_f, phi_e (graded)."""
        return dict(self._native.quantities())

    def __repr__(self) -> str:
        return f"segflux.Solution({self.problem}, {self.regime})"

    def phi(self, xi, psi) -> np.ndarray:
        """The exact concentration phi(xi, psi); xi and psi broadcast against each other
        (any shapes, strides, dtypes convertible to float64). Evaluated without the GIL, in
        parallel for large inputs. A scalar pair gives a 0-d array."""
        x = _floats(xi, "xi")
        p = _floats(psi, "psi")
        try:
            x, p = np.broadcast_arrays(x, p)
        except ValueError as e:
            raise ParameterError(f"xi and psi do not broadcast: {e}") from None
        shape = x.shape
        out = self._native.phi(
            np.ascontiguousarray(x.ravel()), np.ascontiguousarray(p.ravel())
        )
        return out.reshape(shape)

    def profile(self, xi: float, n: int = 101) -> Tuple[np.ndarray, np.ndarray]:
        """The profile at station xi at n depths uniform in psi: (psi, phi)."""
        return self._native.profile(float(xi), int(n))

    def mass(self, xi: float) -> float:
        """The integral of phi over psi in [0, 1] at xi: the same at every station."""
        return self._native.mass(float(xi))

    def xi_extent(self) -> float:
        """A downstream extent that shows the whole structure (1.25 xi_F, or 3 xi_E when F
        is at infinity)."""
        return self._native.xi_extent()

    def waves(self) -> List[Wave]:
        """The shocks, semi-shocks and fan edges with their sampled paths."""
        return [Wave(n, k, x, p) for n, k, x, p in self._native.waves()]


@dataclass(frozen=True)
class Simulation:
    """A finite-volume march: the profile at xi_end and what the run did."""

    psi: np.ndarray
    """Cell centres in psi."""
    phi: np.ndarray
    """Cell averages of phi at xi_end."""
    steps: int
    mass: float
    mass_inflow: float
    mass_drift: float
    march_phi_min: float
    march_phi_max: float


def simulate(
    flux: Flux,
    sr: float,
    cells: int,
    xi_end: float,
    phi0: Optional[float] = None,
    psi_a: Optional[float] = None,
    dr: float = 0.0,
    order: int = 2,
) -> Simulation:
    """March the segregation equation with the finite-volume solver (the CLI's
    ``simulate``): exactly one of phi0 (homogeneous) or psi_a (graded inflow), diffusive
    remixing D_r = dr."""
    psi, phi, stats = flux._native.simulate(
        float(sr), int(cells), float(xi_end), phi0, psi_a, float(dr), int(order)
    )
    return Simulation(psi=psi, phi=phi, **stats)
