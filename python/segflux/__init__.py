"""segflux: particle-size segregation with asymmetric flux functions (Gajjar & Gray 2014).

The steady, non-diffuse segregation equation (4.3) of the paper, d(phi)/d(xi) +
S_r d(F(phi))/d(psi) = 0, for a flux F that is yours: its analysis (section 3), the exact
solutions of the homogeneous (section 5) and normally graded (section 6) inflow problems,
Riemann problems, front tracking from any inflow, finite volumes with diffusion, and fits
of all of these to measurements. The same concepts as the Rust library and the command
line::

    import segflux
    flux = segflux.Flux.family("cubic", gamma=0.9)        # or Flux.load("my.ron", g=0.6)
    flux = segflux.Flux.from_formula("phi*(1-phi)*(1-g*phi)^2", g=0.6)
    a = flux.analyse()        # .scale .phi_max .convex .inflections .phi_c .phi_d
    sol = flux.graded(psi_a=0.5, sr=0.5)      # flux.homogeneous(phi0=0.5, sr=0.5)
    sol.regime                # the JSON regime names
    sol.points                # {"A": (xi, psi), ...}
    sol.phi(xi, psi)          # numpy arrays, broadcast; same values as the CLI's --at
    rp = flux.riemann(left=0.2, right=0.8, sr=0.5)   # rp.waves, rp.phi(xi, psi)
    tr = flux.track(sr=0.5, delta=1/256, xi_end=3, psi_a=0.5)
    tr.interactions, tr.mass_drift, tr.fronts, tr.phi(xi, psi)
    r = segflux.fit("cubic", free=["gamma", "sr"], observables="obs.csv", psi_a=0.374)
    r.parameters["gamma"].value, .stderr, .interval

Every error raised by the package is a subclass of :class:`SegfluxError` and of the builtin
it means: ``ValueError`` for bad values, parameters, data and input files, ``RuntimeError``
for a computation that did not finish.
"""

from __future__ import annotations

import os
import pathlib
from dataclasses import dataclass
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native
from ._native import (
    DataError,
    FamilyError,
    FitError,
    FluxError,
    NotCoveredError,
    NumericalError,
    ParameterError,
    SegfluxError,
    SimulationError,
    TrackingError,
    __version__,
)

__all__ = [
    "Analysis",
    "DataError",
    "Estimate",
    "FamilyError",
    "FitError",
    "FitResult",
    "Flux",
    "FluxError",
    "Fronts",
    "Groups",
    "Hyperbolicity",
    "Mixture",
    "MixtureSimulation",
    "NotCoveredError",
    "NumericalError",
    "ParameterError",
    "PhysicalSolution",
    "PhysicalTrack",
    "PhysicalWave",
    "Profile",
    "Riemann",
    "RiemannWave",
    "SegfluxError",
    "SimulationError",
    "Simulation",
    "Solution",
    "Track",
    "TrackingError",
    "Umbilic",
    "Velocity",
    "Verification",
    "VerifyCheck",
    "Wave",
    "figure",
    "fit",
    "simulate",
    "track",
    "verify",
]


def _numbers(x, name: str) -> np.ndarray:
    """x as a float64 array (NaN and infinities kept), or a ParameterError naming it."""
    try:
        return np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise ParameterError(f"{name} is not an array of numbers: {e}") from None


def _evaluate(native, names: Sequence[str], *args):
    """``native`` (1-D contiguous float64 arrays in, one array out) over ``args`` broadcast
    against each other, in their broadcast shape, as numpy's functions work: where any
    argument is NaN the result is NaN (``native`` never sees it); every other value is
    checked by ``native``, which raises for it; a result of scalars is a Python float."""
    arrays = [_numbers(a, n) for a, n in zip(args, names)]
    try:
        arrays = np.broadcast_arrays(*arrays)
    except ValueError as e:
        raise ParameterError(f"{' and '.join(names)} do not broadcast: {e}") from None
    shape = arrays[0].shape
    flat = [a.ravel() for a in arrays]
    nan = np.zeros(flat[0].shape, dtype=bool)
    for a in flat:
        nan |= np.isnan(a)
    if nan.any():
        out = np.full(nan.shape, np.nan)
        keep = ~nan
        if keep.any():
            out[keep] = native(*(np.ascontiguousarray(a[keep]) for a in flat))
    else:
        out = native(*(np.ascontiguousarray(a) for a in flat))
    out = np.asarray(out, dtype=np.float64).reshape(shape)
    return float(out[()]) if out.ndim == 0 else out


def _each(native_scalar):
    """A scalar function of the native layer as one over 1-D arrays."""
    return lambda a: np.array([native_scalar(float(v)) for v in a], dtype=np.float64)


def _xarray():
    """The xarray module, or an ImportError that says how to get it (an optional
    dependency)."""
    try:
        import xarray
    except ImportError:
        raise ImportError("to_xarray needs xarray, an optional dependency: pip install xarray") from None
    return xarray


def _axis(values, n: int, end: float, name: str) -> np.ndarray:
    """The given coordinates as a 1-D float64 array, or n points uniform in [0, end] as
    ``segflux field`` makes them (end * i / (n - 1), so the same numbers)."""
    if values is not None:
        a = _floats(values, name)
        if a.ndim != 1 or a.size == 0:
            raise ParameterError(f"{name} must be a non-empty 1-D array of stations or depths")
        return a
    n = int(n)
    if n < 2:
        raise ParameterError(f"n{name} = {n} must be at least 2")
    return end * np.arange(n, dtype=np.float64) / (n - 1)


def _flux_attrs(flux: Flux) -> Dict[str, object]:
    """The flux as netCDF-safe attributes (strings and numbers)."""
    attrs: Dict[str, object] = {"flux": flux.name, "family": flux.family_name}
    attrs.update({f"parameter_{k}": v for k, v in flux.parameters.items()})
    attrs["segflux_version"] = __version__
    return attrs


def _field(evaluate, xi, psi, attrs):
    """phi on the grid xi x psi as an xarray.DataArray."""
    xr = _xarray()
    phi = evaluate(xi[:, None], psi[None, :])
    return xr.DataArray(
        np.asarray(phi, dtype=np.float64).reshape(len(xi), len(psi)),
        dims=("xi", "psi"),
        coords={"xi": xi, "psi": psi},
        name="phi",
        attrs={"long_name": "small-particle concentration", **attrs},
    )


def _scalar(x, name: str) -> float:
    """x as a finite float, or a ParameterError naming it."""
    try:
        v = float(x)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} = {x!r} is not a number") from None
    if not np.isfinite(v):
        raise ParameterError(f"{name} = {v} must be finite")
    return v


def _opt(x, name: str) -> Optional[float]:
    return None if x is None else _scalar(x, name)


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
    """The key concentrations of a flux, section 3 of the paper (:meth:`Flux.analyse`).

    Attributes
    ----------
    scale : float
        The factor A that makes max F = 1/4 (1 for a family that is not normalised).
    phi_max : float
        Where F is largest.
    f_max : float
        max F (1/4 for a normalised family).
    convex : bool
        True when -S_r F'' > 0 on (0, 1): no inflection point.
    inflections : tuple of float
        Every point in (0, 1) where F'' changes sign, ascending.
    phi_inf : float or None
        The single inflection point (3.5) of the paper's class, or None.
    phi_c : float or None
        phi_crit = 1°, the image point of 1 (3.3), (3.8); None for a convex flux.
    phi_d : float or None
        phi_D, whose image point is 1 (3.9); None for a convex flux.

    Examples
    --------
    >>> import segflux
    >>> a = segflux.Flux.family("cubic", gamma=0.9).analyse()
    >>> a.convex, len(a.inflections)
    (False, 1)
    >>> # (3.5), (3.8), (3.9): phi_inf = (1 + g)/(3 g), phi_C = 1/(2 g), phi_D = (1 - g)/g
    >>> [round(v, 12) for v in (a.phi_inf, a.phi_c, a.phi_d)]
    [0.703703703704, 0.555555555556, 0.111111111111]
    """

    scale: float
    phi_max: float
    f_max: float
    convex: bool
    inflections: Tuple[float, ...]
    phi_inf: Optional[float]
    phi_c: Optional[float]
    phi_d: Optional[float]


PROFILE_KINDS = ("samples", "cells", "pieces")


@dataclass(frozen=True, eq=False)
class Profile:
    """A concentration profile phi(psi) at one station xi.

    The one type that exact solutions (:meth:`Solution.profile`), front tracking
    (:meth:`Track.profile`) and finite volumes (:attr:`Simulation.profile`) give. Entry k
    says phi = ``phi[k]`` over [``psi_lo[k]``, ``psi_hi[k]``]: a point for samples, a cell
    for cell averages, a constant piece for a front-tracked profile. Iterating gives the
    tuples these methods returned before: ``psi, phi`` for samples and cells, ``psi_lo,
    psi_hi, phi`` for pieces.

    Attributes
    ----------
    xi : float
        The station.
    psi : numpy.ndarray
        Where each value sits: the sample depth, the cell centre or the piece's midpoint.
    phi : numpy.ndarray
        The concentration: the exact value, the cell average or the piece's constant.
    psi_lo : numpy.ndarray
        The lower end of what each value covers (``psi`` itself for samples).
    psi_hi : numpy.ndarray
        The upper end of what each value covers (``psi`` itself for samples).
    kind : str
        ``samples`` (exact values at points), ``cells`` (finite-volume cell averages) or
        ``pieces`` (the constant pieces of a front-tracked profile).
    z : numpy.ndarray or None
        The physical heights of ``psi`` through a velocity profile, (4.2): for a profile
        in physical coordinates (:meth:`PhysicalSolution.profile`,
        :meth:`PhysicalTrack.profile`, a :func:`simulate` run with ``velocity``); None
        otherwise.

    Examples
    --------
    >>> import segflux
    >>> flux = segflux.Flux.family("cubic", gamma=0.9)
    >>> p = flux.track(sr=0.5, delta=1/64, xi_end=3, psi_a=0.5).profile(3.0)
    >>> p.kind, float(p.psi_lo[0]), float(p.psi_hi[-1])
    ('pieces', 0.0, 1.0)
    >>> # The pieces integrate to the mass of the inflow, psi_A = 0.5 of fines.
    >>> round(float(sum(p.phi * (p.psi_hi - p.psi_lo))), 12)
    0.5
    """

    xi: float
    psi: np.ndarray
    phi: np.ndarray
    psi_lo: np.ndarray
    psi_hi: np.ndarray
    kind: str
    z: Optional[np.ndarray]

    def __iter__(self):
        # The tuples these methods returned before Profile: (psi, phi) for samples and
        # cells, (psi_lo, psi_hi, phi) for pieces.
        if self.kind == "pieces":
            return iter((self.psi_lo, self.psi_hi, self.phi))
        return iter((self.psi, self.phi))

    def __eq__(self, other) -> bool:
        if not isinstance(other, Profile):
            return NotImplemented
        if (self.z is None) != (other.z is None):
            return False
        return (self.xi == other.xi and self.kind == other.kind and all(
            np.array_equal(getattr(self, k), getattr(other, k))
            for k in ("psi", "phi", "psi_lo", "psi_hi")) and (
            self.z is None or np.array_equal(self.z, other.z)))

    __hash__ = None

    def to_xarray(self):
        """The profile as an xarray object (xarray is an optional dependency).

        Returns
        -------
        xarray.DataArray
            ``phi`` over the dimension ``psi``, with ``psi_lo`` and ``psi_hi`` as
            coordinates on it and ``xi``, ``kind`` as attributes.

        Raises
        ------
        ImportError
            If xarray is not installed.

        Examples
        --------
        >>> import segflux
        >>> sol = segflux.Flux.family("cubic", gamma=0.9).graded(psi_a=0.5, sr=0.5)
        >>> da = sol.profile(1.0, n=5).to_xarray()  # doctest: +SKIP
        >>> da.dims, da.attrs["kind"]  # doctest: +SKIP
        (('psi',), 'samples')
        """
        xr = _xarray()
        return xr.DataArray(
            self.phi,
            dims=("psi",),
            coords={"psi": self.psi, "psi_lo": ("psi", self.psi_lo),
                    "psi_hi": ("psi", self.psi_hi)},
            name="phi",
            attrs={"long_name": "small-particle concentration", "xi": self.xi,
                   "kind": self.kind},
        )

    def __repr__(self) -> str:
        return f"segflux.Profile(xi={self.xi!r}, kind={self.kind!r}, {len(self.phi)} values)"


def _profile(xi: float, kind: str, psi, phi, lo, hi, z=None) -> Profile:
    return Profile(xi=float(xi), psi=psi, phi=phi, psi_lo=lo, psi_hi=hi, kind=kind, z=z)


@dataclass(frozen=True)
class Wave:
    """A wave of an exact solution (:meth:`Solution.waves`).

    Attributes
    ----------
    name : str
        Its name in the paper: the key points it joins, e.g. ``DE``.
    kind : str
        ``shock``, ``semi-shock`` or ``fan-edge``.
    xi, psi : numpy.ndarray
        Its path, sampled from its start to its end.
    """

    name: str
    kind: str
    xi: np.ndarray
    psi: np.ndarray


# Points along a straight wave or front in physical coordinates: a segment is refined into
# this many points before mapping (the plots of segflux-plot refine with as many).
WAVE_SAMPLES = 48


class Velocity:
    """A downslope velocity profile u(z) and the map (4.2) between coordinates.

    Physical coordinates are (x, z), mapped ones (xi, psi) with x = xi and psi(z) the
    integral of u from 0 to z, scaled so that psi(1) = 1 (section 6.4). The profiles of the
    CLI's ``--velocity``: ``bagnold`` (6.34), ``plug``, ``exponential:BETA`` (6.30),
    ``linear:SLIP``, a RON file ``(name: .., formula: "u(z)")``, or a formula
    (:meth:`from_formula`). Velocity profiles pickle.

    Parameters
    ----------
    spec : str or os.PathLike
        The profile's name as ``--velocity`` takes it, or a RON file.

    Raises
    ------
    ParameterError
        If the name is unknown or its parameter is out of range (``exponential:0``).
    FamilyError
        If a RON file cannot be read or its formula does not parse.

    Examples
    --------
    >>> import segflux
    >>> v = segflux.Velocity("bagnold")
    >>> round(v.z(0.5), 3)  # figure 13: psi_A = 0.5 is z_A = 0.676
    0.676
    >>> round(v.psi(v.z(0.3)), 12)
    0.3
    """

    __slots__ = ("_native",)

    def __init__(self, spec: Union[str, "os.PathLike[str]"]):
        self._native = _native.NativeVelocity.parse(os.fspath(spec))

    @staticmethod
    def from_formula(formula: str, name: str = "user") -> Velocity:
        """A profile from a formula u(z) in ``z``, scaled so that psi(1) = 1.

        Parameters
        ----------
        formula : str
            u(z), finite and >= 0 on [0, 1] (the expression language of the fluxes).
        name : str, default "user"
            The profile's name in messages.

        Returns
        -------
        Velocity
            The profile.

        Raises
        ------
        FamilyError
            If the formula does not parse.
        ParameterError
            If u cannot be shown finite and positive on (0, 1).

        Examples
        --------
        >>> import segflux
        >>> v = segflux.Velocity.from_formula("1 + z")  # psi = (z + z^2 / 2) / (3 / 2)
        >>> round(v.psi(0.5), 12), round((0.5 + 0.125) / 1.5, 12)
        (0.416666666667, 0.416666666667)
        """
        v = Velocity.__new__(Velocity)
        v._native = _native.NativeVelocity.user(str(name), str(formula))
        return v

    @property
    def name(self) -> str:
        """A short name, e.g. ``exponential(beta=3.3)``."""
        return self._native.name

    def __repr__(self) -> str:
        return f"segflux.Velocity({self.name})"

    def __reduce__(self):
        return (_velocity_from_state, (self._native.state(),))

    def u(self, z):
        """The velocity u(z), normalised to a depth average of 1.

        Parameters
        ----------
        z : array_like
            Heights in [0, 1]; NaN gives NaN.

        Returns
        -------
        float or numpy.ndarray
            A float for a scalar, else an array of the shape of ``z``.

        Raises
        ------
        ParameterError
            If a height is outside [0, 1].

        Examples
        --------
        >>> import segflux
        >>> segflux.Velocity("plug").u([0.0, 1.0]).tolist()
        [1.0, 1.0]
        """
        return _evaluate(self._native.u, ("z",), z)

    def psi(self, z):
        """The mapped depth psi(z), (4.2).

        Parameters
        ----------
        z : array_like
            Heights in [0, 1]; NaN gives NaN.

        Returns
        -------
        float or numpy.ndarray
            A float for a scalar, else an array of the shape of ``z``.

        Raises
        ------
        ParameterError
            If a height is outside [0, 1].

        Examples
        --------
        >>> import segflux
        >>> v = segflux.Velocity("exponential:3.3")  # (6.30): (e^(beta z) - 1) / (e^beta - 1)
        >>> import math; round(v.psi(0.7) - math.expm1(3.3 * 0.7) / math.expm1(3.3), 15)
        0.0
        """
        return _evaluate(self._native.psi, ("z",), z)

    def z(self, psi):
        """The height z(psi), the inverse of (4.2).

        Parameters
        ----------
        psi : array_like
            Depths in [0, 1]; NaN gives NaN.

        Returns
        -------
        float or numpy.ndarray
            A float for a scalar, else an array of the shape of ``psi``.

        Raises
        ------
        ParameterError
            If a depth is outside [0, 1].

        Examples
        --------
        >>> import segflux
        >>> segflux.Velocity("linear:1").z(0.25)  # slip 1 is a plug
        0.25
        """
        return _evaluate(self._native.z, ("psi",), psi)



def _formats(format) -> Optional[str]:
    """A ``format`` keyword as the comma-separated list segflux-plot takes."""
    if format is None:
        return None
    if isinstance(format, str):
        return format
    return ",".join(str(f) for f in format)


def _draw_keywords(format, width, style, title, grid, dpi) -> Dict[str, object]:
    """The drawing keywords of ``plot`` and ``figure`` as ``_native`` takes them."""
    return dict(draw_state=(_formats(format), None if width is None else str(width),
                            str(style), bool(title), bool(grid), _scalar(dpi, "dpi")))


def _plot(flux: Flux, kind: str, path, velocity=None, **kw) -> List[pathlib.Path]:
    """Draw through ``segflux plot``'s request; the paths written."""
    native_velocity = None if velocity is None else _velocity(velocity)._native
    return [pathlib.Path(p) for p in
            _native.plot(flux._native, kind, os.fspath(path), velocity=native_velocity, **kw)]

def _velocity_from_state(state) -> Velocity:
    v = Velocity.__new__(Velocity)
    v._native = _native.NativeVelocity.from_state(state)
    return v


def _velocity(v) -> Velocity:
    """``v`` as a Velocity: one already, or the name or file ``Velocity`` takes."""
    if isinstance(v, Velocity):
        return v
    if isinstance(v, (str, os.PathLike)):
        return Velocity(v)
    raise ParameterError(f"velocity = {v!r} must be a Velocity, a profile name or a RON file")


def _samples(samples) -> int:
    n = int(samples)
    if n < 2:
        raise ParameterError(f"samples = {n} must be at least 2")
    return n


def _heights(velocity: Velocity, z) -> np.ndarray:
    """psi(z) of heights, inside [0, 1] (psi(1) may round to just above 1)."""
    return np.clip(velocity.psi(z), 0.0, 1.0)


@dataclass(frozen=True, eq=False)
class PhysicalWave:
    """A wave of an exact solution in physical coordinates (:meth:`PhysicalSolution.waves`).

    Attributes
    ----------
    name : str
        Its name in the paper, e.g. ``DE``.
    kind : str
        ``shock``, ``semi-shock`` or ``fan-edge``.
    x, z : numpy.ndarray
        Its path in (x, z): a straight wave of (xi, psi) is refined before it is mapped,
        since it is a curve in (x, z).
    """

    name: str
    kind: str
    x: np.ndarray
    z: np.ndarray


class PhysicalSolution:
    """An exact solution in physical coordinates (x, z) (:meth:`Solution.to_physical`).

    The same solution read through a velocity profile, (4.2): x = xi, psi = psi(z).
    Physical solutions pickle.

    Attributes
    ----------
    solution : Solution
        The solution in mapped coordinates.
    velocity : Velocity
        The profile that maps it.
    regime : str
        The solution's regime.
    points : dict of str to (float, float)
        The key points in (x, z).

    Examples
    --------
    >>> import segflux
    >>> sol = segflux.Flux.family("cubic", gamma=0.9).graded(psi_a=0.5, sr=0.5)
    >>> ph = sol.to_physical("bagnold")
    >>> x, z = ph.points["A"]
    >>> round(z, 3)  # psi_A = 0.5 is z_A = 0.676 (figure 13)
    0.676
    """

    __slots__ = ("_solution", "_velocity")

    def __init__(self, solution: Solution, velocity):
        self._solution = solution
        self._velocity = _velocity(velocity)

    def __reduce__(self):
        return (PhysicalSolution, (self._solution, self._velocity))

    def __repr__(self) -> str:
        return f"segflux.PhysicalSolution({self._solution.problem}, {self.regime}, {self._velocity.name})"

    @property
    def solution(self) -> Solution:
        """The solution in mapped coordinates."""
        return self._solution

    @property
    def velocity(self) -> Velocity:
        """The velocity profile."""
        return self._velocity

    @property
    def regime(self) -> str:
        """The solution's regime, as the JSON names it."""
        return self._solution.regime

    @property
    def points(self) -> Dict[str, Tuple[float, float]]:
        """The key points that exist, ``{"A": (x, z), ...}``."""
        return {n: (x, float(self._velocity.z(min(max(p, 0.0), 1.0))))
                for n, (x, p) in self._solution.points.items()}

    def phi(self, x, z):
        """The concentration phi at (x, z), vectorised as numpy's functions are.

        Parameters
        ----------
        x : array_like
            Stations, >= 0 (x = xi).
        z : array_like
            Heights in [0, 1], broadcast against ``x``.

        Returns
        -------
        float or numpy.ndarray
            A float for scalars, else an array of the broadcast shape; NaN where ``x`` or
            ``z`` is NaN.

        Raises
        ------
        ParameterError
            If a station is negative, a height is outside [0, 1], or the arguments do not
            broadcast.

        Examples
        --------
        >>> import segflux
        >>> sol = segflux.Flux.family("cubic", gamma=0.9).graded(psi_a=0.5, sr=0.5)
        >>> ph = sol.to_physical("bagnold")
        >>> ph.phi(0.0, [0.6, 0.7]).tolist()  # below and above z_A = 0.676 at the inflow
        [0.0, 1.0]
        """
        native, v = self._solution._native, self._velocity
        return _evaluate(lambda a, b: native.phi(a, np.ascontiguousarray(_heights(v, b))),
                         ("x", "z"), x, z)

    def profile(self, x: float, n: int = 21) -> Profile:
        """The profile at one station, sampled at heights uniform in z.

        The samples of ``segflux profile --velocity V --points n``.

        Parameters
        ----------
        x : float
            The station, >= 0.
        n : int, default 21
            The number of heights, from z = 0 to 1 (at least 2).

        Returns
        -------
        Profile
            Of kind ``samples``, with ``z`` the heights and ``psi`` = psi(z).

        Raises
        ------
        ParameterError
            If x is negative or not finite, or n < 2.

        Examples
        --------
        >>> import segflux
        >>> sol = segflux.Flux.family("cubic", gamma=0.9).graded(psi_a=0.5, sr=0.5)
        >>> p = sol.to_physical("plug").profile(1.0, n=5)  # a plug maps z to psi = z
        >>> p.z.tolist() == p.psi.tolist()
        True
        """
        x = _scalar(x, "x")
        n = int(n)
        if n < 2:
            raise ParameterError(f"n = {n} must be at least 2")
        z = np.arange(n, dtype=np.float64) / (n - 1)
        psi = _heights(self._velocity, z)
        phi = np.asarray(self._solution.phi(x, psi), dtype=np.float64)
        return _profile(x, "samples", psi, phi, psi, psi, z)

    def plot(self, path: Union[str, "os.PathLike[str]"], *,
             format: Union[str, Sequence[str], None] = None, width: Optional[str] = None,
             style: str = "paper", title: bool = False, grid: bool = False,
             dpi: float = 300.0) -> List[pathlib.Path]:
        """Draw this solution in physical coordinates, as ``segflux plot ... --velocity``.

        The same as ``self.solution.plot(path, velocity=self.velocity, ...)``
        (:meth:`Solution.plot`, where the keywords are described).

        Parameters
        ----------
        path : str or os.PathLike
            The file, or a directory (see :meth:`Solution.plot`).
        format, width, style, title, grid, dpi : optional
            As for :meth:`Solution.plot`.

        Returns
        -------
        list of pathlib.Path
            The files written, in the order of the formats.

        Raises
        ------
        ParameterError
            If a keyword is out of range or ``path``'s extension names no format.
        DataError
            If a file or directory cannot be written.

        Examples
        --------
        >>> import segflux, tempfile, os
        >>> sol = segflux.Flux.family("quartic").graded(psi_a=0.5, sr=0.5)
        >>> out = os.path.join(tempfile.mkdtemp(), "q.svg")
        >>> [p.name for p in sol.to_physical("bagnold").plot(out)]
        ['q.svg']
        """
        return self._solution.plot(path, velocity=self._velocity, format=format,
                                   width=width, style=style, title=title, grid=grid, dpi=dpi)

    def waves(self, samples: int = WAVE_SAMPLES) -> List[PhysicalWave]:
        """The waves in (x, z), straight ones refined into curves.

        Parameters
        ----------
        samples : int, default 48
            Points each straight segment of a wave is refined into before mapping (at
            least 2): a shock is straight in (xi, psi) but curved in (x, z).

        Returns
        -------
        list of PhysicalWave
            In the order of :meth:`Solution.waves`.

        Raises
        ------
        ParameterError
            If samples < 2.

        Examples
        --------
        >>> import segflux
        >>> sol = segflux.Flux.family("cubic", gamma=0.9).graded(psi_a=0.5, sr=0.5)
        >>> w = sol.to_physical("bagnold").waves()[0]  # straight in (xi, psi)
        >>> w.name, w.kind, len(w.x)
        ('AB', 'fan-edge', 48)
        """
        n = _samples(samples)
        return [PhysicalWave(name, kind, x, z) for name, kind, x, z in
                self._solution._native.waves_physical(self._velocity._native, n)]


class PhysicalTrack:
    """A front-tracked solution in physical coordinates (x, z) (:meth:`Track.to_physical`).

    Physical tracks pickle.

    Attributes
    ----------
    track : Track
        The tracked solution in mapped coordinates.
    velocity : Velocity
        The profile that maps it.

    Examples
    --------
    >>> import segflux
    >>> t = segflux.Flux.family("cubic", gamma=0.9).track(sr=0.5, delta=1/64, xi_end=3, psi_a=0.5)
    >>> ph = t.to_physical("bagnold")
    >>> ph.phi(0.0, [0.6, 0.7]).tolist()
    [0.0, 1.0]
    """

    __slots__ = ("_track", "_velocity")

    def __init__(self, track: Track, velocity):
        self._track = track
        self._velocity = _velocity(velocity)

    def __reduce__(self):
        return (PhysicalTrack, (self._track, self._velocity))

    def __repr__(self) -> str:
        return f"segflux.PhysicalTrack({self._track!r}, {self._velocity.name})"

    @property
    def track(self) -> Track:
        """The tracked solution in mapped coordinates."""
        return self._track

    @property
    def velocity(self) -> Velocity:
        """The velocity profile."""
        return self._velocity

    def phi(self, x, z):
        """The tracked concentration at (x, z), vectorised; on a front, the value above it.

        Parameters
        ----------
        x : array_like
            Stations in [0, xi_end].
        z : array_like
            Heights in [0, 1], broadcast against ``x``.

        Returns
        -------
        float or numpy.ndarray
            A float for scalars, else an array of the broadcast shape; NaN where ``x`` or
            ``z`` is NaN.

        Raises
        ------
        ParameterError
            If a point lies outside the tracked domain, or the arguments do not broadcast.

        Examples
        --------
        >>> import segflux
        >>> t = segflux.Flux.family("cubic", gamma=0.9).track(sr=0.5, delta=1/64, xi_end=3, psi_a=0.5)
        >>> t.to_physical("plug").phi(0.0, 0.75) == t.phi(0.0, 0.75)
        True
        """
        native, v = self._track._native, self._velocity
        return _evaluate(lambda a, b: native.phi(a, np.ascontiguousarray(_heights(v, b))),
                         ("x", "z"), x, z)

    def profile(self, x: float) -> Profile:
        """The piecewise-constant profile at one station, with the heights of its pieces.

        Parameters
        ----------
        x : float
            The station, in [0, xi_end].

        Returns
        -------
        Profile
            Of kind ``pieces``; ``z`` holds the heights of the pieces' midpoints in psi
            (``velocity.z(psi_lo)`` and ``velocity.z(psi_hi)`` are their ends).

        Raises
        ------
        ParameterError
            If x is outside [0, xi_end].

        Examples
        --------
        >>> import segflux
        >>> t = segflux.Flux.family("cubic", gamma=0.9).track(sr=0.5, delta=1/64, xi_end=3, psi_a=0.5)
        >>> p = t.to_physical("plug").profile(0.0)
        >>> p.z.tolist()
        [0.25, 0.75]
        """
        p = self._track.profile(x)
        return _profile(p.xi, p.kind, p.psi, p.phi, p.psi_lo, p.psi_hi,
                        np.asarray(self._velocity.z(p.psi), dtype=np.float64))

    def plot(self, path: Union[str, "os.PathLike[str]"], *,
             format: Union[str, Sequence[str], None] = None, width: Optional[str] = None,
             style: str = "paper", title: bool = False, grid: bool = False,
             dpi: float = 300.0) -> List[pathlib.Path]:
        """Draw this track in physical coordinates, as ``segflux plot ... --engine track``.

        The same as ``self.track.plot(path, velocity=self.velocity, ...)``
        (:meth:`Track.plot`).

        Parameters
        ----------
        path : str or os.PathLike
            The file, or a directory (see :meth:`Track.plot`).
        format, width, style, title, grid, dpi : optional
            As for :meth:`Solution.plot`.

        Returns
        -------
        list of pathlib.Path
            The files written, in the order of the formats.

        Raises
        ------
        ParameterError
            If a keyword is out of range or ``path``'s extension names no format.
        DataError
            If a file or directory cannot be written.

        Examples
        --------
        >>> import segflux, tempfile, os
        >>> t = segflux.Flux.family("cubic", gamma=0.9).track(sr=0.5, delta=1/64, xi_end=3, psi_a=0.5)
        >>> out = os.path.join(tempfile.mkdtemp(), "t.png")
        >>> [p.name for p in t.to_physical("bagnold").plot(out)]
        ['t.png']
        """
        return self._track.plot(path, velocity=self._velocity, format=format, width=width,
                                style=style, title=title, grid=grid, dpi=dpi)

    def fronts(self, samples: int = WAVE_SAMPLES) -> List[Tuple[np.ndarray, np.ndarray]]:
        """Every front in (x, z), each refined into a curve.

        Parameters
        ----------
        samples : int, default 48
            Points each front (straight in (xi, psi)) is refined into before mapping (at
            least 2).

        Returns
        -------
        list of (numpy.ndarray, numpy.ndarray)
            ``(x, z)`` per front, in the order of :attr:`Track.fronts`.

        Raises
        ------
        ParameterError
            If samples < 2.

        Examples
        --------
        >>> import segflux
        >>> t = segflux.Flux.family("cubic", gamma=0.9).track(sr=0.5, delta=1/64, xi_end=3, psi_a=0.5)
        >>> f = t.to_physical("bagnold").fronts(samples=10)
        >>> len(f) == len(t.fronts), len(f[0][0])
        (True, 10)
        """
        n = _samples(samples)
        return list(self._track._native.fronts_physical(self._velocity._native, n))


class Flux:
    """A flux function F(phi), validated against (2.13) and analysed (section 3).

    A member of a family, with exact (symbolic) derivatives. Made by :meth:`family` (built-in families), :meth:`load` (a RON file) or
    :meth:`from_formula`; solved by :meth:`homogeneous`, :meth:`graded`, :meth:`riemann`,
    :meth:`track` and :func:`simulate`. Fluxes pickle (the family's specification and the
    member's values travel, not a file name).

    Attributes
    ----------
    name : str
        The member, e.g. ``cubic(gamma=0.9)``.
    family_name : str
        The family, e.g. ``cubic``.
    parameters : dict of str to float
        The parameter values.

    Examples
    --------
    >>> import segflux
    >>> flux = segflux.Flux.family("cubic", gamma=0.9)
    >>> flux
    segflux.Flux(cubic(gamma=0.9))
    >>> flux.f(0.0), flux.f(1.0)
    (0.0, 0.0)
    """

    __slots__ = ("_native",)

    def __init__(self, native: _native.NativeFlux):
        self._native = native

    @staticmethod
    def family(name: str, **parameters: float) -> Flux:
        """A member of a built-in family.

        Parameters
        ----------
        name : str
            ``quadratic``, ``cubic`` (3.4), ``quartic``, ``logarithmic``, ``two-inflection``
            and the others of ``fluxes/``; a path to a RON file works as in :meth:`load`.
        **parameters : float
            Parameter values; the family's defaults for the others.

        Returns
        -------
        Flux
            The member, validated and analysed.

        Raises
        ------
        FamilyError
            If ``name`` is neither a built-in family nor a readable RON file.
        ParameterError
            If a parameter is unknown to the family or outside its declared range.
        FluxError
            If the member violates (2.13) (F = 0 at 0 and 1, F > 0 inside).

        Examples
        --------
        >>> import segflux
        >>> segflux.Flux.family("cubic", gamma=0.9).parameters
        {'gamma': 0.9}
        >>> segflux.Flux.family("cubic", gamma=2.0)
        Traceback (most recent call last):
        ...
        segflux.ParameterError: family `cubic`: parameter `gamma` = 2 is outside its range [0, 1]
        """
        return Flux(_native.NativeFlux.load(name, parameters))

    @staticmethod
    def load(path: Union[str, "os.PathLike[str]"], **parameters: float) -> Flux:
        """A member of a family read from a RON file (the format of ``fluxes/``).

        Parameters
        ----------
        path : str or os.PathLike
            The RON file: ``(name: .., formula: .., parameters: {..})``.
        **parameters : float
            Parameter values; the file's defaults for the others.

        Returns
        -------
        Flux
            The member, validated and analysed.

        Raises
        ------
        FamilyError
            If the file cannot be read, is not valid RON, or its formula does not parse.
        ParameterError
            If a parameter is unknown to the family or outside its declared range.
        FluxError
            If the member violates (2.13).

        Examples
        --------
        >>> import pathlib, tempfile, segflux
        >>> path = pathlib.Path(tempfile.mkdtemp()) / "mine.ron"
        >>> _ = path.write_text('(name: "mine", formula: "phi*(1-phi)*(1-g*phi)", '
        ...                     'parameters: {"g": (default: 0.5, min: 0.0, max: 1.0)})')
        >>> segflux.Flux.load(path, g=0.9).name
        'mine(g=0.9)'
        """
        return Flux(_native.NativeFlux.load(os.fspath(path), parameters))

    @staticmethod
    def from_formula(
        formula: str, normalise: bool = True, name: str = "formula", **parameters: float
    ) -> Flux:
        """A flux from a formula in ``phi``.

        Parameters
        ----------
        formula : str
            F(phi) in the expression language of the RON files: ``+ - * / ^``, ``sqrt``,
            ``exp``, ``ln``, ``sin``, ``cos``, ... and the parameters.
        normalise : bool, default True
            Scale F so that max F = 1/4, as the paper does for (3.4).
        name : str, default "formula"
            The family name in messages and output.
        **parameters : float
            Each keyword is a parameter of the formula and its value.

        Returns
        -------
        Flux
            The flux, validated and analysed.

        Raises
        ------
        FamilyError
            If the formula does not parse (the message shows the column).
        FluxError
            If F violates (2.13).

        Examples
        --------
        >>> import segflux
        >>> flux = segflux.Flux.from_formula("phi*(1-phi)*(1-g*phi)^2", g=0.6)
        >>> flux.name, round(flux.analyse().f_max, 12)
        ('formula(g=0.6)', 0.25)
        """
        return Flux(_native.NativeFlux.from_formula(formula, parameters, normalise, name))

    @property
    def name(self) -> str:
        """The member's name, e.g. ``cubic(gamma=0.9)``."""
        return self._native.name

    @property
    def family_name(self) -> str:
        """The family's name, e.g. ``cubic``."""
        return self._native.family

    @property
    def parameters(self) -> Dict[str, float]:
        """The parameter values, by name."""
        return dict(self._native.parameters)

    def __repr__(self) -> str:
        return f"segflux.Flux({self.name})"

    def __reduce__(self):
        # The family's specification and the member's values: rebuilt, the flux evaluates
        # and solves bit for bit as this one (no file is read again).
        return (_flux_from_state, (self._native.state(),))

    def analyse(self) -> Analysis:
        """The analysis of section 3 of the paper.

        The maximum, normalisation, convexity, inflection points, phi_crit = 1° and phi_D.

        Returns
        -------
        Analysis
            Computed once, when the flux was made.

        Examples
        --------
        >>> import segflux
        >>> a = segflux.Flux.family("quadratic").analyse()
        >>> a.convex, a.phi_max, a.phi_c
        (True, 0.5, None)
        """
        d = self._native.analysis()
        d["inflections"] = tuple(d["inflections"])
        return Analysis(**d)

    def f(self, phi, derivative: int = 0):
        """F(phi) or a derivative, vectorised as numpy's functions are.

        Parameters
        ----------
        phi : array_like
            Concentrations in [0, 1]; NaN gives NaN.
        derivative : {0, 1, 2}, default 0
            F (0), F' (1) or F'' (2), exact (symbolic derivatives of the formula).

        Returns
        -------
        float or numpy.ndarray
            A float for a scalar ``phi``, else an array of its shape.

        Raises
        ------
        ParameterError
            If a value of ``phi`` is outside [0, 1] (NaN aside), or ``derivative`` is not
            0, 1 or 2.

        Examples
        --------
        >>> import segflux
        >>> flux = segflux.Flux.family("quadratic")
        >>> flux.f(0.5), flux.f(0.5, derivative=1)
        (0.25, 0.0)
        >>> flux.f([0.0, float("nan"), 1.0]).tolist()
        [0.0, nan, 0.0]
        """
        if derivative not in (0, 1, 2):
            raise ParameterError(f"derivative = {derivative!r} must be 0, 1 or 2")
        return _evaluate(lambda p: self._native.eval(p, derivative), ("phi",), phi)

    def image_point(self, phi):
        """The image point phi° of phi, (3.6).

        The point where the tangent to F has the slope of the chord from phi.

        Parameters
        ----------
        phi : array_like
            Concentrations in [0, 1]; NaN gives NaN.

        Returns
        -------
        float, None or numpy.ndarray
            For a scalar, the image point, or None where none exists in [0, 1]; for an
            array, an array of its shape with NaN where none exists.

        Raises
        ------
        ParameterError
            If a value is outside [0, 1] (NaN aside).

        Examples
        --------
        >>> import segflux
        >>> flux = segflux.Flux.family("cubic", gamma=0.9)
        >>> round(flux.image_point(1.0), 12)  # (3.8): 1/(2 gamma)
        0.555555555556
        >>> flux.image_point(0.05) is None  # below phi_D = (1 - gamma)/gamma
        True
        >>> flux.image_point([0.05, 1.0]).round(6).tolist()
        [nan, 0.555556]
        """
        if np.ndim(phi) == 0:
            v = _numbers(phi, "phi")
            if np.isnan(v):
                return float("nan")
            return self._native.image_point(float(v))
        return _evaluate(self._native.image_points, ("phi",), phi)

    def homogeneous(self, phi0: float, sr: float, *, path: str = "generic") -> Solution:
        """The exact solution for homogeneous inflow phi = phi0 (section 5).

        Parameters
        ----------
        phi0 : float
            The inflow concentration of small particles, in (0, 1), (5.1).
        sr : float
            The segregation number S_r > 0, (2.19).
        path : {"generic", "closed-form"}, default "generic"
            The engine, as the CLI's ``--path``: the generic construction (any flux of the
            class), or the closed forms of the cubic (3.4) (a ``FluxError`` for another
            flux).

        Returns
        -------
        Solution
            Regime ``three-shock``, ``semi-shock`` or ``fan``.

        Raises
        ------
        ParameterError
            If phi0 is not in (0, 1) or sr is not positive and finite.
        FluxError
            If the flux lies outside the class the exact construction covers (more than
            one inflection point: use :meth:`track` or :func:`simulate`).

        Examples
        --------
        >>> import segflux
        >>> flux = segflux.Flux.family("cubic", gamma=0.35)
        >>> sol = flux.homogeneous(phi0=0.5, sr=0.5)
        >>> sol.regime
        'three-shock'
        >>> # (5.14): xi_F = 1 / (S_r A (1 - gamma phi0)) for a convex cubic
        >>> a = flux.analyse().scale
        >>> round(sol.points["F"][0] - 1 / (0.5 * a * (1 - 0.35 * 0.5)), 10)
        0.0
        """
        phi0, sr = float(phi0), float(sr)
        native = self._native.homogeneous(phi0, sr, str(path))
        return Solution(native, self, ("homogeneous", phi0, sr, str(path)))

    def graded(self, psi_a: float, sr: float, *, path: str = "generic") -> Solution:
        """The exact solution for normally graded inflow, section 6.

        Large particles (phi = 0) below psi_A, small ones (phi = 1) above, (6.1).

        Parameters
        ----------
        psi_a : float
            The height of the inflow's jump in psi, in (0, 1).
        sr : float
            The segregation number S_r > 0, (2.19).
        path : {"generic", "closed-form"}, default "generic"
            The engine, as the CLI's ``--path``: the generic construction (any flux of the
            class), or the closed forms of the cubic (3.4) (a ``FluxError`` for another
            flux).

        Returns
        -------
        Solution
            Regime ``convex``, ``non-convex``, ``non-convex-semi-shock`` or
            ``non-convex-pinched``.

        Raises
        ------
        ParameterError
            If psi_a is not in (0, 1) or sr is not positive and finite.
        FluxError
            If the flux lies outside the class the exact construction covers.
        NotCoveredError
            If psi_a is so small that the structure is one the construction does not build
            (its ``psi_a_min`` says from where it does).

        Examples
        --------
        >>> import segflux
        >>> sol = segflux.Flux.family("cubic", gamma=0.9).graded(psi_a=0.5, sr=0.5)
        >>> sol.regime
        'non-convex-semi-shock'
        >>> sorted(sol.points)
        ['A', 'B', 'C', 'D', 'E', 'F']
        >>> # `segflux graded --flux cubic --set gamma=0.9 --psi-a 0.5 --sr 0.5 --path closed-form`
        >>> closed = segflux.Flux.family("cubic", gamma=0.9).graded(0.5, 0.5, path="closed-form")
        >>> closed.path, closed.regime
        ('closed-form', 'non-convex-semi-shock')
        """
        psi_a, sr = float(psi_a), float(sr)
        native = self._native.graded(psi_a, sr, str(path))
        return Solution(native, self, ("graded", psi_a, sr, str(path)))

    def riemann(self, left: float, right: float, sr: float) -> Riemann:
        """The exact entropy solution of a Riemann problem of (4.3) on the whole psi-line.

        The Oleinik-admissible solution for a flux with any number of inflections (the
        CLI's ``segflux riemann``).

        Parameters
        ----------
        left : float
            The state below psi = 0, in [0, 1].
        right : float
            The state above psi = 0, in [0, 1].
        sr : float
            The segregation number S_r > 0.

        Returns
        -------
        Riemann
            Its waves (shocks, semi-shocks, fans) in order of speed.

        Raises
        ------
        ParameterError
            If a state is outside [0, 1] or sr is not positive and finite.
        NumericalError
            If a contact point of the convex envelope cannot be solved for.

        Examples
        --------
        >>> import segflux
        >>> r = segflux.Flux.family("cubic", gamma=0.9).riemann(left=0.2, right=0.8, sr=0.5)
        >>> [w.kind for w in r.waves]
        ['fan', 'semi-shock']
        """
        args = (_scalar(left, "left"), _scalar(right, "right"), _scalar(sr, "sr"))
        return Riemann(self._native.riemann(*args), self, args)

    def plot(self, path: Union[str, "os.PathLike[str]"], *,
             format: Union[str, Sequence[str], None] = None, width: Optional[str] = None,
             style: str = "paper", title: bool = False, grid: bool = False,
             dpi: float = 300.0) -> List[pathlib.Path]:
        """Draw this flux as ``segflux plot flux`` does (SVG, PDF, PNG).

        (a) -F with its maximum, inflection points, phi_C and phi_D and their chords, and
        one image-point chord (3.6); (b) the segregation speeds (3.1) per unit S_r. The
        files are byte for byte those of the CLI for the same arguments.

        Parameters
        ----------
        path : str or os.PathLike
            The file (its extension names the format unless ``format`` is given; with
            ``format``, one file per format with the extension replaced), or a directory (an
            existing one, or a path ending in ``/``) to write ``flux.svg`` ... into.
        format : str or sequence of str, optional
            ``svg``, ``pdf`` and ``png``, as a list or comma-separated. Default: the one
            ``path``'s extension names (as ``matplotlib.pyplot.savefig``), or all three when
            ``path`` has no extension or is a directory.
        width : str, optional
            Page width with a unit: ``13cm``, ``130mm``, ``5.1in`` or ``368pt`` (4 to 60
            cm). Default: 8.5 cm for one panel, 13 cm (the JFM text width) for two.
        style : {"paper", "slides"}, default "paper"
            8 pt text and 0.5 pt thinnest line, or 14 pt and 1 pt.
        title : bool, default False
            Draw the figure's title across the top.
        grid : bool, default False
            Draw grid lines at the ticks.
        dpi : float, default 300
            PNG resolution in dots per inch, 10 to 2400 (recorded in the file's pHYs
            chunk).

        Returns
        -------
        list of pathlib.Path
            The files written, in the order of the formats.

        Raises
        ------
        ParameterError
            If a keyword is out of range (``width``, ``style``, ``format``, ``dpi``) or
            ``path``'s extension names no format and ``format`` is not given.
        DataError
            If a file or directory cannot be written.

        Examples
        --------
        >>> import segflux, tempfile, os
        >>> flux = segflux.Flux.family("cubic", gamma=0.9)
        >>> d = tempfile.mkdtemp() + "/"
        >>> [p.name for p in flux.plot(d, format="svg,pdf")]
        ['flux.svg', 'flux.pdf']
        """
        return _plot(self, "flux", path, **_draw_keywords(format, width, style, title, grid,
                                                          dpi))

    def track(
        self,
        sr: float,
        delta: float,
        xi_end: float,
        phi0: Optional[float] = None,
        psi_a: Optional[float] = None,
        layers: Optional[Sequence[Tuple[float, float]]] = None,
        formula: Optional[str] = None,
        inflow: Optional[Union[str, "os.PathLike[str]"]] = None,
        cap: int = 10_000_000,
        *,
        table: Optional[Mapping[str, object]] = None,
        interpolation: Optional[str] = None,
        velocity=None,
    ) -> Track:
        """Wave-front tracking from any inflow (the CLI's ``segflux track``).

        The exact entropy solution for F_delta, the piecewise-linear interpolant of this
        flux, and the inflow projected on its nodes, from xi = 0 to ``xi_end``. Exactly
        one of ``phi0``, ``psi_a``, ``layers``, ``formula`` and ``inflow`` is given.

        Parameters
        ----------
        sr : float
            The segregation number S_r > 0.
        delta : float
            The largest node spacing of F_delta, in (0, 0.1] (1/256 to 1/4096 resolve F).
        xi_end : float
            Where the run ends, >= 0.
        phi0 : float, optional
            Homogeneous inflow.
        psi_a : float, optional
            Normally graded inflow with its jump at psi_a.
        layers : sequence of (top, phi), optional
            Piecewise-constant layers from the base up; the last top is 1.
        formula : str, optional
            A formula phi(psi) in ``psi`` with values in [0, 1].
        inflow : str or os.PathLike, optional
            A file: RON (the format of ``simulate --inflow``) or a CSV table ``psi,phi``
            (or ``z,phi`` with ``velocity``).
        cap : int, default 10**7
            The most fronts or interactions the run may need (at most 10**7).
        table : mapping, optional
            A tabulated inflow: columns ``psi`` (or ``z``, mapped by ``velocity``) and
            ``phi``, ascending from 0 to 1, as a CSV inflow file holds them.
        interpolation : {"linear", "constant"}, optional
            How a tabulated inflow (``table``, or a CSV file) is read between its samples
            (default linear).
        velocity : Velocity or str, optional
            The profile that maps the ``z`` column of a tabulated inflow to psi (the
            track itself is in mapped coordinates: see :meth:`Track.to_physical`).

        Returns
        -------
        Track
            Every front, event and group of the run.

        Raises
        ------
        ParameterError
            If the inflow is not one concentration profile in [0, 1], delta is outside
            (0, 0.1], sr is not positive or xi_end is negative.
        TrackingError
            If the run needs more than ``cap`` fronts or interactions (with the count).

        Examples
        --------
        >>> import segflux
        >>> flux = segflux.Flux.family("cubic", gamma=0.9)
        >>> t = flux.track(sr=0.5, delta=1/64, xi_end=3, psi_a=0.5)
        >>> len(t.fronts), t.interactions, t.mass_drift < 1e-13
        (75, 30, True)
        >>> t = flux.track(sr=0.5, delta=1/64, xi_end=1, layers=[(0.3, 0.8), (1.0, 0.2)])
        >>> t.phi(0.0, [0.1, 0.9]).tolist()
        [0.796875, 0.203125]
        """
        kw = _inflow_keywords(phi0, psi_a, layers, formula, inflow, table, interpolation,
                              velocity)
        if velocity is not None:
            if "heights" not in kw and not (
                    inflow is not None and os.fspath(inflow).lower().endswith(".csv")):
                raise ParameterError(
                    "`velocity` has no effect here: track marches in mapped coordinates; the "
                    "profile only maps the z column of a tabulated inflow (use "
                    "Track.to_physical for physical coordinates)")
            kw["velocity"] = _velocity(velocity)._native
        args = (_scalar(sr, "sr"), _scalar(delta, "delta"), _scalar(xi_end, "xi_end"), int(cap))
        native = self._native.track(args[0], args[1], args[2], cap=args[3], **kw)
        return Track(native, self, args)


def _inflow_keywords(phi0, psi_a, layers, formula, inflow, table, interpolation,
                     velocity) -> Dict[str, object]:
    """The inflow keywords of :meth:`Flux.track` and :func:`simulate` as the native layer
    takes them (which checks that exactly one inflow is given)."""
    kw: Dict[str, object] = {"phi0": _opt(phi0, "phi0"), "psi_a": _opt(psi_a, "psi_a")}
    if layers is not None:
        try:
            kw["layers"] = [(_scalar(t, "layer top"), _scalar(v, "layer phi")) for t, v in layers]
        except (TypeError, ValueError):
            raise ParameterError("layers must be a sequence of (top, phi) pairs") from None
    if formula is not None:
        kw["formula"] = str(formula)
    if inflow is not None:
        kw["inflow"] = os.fspath(inflow)
    how = "linear" if interpolation is None else str(interpolation)
    is_csv = inflow is not None and os.fspath(inflow).lower().endswith(".csv")
    if table is not None:
        if not isinstance(table, Mapping) or "phi" not in table or (
                ("psi" in table) == ("z" in table)):
            raise ParameterError(
                "table must be a mapping of columns: 'psi' or 'z', and 'phi'")
        phi = _floats(table["phi"], "table['phi']").ravel().tolist()
        if "psi" in table:
            kw["table"] = (_floats(table["psi"], "table['psi']").ravel().tolist(), phi, how)
        else:
            kw["heights"] = (_floats(table["z"], "table['z']").ravel().tolist(), phi, how)
    elif interpolation is not None and not is_csv:
        raise ParameterError(
            "`interpolation` has no effect here: it reads a tabulated inflow (table=, or "
            "inflow= a CSV file) between its samples")
    else:
        kw["interpolation"] = how
    return kw


class Solution:
    """An exact solution of the homogeneous or normally graded inflow problem.

    Sections 5 and 6, with its flux: its regime, key points and waves, and phi anywhere.
    Made by :meth:`Flux.homogeneous` and :meth:`Flux.graded`. Solutions pickle (solved
    again on the other side, bit for bit the same).

    Attributes
    ----------
    flux : Flux
        The flux it solves.
    regime : str
        The structure, as the JSON names it.
    problem : str
        ``homogeneous`` or ``graded``.
    path : str
        The engine that built it, ``generic`` or ``closed-form``.
    points : dict of str to (float, float)
        The key points that exist, ``{"A": (xi, psi), ...}``.
    quantities : dict of str to float or None
        The solution's scalars.

    Examples
    --------
    >>> import segflux
    >>> sol = segflux.Flux.family("cubic", gamma=0.9).graded(psi_a=0.5, sr=0.5)
    >>> sol
    segflux.Solution(graded, non-convex-semi-shock)
    >>> round(sol.mass(2.0), 12)  # psi_A = 0.5 of fines, at every station
    0.5
    """

    __slots__ = ("_native", "_flux", "_args")

    def __init__(self, native: _native.NativeSolution, flux: Flux, args: tuple):
        self._native = native
        self._flux = flux
        self._args = args

    def __reduce__(self):
        # Solved again from the flux and the problem: the construction is deterministic, so
        # every number is the same bit for bit.
        return (_solution_from_state, (self._flux, *self._args))

    @property
    def flux(self) -> Flux:
        """The flux it solves."""
        return self._flux

    @property
    def regime(self) -> str:
        """The structure, as the JSON names it.

        ``three-shock``, ``semi-shock`` or ``fan`` (homogeneous); ``convex``,
        ``non-convex``, ``non-convex-semi-shock`` or ``non-convex-pinched`` (graded).
        """
        return self._native.regime

    @property
    def path(self) -> str:
        """The engine that built it: ``generic`` or ``closed-form`` (the JSON's ``path``)."""
        return self._native.path

    @property
    def problem(self) -> str:
        """``homogeneous`` or ``graded``."""
        return self._native.problem

    @property
    def points(self) -> Dict[str, Tuple[float, float]]:
        """The key points that exist, ``{"A": (xi, psi), ...}``, as in the CLI's JSON."""
        return {n: (x, p) for n, x, p in self._native.points()}

    @property
    def quantities(self) -> Dict[str, Optional[float]]:
        """The solution's scalars, by name.

        ``phi0``, ``sr``, ``xi_f``, ``image``, ``phi_fan`` (homogeneous) or ``psi_a``,
        ``sr``, ``phi_f``, ``phi_e`` (graded); None where a quantity does not arise.
        """
        return dict(self._native.quantities())

    def __repr__(self) -> str:
        return f"segflux.Solution({self.problem}, {self.regime})"

    def phi(self, xi, psi):
        """The exact concentration phi(xi, psi), vectorised as numpy's functions are.

        Parameters
        ----------
        xi : array_like
            Stations, >= 0 (xi = 0 is the inflow).
        psi : array_like
            Depths in [0, 1]; broadcast against ``xi`` (any shapes, strides and dtypes
            that convert to float64).

        Returns
        -------
        float or numpy.ndarray
            A float for scalars, else an array of the broadcast shape; NaN where ``xi`` or
            ``psi`` is NaN. Evaluated without the GIL, in parallel for large inputs; the
            same values as the CLI's ``--at``.

        Raises
        ------
        ParameterError
            If a station is negative or infinite, a depth is outside [0, 1], or the
            arguments do not broadcast.

        Examples
        --------
        >>> import numpy as np, segflux
        >>> sol = segflux.Flux.family("cubic", gamma=0.9).graded(psi_a=0.5, sr=0.5)
        >>> sol.phi(0.0, 0.25), sol.phi(0.0, 0.75)  # the inflow (6.1)
        (0.0, 1.0)
        >>> sol.phi(np.linspace(0, 8, 5)[:, None], np.linspace(0, 1, 3)).shape
        (5, 3)
        """
        return _evaluate(self._native.phi, ("xi", "psi"), xi, psi)

    def profile(self, xi: float, n: int = 101) -> Profile:
        """The profile at one station, sampled at depths uniform in psi.

        Parameters
        ----------
        xi : float
            The station, >= 0.
        n : int, default 101
            The number of depths, from psi = 0 to 1 (at least 2).

        Returns
        -------
        Profile
            Of kind ``samples``; it unpacks as ``psi, phi``.

        Raises
        ------
        ParameterError
            If xi is negative or not finite, or n < 2.

        Examples
        --------
        >>> import segflux
        >>> sol = segflux.Flux.family("cubic", gamma=0.9).graded(psi_a=0.5, sr=0.5)
        >>> psi, phi = sol.profile(1.0, n=5)
        >>> psi.tolist(), phi.round(4).tolist()
        ([0.0, 0.25, 0.5, 0.75, 1.0], [1.0, 0.2135, 0.3504, 1.0, 1.0])
        """
        xi = _scalar(xi, "xi")
        psi, phi = self._native.profile(xi, int(n))
        return _profile(xi, "samples", psi, phi, psi, psi)

    def mass(self, xi):
        """The mass of small particles at a station, the same at every station.

        The integral of phi over psi in [0, 1] (a conservation law the construction does
        not impose).

        Parameters
        ----------
        xi : array_like
            Stations, >= 0; NaN gives NaN.

        Returns
        -------
        float or numpy.ndarray
            A float for a scalar, else an array of the shape of ``xi``.

        Raises
        ------
        ParameterError
            If a station is negative or infinite.

        Examples
        --------
        >>> import segflux
        >>> sol = segflux.Flux.family("cubic", gamma=0.9).homogeneous(phi0=0.4, sr=0.5)
        >>> sol.mass([0.0, 1.0, 5.0]).round(12).tolist()
        [0.4, 0.4, 0.4]
        """
        return _evaluate(_each(self._native.mass), ("xi",), xi)

    def xi_extent(self) -> float:
        """A downstream extent that shows the whole structure.

        Returns
        -------
        float
            1.25 xi_F, or 3 xi_E when F is at infinity (the CLI's default ``--xi-max``).

        Examples
        --------
        >>> import segflux
        >>> sol = segflux.Flux.family("cubic", gamma=0.9).graded(psi_a=0.5, sr=0.5)
        >>> sol.xi_extent() == 1.25 * sol.points["F"][0]
        True
        """
        return self._native.xi_extent()

    def waves(self) -> List[Wave]:
        """The shocks, semi-shocks and fan edges with their sampled paths.

        Returns
        -------
        list of Wave
            In the order the CLI's ``--waves`` lists them.

        Examples
        --------
        >>> import segflux
        >>> sol = segflux.Flux.family("cubic", gamma=0.9).graded(psi_a=0.5, sr=0.5)
        >>> [(w.name, w.kind) for w in sol.waves()][:3]
        [('AB', 'fan-edge'), ('AC', 'semi-shock'), ('BD', 'shock')]
        """
        return [Wave(n, k, x, p) for n, k, x, p in self._native.waves()]

    def to_physical(self, velocity) -> PhysicalSolution:
        """This solution in physical coordinates (x, z) through a velocity profile, (4.2).

        Parameters
        ----------
        velocity : Velocity, str or os.PathLike
            The profile, or a name or RON file as :class:`Velocity` takes it
            (``bagnold``, ``exponential:3.3``, ...).

        Returns
        -------
        PhysicalSolution
            phi(x, z), the key points, profiles uniform in z and the waves as curves.

        Raises
        ------
        ParameterError
            If the profile's name or parameter is not one :class:`Velocity` accepts.

        Examples
        --------
        >>> import segflux
        >>> sol = segflux.Flux.family("quartic").graded(psi_a=0.5, sr=0.5)
        >>> sol.to_physical("bagnold")
        segflux.PhysicalSolution(graded, non-convex-semi-shock, bagnold)
        """
        return PhysicalSolution(self, velocity)

    def plot(self, path: Union[str, "os.PathLike[str]"], *, velocity=None,
             format: Union[str, Sequence[str], None] = None, width: Optional[str] = None,
             style: str = "paper", title: bool = False, grid: bool = False,
             dpi: float = 300.0) -> List[pathlib.Path]:
        """Draw this solution as ``segflux plot homogeneous|graded`` does (SVG, PDF, PNG).

        The concentration as a filled contour bounded by the exact waves, the
        characteristics, the key points (crowded ones magnified in an inset) and a legend;
        the files are byte for byte those of the CLI for the same arguments. The picture
        is built by the generic construction whatever ``path`` made this solution, as
        ``segflux plot`` (which has no ``--path``) builds it.

        Parameters
        ----------
        path : str or os.PathLike
            The file (its extension names the format unless ``format`` is given; with
            ``format``, one file per format with the extension replaced), or a directory (an
            existing one, or a path ending in ``/``) to write ``homogeneous.svg`` or
            ``graded.svg`` ... into.
        velocity : Velocity, str or os.PathLike, optional
            Draw in physical coordinates (x, z) through this profile (the CLI's
            ``--velocity``); default: mapped (xi, psi).
        format : str or sequence of str, optional
            ``svg``, ``pdf`` and ``png``, as a list or comma-separated. Default: the one
            ``path``'s extension names (as ``matplotlib.pyplot.savefig``), or all three when
            ``path`` has no extension or is a directory.
        width : str, optional
            Page width with a unit: ``13cm``, ``130mm``, ``5.1in`` or ``368pt`` (4 to 60
            cm). Default: 8.5 cm for one panel, 13 cm (the JFM text width) for two.
        style : {"paper", "slides"}, default "paper"
            8 pt text and 0.5 pt thinnest line, or 14 pt and 1 pt.
        title : bool, default False
            Draw the figure's title across the top.
        grid : bool, default False
            Draw grid lines at the ticks.
        dpi : float, default 300
            PNG resolution in dots per inch, 10 to 2400 (recorded in the file's pHYs
            chunk).

        Returns
        -------
        list of pathlib.Path
            The files written, in the order of the formats.

        Raises
        ------
        ParameterError
            If a keyword is out of range (``width``, ``style``, ``format``, ``dpi``) or
            ``path``'s extension names no format and ``format`` is not given.
        DataError
            If a file or directory cannot be written.

        Examples
        --------
        >>> import segflux, tempfile, os
        >>> sol = segflux.Flux.family("quartic").graded(psi_a=0.5, sr=0.5)
        >>> d = tempfile.mkdtemp()
        >>> [p.name for p in sol.plot(os.path.join(d, "q.svg"), velocity="bagnold")]
        ['q.svg']
        >>> [p.name for p in sol.plot(os.path.join(d, "q"), format=["svg", "png"])]
        ['q.svg', 'q.png']
        """
        kind, value, sr = self._args[:3]
        key = "phi0" if kind == "homogeneous" else "psi_a"
        return _plot(self._flux, kind, path, velocity, sr=sr, **{key: value},
                     **_draw_keywords(format, width, style, title, grid, dpi))

    def to_xarray(self, xi=None, psi=None, *, nx: int = 200, npsi: int = 100):
        """The concentration field as an xarray object (xarray is an optional dependency).

        Parameters
        ----------
        xi : array_like, optional
            The stations (1-D); by default nx stations uniform in [0, :meth:`xi_extent`].
        psi : array_like, optional
            The depths (1-D); by default npsi depths uniform in [0, 1].
        nx, npsi : int, default 200 and 100
            The default grid's sizes: the grid of ``segflux field --nx --nz``, the same
            numbers.

        Returns
        -------
        xarray.DataArray
            ``phi`` over (``xi``, ``psi``), with the flux, problem, regime and key points
            (``B_xi``, ``B_psi``, ...) as attributes.

        Raises
        ------
        ImportError
            If xarray is not installed.
        ParameterError
            If a coordinate is out of range, or a grid size is below 2.

        Examples
        --------
        >>> import segflux
        >>> sol = segflux.Flux.family("cubic", gamma=0.9).graded(psi_a=0.5, sr=0.5)
        >>> da = sol.to_xarray(nx=50, npsi=20)  # doctest: +SKIP
        >>> da.dims, da.shape, da.attrs["regime"]  # doctest: +SKIP
        (('xi', 'psi'), (50, 20), 'non-convex-semi-shock')
        """
        xs = _axis(xi, nx, self.xi_extent() if xi is None else 0.0, "xi")
        ps = _axis(psi, npsi, 1.0, "psi")
        kind, value, sr = self._args[:3]
        attrs = {**_flux_attrs(self._flux), "problem": kind,
                 ("phi0" if kind == "homogeneous" else "psi_a"): value, "sr": sr,
                 "regime": self.regime}
        for name, (x, p) in self.points.items():
            attrs[f"{name}_xi"], attrs[f"{name}_psi"] = x, p
        return _field(self.phi, xs, ps, attrs)


@dataclass(frozen=True, eq=False)
class Simulation:
    """A finite-volume march (:func:`simulate`): the profiles it kept and the run's work.

    The keys of ``segflux simulate --json``. Simulations pickle.

    Attributes
    ----------
    psi : numpy.ndarray
        Cell centres in psi.
    phi : numpy.ndarray
        Cell averages of phi at xi_end.
    steps : int
        The steps in xi the march took.
    mass : float
        The mass of small particles at xi_end (the integral of phi over psi).
    mass_inflow : float
        The mass of the inflow.
    mass_drift : float
        The largest relative change of the mass from the inflow's during the march.
    march_phi_min, march_phi_max : float
        The smallest and largest cell average during the march (inside [0, 1] for a
        bounded scheme).
    xi : float
        The station of the profile (xi_end).
    psi_edges : numpy.ndarray
        The cell edges in psi, from 0 to 1 (one more than the cells).
    step : float
        The full step in xi (the last one may be shorter).
    max_step_mass_change : float
        The largest relative change of the mass in one step.
    l1_error : float or None
        The L1 distance in psi at xi_end to the exact solution's cell averages (D_r = 0
        with homogeneous or graded inflow; None otherwise).
    balance_l1_error : float or None
        With diffusion, the L1 distance at xi_end to the fully developed balance
        S_r F = -D_r dphi/dz.
    exact_unavailable : str or None
        Why there is no exact comparison where one was looked for.
    limiter : str
        The limiter of the second order (``van-leer`` unless given).
    dr : str
        D_r as the run used it: ``0``, a number, or the formula.
    z, z_edges : numpy.ndarray or None
        With ``velocity``, the cell centres and edges in z (physical heights).
    stations : list of Profile
        The kept profiles, of kind ``cells``: one per station asked for, then xi_end's.
    profile : Profile
        The profile at xi_end, of kind ``cells``.

    Examples
    --------
    >>> import segflux
    >>> flux = segflux.Flux.family("cubic", gamma=0.9)
    >>> r = segflux.simulate(flux, sr=0.5, cells=100, xi_end=1.0, psi_a=0.5)
    >>> r.psi.shape, round(r.mass, 12), r.mass_drift < 1e-12
    ((100,), 0.5, True)
    """

    psi: np.ndarray
    phi: np.ndarray
    steps: int
    mass: float
    mass_inflow: float
    mass_drift: float
    march_phi_min: float
    march_phi_max: float
    xi: float
    psi_edges: np.ndarray
    step: float
    max_step_mass_change: float
    l1_error: Optional[float]
    balance_l1_error: Optional[float]
    exact_unavailable: Optional[str]
    limiter: str
    dr: str
    z: Optional[np.ndarray]
    z_edges: Optional[np.ndarray]
    stations: List[Profile]

    @property
    def profile(self) -> Profile:
        """The profile at xi_end: a :class:`Profile` of kind ``cells``."""
        e = self.psi_edges
        return _profile(self.xi, "cells", self.psi, self.phi, e[:-1], e[1:], self.z)

    def to_xarray(self):
        """The profile at xi_end as an xarray object (xarray is an optional dependency).

        Returns
        -------
        xarray.DataArray
            As :meth:`Profile.to_xarray`, with the run's statistics (``steps``, ``mass``,
            ``mass_drift``, ...) as attributes.

        Raises
        ------
        ImportError
            If xarray is not installed.

        Examples
        --------
        >>> import segflux
        >>> flux = segflux.Flux.family("cubic", gamma=0.9)
        >>> r = segflux.simulate(flux, sr=0.5, cells=50, xi_end=1.0, psi_a=0.5)
        >>> r.to_xarray().attrs["steps"] == r.steps  # doctest: +SKIP
        True
        """
        da = self.profile.to_xarray()
        da.attrs.update({k: getattr(self, k) for k in (
            "steps", "mass", "mass_inflow", "mass_drift", "march_phi_min", "march_phi_max")})
        return da


def simulate(
    flux: Flux,
    sr: float,
    cells: int,
    xi_end: float,
    phi0: Optional[float] = None,
    psi_a: Optional[float] = None,
    dr: Union[float, str] = 0.0,
    order: int = 2,
    *,
    layers: Optional[Sequence[Tuple[float, float]]] = None,
    formula: Optional[str] = None,
    inflow: Optional[Union[str, "os.PathLike[str]"]] = None,
    table: Optional[Mapping[str, object]] = None,
    interpolation: Optional[str] = None,
    velocity=None,
    grid: Optional[str] = None,
    stations: Sequence[float] = (),
    limiter: Optional[str] = None,
    cfl: Optional[float] = None,
    max_steps: Optional[int] = None,
) -> Simulation:
    """March the segregation equation by finite volumes (the CLI's ``segflux simulate``).

    With or without diffusive remixing, from any inflow, in mapped or physical
    coordinates. Exactly one of ``phi0``, ``psi_a``, ``layers``, ``formula``, ``inflow``
    and ``table`` is given.

    Parameters
    ----------
    flux : Flux
        The flux (any shape: the finite volumes need no class).
    sr : float
        The segregation number S_r > 0.
    cells : int
        Cells across the depth.
    xi_end : float
        Where the march ends, > 0.
    phi0 : float, optional
        Homogeneous inflow.
    psi_a : float, optional
        Normally graded inflow with its jump at psi_a.
    dr : float or str, default 0
        The diffusive-remixing number D_r >= 0, or a formula D_r(phi) in ``phi``.
    order : {1, 2}, default 2
        First order (exact Godunov fluxes) or second (MUSCL reconstruction and SSP
        Runge-Kutta in xi, with an entropy guard at inflections).
    layers : sequence of (top, phi), optional
        Piecewise-constant layers from the base up; the last top is 1.
    formula : str, optional
        A formula phi(psi) in ``psi`` with values in [0, 1].
    inflow : str or os.PathLike, optional
        A file: RON (``Homogeneous(phi0: X)``, ``Graded(psi_a: X)``, ``Layers([..])``,
        ``Formula("..")``) or a CSV table ``psi,phi`` (or ``z,phi`` with ``velocity``).
    table : mapping, optional
        A tabulated inflow: columns ``psi`` (or ``z``, mapped by ``velocity``) and ``phi``,
        ascending from 0 to 1.
    interpolation : {"linear", "constant"}, optional
        How a tabulated inflow is read between its samples (default linear).
    velocity : Velocity or str, optional
        March in physical coordinates: the cells are placed in z through this profile,
        which also maps the ``z`` column of a tabulated inflow.
    grid : {"mapped", "physical"}, optional
        With ``velocity``: cells uniform in psi (``mapped``, the default; fast) or uniform
        in z (``physical``; the thin base cell sets a much smaller step).
    stations : sequence of float, default ()
        Also keep the profiles at these stations in [0, xi_end] (:attr:`Simulation.stations`).
    limiter : {"minmod", "van-leer", "mc"}, optional
        The slope limiter of the second order (default van Leer).
    cfl : float, optional
        The step as a fraction of the stability limit, in (0, 1].
    max_steps : int, optional
        The most steps the run may take.

    Returns
    -------
    Simulation
        The kept profiles and the run's statistics.

    Raises
    ------
    ParameterError
        If an argument is out of range, not exactly one inflow is given, or a setting would
        do nothing (a limiter with order 1, a grid without velocity, a station beyond
        xi_end).
    FamilyError
        If an inflow file cannot be read.
    SimulationError
        If the march would need more steps than the limit, or did not finish.

    Examples
    --------
    >>> import numpy as np, segflux
    >>> flux = segflux.Flux.family("cubic", gamma=0.9)
    >>> r = segflux.simulate(flux, sr=0.5, cells=200, xi_end=1.0, psi_a=0.5)
    >>> exact = flux.graded(psi_a=0.5, sr=0.5).phi(1.0, r.psi)
    >>> float(np.mean(np.abs(r.phi - exact))) < 0.01  # L1 distance to the exact solution
    True
    >>> r = segflux.simulate(flux, sr=0.5, cells=100, xi_end=1.0, velocity="bagnold",
    ...                      layers=[(0.3, 1.0), (1.0, 0.2)], stations=[0.5])
    >>> [p.xi for p in r.stations], r.z.shape
    ([0.5, 1.0], (100,))
    """
    kw = _inflow_keywords(phi0, psi_a, layers, formula, inflow, table, interpolation, velocity)
    if velocity is not None:
        kw["velocity"] = _velocity(velocity)._native
    if isinstance(dr, str):
        kw["dr"] = dr
    else:
        kw["dr"] = repr(_scalar(dr, "dr"))
    if cfl is not None:
        kw["cfl"] = _scalar(cfl, "cfl")
    if max_steps is not None:
        kw["max_steps"] = int(max_steps)
    d = flux._native.simulate(
        _scalar(sr, "sr"), int(cells), _scalar(xi_end, "xi_end"), order=int(order),
        limiter=limiter, grid=grid,
        stations=[float(x) for x in _floats(stations, "stations").ravel()], **kw)
    edges = d.pop("psi_edges")
    z = d.pop("z", None)
    z_edges = d.pop("z_edges", None)
    kept = [_profile(x, "cells", d["psi"], phi, edges[:-1], edges[1:], z)
            for x, phi in d.pop("stations")]
    return Simulation(phi=kept[-1].phi, psi_edges=edges, z=z, z_edges=z_edges,
                      stations=kept, **d)


@dataclass(frozen=True)
class RiemannWave:
    """One wave of a Riemann solution (the JSON keys of ``segflux riemann``).

    Attributes
    ----------
    kind : str
        ``shock``, ``semi-shock`` or ``fan``.
    below : float
        The state on its lower-psi side.
    above : float
        The state on its upper-psi side.
    speed_lo : float
        The slowest speed d(psi)/d(xi) (the jump's speed for a shock).
    speed_hi : float
        The fastest speed (equal to speed_lo for a jump).
    speed : float or None
        The jump's speed (None for a fan).
    tangent : str or None
        For a semi-shock, the side(s) where the chord is tangent to -S_r F: ``below``,
        ``above`` or ``both``; None otherwise.
    """

    kind: str
    below: float
    above: float
    speed_lo: float
    speed_hi: float
    speed: Optional[float]
    tangent: Optional[str]


class Riemann:
    """The entropy solution of one Riemann problem of (4.3) on the whole psi-line.

    Self-similar in psi / xi (:meth:`Flux.riemann`). Riemann solutions pickle.

    Attributes
    ----------
    flux : Flux
        The flux it solves.
    left, right : float
        The states below and above psi = 0.
    sr : float
        The segregation number.
    waves : list of RiemannWave
        The waves in increasing order of speed; empty when left == right.

    Examples
    --------
    >>> import segflux
    >>> r = segflux.Flux.family("cubic", gamma=0.9).riemann(0.2, 0.8, 0.5)
    >>> r
    segflux.Riemann(0.2 | 0.8: fan, semi-shock)
    """

    __slots__ = ("_native", "_flux", "_args")

    def __init__(self, native: _native.NativeRiemann, flux: Flux, args: tuple):
        self._native = native
        self._flux = flux
        self._args = args

    def __reduce__(self):
        return (_riemann_from_state, (self._flux, *self._args))

    @property
    def flux(self) -> Flux:
        """The flux it solves."""
        return self._flux

    @property
    def left(self) -> float:
        """The state below psi = 0."""
        return self._native.states()[0]

    @property
    def right(self) -> float:
        """The state above psi = 0."""
        return self._native.states()[1]

    @property
    def sr(self) -> float:
        """The segregation number S_r."""
        return self._native.states()[2]

    @property
    def waves(self) -> List[RiemannWave]:
        """The waves in increasing order of speed; empty when left == right."""
        return [RiemannWave(**w) for w in self._native.waves()]

    def phi(self, xi, psi):
        """The concentration phi(xi, psi) on the whole line, vectorised.

        Parameters
        ----------
        xi : array_like
            Stations, >= 0; at xi = 0 the initial jump.
        psi : array_like
            Any depths (the whole line), broadcast against ``xi``. On a jump either side's
            value may be returned.

        Returns
        -------
        float or numpy.ndarray
            A float for scalars, else an array of the broadcast shape; NaN where ``xi`` or
            ``psi`` is NaN.

        Raises
        ------
        ParameterError
            If a station is negative or infinite, or the arguments do not broadcast.

        Examples
        --------
        >>> import segflux
        >>> flux = segflux.Flux.family("cubic", gamma=0.9)
        >>> r = flux.riemann(0.2, 0.8, 0.5)
        >>> r.phi(1.0, [-0.5, 0.5]).tolist()
        [0.2, 0.8]
        >>> # Inside the fan, -S_r F'(phi) = psi / xi (4.7).
        >>> round(-0.5 * flux.f(r.phi(1.0, 0.1), derivative=1), 12)
        0.1
        """
        return _evaluate(self._native.phi, ("xi", "psi"), xi, psi)

    def __repr__(self) -> str:
        kinds = ", ".join(w.kind for w in self.waves)
        return f"segflux.Riemann({self.left} | {self.right}: {kinds or 'no wave'})"


@dataclass(frozen=True)
class Fronts:
    """Every front of a tracked solution as columns (the ``--fronts`` CSV).

    In order of creation; ``len(fronts)`` is the JSON's ``fronts``.

    Attributes
    ----------
    xi0, psi0 : numpy.ndarray
        Where each front starts (an event).
    xi1, psi1 : numpy.ndarray
        Where it ends (an interaction), capped at xi_end.
    speed : numpy.ndarray
        d(psi)/d(xi) = -S_r [F_delta] / [phi], (4.9).
    below, above : numpy.ndarray
        The states on its two sides.
    kind : list of str
        ``step`` (one node interval: a fan's staircase) or ``shock``.
    group : numpy.ndarray of int64
        Index into :attr:`Track.groups`.
    created_by : numpy.ndarray of int64
        Index of the event that created it (see :attr:`Track.events`).
    ended_by : numpy.ndarray of int64
        Index of the interaction that ended it, -1 if it reaches xi_end.
    """

    xi0: np.ndarray
    psi0: np.ndarray
    xi1: np.ndarray
    psi1: np.ndarray
    speed: np.ndarray
    below: np.ndarray
    above: np.ndarray
    kind: List[str]
    group: np.ndarray
    created_by: np.ndarray
    ended_by: np.ndarray

    def __len__(self) -> int:
        return len(self.xi0)


@dataclass(frozen=True)
class Groups:
    """The groups of a tracked solution, indexed by :attr:`Fronts.group`.

    Each approximates one smooth wave.

    Attributes
    ----------
    kind : list of str
        ``centred-fan`` (the steps out of one Riemann problem), ``non-centred-fan`` (steps
        emitted beside one shock lineage) or ``shock`` (one shock through its
        interactions).
    fronts : numpy.ndarray of int64
        The number of fronts in each group.
    counts : dict of str to int
        The JSON's ``groups``: how many groups of each kind (``centred_fan``,
        ``non_centred_fan``, ``shock``).
    """

    kind: List[str]
    fronts: np.ndarray
    counts: Dict[str, int]

    def __len__(self) -> int:
        return len(self.kind)


class Track:
    """A front-tracked solution (:meth:`Flux.track`) with its history.

    The exact entropy solution for F_delta and the inflow projected on its nodes, with
    every front, event and group. Tracks pickle (tracked again on the other side, bit for bit the same, from
    the inflow as it was read).

    Attributes
    ----------
    flux : Flux
        The flux F_delta interpolates.
    sr, delta, xi_end : float
        The run's settings.
    nodes : int
        The nodes of F_delta.
    interactions : int
        The collisions resolved.
    mass_inflow : float
        The mass of the projected inflow.
    mass_drift : float
        The largest relative change of the mass over 17 stations (the CLI's
        ``mass_drift``).
    fronts_at_end : int
        The fronts that reach xi_end.
    fronts : Fronts
        Every front.
    groups : Groups
        The groups of fronts.
    events : dict of str to numpy.ndarray
        Every event as columns.

    Examples
    --------
    >>> import segflux
    >>> t = segflux.Flux.family("cubic", gamma=0.9).track(sr=0.5, delta=1/64, xi_end=3, psi_a=0.5)
    >>> t
    segflux.Track(delta=0.015625, xi_end=3.0: 75 fronts, 30 interactions)
    >>> t.groups.counts
    {'centred_fan': 1, 'non_centred_fan': 1, 'shock': 3}
    """

    __slots__ = ("_native", "_summary", "_flux", "_args")

    def __init__(self, native: _native.NativeTrack, flux: Flux, args: tuple):
        self._native = native
        self._summary = native.summary()
        self._flux = flux
        self._args = args

    def __reduce__(self):
        # Tracked again from the flux, the inflow as it was read (a file's contents, not its
        # name) and the same settings: front tracking is deterministic.
        key, value = self._native.inflow_state()
        return (_track_from_state, (self._flux, key, value, *self._args))

    @property
    def flux(self) -> Flux:
        """The flux it tracks (F_delta interpolates it)."""
        return self._flux

    @property
    def sr(self) -> float:
        """The segregation number S_r."""
        return self._summary["sr"]

    @property
    def delta(self) -> float:
        """The largest node spacing of F_delta asked for."""
        return self._summary["delta"]

    @property
    def nodes(self) -> int:
        """The number of nodes of F_delta."""
        return self._summary["nodes"]

    @property
    def xi_end(self) -> float:
        """Where the run ends."""
        return self._summary["xi_end"]

    @property
    def interactions(self) -> int:
        """The number of collisions resolved."""
        return self._summary["interactions"]

    @property
    def mass_drift(self) -> float:
        """The largest relative change of the mass (the CLI's ``mass_drift``).

        From mass_inflow, over 17 stations from 0 to xi_end.
        """
        return self._summary["mass_drift"]

    @property
    def mass_inflow(self) -> float:
        """The mass of the inflow projected on the nodes of F_delta."""
        return self._summary["mass_inflow"]

    @property
    def fronts_at_end(self) -> int:
        """The number of fronts that reach xi_end."""
        return self._summary["fronts_at_end"]

    @property
    def groups(self) -> Groups:
        """The groups of fronts that approximate one smooth wave each.

        ``len`` is the number of groups; ``.counts`` is the JSON's ``groups``.
        """
        g = self._native.groups()
        return Groups(
            kind=[k for k, _ in g],
            fronts=np.array([n for _, n in g], dtype=np.int64),
            counts=dict(self._summary["groups"]),
        )

    @property
    def fronts(self) -> Fronts:
        """Every front (``len`` is the JSON's ``fronts``)."""
        return Fronts(**self._native.fronts())

    @property
    def events(self) -> Dict[str, np.ndarray]:
        """Every event as columns ``xi``, ``psi``, ``fronts_in``, ``fronts_out``, ``first_out``.

        The initial Riemann problems first, then the interactions in xi order.
        """
        return dict(self._native.events())

    def phi(self, xi, psi):
        """The tracked concentration phi(xi, psi), vectorised as numpy's functions are.

        Parameters
        ----------
        xi : array_like
            Stations in [0, xi_end].
        psi : array_like
            Depths in [0, 1], broadcast against ``xi``; on a front, the value above it.

        Returns
        -------
        float or numpy.ndarray
            A float for scalars, else an array of the broadcast shape; NaN where ``xi`` or
            ``psi`` is NaN. The same values as the CLI's ``--at``.

        Raises
        ------
        ParameterError
            If a point lies outside the tracked domain, or the arguments do not broadcast.

        Examples
        --------
        >>> import segflux
        >>> t = segflux.Flux.family("cubic", gamma=0.9).track(sr=0.5, delta=1/64, xi_end=3, psi_a=0.5)
        >>> t.phi(0.0, [0.25, 0.75]).tolist()  # the inflow (6.1)
        [0.0, 1.0]
        """
        return _evaluate(self._native.phi, ("xi", "psi"), xi, psi)

    def profile(self, xi: float) -> Profile:
        """The piecewise-constant profile at one station, from the base up.

        Parameters
        ----------
        xi : float
            The station, in [0, xi_end].

        Returns
        -------
        Profile
            Of kind ``pieces``; it unpacks as ``psi_lo, psi_hi, phi``.

        Raises
        ------
        ParameterError
            If xi is outside [0, xi_end].

        Examples
        --------
        >>> import segflux
        >>> t = segflux.Flux.family("cubic", gamma=0.9).track(sr=0.5, delta=1/64, xi_end=3, psi_a=0.5)
        >>> p = t.profile(0.0)
        >>> p.psi_lo.tolist(), p.psi_hi.tolist(), p.phi.tolist()
        ([0.0, 0.5], [0.5, 1.0], [0.0, 1.0])
        """
        xi = _scalar(xi, "xi")
        lo, hi, phi = self._native.profile(xi)
        return _profile(xi, "pieces", 0.5 * (lo + hi), phi, lo, hi)

    def profiles(self, stations) -> List[Profile]:
        """The profiles at several stations (one profile is built per station).

        Parameters
        ----------
        stations : array_like
            Stations in [0, xi_end] (1-D).

        Returns
        -------
        list of Profile
            One profile of kind ``pieces`` per station, in the order given.

        Raises
        ------
        ParameterError
            If a station is outside [0, xi_end] or not finite.

        Examples
        --------
        >>> import segflux
        >>> t = segflux.Flux.family("cubic", gamma=0.9).track(sr=0.5, delta=1/64, xi_end=3, psi_a=0.5)
        >>> [len(p.phi) for p in t.profiles([0.0, 3.0])]
        [2, 16]
        """
        xs = _floats(stations, "stations").ravel()
        return [self.profile(float(x)) for x in xs]

    def to_physical(self, velocity) -> PhysicalTrack:
        """This track in physical coordinates (x, z) through a velocity profile, (4.2).

        Parameters
        ----------
        velocity : Velocity, str or os.PathLike
            The profile, or a name or RON file as :class:`Velocity` takes it.

        Returns
        -------
        PhysicalTrack
            phi(x, z), profiles with heights, and the fronts as curves.

        Raises
        ------
        ParameterError
            If the profile's name or parameter is not one :class:`Velocity` accepts.

        Examples
        --------
        >>> import segflux
        >>> t = segflux.Flux.family("cubic", gamma=0.9).track(sr=0.5, delta=1/64, xi_end=3, psi_a=0.5)
        >>> t.to_physical("exponential:3.3").velocity.name
        'exponential(beta=3.3)'
        """
        return PhysicalTrack(self, velocity)

    def plot(self, path: Union[str, "os.PathLike[str]"], *, velocity=None,
             format: Union[str, Sequence[str], None] = None, width: Optional[str] = None,
             style: str = "paper", title: bool = False, grid: bool = False,
             dpi: float = 300.0) -> List[pathlib.Path]:
        """Draw this track from xi = 0 to ``xi_end``, as ``segflux plot ... --engine track``.

        Every front of F_delta, drawn exactly (the field is piecewise constant between
        straight fronts): the concentration in 20 bands, shock fronts thick, fan steps thin.
        For a homogeneous or graded inflow the files are byte for byte those of
        ``segflux plot homogeneous|graded --engine track --delta D --xi-max XI_END``.

        Parameters
        ----------
        path : str or os.PathLike
            The file (its extension names the format unless ``format`` is given), or a
            directory (an existing one, or a path ending in ``/``) to write ``track.svg``
            ... into.
        velocity : Velocity, str or os.PathLike, optional
            Draw in physical coordinates (x, z) through this profile; default: mapped
            (xi, psi).
        format, width, style, title, grid, dpi : optional
            As for :meth:`Solution.plot`.

        Returns
        -------
        list of pathlib.Path
            The files written, in the order of the formats.

        Raises
        ------
        ParameterError
            If a keyword is out of range, ``path``'s extension names no format, or drawing
            every front would pass the cap of 10^8 (front, strip) pairs (track with a
            larger ``delta`` or a smaller ``xi_end``).
        DataError
            If a file or directory cannot be written.

        Examples
        --------
        >>> import segflux, tempfile, os
        >>> t = segflux.Flux.family("cubic", gamma=0.9).track(sr=0.5, delta=1/64, xi_end=3, psi_a=0.5)
        >>> [p.name for p in t.plot(os.path.join(tempfile.mkdtemp(), "t.svg"))]
        ['t.svg']
        """
        native_velocity = None if velocity is None else _velocity(velocity)._native
        return [pathlib.Path(p) for p in _native.plot_track(
            self._native, self._flux._native, os.fspath(path), self.xi_end,
            velocity=native_velocity, **_draw_keywords(format, width, style, title, grid, dpi))]

    def cell_averages(self, xi: float, edges) -> np.ndarray:
        """Exact averages of the profile at one station over cells.

        To compare with a finite-volume solution.

        Parameters
        ----------
        xi : float
            The station, in [0, xi_end].
        edges : array_like
            At least two ascending cell edges in [0, 1].

        Returns
        -------
        numpy.ndarray
            One average per cell (one fewer than the edges).

        Raises
        ------
        ParameterError
            If the edges are not ascending in [0, 1], or xi is outside [0, xi_end].

        Examples
        --------
        >>> import segflux
        >>> t = segflux.Flux.family("cubic", gamma=0.9).track(sr=0.5, delta=1/64, xi_end=3, psi_a=0.5)
        >>> t.cell_averages(0.0, [0.0, 0.25, 0.75, 1.0]).tolist()
        [0.0, 0.5, 1.0]
        """
        e = np.ascontiguousarray(_floats(edges, "edges").ravel())
        return self._native.cell_averages(_scalar(xi, "xi"), e)

    def mass(self, xi):
        """The mass of small particles at a station.

        The integral of phi over psi in [0, 1], exact for F_delta (it changes only by
        rounding).

        Parameters
        ----------
        xi : array_like
            Stations in [0, xi_end]; NaN gives NaN.

        Returns
        -------
        float or numpy.ndarray
            A float for a scalar, else an array of the shape of ``xi``.

        Raises
        ------
        ParameterError
            If a station is outside [0, xi_end].

        Examples
        --------
        >>> import segflux
        >>> t = segflux.Flux.family("cubic", gamma=0.9).track(sr=0.5, delta=1/64, xi_end=3, psi_a=0.5)
        >>> bool((abs(t.mass([0.0, 1.5, 3.0]) - 0.5) < 1e-13).all())
        True
        """
        return _evaluate(_each(self._native.mass), ("xi",), xi)

    def fronts_csv(self) -> str:
        """The fronts as the CSV that ``segflux track --fronts FILE`` writes.

        Returns
        -------
        str
            A header line and one line per front.

        Examples
        --------
        >>> import segflux
        >>> t = segflux.Flux.family("cubic", gamma=0.9).track(sr=0.5, delta=1/64, xi_end=3, psi_a=0.5)
        >>> t.fronts_csv().splitlines()[0]
        'id,xi0,psi0,xi1,psi1,speed,below,above,kind,group,group_kind,created_by,ended_by'
        """
        return self._native.fronts_csv()

    def to_xarray(self, xi=None, psi=None, *, nx: int = 200, npsi: int = 100):
        """The tracked field as an xarray object (xarray is an optional dependency).

        Parameters
        ----------
        xi : array_like, optional
            The stations (1-D); by default nx stations uniform in [0, xi_end].
        psi : array_like, optional
            The depths (1-D); by default npsi depths uniform in [0, 1].
        nx, npsi : int, default 200 and 100
            The default grid's sizes (the grid of ``segflux field --engine track --xi-max
            XI_END``, the same numbers).

        Returns
        -------
        xarray.DataArray
            ``phi`` over (``xi``, ``psi``), with the flux and the run's settings as
            attributes.

        Raises
        ------
        ImportError
            If xarray is not installed.
        ParameterError
            If a coordinate is out of range, or a grid size is below 2.

        Examples
        --------
        >>> import segflux
        >>> t = segflux.Flux.family("cubic", gamma=0.9).track(sr=0.5, delta=1/64, xi_end=3, psi_a=0.5)
        >>> t.to_xarray(nx=4, npsi=3).shape  # doctest: +SKIP
        (4, 3)
        """
        xs = _axis(xi, nx, self.xi_end, "xi")
        ps = _axis(psi, npsi, 1.0, "psi")
        attrs = {**_flux_attrs(self._flux), "sr": self.sr, "delta": self.delta,
                 "xi_end": self.xi_end, "interactions": self.interactions,
                 "mass_drift": self.mass_drift}
        return _field(self.phi, xs, ps, attrs)

    def __repr__(self) -> str:
        return (
            f"segflux.Track(delta={self.delta}, xi_end={self.xi_end}: "
            f"{len(self.fronts)} fronts, {self.interactions} interactions)"
        )


@dataclass(frozen=True)
class Umbilic:
    """A composition where two wave speeds of a mixture coincide (:class:`Hyperbolicity`).

    Attributes
    ----------
    composition : tuple of float
        The composition, one concentration per species.
    speed : float
        The repeated speed (times S_r = 1).
    diagonalisable : bool
        Whether the reduced Jacobian is a multiple of the identity there (umbilic); else
        a Jordan block.
    found_on : str
        ``edge`` (a root on an edge of the simplex) or ``lattice``.
    """

    composition: Tuple[float, ...]
    speed: float
    diagonalisable: bool
    found_on: str


@dataclass(frozen=True, eq=False)
class MixtureSimulation:
    """A mixture march (:meth:`Mixture.simulate`): the profiles it kept and the run's work.

    The keys of ``segflux mixture simulate --json``, with the profiles as arrays.

    Attributes
    ----------
    species : list of str
        The species, smallest first.
    xi : float
        The station of the profile (xi_end).
    psi : numpy.ndarray
        Cell centres in psi.
    psi_edges : numpy.ndarray
        The cell edges in psi, from 0 to 1 (one more than the cells).
    phi : numpy.ndarray
        Cell averages at xi_end, one row per species (shape species x cells).
    z : numpy.ndarray or None
        With ``velocity``, the cell centres in z (physical heights).
    mass, mass_inflow : numpy.ndarray
        The mass of each species at xi_end and in the inflow.
    mass_drift : float
        The largest relative change of a species' mass from the inflow's during the march.
    elliptic : dict or None
        The first elliptic state met (``xi``, ``psi``, ``cell``, ``composition``,
        ``imaginary``), with ``allow_elliptic``; None if there was none.
    elliptic_steps : int
        Steps taken with an elliptic state in the column.
    sr, dr : float
        S_r and D_r of the run.
    cells, order : int
        The cells and the order of the scheme.
    limiter : str or None
        The limiter of the second order (None for the first).
    cfl : float
        The step as a fraction of the positivity limit.
    steps, retries : int
        The steps taken, and the steps repeated with a smaller size.
    step_range : (float, float)
        The smallest and largest step in xi.
    sum_error : float
        The largest |sum of the concentrations - 1| in a cell.
    march_phi_min : float
        The smallest concentration during the march.
    negative_flushes : int
        Rounding-level negative values set to zero.
    observables : dict
        ``layers`` ((species, bottom, top) from the base, predicted), ``layers_determined``,
        ``purity_distance`` (where each species' final layer becomes pure, or None),
        ``deviation``, ``purity_threshold``, ``order`` (species from the base) and
        ``centre_of_mass``.
    mass_along_xi : (numpy.ndarray, numpy.ndarray)
        The stations of the mass record and each species' mass there (species x stations).
    exact : dict or None
        Three species, uniform inflow and D_r = 0: ``l1`` (the L1 distance in psi to the
        exact ternary solution, all species), ``l1_species``, ``purity_distance`` and
        ``meet``.
    exact_unavailable : str or None
        Why there is no exact comparison for a ternary run without diffusion.
    stations : list of (float, numpy.ndarray)
        The kept profiles (xi, species x cells): one per station asked for, then xi_end's.

    Examples
    --------
    >>> import segflux
    >>> m = segflux.Mixture.load("mixtures/ternary-linear.ron")
    >>> r = m.simulate(sr=1.0, cells=80, xi_end=0.3, uniform=[0.3, 0.3, 0.4])
    >>> r.phi.shape, r.mass_drift < 1e-12, r.exact["l1"] < 0.05
    ((3, 80), True, True)
    """

    species: List[str]
    xi: float
    psi: np.ndarray
    psi_edges: np.ndarray
    phi: np.ndarray
    z: Optional[np.ndarray]
    mass: np.ndarray
    mass_inflow: np.ndarray
    mass_drift: float
    elliptic: Optional[Dict[str, Any]]
    elliptic_steps: int
    sr: float
    dr: float
    cells: int
    order: int
    limiter: Optional[str]
    cfl: float
    steps: int
    retries: int
    step_range: Tuple[float, float]
    sum_error: float
    march_phi_min: float
    negative_flushes: int
    observables: Dict[str, Any]
    mass_along_xi: Tuple[np.ndarray, np.ndarray]
    exact: Optional[Dict[str, Any]]
    exact_unavailable: Optional[str]
    stations: List[Tuple[float, np.ndarray]]


@dataclass(frozen=True, eq=False)
class Hyperbolicity:
    """The hyperbolicity map of a mixture (:meth:`Mixture.analyse`).

    The keys of ``segflux mixture analyse --json``, and every lattice composition with its
    class and speeds (the ``--samples`` CSV).

    Attributes
    ----------
    hyperbolic : bool
        No composition sampled has complex wave speeds.
    elliptic_fraction : float
        The area fraction of the simplex with complex speeds.
    most_elliptic : tuple of float or None
        The composition with the largest imaginary part, if any is elliptic.
    most_elliptic_imaginary : float or None
        That imaginary part.
    umbilic : list of Umbilic
        Isolated coincidences of two speeds.
    coincident_segments : list of (tuple, tuple)
        Edges of the simplex along which two speeds coincide, by their end compositions.
    divisions : int
        The lattice divisions M (compositions k / M).
    counts : dict of str to int
        ``strictly_hyperbolic``, ``non_strictly_hyperbolic`` and ``elliptic`` lattice
        compositions.
    speed_range : (float, float)
        The smallest and largest real part of a wave speed (times S_r = 1).
    compositions : numpy.ndarray
        Every lattice composition, one row each (species in columns).
    speeds : numpy.ndarray of complex
        Its N - 1 wave speeds per row, real parts ascending.
    classes : list of str
        Its class: ``strictly-hyperbolic``, ``non-strictly-hyperbolic`` or ``elliptic``.
    """

    hyperbolic: bool
    elliptic_fraction: float
    most_elliptic: Optional[Tuple[float, ...]]
    most_elliptic_imaginary: Optional[float]
    umbilic: List[Umbilic]
    coincident_segments: List[Tuple[Tuple[float, ...], Tuple[float, ...]]]
    divisions: int
    counts: Dict[str, int]
    speed_range: Tuple[float, float]
    compositions: np.ndarray
    speeds: np.ndarray
    classes: List[str]


class Mixture:
    """A polydisperse mixture: N species with pairwise segregation laws (segflux-mix).

    Read from a RON file (the format of ``mixtures/``, :doc:`mixtures`), as
    ``segflux mixture --mixture FILE --set k=v`` reads it. Mixtures pickle (the file's text
    travels, not its name).

    Attributes
    ----------
    name : str
        The mixture's name.
    species : list of str
        The species, smallest first.
    parameters : dict of str to float
        Every parameter value.

    Examples
    --------
    >>> import segflux
    >>> m = segflux.Mixture.load("mixtures/ternary-nonmonotone.ron")
    >>> m.species
    ['fine', 'medium', 'coarse']
    """

    __slots__ = ("_native",)

    def __init__(self, native: _native.NativeMixture):
        self._native = native

    @staticmethod
    def load(path: Union[str, "os.PathLike[str]"], **parameters: float) -> Mixture:
        """A mixture from a RON file, with parameter values.

        Parameters
        ----------
        path : str or os.PathLike
            The RON file: species smallest first, pairs, parameters.
        **parameters : float
            Parameter values; the file's defaults for the others.

        Returns
        -------
        Mixture
            The mixture, its pair laws checked.

        Raises
        ------
        FamilyError
            If the file cannot be read, is not valid RON, or a formula does not parse.
        ParameterError
            If a parameter is unknown or out of its range.
        FluxError
            If a pair law is not positive on the simplex.

        Examples
        --------
        >>> import segflux
        >>> segflux.Mixture.load("mixtures/ternary-nonmonotone.ron").name
        'ternary-nonmonotone'
        """
        settings = {k: _scalar(v, k) for k, v in parameters.items()}
        return Mixture(_native.NativeMixture.load(os.fspath(path), settings))

    @property
    def name(self) -> str:
        """The mixture's name."""
        return self._native.name

    @property
    def species(self) -> List[str]:
        """The species, smallest first."""
        return list(self._native.species)

    @property
    def parameters(self) -> Dict[str, float]:
        """Every parameter value, by name."""
        return dict(self._native.parameters)

    def __repr__(self) -> str:
        return f"segflux.Mixture({self.name}: {', '.join(self.species)})"

    def __reduce__(self):
        return (_mixture_from_state, (self._native.state(),))

    def flux(self, phi) -> np.ndarray:
        """The segregation flux of every species at one composition.

        Parameters
        ----------
        phi : array_like
            One concentration per species, each in [0, 1].

        Returns
        -------
        numpy.ndarray
            One flux per species (they sum to zero).

        Raises
        ------
        ParameterError
            If phi has the wrong length or a value outside [0, 1].

        Examples
        --------
        >>> import segflux
        >>> m = segflux.Mixture.load("mixtures/ternary-nonmonotone.ron")
        >>> abs(float(m.flux([0.2, 0.3, 0.5]).sum())) < 1e-15
        True
        """
        v = _floats(phi, "phi").ravel()
        return np.asarray(self._native.flux(v.tolist()), dtype=np.float64)

    def analyse(self, divisions: Optional[int] = None) -> Hyperbolicity:
        """The hyperbolicity map: wave speeds over the simplex, elliptic regions, umbilics.

        ``segflux mixture analyse``.

        Parameters
        ----------
        divisions : int, optional
            Lattice divisions M in [1, 2000] (compositions k / M); by default 200 for three
            species, about 20 000 compositions beyond.

        Returns
        -------
        Hyperbolicity
            The map.

        Raises
        ------
        ParameterError
            If divisions is outside [1, 2000] or the lattice would not fit in memory.
        NumericalError
            If the eigenvalues at a composition cannot be computed.

        Examples
        --------
        >>> import segflux
        >>> m = segflux.Mixture.load("mixtures/ternary-nonmonotone.ron")
        >>> h = m.analyse()
        >>> h.hyperbolic, h.counts["elliptic"] > 0
        (False, True)
        """
        d = self._native.analyse(None if divisions is None else int(divisions))
        comp, n = d.pop("sample_compositions")
        re, im, k = d.pop("sample_speeds")
        counts = d.pop("counts")
        return Hyperbolicity(
            hyperbolic=d["hyperbolic"],
            elliptic_fraction=d["elliptic_fraction"],
            most_elliptic=None if d["most_elliptic"] is None else tuple(d["most_elliptic"]),
            most_elliptic_imaginary=d["most_elliptic_imaginary"],
            umbilic=[Umbilic(tuple(c), s, g, f) for c, s, g, f in d["umbilic"]],
            coincident_segments=[(tuple(a), tuple(b)) for a, b in d["coincident_segments"]],
            divisions=d["divisions"],
            counts={"strictly_hyperbolic": counts[0], "non_strictly_hyperbolic": counts[1],
                    "elliptic": counts[2]},
            speed_range=tuple(d["speed_range"]),
            compositions=np.asarray(comp, dtype=np.float64).reshape(-1, n),
            speeds=(np.asarray(re) + 1j * np.asarray(im)).reshape(-1, k),
            classes=list(d.pop("sample_classes")),
        )

    def simulate(self, sr: float, cells: int, xi_end: float, uniform=None, layers=None,
                 inflow: Optional[str] = None, dr: float = 0.0, order: int = 2,
                 limiter: Optional[str] = None, cfl: Optional[float] = None,
                 max_steps: Optional[int] = None, allow_elliptic: bool = False,
                 velocity=None, grid: Optional[str] = None,
                 stations=()) -> MixtureSimulation:
        """March the N-species segregation equations with finite volumes.

        ``segflux mixture simulate``: the same set-up (segflux-mix's ``Setup``), the same
        numbers.

        Parameters
        ----------
        sr : float
            Segregation number S_r > 0, (2.19a).
        cells : int
            Cells across the depth.
        xi_end : float
            March from xi = 0 to this station.
        uniform : array_like, optional
            One composition through the depth (one concentration per species, summing
            to 1).
        layers : sequence of (float, array_like), optional
            Layers (top, composition) from the base up; the last top is 1.
        inflow : str, optional
            A RON inflow file: ``Uniform([..])`` or ``Layers([(top: PSI, phi: [..]), ..])``.
            Exactly one of ``uniform``, ``layers`` and ``inflow`` is given.
        dr : float, default 0
            Diffusive-remixing number D_r >= 0, (2.19b), the same for every species.
        order : {1, 2}, default 2
            1: HLL with forward Euler; 2: MUSCL with SSP Runge-Kutta.
        limiter : {"minmod", "van-leer", "mc"}, optional
            The slope limiter of the second order (default van Leer).
        cfl : float, optional
            The step as a fraction of the positivity limit, in (0, 1].
        max_steps : int, optional
            The most steps the run may take.
        allow_elliptic : bool, default False
            Continue through elliptic states (complex wave speeds) instead of stopping;
            only with ``dr`` > 0.
        velocity : Velocity or str, optional
            Place the cells in z through this profile.
        grid : {"mapped", "physical"}, optional
            With ``velocity``: cells uniform in psi (the default) or in z.
        stations : sequence of float, default ()
            Also keep the profiles at these stations in [0, xi_end].

        Returns
        -------
        MixtureSimulation
            The kept profiles, the run's statistics, the observables and the comparison
            with the exact ternary solution where it exists.

        Raises
        ------
        ParameterError
            If not exactly one inflow is given, an inflow composition is not one per
            species summing to 1, an argument is out of range, or a setting would do
            nothing (a limiter with order 1, a grid without velocity, a station beyond
            xi_end, allow_elliptic without dr > 0).
        FamilyError
            If an inflow file cannot be read.
        SimulationError
            If the march meets an elliptic state (without ``allow_elliptic``), needs more
            steps than the limit, or loses positivity.

        Examples
        --------
        >>> import segflux
        >>> m = segflux.Mixture.load("mixtures/ternary-linear.ron")
        >>> r = m.simulate(sr=1.0, cells=80, xi_end=0.3, uniform=[0.3, 0.3, 0.4],
        ...                stations=[0.1])
        >>> [x for x, _ in r.stations], r.observables["order"]
        ([0.1, 0.3], ['fine', 'medium', 'coarse'])
        """
        kw = {}
        if uniform is not None:
            kw["uniform"] = [float(x) for x in _floats(uniform, "uniform").ravel()]
        if layers is not None:
            kw["layers"] = [(_scalar(top, "layers"),
                             [float(x) for x in _floats(phi, "layers").ravel()])
                            for top, phi in layers]
        if inflow is not None:
            kw["inflow"] = str(inflow)
        if velocity is not None:
            kw["velocity"] = _velocity(velocity)._native
        if cfl is not None:
            kw["cfl"] = _scalar(cfl, "cfl")
        if max_steps is not None:
            kw["max_steps"] = int(max_steps)
        d = self._native.simulate(
            _scalar(sr, "sr"), int(cells), _scalar(xi_end, "xi_end"), dr=_scalar(dr, "dr"),
            order=int(order), limiter=limiter, allow_elliptic=bool(allow_elliptic), grid=grid,
            stations=[float(x) for x in _floats(stations, "stations").ravel()], **kw)
        e = d["elliptic"]
        if e is not None:
            d["elliptic"] = dict(zip(("xi", "psi", "cell", "composition", "imaginary"), e))
        x = d["exact"]
        if x is not None:
            d["exact"] = {"l1": x[0], "l1_species": list(x[1]),
                          "purity_distance": list(x[2]), "meet": tuple(x[3])}
        obs = d["observables"]
        obs["layers"] = [tuple(layer) for layer in obs["layers"]]
        xs, masses = d["mass_along_xi"]
        d["mass_along_xi"] = (np.asarray(xs, dtype=np.float64),
                              np.asarray(masses, dtype=np.float64))
        d["phi"] = np.asarray(d["phi"], dtype=np.float64)
        d["mass"] = np.asarray(d["mass"], dtype=np.float64)
        d["mass_inflow"] = np.asarray(d["mass_inflow"], dtype=np.float64)
        d["step_range"] = tuple(d["step_range"])
        d["stations"] = [(x, np.asarray(p, dtype=np.float64)) for x, p in d["stations"]]
        d.setdefault("z", None)
        return MixtureSimulation(**d)

def _mixture_from_state(state) -> Mixture:
    return Mixture(_native.NativeMixture.from_state(state))


@dataclass(frozen=True)
class VerifyCheck:
    """One compared quantity of :func:`verify` (the JSON's ``checks`` entries).

    Attributes
    ----------
    quantity : str
        What is compared, e.g. ``scale A_g``.
    equation : str
        The paper's equation or figure.
    cases : int
        Values compared.
    worst_abs, worst_rel : float
        The largest absolute and relative difference between the generic engine and the
        closed form.
    worst_at : str
        Where the worst difference occurs.
    tolerance : float
        The tolerance: |difference| <= tolerance * max(|closed form|, 1).
    failures : int
        Cases outside the tolerance or of another kind.
    first_failure : str or None
        The first failure, described.
    max_allowance : float
        The largest conditioning allowance added to the tolerance.
    passed : bool
        No failure, and at least one case.
    """

    quantity: str
    equation: str
    cases: int
    worst_abs: float
    worst_rel: float
    worst_at: str
    tolerance: float
    failures: int
    first_failure: Optional[str]
    max_allowance: float
    passed: bool


@dataclass(frozen=True)
class Verification:
    """The report of :func:`verify`.

    Attributes
    ----------
    passed : bool
        Every check passed.
    checks : list of VerifyCheck
        The checks, in the order of ``segflux verify``.
    """

    passed: bool
    checks: List[VerifyCheck]


def verify(grid: str = "full") -> Verification:
    """The generic engine against every closed form of the cubic family (``segflux verify``).

    Every quantity the closed forms of section 3, 5 and 6 give for the cubic (3.4) (scale,
    image points, regime boundaries, key points, phi fields), compared with the generic
    construction over a grid of gamma, inflows and S_r. Unlike the CLI, a failed check does
    not raise: the report says so.

    Parameters
    ----------
    grid : {"full", "ci"}, default "full"
        gamma densely over (0, 1], or the smaller grid the tests run.

    Returns
    -------
    Verification
        ``passed`` and one :class:`VerifyCheck` per quantity.

    Raises
    ------
    ParameterError
        If the grid is neither ``full`` nor ``ci``.

    Examples
    --------
    >>> import segflux
    >>> r = segflux.verify("ci")
    >>> r.passed, r.checks[0].quantity
    (True, 'scale A_g')
    """
    passed, checks = _native.verify_grid(str(grid))
    return Verification(passed=passed, checks=[VerifyCheck(**c) for c in checks])


def figure(number: int, out_dir: Union[str, "os.PathLike[str]"] = ".", *,
           formats: Union[str, Sequence[str]] = ("svg", "png"), width: Optional[str] = None,
           style: str = "paper", title: bool = False, grid: bool = False,
           dpi: float = 300.0) -> List[pathlib.Path]:
    """Draw figure ``number`` of the paper, as ``segflux figure N`` does.

    Written as ``figure_NN.svg`` (and ``.pdf``, ``.png``, those asked for) into
    ``out_dir``, byte for byte the files of the CLI for the same arguments.

    Parameters
    ----------
    number : int
        3 to 13 (12 is the non-centred fan of figure 10(c); 1 and 2 are sketches with no
        data).
    out_dir : str or os.PathLike, default "."
        The directory written into (made if missing).
    formats : str or sequence of str, default ("svg", "png")
        ``svg``, ``pdf`` and ``png``, as a list or comma-separated. (The CLI writes all
        three by default; PDF is left out here as a notebook shows SVG and PNG.)
    width : str, optional
        Page width with a unit: ``13cm``, ``130mm``, ``5.1in`` or ``368pt`` (4 to 60 cm).
        Default: 13 cm (the JFM text width) for figures with panels side by side, 8.5 cm
        for one-panel figures.
    style : {"paper", "slides"}, default "paper"
        8 pt text and 0.5 pt thinnest line, or 14 pt and 1 pt.
    title : bool, default False
        Draw the figure's title across the top.
    grid : bool, default False
        Draw grid lines at the ticks.
    dpi : float, default 300
        PNG resolution in dots per inch, 10 to 2400.

    Returns
    -------
    list of pathlib.Path
        The files written, in the order of ``formats``.

    Raises
    ------
    ParameterError
        If there is no such figure or a keyword is out of range.
    DataError
        If a file or directory cannot be written.

    Examples
    --------
    >>> import segflux, tempfile
    >>> [p.name for p in segflux.figure(10, tempfile.mkdtemp(), formats="svg")]
    ['figure_10.svg']
    """
    if (isinstance(number, bool) or not isinstance(number, (int, np.integer))
            or not 0 <= number < 2**32):
        raise ParameterError(f"figure number {number!r}: give a figure of the paper, 3 to 13")
    return [pathlib.Path(p) for p in
            _native.figure(int(number), os.fspath(out_dir),
                           **_draw_keywords(formats, width, style, title, grid, dpi))]


def _flux_from_state(state) -> Flux:
    return Flux(_native.NativeFlux.from_state(state))


def _solution_from_state(flux: Flux, problem: str, value: float, sr: float,
                         path: str = "generic") -> Solution:
    return getattr(flux, problem)(value, sr, path=path)


def _riemann_from_state(flux: Flux, left: float, right: float, sr: float) -> Riemann:
    return flux.riemann(left, right, sr)


def _track_from_state(flux: Flux, key: str, value, sr: float, delta: float, xi_end: float,
                      cap: int) -> Track:
    native = flux._native.track(sr, delta, xi_end, cap=cap, **{key: value})
    return Track(native, flux, (sr, delta, xi_end, cap))


def track(flux: Flux, sr: float, delta: float, xi_end: float, **inflow) -> Track:
    """Wave-front tracking of ``flux``: the same as :meth:`Flux.track`.

    Parameters
    ----------
    flux : Flux
        The flux.
    sr, delta, xi_end : float
        As for :meth:`Flux.track`.
    **inflow
        Exactly one of ``phi0``, ``psi_a``, ``layers``, ``formula``, ``inflow``, and
        optionally ``cap``, as for :meth:`Flux.track`.

    Returns
    -------
    Track
        The tracked solution.

    Raises
    ------
    ParameterError, TrackingError
        As :meth:`Flux.track`.

    Examples
    --------
    >>> import segflux
    >>> flux = segflux.Flux.family("cubic", gamma=0.9)
    >>> segflux.track(flux, 0.5, 1/64, 3, psi_a=0.5).interactions
    30
    """
    return flux.track(sr, delta, xi_end, **inflow)


@dataclass(frozen=True)
class Estimate:
    """A fitted parameter (:attr:`FitResult.parameters`).

    Attributes
    ----------
    value : float
        The best value.
    stderr : float or None
        The standard error from the Jacobian at the optimum (None when not estimable).
    interval : (float or None, float or None) or None
        The 95 % profile-likelihood interval (None when not computed or not estimable);
        an end is None where the interval is open (the profile likelihood stays within
        its threshold to a bound, across a flat valley or to where the model fails: a
        warning says which).
    """

    value: float
    stderr: Optional[float]
    interval: Optional[Tuple[Optional[float], Optional[float]]]


@dataclass(frozen=True)
class FitResult:
    """The result of :func:`fit` (the JSON keys of ``segflux fit``). Fit results pickle.

    Attributes
    ----------
    flux : dict
        The fitted member as the JSON's ``flux``: ``{"family": .., "parameters": {..}}``.
    model : str
        The forward model: ``exact``, ``fv`` or ``track``.
    parameters : dict of str to Estimate
        The free parameters, in the order given.
    values : dict of str to float
        Every parameter at the optimum, free and fixed.
    correlation : numpy.ndarray or None
        The correlation matrix of the free parameters (None where the covariance is not
        defined).
    chi2 : float
        chi^2 at the optimum.
    dof : int
        The degrees of freedom: data minus free parameters.
    reduced_chi2 : float or None
        chi2 / dof (None for dof = 0).
    regime : str or None
        The regime of the exact solution at the optimum.
    warnings : list of str
        Identifiability and quality warnings.
    aic, bic : float or None
        Akaike's and the Bayesian information criterion.
    n_data : int
        The number of data.
    sigma : str
        ``given`` (in the data) or ``estimated`` (from the residuals).
    fitted : numpy.ndarray
        The model at the data, in data order.
    best : dict of str to float
        The best values of the free parameters.
    """

    flux: Dict[str, object]
    model: str
    parameters: Dict[str, Estimate]
    values: Dict[str, float]
    correlation: Optional[np.ndarray]
    chi2: float
    dof: int
    reduced_chi2: Optional[float]
    regime: Optional[str]
    warnings: List[str]
    aic: Optional[float]
    bic: Optional[float]
    n_data: int
    sigma: str
    fitted: np.ndarray

    @property
    def best(self) -> Dict[str, float]:
        """The best values of the free parameters, by name."""
        return {k: e.value for k, e in self.parameters.items()}


def _columns(columns: Mapping[str, object], kind: str):
    """A mapping of columns as (name, list of floats) pairs, for segflux-fit's
    ``from_columns`` (which checks lengths, names and values as it checks a file; NaN is an
    empty cell)."""
    out = []
    for n, col in columns.items():
        try:
            a = np.asarray(col, dtype=np.float64).ravel()
        except (TypeError, ValueError) as e:
            raise DataError(f"{kind}[{n!r}] is not an array of numbers: {e}") from None
        out.append((str(n), a.tolist()))
    return out


def _fit_table(table):
    """A tabulated inflow of :func:`fit` as the native keywords ``table`` (psi, phi) or
    ``heights`` (z, phi)."""
    if not isinstance(table, Mapping) or "phi" not in table or (("psi" in table) == ("z" in table)):
        raise ParameterError("table must be a mapping of columns: 'psi' or 'z', and 'phi'")
    phi = _floats(table["phi"], "table['phi']").ravel().tolist()
    if "psi" in table:
        return {"table": (_floats(table["psi"], "table['psi']").ravel().tolist(), phi)}
    return {"heights": (_floats(table["z"], "table['z']").ravel().tolist(), phi)}


def fit(
    flux: Union[str, Flux],
    free: Sequence[str],
    *,
    profiles=None,
    observables=None,
    phi0: Optional[float] = None,
    psi_a: Optional[float] = None,
    z_a: Optional[float] = None,
    inflow: Optional[Union[str, "os.PathLike[str]"]] = None,
    table: Optional[Mapping[str, object]] = None,
    interpolation: Optional[str] = None,
    velocity: Optional[str] = None,
    sr: Optional[float] = None,
    dr: Optional[float] = None,
    model: Optional[str] = None,
    cells: int = 200,
    delta: Optional[float] = None,
    point_window: float = 0.0,
    intervals: bool = True,
    **parameters: float,
) -> FitResult:
    """Fit flux parameters, S_r, D_r or the inflow to measurements (``segflux fit``).

    Weighted least squares by Levenberg-Marquardt, profile-likelihood intervals.

    Parameters
    ----------
    flux : str, os.PathLike or Flux
        A family name or RON file (its defaults, overridden by ``**parameters``, are the
        starting values) or a :class:`Flux` (its family, starting from its values).
    free : sequence of str or str
        The free names (a list, or one comma-separated string): family parameters,
        ``sr``, ``dr``, ``psi_a``, ``phi0``.
    profiles : str, os.PathLike or mapping, optional
        Concentration data: a CSV file with columns ``xi,psi,phi[,sigma]`` (``psi_lo,psi_hi``
        in place of ``psi`` for bins, or ``x,z,...`` with ``velocity``), or a mapping of
        those column names to arrays, checked as a file is (a NaN is an empty cell: a row
        gives ``psi`` or ``psi_lo,psi_hi``).
    observables : str, os.PathLike or mapping, optional
        Key-point data: a CSV file ``name,value[,sigma]`` or a mapping name -> value or
        name -> (value, sigma), with names such as ``B.xi``, ``C.xi``, ``xi_f`` and
        ratios ``C.xi/B.xi``. Exactly one of ``profiles`` and ``observables``.
    phi0, psi_a : float, optional
        The inflow (homogeneous or graded); the start when it is free.
    z_a : float, optional
        The graded inflow's jump in physical height, mapped by ``velocity`` (4.2).
        Exactly one of ``phi0``, ``psi_a``, ``z_a``, ``inflow`` and ``table``.
    inflow : str or os.PathLike, optional
        A fixed, measured inflow profile from a file, read as ``segflux simulate`` and
        ``segflux track`` read it: RON (``Homogeneous(..)``, ``Graded(..)``, ``Layers([..])``,
        ``Formula("..")``) or a CSV table ``psi,phi`` (or ``z,phi`` with ``velocity``). The
        exact model does not solve it: the model is ``"track"`` by default (``"fv"`` when D_r
        is free or > 0), and ``psi_a``, ``phi0`` cannot be free.
    table : mapping, optional
        A fixed, tabulated inflow: columns ``psi`` (or ``z``, mapped by ``velocity``) and
        ``phi``, ascending from 0 to 1, as a CSV inflow file holds them; as ``inflow``.
    interpolation : {"linear", "constant"}, optional
        How a tabulated inflow (``table``, or a CSV file) is read between its samples
        (default linear).
    velocity : str, optional
        The velocity profile u(z) for physical data, ``z_a`` and a ``z`` inflow table,
        e.g. ``exponential:3.3``.
    sr : float, optional
        S_r (required unless ``sr`` is free; the start when it is).
    dr : float, optional
        D_r (0 unless given; the start when ``dr`` is free).
    model : {"exact", "fv", "track"}, optional
        The forward model: the exact solution (default), finite volumes (default when D_r
        is free or > 0) or front tracking (default with ``inflow`` or ``table`` and no
        diffusion).
    cells : int, default 200
        Cells across the depth for ``model="fv"``.
    delta : float, optional
        The node spacing for ``model="track"`` (default 1/1024).
    point_window : float, default 0
        The half-width in psi of a probe of finite size: a point datum is compared with
        the model's average over it (0: with the model's value at its depth).
    intervals : bool, default True
        Compute the profile-likelihood intervals (the costly part).
    **parameters : float
        Family parameter values (fixed ones, and the starts of free ones).

    Returns
    -------
    FitResult
        Estimates, chi^2, information criteria, warnings and the fitted model.

    Raises
    ------
    ParameterError
        If the set-up is inconsistent: an unknown free name, no sr, not exactly one inflow
        or one kind of data, a model that cannot fit the free names or solve the inflow
        (``model="exact"`` with ``inflow``), a free ``psi_a`` with a fixed inflow, or a bad
        inflow table.
    DataError
        If a data file cannot be read (with ``file``, ``line`` and ``column``) or a mapping
        of data holds bad values (with ``file``, ``row`` and ``column``, the column's name).
    FamilyError
        If the family cannot be read.
    FitError
        If the forward model failed everywhere the optimiser looked.

    Examples
    --------
    Section 6.3 of the paper: xi_B = 0.17 and xi_C = 0.53 with psi_A = 0.374 give gamma
    and S_r exactly (two data, two parameters).

    >>> import segflux
    >>> r = segflux.fit("cubic", ["gamma", "sr"], observables={"B.xi": 0.17, "C.xi": 0.53},
    ...                 psi_a=0.374)
    >>> round(r.best["gamma"], 6), r.dof, r.chi2 < 1e-20
    (0.463122, 0, True)
    """
    settings = {}
    native = flux
    if isinstance(flux, Flux):
        settings.update(flux.parameters)
        native = flux._native
    else:
        native = os.fspath(flux)
    settings.update({k: _scalar(v, k) for k, v in parameters.items()})
    if isinstance(free, str):
        free = [f.strip() for f in free.split(",")]
    free = [str(f) for f in free]
    kw = {}
    for key, data in (("profiles", profiles), ("observables", observables)):
        if data is None:
            continue
        if isinstance(data, (str, os.PathLike)):
            kw[key] = os.fspath(data)
        elif isinstance(data, Mapping) and key == "profiles":
            kw["profiles_columns"] = ("profiles", _columns(data, key))
        elif isinstance(data, Mapping):
            pairs = [isinstance(v, (tuple, list)) for v in data.values()]
            if any(pairs) and not all(pairs):
                raise ParameterError("give sigma for every observable or for none")
            names, values, sigmas = [], [], []
            for n, v in data.items():
                if isinstance(v, (tuple, list)):
                    if len(v) != 2:
                        raise ParameterError(f"observables[{n!r}] must be value or (value, sigma)")
                    values.append(_scalar(v[0], n))
                    sigmas.append(_scalar(v[1], n))
                else:
                    values.append(_scalar(v, n))
                names.append(str(n))
            kw["observables_columns"] = ("observables", names, values, sigmas if any(pairs) else None)
        else:
            raise ParameterError(f"{key} must be a file name or a mapping of columns")
    if inflow is not None:
        kw["inflow"] = os.fspath(inflow)
    if table is not None:
        kw.update(_fit_table(table))
    if interpolation is not None:
        kw["interpolation"] = str(interpolation)
    d = _native.fit_family(
        native,
        settings,
        free,
        phi0=_opt(phi0, "phi0"),
        psi_a=_opt(psi_a, "psi_a"),
        z_a=_opt(z_a, "z_a"),
        velocity=velocity,
        sr=_opt(sr, "sr"),
        dr=_opt(dr, "dr"),
        model=model,
        cells=int(cells),
        delta=_opt(delta, "delta"),
        point_window=_scalar(point_window, "point_window"),
        intervals=bool(intervals),
        **kw,
    )
    params = {
        n: Estimate(v, se, None if iv is None else tuple(iv)) for n, v, se, iv in d.pop("parameters")
    }
    corr = d.pop("correlation")
    d["flux"] = {"family": d["flux"]["family"], "parameters": dict(d["flux"]["parameters"])}
    return FitResult(
        parameters=params,
        correlation=None if corr is None else np.asarray(corr, dtype=np.float64),
        **d,
    )


# Parameter sweeps: the study of `segflux sweep` (segflux_generic::study), on all cores.

import operator as _operator

#: The key points in the order of the paper's figures (the CSV's point columns).
_SWEEP_POINTS = ("A", "B", "C", "D", "E", "F", "G", "H")
#: The case fields with one number each (None where the case has none).
_SWEEP_NUMBERS = ("xi_f", "phi_f", "phi_e")


class Sweep:
    """The cases of a parameter study (:func:`sweep`), as ``segflux sweep --json`` has them.

    :attr:`cases` are the JSON's records, with the same values, except that an infinite
    distance is ``math.inf`` (the JSON's ``"infinity"``); they are made when first asked
    for, from the columns the sweep keeps (about 200 bytes a case). Grid-shaped numpy
    arrays of any column come from :meth:`array` (also ``sweep[name]``), the CSV's columns
    from :meth:`columns`. Sweeps pickle, and two sweeps are equal when their cases are.

    Parameters
    ----------
    flux : dict
        ``{"family": .., "parameters": {..}}``.
    problem : str
        ``homogeneous`` or ``graded``.
    axes : list of dict
        ``{"name": .., "lo": .., "hi": .., "n": ..}`` for each axis.
    coords : mapping of str to array_like
        The values of each axis.
    columns : mapping of str to array_like
        One entry per case, in case order, under every name :meth:`array` takes (a key
        point's coordinates may be left out where no case has the point). Sweeps are made
        by :func:`sweep`; this is for joining the parts of a distributed one.

    Attributes
    ----------
    flux : dict
        ``{"family": .., "parameters": {..}}``: the family and the parameters fixed for
        every case.
    problem : str
        ``homogeneous`` (an inflow phi0, section 5) or ``graded`` (psi_A, section 6).
    axes : list of dict
        ``{"name": .., "lo": .., "hi": .., "n": ..}`` for each axis, in order; the cases
        are their product, the first axis varying slowest.
    coords : dict of str to numpy.ndarray
        The values of each axis (the numbers the cases were solved at).

    Examples
    --------
    >>> import segflux
    >>> s = segflux.sweep("cubic", {"gamma": (0.3, 0.9, 3)}, phi0=0.5, sr=0.5)
    >>> len(s), s.shape, s.problem
    (3, (3,), 'homogeneous')
    >>> s.cases[0]["values"], s.cases[0]["regime"]
    ({'gamma': 0.3}, 'three-shock')
    """

    __slots__ = ("_flux", "_problem", "_axes", "_coords", "_columns", "_cases")

    def __init__(self, flux, problem, axes, coords, columns):
        self._flux = flux
        self._problem = problem
        self._axes = axes
        self._coords = {n: np.asarray(v, dtype=np.float64) for n, v in coords.items()}
        n = int(np.prod([int(a["n"]) for a in axes]))
        cols = {}
        for name in self._names():
            if name in ("regime", "error"):
                col = np.empty(n, dtype=object)
                col[:] = list(columns[name])
            elif name in columns:
                col = np.asarray(columns[name], dtype=np.float64)
            elif "." in name:
                col = np.full(n, np.nan)
            else:
                raise ParameterError(f"the columns of a Sweep lack {name!r}")
            if col.shape != (n,):
                raise ParameterError(f"column {name!r} has {col.size} entries for {n} cases")
            cols[name] = col
        self._columns = cols
        self._cases = None

    def __getstate__(self):
        return (self._flux, self._problem, self._axes, self._coords, self._columns)

    def __setstate__(self, state):
        self._flux, self._problem, self._axes, self._coords, self._columns = state
        self._cases = None

    @property
    def flux(self) -> Dict[str, object]:
        """The family and the parameters fixed for every case, ``{"family", "parameters"}``."""
        return self._flux

    @property
    def problem(self) -> str:
        """``homogeneous`` (an inflow phi0, section 5) or ``graded`` (psi_A, section 6)."""
        return self._problem

    @property
    def axes(self) -> List[Dict[str, object]]:
        """Each axis as ``{"name", "lo", "hi", "n"}``, in order (the first varies slowest)."""
        return self._axes

    @property
    def coords(self) -> Dict[str, np.ndarray]:
        """The values of each axis, by name (the numbers the cases were solved at)."""
        return self._coords

    @property
    def shape(self) -> Tuple[int, ...]:
        """The grid's shape: the number of values of each axis, in axis order."""
        return tuple(int(a["n"]) for a in self.axes)

    @property
    def cases(self) -> List[Dict[str, object]]:
        """One record per case, in case order: the JSON's ``cases``.

        Keys ``values`` (axis name -> value), ``regime``, ``xi_f``, ``phi_f``, ``phi_e``,
        ``points`` (name -> ``{"xi": .., "psi": ..}``) and ``error``: the message when the
        case has no solution (its regime and numbers are then None and its points empty),
        otherwise None.
        """
        if self._cases is None:
            c = self._columns
            axes = [a["name"] for a in self.axes]
            values = np.column_stack([c[a] for a in axes]).tolist() if axes else []
            nums = {k: c[k].tolist() for k in _SWEEP_NUMBERS}
            points = {p: (c[f"{p}.xi"].tolist(), c[f"{p}.psi"].tolist()) for p in _SWEEP_POINTS}
            none = lambda x: None if x != x else x  # noqa: E731  (NaN: no such number)
            out = []
            for i, (regime, error) in enumerate(zip(c["regime"], c["error"])):
                out.append({
                    "values": dict(zip(axes, values[i])),
                    "regime": regime,
                    **{k: none(v[i]) for k, v in nums.items()},
                    "points": {p: {"xi": xi[i], "psi": psi[i]}
                               for p, (xi, psi) in points.items() if psi[i] == psi[i]},
                    "error": error,
                })
            self._cases = out
        return self._cases

    def __len__(self) -> int:
        return len(self._columns["regime"])

    def __eq__(self, other) -> bool:
        if not isinstance(other, Sweep):
            return NotImplemented
        if (self.flux, self.problem, self.axes) != (other.flux, other.problem, other.axes):
            return False
        return all(
            list(a) == list(other._columns[n]) if a.dtype == object
            else np.array_equal(a, other._columns[n], equal_nan=True)
            for n, a in self._columns.items())

    __hash__ = None

    def __repr__(self) -> str:
        solved = sum(e is None for e in self._columns["error"])
        grid = " x ".join(f"{a['name']} ({a['n']})" for a in self.axes)
        return f"segflux.Sweep({self.problem} over {grid}: {len(self)} cases, {solved} solved)"

    def __getitem__(self, name: str) -> np.ndarray:
        return self.array(name)

    def _names(self) -> List[str]:
        """Every column name :meth:`array` takes."""
        points = [f"{p}.{c}" for p in _SWEEP_POINTS for c in ("xi", "psi")]
        return [a["name"] for a in self.axes] + ["regime", *_SWEEP_NUMBERS, *points, "error"]

    def array(self, name: str) -> np.ndarray:
        """One column of the cases as an array of the grid's shape (:attr:`shape`).

        Parameters
        ----------
        name : str
            An axis name (the case's value on it), ``regime`` or ``error`` (object arrays
            of str or None), ``xi_f``, ``phi_f``, ``phi_e``, or a key point's coordinate
            ``A.xi``, ``A.psi``, ... ``H.psi`` (float arrays, NaN where the case has no such
            number or did not solve).

        Returns
        -------
        numpy.ndarray
            Indexed by the axes in order: ``array(name)[i, j]`` is the case at the i-th
            value of the first axis and the j-th of the second (a copy).

        Raises
        ------
        KeyError
            If ``name`` is not one of those.

        Examples
        --------
        >>> import segflux
        >>> s = segflux.sweep("cubic", {"gamma": (0.2, 0.9, 3), "psi_a": (0.3, 0.7, 2)}, sr=0.5)
        >>> s["xi_f"].shape, s["gamma"][:, 0].tolist()
        ((3, 2), [0.2, 0.55, 0.9])
        >>> s["regime"][2, 1]
        'non-convex-semi-shock'
        """
        if name not in self._columns:
            raise KeyError(f"{name!r} is not a column of this sweep: {', '.join(self._names())}")
        return self._columns[name].reshape(self.shape).copy()

    def columns(self) -> Dict[str, np.ndarray]:
        """The CSV of ``segflux sweep --csv`` as 1-D arrays, one per column, in its order.

        The axes, ``regime``, ``xi_f``, ``phi_f``, ``phi_e``, ``NAME.xi`` and ``NAME.psi``
        for the key points that occur in any case, and ``error``; one entry per case, in
        case order (the values and missing-value conventions of :meth:`array`). A
        ``pandas.DataFrame(sweep.columns())`` is the CSV's table.

        Returns
        -------
        dict of str to numpy.ndarray
            Column name -> values (copies).

        Examples
        --------
        >>> import segflux
        >>> s = segflux.sweep("cubic", {"gamma": (0.3, 0.9, 3)}, phi0=0.5, sr=0.5)
        >>> list(s.columns())[:6]
        ['gamma', 'regime', 'xi_f', 'phi_f', 'phi_e', 'A.xi']
        """
        c = self._columns
        present = [p for p in _SWEEP_POINTS if not np.isnan(c[f"{p}.psi"]).all()]
        names = [a["name"] for a in self.axes] + ["regime", *_SWEEP_NUMBERS]
        names += [f"{p}.{x}" for p in present for x in ("xi", "psi")] + ["error"]
        return {n: c[n].copy() for n in names}

    def to_xarray(self):
        """The sweep as an ``xarray.Dataset`` on the grid (xarray is an optional dependency).

        One dimension per axis, with its values as coordinates; data variables ``regime``,
        ``xi_f``, ``phi_f``, ``phi_e``, the present key points' ``NAME.xi`` and
        ``NAME.psi`` and ``error``, each of the grid's shape (:meth:`array`).

        Returns
        -------
        xarray.Dataset
            With the flux, its fixed parameters and the problem as attributes.

        Raises
        ------
        ImportError
            If xarray is not installed.

        Examples
        --------
        >>> import segflux
        >>> s = segflux.sweep("cubic", {"gamma": (0.3, 0.9, 3)}, phi0=0.5, sr=0.5)
        >>> ds = s.to_xarray()  # doctest: +SKIP
        >>> ds["xi_f"].sel(gamma=0.9)  # doctest: +SKIP
        """
        xr = _xarray()
        dims = [a["name"] for a in self.axes]
        data = {n: (dims, v.reshape(self.shape))
                for n, v in self.columns().items() if n not in dims}
        attrs = {"family": self.flux["family"], "problem": self.problem,
                 "segflux_version": __version__}
        attrs.update({f"parameter_{k}": v for k, v in self.flux["parameters"].items()})
        return xr.Dataset(data, coords={n: self.coords[n] for n in dims}, attrs=attrs)


def _grid_axis(name, spec) -> str:
    """One axis of :func:`sweep`'s grid as the library reads it, ``NAME=LO:HI:N``."""
    if isinstance(spec, str):
        return f"{name}={spec}"
    try:
        lo, hi, n = spec
    except (TypeError, ValueError):
        raise ParameterError(
            f"grid[{name!r}] = {spec!r}: expected (lo, hi, n), n values from lo to hi inclusive"
        ) from None
    try:
        lo, hi = float(lo), float(hi)
    except (TypeError, ValueError):
        raise ParameterError(f"grid[{name!r}]: lo and hi must be numbers, not {spec!r}") from None
    if isinstance(n, float) and n.is_integer():
        n = int(n)
    try:
        n = _operator.index(n)
    except TypeError:
        raise ParameterError(f"grid[{name!r}]: n = {n!r} is not a count of values") from None
    # repr round-trips a float exactly; the library reads it back (nan and inf it refuses).
    return f"{name}={lo!r}:{hi!r}:{n}"


def sweep(
    flux: Union[str, "os.PathLike[str]", Flux],
    grid,
    *,
    sr: Optional[float] = None,
    phi0: Optional[float] = None,
    psi_a: Optional[float] = None,
    threads: Optional[int] = None,
    progress=None,
    **parameters: float,
) -> Sweep:
    """Solve the exact problem over a grid of flux parameters, inflows and S_r (``segflux sweep``).

    Every case is the homogeneous (section 5) or graded (section 6) solve of a single
    :meth:`Flux.homogeneous` or :meth:`Flux.graded`, made by the library that ``segflux
    sweep`` runs, on ``threads`` threads (all cores by default) with the GIL released. A
    case that cannot be solved keeps its error and the others go on. Ctrl-C stops a sweep
    (``KeyboardInterrupt``), as does a ``progress`` callback that raises.

    Parameters
    ----------
    flux : str, os.PathLike or Flux
        A family name or RON file, or a :class:`Flux` (its family, its parameter values
        fixed for every case except those an axis varies).
    grid : mapping or sequence of str
        The axes, in order (the first varies slowest): a mapping ``name -> (lo, hi, n)``,
        n values from lo to hi inclusive, evenly spaced, or a sequence of ``"NAME=LO:HI:N"``
        as ``--grid`` takes them. A name is a family parameter, ``sr``, ``phi0`` or
        ``psi_a``.
    sr : float, optional
        S_r > 0 for every case (or an axis ``sr``).
    phi0 : float, optional
        A homogeneous inflow phi0 for every case (or an axis ``phi0``).
    psi_a : float, optional
        A normally graded inflow psi_A for every case (or an axis ``psi_a``). Exactly one
        of phi0 and psi_a, given or an axis.
    threads : int, optional
        Threads to solve on (default: every core, as the command line).
    progress : callable, optional
        Called as ``progress(done, total)`` (case counts) about ten times a second while the
        sweep runs and once at its end, on the calling thread.
    **parameters : float
        Family parameters fixed for every case (``--set``).

    Returns
    -------
    Sweep
        The cases, with the JSON's field names, and numpy arrays of them.

    Raises
    ------
    ParameterError
        If the grid has no axis, an axis is not ``(lo, hi, n)`` with finite ends and
        1 <= n, a name is not a parameter of the family, ``sr``, ``phi0`` or ``psi_a``, a
        value is given twice (fixed and an axis), S_r or the inflow is missing, both
        inflows are given, the grid has more than 10^6 cases, or ``threads`` < 1.
    FamilyError
        If the family cannot be read.
    TypeError
        If ``progress`` is not callable.

    Examples
    --------
    A regime map like figure 11 of the paper: the graded problem over gamma and psi_A.

    >>> import segflux
    >>> s = segflux.sweep("cubic", {"gamma": (0, 1, 11), "psi_a": (0.05, 0.95, 10)}, sr=0.5)
    >>> s.shape, sorted(set(s["regime"].ravel()))
    ((11, 10), ['convex', 'non-convex', 'non-convex-pinched', 'non-convex-semi-shock'])
    >>> s.cases[-1]["values"], s.cases[-1]["regime"]
    ({'gamma': 1.0, 'psi_a': 0.95}, 'non-convex-semi-shock')
    """
    if isinstance(grid, Mapping):
        axes = [_grid_axis(str(n), spec) for n, spec in grid.items()]
    elif isinstance(grid, str):
        axes = [grid]
    else:
        axes = [str(g) for g in grid]
    if not axes:
        raise ParameterError(
            "grid has no axis: a sweep needs at least one, e.g. {'gamma': (0, 1, 11)}")
    names = [a.partition("=")[0].strip() for a in axes]
    settings: Dict[str, float] = {}
    if isinstance(flux, Flux):
        settings.update({k: v for k, v in flux.parameters.items() if k not in names})
        native = flux._native
    else:
        native = os.fspath(flux)
    settings.update({k: _scalar(v, k) for k, v in parameters.items()})
    for key, value in (("phi0", phi0), ("psi_a", psi_a)):
        if value is not None:
            settings[key] = _scalar(value, key)
    if threads is not None:
        try:
            threads = _operator.index(threads)
        except TypeError:
            raise ParameterError(f"threads = {threads!r} is not a count of threads") from None
        if threads < 1:
            raise ParameterError(f"threads = {threads}: a sweep needs at least 1 thread")
    if progress is not None and not callable(progress):
        raise TypeError(f"progress must be callable as progress(done, total), not {progress!r}")
    d = _native.sweep_study(native, settings, axes, _opt(sr, "sr"), threads, progress)
    return Sweep(
        flux={"family": d["family"], "parameters": dict(d["parameters"])},
        problem=d["problem"],
        axes=[{"name": n, "lo": lo, "hi": hi, "n": k} for n, lo, hi, k, _ in d["axes"]],
        coords={n: v for n, _, _, _, v in d["axes"]},
        columns=d["columns"],
    )


__all__ += ["Sweep", "sweep"]
