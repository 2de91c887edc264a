from dataclasses import dataclass
import os
from typing import Any, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
# A float for scalar arguments, an array of their broadcast shape otherwise.
FloatOrArray = Union[float, npt.NDArray[np.float64]]

__version__: str

class SegfluxError(Exception): ...
class FluxError(SegfluxError, ValueError): ...
class NotCoveredError(SegfluxError, ValueError):
    psi_a_min: Optional[float]
class ParameterError(SegfluxError, ValueError): ...
class FamilyError(SegfluxError, ValueError): ...
class NumericalError(SegfluxError, RuntimeError): ...
class SimulationError(SegfluxError, RuntimeError): ...
class TrackingError(SegfluxError, RuntimeError):
    what: str
    count: int
    limit: int
    xi: float
class DataError(SegfluxError, ValueError):
    file: str
    line: int
    column: int
class FitError(SegfluxError, RuntimeError): ...

@dataclass(frozen=True)
class Analysis:
    scale: float
    phi_max: float
    f_max: float
    convex: bool
    inflections: Tuple[float, ...]
    phi_inf: Optional[float]
    phi_c: Optional[float]
    phi_d: Optional[float]

@dataclass(frozen=True, eq=False)
class Profile:
    xi: float
    psi: npt.NDArray[np.float64]
    phi: npt.NDArray[np.float64]
    psi_lo: npt.NDArray[np.float64]
    psi_hi: npt.NDArray[np.float64]
    kind: str
    def __iter__(self) -> Iterator[npt.NDArray[np.float64]]: ...
    def to_xarray(self) -> Any: ...

@dataclass(frozen=True)
class Wave:
    name: str
    kind: str
    xi: npt.NDArray[np.float64]
    psi: npt.NDArray[np.float64]

class Flux:
    @staticmethod
    def family(name: str, **parameters: float) -> Flux: ...
    @staticmethod
    def load(path: str, **parameters: float) -> Flux: ...
    @staticmethod
    def from_formula(
        formula: str, normalise: bool = True, name: str = "formula", **parameters: float
    ) -> Flux: ...
    @property
    def name(self) -> str: ...
    @property
    def family_name(self) -> str: ...
    @property
    def parameters(self) -> Dict[str, float]: ...
    def analyse(self) -> Analysis: ...
    def f(self, phi: ArrayLike, derivative: int = 0) -> FloatOrArray: ...
    def image_point(self, phi: ArrayLike) -> Union[None, float, npt.NDArray[np.float64]]: ...
    def homogeneous(self, phi0: float, sr: float) -> Solution: ...
    def graded(self, psi_a: float, sr: float) -> Solution: ...
    def riemann(self, left: float, right: float, sr: float) -> Riemann: ...
    def track(
        self,
        sr: float,
        delta: float,
        xi_end: float,
        phi0: Optional[float] = None,
        psi_a: Optional[float] = None,
        layers: Optional[Sequence[Tuple[float, float]]] = None,
        formula: Optional[str] = None,
        inflow: Optional[Union[str, os.PathLike[str]]] = None,
        cap: int = 10_000_000,
    ) -> Track: ...

class Solution:
    @property
    def flux(self) -> Flux: ...
    @property
    def regime(self) -> str: ...
    @property
    def problem(self) -> str: ...
    @property
    def points(self) -> Dict[str, Tuple[float, float]]: ...
    @property
    def quantities(self) -> Dict[str, Optional[float]]: ...
    def phi(self, xi: ArrayLike, psi: ArrayLike) -> FloatOrArray: ...
    def profile(self, xi: float, n: int = 101) -> Profile: ...
    def mass(self, xi: ArrayLike) -> FloatOrArray: ...
    def xi_extent(self) -> float: ...
    def waves(self) -> List[Wave]: ...
    def to_xarray(
        self,
        xi: Optional[ArrayLike] = None,
        psi: Optional[ArrayLike] = None,
        *,
        nx: int = 200,
        npsi: int = 100,
    ) -> Any: ...

@dataclass(frozen=True)
class Simulation:
    psi: npt.NDArray[np.float64]
    phi: npt.NDArray[np.float64]
    steps: int
    mass: float
    mass_inflow: float
    mass_drift: float
    march_phi_min: float
    march_phi_max: float
    xi: float
    psi_edges: npt.NDArray[np.float64]
    @property
    def profile(self) -> Profile: ...
    def to_xarray(self) -> Any: ...

def simulate(
    flux: Flux,
    sr: float,
    cells: int,
    xi_end: float,
    phi0: Optional[float] = None,
    psi_a: Optional[float] = None,
    dr: float = 0.0,
    order: int = 2,
) -> Simulation: ...

@dataclass(frozen=True)
class RiemannWave:
    kind: str
    below: float
    above: float
    speed_lo: float
    speed_hi: float
    speed: Optional[float]
    tangent: Optional[str]

class Riemann:
    @property
    def flux(self) -> Flux: ...
    @property
    def left(self) -> float: ...
    @property
    def right(self) -> float: ...
    @property
    def sr(self) -> float: ...
    @property
    def waves(self) -> List[RiemannWave]: ...
    def phi(self, xi: ArrayLike, psi: ArrayLike) -> FloatOrArray: ...

@dataclass(frozen=True)
class Fronts:
    xi0: npt.NDArray[np.float64]
    psi0: npt.NDArray[np.float64]
    xi1: npt.NDArray[np.float64]
    psi1: npt.NDArray[np.float64]
    speed: npt.NDArray[np.float64]
    below: npt.NDArray[np.float64]
    above: npt.NDArray[np.float64]
    kind: List[str]
    group: npt.NDArray[np.int64]
    created_by: npt.NDArray[np.int64]
    ended_by: npt.NDArray[np.int64]
    def __len__(self) -> int: ...

@dataclass(frozen=True)
class Groups:
    kind: List[str]
    fronts: npt.NDArray[np.int64]
    counts: Dict[str, int]
    def __len__(self) -> int: ...

class Track:
    @property
    def flux(self) -> Flux: ...
    @property
    def sr(self) -> float: ...
    @property
    def delta(self) -> float: ...
    @property
    def nodes(self) -> int: ...
    @property
    def xi_end(self) -> float: ...
    @property
    def interactions(self) -> int: ...
    @property
    def mass_drift(self) -> float: ...
    @property
    def mass_inflow(self) -> float: ...
    @property
    def fronts_at_end(self) -> int: ...
    @property
    def groups(self) -> Groups: ...
    @property
    def fronts(self) -> Fronts: ...
    @property
    def events(self) -> Dict[str, npt.NDArray[np.generic]]: ...
    def phi(self, xi: ArrayLike, psi: ArrayLike) -> FloatOrArray: ...
    def profile(self, xi: float) -> Profile: ...
    def cell_averages(self, xi: float, edges: ArrayLike) -> npt.NDArray[np.float64]: ...
    def mass(self, xi: ArrayLike) -> FloatOrArray: ...
    def fronts_csv(self) -> str: ...
    def to_xarray(
        self,
        xi: Optional[ArrayLike] = None,
        psi: Optional[ArrayLike] = None,
        *,
        nx: int = 200,
        npsi: int = 100,
    ) -> Any: ...

def track(
    flux: Flux,
    sr: float,
    delta: float,
    xi_end: float,
    phi0: Optional[float] = None,
    psi_a: Optional[float] = None,
    layers: Optional[Sequence[Tuple[float, float]]] = None,
    formula: Optional[str] = None,
    inflow: Optional[Union[str, os.PathLike[str]]] = None,
    cap: int = 10_000_000,
) -> Track: ...

@dataclass(frozen=True)
class Estimate:
    value: float
    stderr: Optional[float]
    interval: Optional[Tuple[float, float]]

@dataclass(frozen=True)
class FitResult:
    flux: Dict[str, object]
    model: str
    parameters: Dict[str, Estimate]
    values: Dict[str, float]
    correlation: Optional[npt.NDArray[np.float64]]
    chi2: float
    dof: int
    reduced_chi2: Optional[float]
    regime: Optional[str]
    warnings: List[str]
    aic: Optional[float]
    bic: Optional[float]
    n_data: int
    sigma: str
    fitted: npt.NDArray[np.float64]
    @property
    def best(self) -> Dict[str, float]: ...

def fit(
    flux: Union[str, Flux],
    free: Union[str, Sequence[str]],
    *,
    profiles: Union[None, str, os.PathLike[str], Mapping[str, ArrayLike]] = None,
    observables: Union[
        None, str, os.PathLike[str], Mapping[str, Union[float, Tuple[float, float]]]
    ] = None,
    phi0: Optional[float] = None,
    psi_a: Optional[float] = None,
    z_a: Optional[float] = None,
    velocity: Optional[str] = None,
    sr: Optional[float] = None,
    dr: Optional[float] = None,
    model: Optional[str] = None,
    cells: int = 200,
    delta: Optional[float] = None,
    point_window: float = 0.005,
    intervals: bool = True,
    **parameters: float,
) -> FitResult: ...
