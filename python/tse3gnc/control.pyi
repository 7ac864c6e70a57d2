from typing import Any

import numpy as np

__all__ = ["TrackingController", "morse"]

def morse(eps_R: Any, a: Any = ...) -> tuple[float, np.ndarray]: ...

class TrackingController:
    def __init__(
        self,
        mass: float,
        inertia: Any,
        k1: tuple[float, float] = ...,
        k2: tuple[float, float] = ...,
        kappa: float = ...,
        a: tuple[float, float, float] = ...,
        frame: str = ...,
        gravity_compensation: bool = ...,
        feedforward: bool = ...,
        max_force: float | None = ...,
        max_torque: float | None = ...,
        saturation: str = ...,
    ) -> None: ...
    def wrench(self, state: Any, reference: Any, gravity_wrench: Any = ...) -> np.ndarray: ...
    def errors(self, state: Any, reference: Any) -> dict[str, Any]: ...
    def lyapunov(self, state: Any, reference: Any) -> np.ndarray: ...
