from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

State = tuple[ArrayLike, ArrayLike, ArrayLike, ArrayLike]
StateOut = tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]

class BaselineUpdateResult:
    @property
    def status(self) -> str: ...
    @property
    def nis(self) -> float: ...
    @property
    def residual(self) -> NDArray[np.float64]: ...
    @property
    def gated(self) -> bool: ...
    def __getitem__(self, key: str) -> Any: ...

class _Baseline:
    """The constructor and methods shared by Ekf and Iekf (not a runtime class)."""

    def __init__(
        self,
        body: Any,
        field: Any,
        spin_rate: float,
        Q: ArrayLike,
        R: ArrayLike,
        x0: State,
        P0: ArrayLike,
        measurement: str = "pose",
        alpha: float | ArrayLike = 1e-3,
        method: str = "rkmk4",
        substeps: int = 1,
        gate: float | None = None,
        bias: ArrayLike | None = None,
        t0: float = 0.0,
    ) -> None: ...
    def predict(self, u: ArrayLike, dt: float) -> str: ...
    def update(self, z: ArrayLike) -> BaselineUpdateResult: ...
    def measure(self, state: State) -> NDArray[np.float64]: ...
    def nees(self, true_state: State) -> float: ...
    def jacobians(self, u: ArrayLike, dt: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
    @property
    def t(self) -> float: ...
    @property
    def state(self) -> StateOut: ...
    @property
    def P(self) -> NDArray[np.float64]: ...
    @property
    def measurement(self) -> str: ...
    @property
    def method(self) -> str: ...
    @property
    def substeps(self) -> int: ...
    @property
    def gate(self) -> float | None: ...

class Ekf(_Baseline):
    """The Lie-group EKF; P in the coordinates [Theta, rho, omega, v]."""

class Iekf(_Baseline):
    """The invariant EKF; P, nees and jacobians in the coordinates [Theta, rho, d_omega, nu]."""
