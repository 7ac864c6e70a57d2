"""Type stub of tse3gnc.gravity (docs/design.md section 4). Shapes in the comments; '...' is any batch."""

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

class _Field:
    @property
    def mu(self) -> float: ...  # GM [m^3/s^2]
    def potential(self, x: ArrayLike) -> Any: ...  # (3,) -> float, (..., 3) -> (...)
    def acceleration(self, x: ArrayLike) -> NDArray[np.float64]: ...  # (..., 3) -> (..., 3)
    def hessian(self, x: ArrayLike) -> NDArray[np.float64]: ...  # (..., 3) -> (..., 3, 3)
    def inside(self, x: ArrayLike) -> Any: ...  # (3,) -> bool, (..., 3) -> (...) bool

class PointMass(_Field):
    def __init__(self, mu: float) -> None: ...

class Degree2(_Field):
    def __init__(self, mu: float, c20: float, c22: float, r_ref: float) -> None: ...
    @staticmethod
    def from_ellipsoid(mu: float, a: float, b: float, c: float) -> Degree2: ...
    @property
    def c20(self) -> float: ...
    @property
    def c22(self) -> float: ...
    @property
    def r_ref(self) -> float: ...  # [m]

class ExactEllipsoid(_Field):
    def __init__(self, mu: float, a: float, b: float, c: float) -> None: ...
    @property
    def a(self) -> float: ...
    @property
    def b(self) -> float: ...
    @property
    def c(self) -> float: ...

def ellipsoid_coefficients(
    a: float, b: float, c: float
) -> tuple[float, float, float]: ...  # (c20, c22, r_ref)
def rigid_body_wrench(
    field: Any, R: ArrayLike, r: ArrayLike, m: float, J: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...  # R (..., 3, 3), r (..., 3) -> M_S, F_S (..., 3)
def point_acceleration(
    field: Any, r: ArrayLike, spin_rate: float = 0.0, t: float = 0.0
) -> NDArray[np.float64]: ...  # (..., 3) in N -> (..., 3) in N

from .gravity_hifi import Polyhedron as Polyhedron  # noqa: E402
from .gravity_hifi import SphericalHarmonics as SphericalHarmonics  # noqa: E402
from .gravity_hifi import SrpCannonball as SrpCannonball  # noqa: E402
from .gravity_hifi import SrpPlates as SrpPlates  # noqa: E402
