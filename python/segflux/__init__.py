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
from dataclasses import dataclass
from typing import Dict, List, Mapping, Optional, Sequence, Tuple, Union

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
    "NotCoveredError",
    "NumericalError",
    "ParameterError",
    "Profile",
    "Riemann",
    "RiemannWave",
    "SegfluxError",
    "SimulationError",
    "Simulation",
    "Solution",
    "Track",
    "TrackingError",
    "Wave",
    "fit",
    "simulate",
    "track",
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


def _flux_attrs(flux: "Flux") -> Dict[str, object]:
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


PROFILE_KINDS = ("samples", "cells", "pieces")


@dataclass(frozen=True, eq=False)
class Profile:
    """A concentration profile phi(psi) at one station xi, the one type that exact solutions,
    front tracking and finite volumes give: entry k says phi = ``phi[k]`` over
    [``psi_lo[k]``, ``psi_hi[k]``], a point for samples, a cell for cell averages, a piece
    for a piecewise-constant profile."""

    xi: float
    """The station."""
    psi: np.ndarray
    """Where each value sits: the sample depth, the cell centre or the piece's midpoint."""
    phi: np.ndarray
    """The concentration: the exact value, the cell average or the piece's constant."""
    psi_lo: np.ndarray
    """The lower end of what each value covers (``psi`` itself for samples)."""
    psi_hi: np.ndarray
    """The upper end of what each value covers (``psi`` itself for samples)."""
    kind: str
    """``samples`` (exact values at points), ``cells`` (finite-volume cell averages) or
    ``pieces`` (the constant pieces of a front-tracked profile)."""

    def __iter__(self):
        # The tuples these methods returned before Profile: (psi, phi) for samples and
        # cells, (psi_lo, psi_hi, phi) for pieces.
        if self.kind == "pieces":
            return iter((self.psi_lo, self.psi_hi, self.phi))
        return iter((self.psi, self.phi))

    def __eq__(self, other) -> bool:
        if not isinstance(other, Profile):
            return NotImplemented
        return (self.xi == other.xi and self.kind == other.kind and all(
            np.array_equal(getattr(self, k), getattr(other, k))
            for k in ("psi", "phi", "psi_lo", "psi_hi")))

    __hash__ = None

    def to_xarray(self):
        """The profile as an ``xarray.DataArray`` ``phi`` over ``psi``, with ``psi_lo`` and
        ``psi_hi`` as coordinates and ``xi``, ``kind`` as attributes (needs xarray)."""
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


def _profile(xi: float, kind: str, psi, phi, lo, hi) -> Profile:
    return Profile(xi=float(xi), psi=psi, phi=phi, psi_lo=lo, psi_hi=hi, kind=kind)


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

    def __reduce__(self):
        # The family's specification and the member's values: rebuilt, the flux evaluates
        # and solves bit for bit as this one (no file is read again).
        return (_flux_from_state, (self._native.state(),))

    def analyse(self) -> Analysis:
        """The analysis of section 3 (computed once, when the flux was made)."""
        d = self._native.analysis()
        d["inflections"] = tuple(d["inflections"])
        return Analysis(**d)

    def f(self, phi, derivative: int = 0):
        """F(phi) (derivative=0), F'(phi) (1) or F''(phi) (2) for phi in [0, 1]; vectorised
        (a scalar gives a float, NaN gives NaN)."""
        if derivative not in (0, 1, 2):
            raise ParameterError(f"derivative = {derivative!r} must be 0, 1 or 2")
        return _evaluate(lambda p: self._native.eval(p, derivative), ("phi",), phi)

    def image_point(self, phi):
        """The image point phi° of phi (3.6). A scalar gives a float, or None where no image
        point exists in [0, 1]; an array gives an array with NaN there. NaN gives NaN."""
        if np.ndim(phi) == 0:
            v = _numbers(phi, "phi")
            if np.isnan(v):
                return float("nan")
            return self._native.image_point(float(v))
        return _evaluate(self._native.image_points, ("phi",), phi)

    def homogeneous(self, phi0: float, sr: float) -> "Solution":
        """The exact solution for homogeneous inflow phi0 (section 5)."""
        phi0, sr = float(phi0), float(sr)
        return Solution(self._native.homogeneous(phi0, sr), self, ("homogeneous", phi0, sr))

    def graded(self, psi_a: float, sr: float) -> "Solution":
        """The exact solution for normally graded inflow with the jump at psi_a (section 6)."""
        psi_a, sr = float(psi_a), float(sr)
        return Solution(self._native.graded(psi_a, sr), self, ("graded", psi_a, sr))

    def riemann(self, left: float, right: float, sr: float) -> "Riemann":
        """The exact (Oleinik-admissible) solution of the Riemann problem of (4.3) on the
        whole psi-line: ``left`` below psi = 0, ``right`` above, for this smooth flux with any
        number of inflections (the CLI's ``segflux riemann``)."""
        args = (_scalar(left, "left"), _scalar(right, "right"), _scalar(sr, "sr"))
        return Riemann(self._native.riemann(*args), self, args)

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
    ) -> "Track":
        """Wave-front tracking (the CLI's ``segflux track``): the exact entropy solution for
        the piecewise-linear interpolant F_delta of this flux on nodes of spacing at most
        ``delta`` in (0, 0.1], from xi = 0 to ``xi_end``. Exactly one inflow: ``phi0``
        (homogeneous), ``psi_a`` (graded), ``layers`` [(top, phi), ...] from the base up
        (the last top is 1), ``formula`` (in ``psi``) or ``inflow`` (a RON file, the format
        of ``simulate --inflow``). A run that needs more than ``cap`` fronts or interactions
        (at most 10**7) raises :class:`TrackingError` with the count reached."""
        if layers is not None:
            try:
                layers = [(_scalar(t, "layer top"), _scalar(v, "layer phi")) for t, v in layers]
            except (TypeError, ValueError):
                raise ParameterError("layers must be a sequence of (top, phi) pairs") from None
        args = (_scalar(sr, "sr"), _scalar(delta, "delta"), _scalar(xi_end, "xi_end"), int(cap))
        native = self._native.track(
            args[0],
            args[1],
            args[2],
            _opt(phi0, "phi0"),
            _opt(psi_a, "psi_a"),
            layers,
            None if formula is None else str(formula),
            None if inflow is None else os.fspath(inflow),
            args[3],
        )
        return Track(native, self, args)


class Solution:
    """An exact solution together with its flux: evaluate it anywhere."""

    __slots__ = ("_native", "_flux", "_args")

    def __init__(self, native: "_native.NativeSolution", flux: Flux, args: tuple):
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
        parallel for large inputs. A scalar pair gives a float; NaN gives NaN."""
        return _evaluate(self._native.phi, ("xi", "psi"), xi, psi)

    def profile(self, xi: float, n: int = 101) -> Profile:
        """The profile at station xi, sampled at n depths uniform in psi (a
        :class:`Profile` of kind ``samples``; it unpacks as ``psi, phi``)."""
        xi = _scalar(xi, "xi")
        psi, phi = self._native.profile(xi, int(n))
        return _profile(xi, "samples", psi, phi, psi, psi)

    def mass(self, xi):
        """The integral of phi over psi in [0, 1] at xi: the same at every station.
        Vectorised in xi."""
        return _evaluate(_each(self._native.mass), ("xi",), xi)

    def xi_extent(self) -> float:
        """A downstream extent that shows the whole structure (1.25 xi_F, or 3 xi_E when F
        is at infinity)."""
        return self._native.xi_extent()

    def waves(self) -> List[Wave]:
        """The shocks, semi-shocks and fan edges with their sampled paths."""
        return [Wave(n, k, x, p) for n, k, x, p in self._native.waves()]

    def to_xarray(self, xi=None, psi=None, *, nx: int = 200, npsi: int = 100):
        """The concentration field as an ``xarray.DataArray`` ``phi`` over (``xi``,
        ``psi``): at the given stations and depths, or on the grid of ``segflux field``
        (nx stations uniform in [0, xi_extent()], npsi depths uniform in [0, 1]), with the
        flux, problem and key points as attributes (needs xarray)."""
        xs = _axis(xi, nx, self.xi_extent() if xi is None else 0.0, "xi")
        ps = _axis(psi, npsi, 1.0, "psi")
        kind, value, sr = self._args
        attrs = {**_flux_attrs(self._flux), "problem": kind,
                 ("phi0" if kind == "homogeneous" else "psi_a"): value, "sr": sr,
                 "regime": self.regime}
        for name, (x, p) in self.points.items():
            attrs[f"{name}_xi"], attrs[f"{name}_psi"] = x, p
        return _field(self.phi, xs, ps, attrs)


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
    xi: float
    """The station of the profile (xi_end)."""
    psi_edges: np.ndarray
    """The cell edges in psi, from 0 to 1 (one more than the cells)."""

    @property
    def profile(self) -> Profile:
        """The profile at xi_end (a :class:`Profile` of kind ``cells``)."""
        e = self.psi_edges
        return _profile(self.xi, "cells", self.psi, self.phi, e[:-1], e[1:])

    def to_xarray(self):
        """The profile at xi_end as an ``xarray.DataArray`` (see :meth:`Profile.to_xarray`),
        with the run's statistics as attributes (needs xarray)."""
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
    dr: float = 0.0,
    order: int = 2,
) -> Simulation:
    """March the segregation equation with the finite-volume solver (the CLI's
    ``simulate``): exactly one of phi0 (homogeneous) or psi_a (graded inflow), diffusive
    remixing D_r = dr."""
    psi, phi, edges, stats = flux._native.simulate(
        float(sr), int(cells), float(xi_end), phi0, psi_a, float(dr), int(order)
    )
    return Simulation(psi=psi, phi=phi, psi_edges=edges, **stats)


@dataclass(frozen=True)
class RiemannWave:
    """One wave of a Riemann solution (the JSON keys of ``segflux riemann``)."""

    kind: str
    """``shock``, ``semi-shock`` or ``fan``."""
    below: float
    """The state on its lower-psi side."""
    above: float
    """The state on its upper-psi side."""
    speed_lo: float
    """Slowest speed d(psi)/d(xi) (the jump's speed for a shock)."""
    speed_hi: float
    """Fastest speed (equal to speed_lo for a jump)."""
    speed: Optional[float]
    """The jump's speed (None for a fan)."""
    tangent: Optional[str]
    """For a semi-shock, the side(s) where the chord is tangent: ``below``, ``above`` or
    ``both``; None otherwise."""


class Riemann:
    """The entropy solution of one Riemann problem, self-similar in psi / xi."""

    __slots__ = ("_native", "_flux", "_args")

    def __init__(self, native: "_native.NativeRiemann", flux: Flux, args: tuple):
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
        return self._native.states()[2]

    @property
    def waves(self) -> List[RiemannWave]:
        """The waves in increasing order of speed; empty when left == right."""
        return [RiemannWave(**w) for w in self._native.waves()]

    def phi(self, xi, psi) -> np.ndarray:
        """phi(xi, psi) for xi >= 0 and any psi (the whole line); xi and psi broadcast.
        At xi = 0 the initial jump; on a jump either side's value may be returned."""
        return _evaluate(self._native.phi, ("xi", "psi"), xi, psi)

    def __repr__(self) -> str:
        kinds = ", ".join(w.kind for w in self.waves)
        return f"segflux.Riemann({self.left} | {self.right}: {kinds or 'no wave'})"


@dataclass(frozen=True)
class Fronts:
    """Every front of a tracked solution as columns (the ``--fronts`` CSV), in order of
    creation. ``len(fronts)`` is the JSON's ``fronts``."""

    xi0: np.ndarray
    psi0: np.ndarray
    xi1: np.ndarray
    """Where it ends (an interaction), capped at xi_end."""
    psi1: np.ndarray
    speed: np.ndarray
    """d(psi)/d(xi) = -S_r [F_delta] / [phi], (4.9)."""
    below: np.ndarray
    above: np.ndarray
    kind: List[str]
    """``step`` (one node interval: a fan's staircase) or ``shock``."""
    group: np.ndarray
    """Index into :attr:`Track.groups`."""
    created_by: np.ndarray
    """Index of the event that created it (see :attr:`Track.events`)."""
    ended_by: np.ndarray
    """Index of the interaction that ended it, -1 if it reaches xi_end."""

    def __len__(self) -> int:
        return len(self.xi0)


@dataclass(frozen=True)
class Groups:
    """The groups of a tracked solution, indexed by :attr:`Fronts.group`."""

    kind: List[str]
    """``centred-fan`` (the steps out of one Riemann problem), ``non-centred-fan`` (steps
    emitted beside one shock lineage) or ``shock`` (one shock through its interactions)."""
    fronts: np.ndarray
    """The number of fronts in each group."""
    counts: Dict[str, int]
    """The JSON's ``groups``: how many groups of each kind (``centred_fan``,
    ``non_centred_fan``, ``shock``)."""

    def __len__(self) -> int:
        return len(self.kind)


class Track:
    """A front-tracked solution: the exact entropy solution for F_delta and the projected
    inflow, with its full history of fronts, events and groups."""

    __slots__ = ("_native", "_summary", "_flux", "_args")

    def __init__(self, native: "_native.NativeTrack", flux: Flux, args: tuple):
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
        return self._summary["sr"]

    @property
    def delta(self) -> float:
        return self._summary["delta"]

    @property
    def nodes(self) -> int:
        """The number of nodes of F_delta."""
        return self._summary["nodes"]

    @property
    def xi_end(self) -> float:
        return self._summary["xi_end"]

    @property
    def interactions(self) -> int:
        """The number of collisions resolved."""
        return self._summary["interactions"]

    @property
    def mass_drift(self) -> float:
        """The largest relative change of the mass from mass_inflow over 17 stations from 0
        to xi_end (the CLI's ``mass_drift``)."""
        return self._summary["mass_drift"]

    @property
    def mass_inflow(self) -> float:
        return self._summary["mass_inflow"]

    @property
    def fronts_at_end(self) -> int:
        return self._summary["fronts_at_end"]

    @property
    def groups(self) -> "Groups":
        """The groups of fronts that approximate one smooth wave each (``len`` is the
        number of groups; ``.counts`` is the JSON's ``groups``)."""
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
        """Every event (initial Riemann problems first, then interactions in xi order) as
        columns ``xi``, ``psi``, ``fronts_in``, ``fronts_out``, ``first_out``."""
        return dict(self._native.events())

    def phi(self, xi, psi) -> np.ndarray:
        """The tracked phi(xi, psi) for 0 <= xi <= xi_end, 0 <= psi <= 1 (on a front, the
        value above it); xi and psi broadcast; same values as the CLI's ``--at``."""
        return _evaluate(self._native.phi, ("xi", "psi"), xi, psi)

    def profile(self, xi: float) -> Profile:
        """The piecewise-constant profile at xi from the base up (a :class:`Profile` of kind
        ``pieces``; it unpacks as ``psi_lo, psi_hi, phi``)."""
        xi = _scalar(xi, "xi")
        lo, hi, phi = self._native.profile(xi)
        return _profile(xi, "pieces", 0.5 * (lo + hi), phi, lo, hi)

    def cell_averages(self, xi: float, edges) -> np.ndarray:
        """Exact averages of the profile at xi over cells with these ascending edges in
        [0, 1] (compare with a finite-volume solution)."""
        e = np.ascontiguousarray(_floats(edges, "edges").ravel())
        return self._native.cell_averages(_scalar(xi, "xi"), e)

    def mass(self, xi):
        """The integral of phi over psi in [0, 1] at xi. Vectorised in xi."""
        return _evaluate(_each(self._native.mass), ("xi",), xi)

    def fronts_csv(self) -> str:
        """The CSV that ``segflux track --fronts FILE`` writes."""
        return self._native.fronts_csv()

    def to_xarray(self, xi=None, psi=None, *, nx: int = 200, npsi: int = 100):
        """The tracked field as an ``xarray.DataArray`` ``phi`` over (``xi``, ``psi``): at
        the given stations and depths, or nx stations uniform in [0, xi_end] and npsi depths
        uniform in [0, 1], with the run's settings as attributes (needs xarray)."""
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


def _flux_from_state(state) -> Flux:
    return Flux(_native.NativeFlux.from_state(state))


def _solution_from_state(flux: Flux, problem: str, value: float, sr: float) -> Solution:
    return getattr(flux, problem)(value, sr)


def _riemann_from_state(flux: Flux, left: float, right: float, sr: float) -> Riemann:
    return flux.riemann(left, right, sr)


def _track_from_state(flux: Flux, key: str, value, sr: float, delta: float, xi_end: float,
                      cap: int) -> Track:
    native = flux._native.track(sr, delta, xi_end, cap=cap, **{key: value})
    return Track(native, flux, (sr, delta, xi_end, cap))


def track(flux: Flux, sr: float, delta: float, xi_end: float, **inflow) -> Track:
    """Front tracking of ``flux``: the same as ``flux.track(sr, delta, xi_end, ...)``."""
    return flux.track(sr, delta, xi_end, **inflow)


@dataclass(frozen=True)
class Estimate:
    """A fitted parameter."""

    value: float
    stderr: Optional[float]
    """The standard error from the Jacobian at the optimum (None when not estimable)."""
    interval: Optional[Tuple[Optional[float], Optional[float]]]
    """The 95 % profile-likelihood interval (None when not computed or not estimable); an
    end is None where the interval is open (the profile likelihood stays within its
    threshold to a bound, across a flat valley or to where the model fails: a warning
    says which)."""


@dataclass(frozen=True)
class FitResult:
    """The result of :func:`fit` (the JSON keys of ``segflux fit``)."""

    flux: Dict[str, object]
    """The fitted member as the JSON's ``flux``: ``{"family": .., "parameters": {..}}``."""
    model: str
    """``exact``, ``fv`` or ``track``."""
    parameters: Dict[str, Estimate]
    """The free parameters, in the order given."""
    values: Dict[str, float]
    """Every parameter at the optimum, free and fixed."""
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
    """``given`` (in the data) or ``estimated`` (from the residuals)."""
    fitted: np.ndarray
    """The model at the data, in data order."""

    @property
    def best(self) -> Dict[str, float]:
        """The best values of the free parameters."""
        return {k: e.value for k, e in self.parameters.items()}


def _csv(columns: Mapping[str, object], kind: str) -> str:
    """A table of equal-length columns as CSV text (numbers written to round-trip)."""
    names = list(columns)
    cols = []
    for n in names:
        a = _floats(columns[n], f"{kind}[{n!r}]").ravel()
        cols.append(a)
    if len({len(c) for c in cols}) > 1:
        raise ParameterError(f"the columns of {kind} differ in length")
    rows = [",".join(names)]
    rows += [",".join(repr(float(c[i])) for c in cols) for i in range(len(cols[0]) if cols else 0)]
    return "\n".join(rows) + "\n"


def fit(
    flux: Union[str, Flux],
    free: Sequence[str],
    *,
    profiles=None,
    observables=None,
    phi0: Optional[float] = None,
    psi_a: Optional[float] = None,
    z_a: Optional[float] = None,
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
    """Fit the ``free`` parameters (family parameters, ``sr``, ``dr``, ``psi_a``, ``phi0``)
    to measurements, as ``segflux fit`` does.

    ``flux`` is a family name or RON file (its defaults, overridden by keyword parameters,
    are the starting values) or a :class:`Flux` (its family, starting from its values).
    The data: ``profiles``, a CSV file (columns ``xi,psi,phi[,sigma]``, ``psi_lo,psi_hi`` for
    bins, or ``x,z,...`` with ``velocity``) or a mapping of those column names to arrays;
    or ``observables``, a CSV file (``name,value[,sigma]``) or a mapping name -> value or
    name -> (value, sigma), with names such as ``B.xi``, ``C.xi``, ``xi_f``, ``C.xi/B.xi``.
    The inflow: exactly one of ``phi0``, ``psi_a`` or ``z_a`` (with ``velocity``). ``model``
    ``exact`` (default), ``fv`` (default when D_r is free or > 0; ``cells`` across the
    depth) or ``track`` (front tracking with node spacing ``delta``, default 1/1024)."""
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
            kw["profiles_text"] = ("profiles (arrays; line = row + 2)", _csv(data, key))
        elif isinstance(data, Mapping):
            rows = ["name,value,sigma"] if any(
                isinstance(v, (tuple, list)) for v in data.values()
            ) else ["name,value"]
            for n, v in data.items():
                if isinstance(v, (tuple, list)):
                    if len(v) != 2:
                        raise ParameterError(f"observables[{n!r}] must be value or (value, sigma)")
                    rows.append(f"{n},{_scalar(v[0], n)!r},{_scalar(v[1], n)!r}")
                elif len(rows[0].split(",")) == 3:
                    raise ParameterError("give sigma for every observable or for none")
                else:
                    rows.append(f"{n},{_scalar(v, n)!r}")
            kw["observables_text"] = ("observables (mapping; line = entry + 2)", "\n".join(rows) + "\n")
        else:
            raise ParameterError(f"{key} must be a file name or a mapping of columns")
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
