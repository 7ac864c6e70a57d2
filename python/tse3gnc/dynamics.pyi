"""Type stub of tse3gnc.dynamics (Eq. 11-14, docs/design.md sections 3-4)."""

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

class RigidBody:
    def __init__(self, mass: float, inertia: ArrayLike) -> None: ...  # inertia (3, 3) or (3,)
    @property
    def mass(self) -> float: ...
    @property
    def inertia(self) -> NDArray[np.float64]: ...  # (3, 3)

@dataclass(frozen=True)
class Trajectory:
    t: NDArray[np.float64]  # (n,)
    R: NDArray[np.float64]  # (n, 3, 3)
    r: NDArray[np.float64]  # (n, 3)
    omega: NDArray[np.float64]  # (n, 3)
    v: NDArray[np.float64]  # (n, 3)
    def __getitem__(self, key: str) -> NDArray[np.float64]: ...
    def keys(self) -> tuple[str, ...]: ...

def twist_rate(body: RigidBody, V: ArrayLike, u: ArrayLike) -> NDArray[np.float64]: ...  # (6,), (6,) -> (6,)
def propagate(
    body: RigidBody,
    field: Any,
    spin_rate: float,
    R0: ArrayLike,
    r0: ArrayLike,
    omega0: ArrayLike,
    v0: ArrayLike,
    dt: float,
    steps: int,
    method: str = "lgvi",
    wrench: ArrayLike | None = None,
    substeps: int = 1,
    t0: float = 0.0,
) -> Trajectory: ...
