from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["Reference", "Hover", "Orbit", "rotation_from_rotvec", "rotation_from_euler"]

def rotation_from_rotvec(rotvec: Any) -> np.ndarray: ...
def rotation_from_euler(angles: Any, sequence: str = ...) -> np.ndarray: ...

@dataclass
class Reference:
    R: np.ndarray
    r: np.ndarray
    v: np.ndarray
    a: np.ndarray = ...
    omega: np.ndarray = ...
    omega_dot: np.ndarray = ...
    @classmethod
    def from_dict(cls, d: dict) -> Reference: ...

class Hover:
    def __init__(
        self,
        point: Any,
        frame: str = ...,
        spin_rate: float = ...,
        attitude_rotvec: Any = ...,
        attitude_euler: Any = ...,
        euler_sequence: str = ...,
    ) -> None: ...
    def reference(self, t: Any, state: Any = ...) -> Reference: ...

class Orbit:
    def __init__(
        self,
        mu: float,
        a: float,
        e: float,
        i: float,
        raan: float = ...,
        argp: float = ...,
        m0: float = ...,
        samples: int = ...,
        mode: str = ...,
        attitude_rotvec: Any = ...,
        attitude_euler: Any = ...,
        euler_sequence: str = ...,
    ) -> None: ...
    def reference(self, t: float, state: Any) -> Reference: ...
    def distance(self, r: Any) -> np.ndarray: ...
    def state_at_time(self, t: float) -> tuple[np.ndarray, np.ndarray]: ...
    @property
    def period(self) -> float: ...
