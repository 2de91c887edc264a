from dataclasses import dataclass
from typing import Dict, List, Optional, Tuple

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike

class SegfluxError(Exception): ...
class FluxError(SegfluxError): ...
class NotCoveredError(SegfluxError):
    psi_a_min: Optional[float]
class ParameterError(SegfluxError): ...
class FamilyError(SegfluxError): ...
class NumericalError(SegfluxError): ...
class SimulationError(SegfluxError): ...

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
    def f(self, phi: ArrayLike, derivative: int = 0) -> npt.NDArray[np.float64]: ...
    def image_point(self, phi: float) -> Optional[float]: ...
    def homogeneous(self, phi0: float, sr: float) -> Solution: ...
    def graded(self, psi_a: float, sr: float) -> Solution: ...

class Solution:
    @property
    def regime(self) -> str: ...
    @property
    def problem(self) -> str: ...
    @property
    def points(self) -> Dict[str, Tuple[float, float]]: ...
    @property
    def quantities(self) -> Dict[str, Optional[float]]: ...
    def phi(self, xi: ArrayLike, psi: ArrayLike) -> npt.NDArray[np.float64]: ...
    def profile(
        self, xi: float, n: int = 101
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    def mass(self, xi: float) -> float: ...
    def xi_extent(self) -> float: ...
    def waves(self) -> List[Wave]: ...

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
