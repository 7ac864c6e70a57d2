"""Guidance: hover and orbit references for the tracking controller (docs/design.md section 7).

A reference holds, in SI and in the inertial frame N: ``R`` the reference attitude (S_ref to N), ``r``, ``v``,
``a`` the reference position, inertial velocity and acceleration, and ``omega``, ``omega_dot`` the reference
body rate and its derivative (in S_ref). Attitude references are constant, from a rotation vector (Eq. 5, 8)
or from Euler angles (rad) with a stated sequence (scipy's convention: lower case extrinsic, upper case
intrinsic).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _core

_c = _core.control

__all__ = ["Reference", "Hover", "Orbit", "rotation_from_rotvec", "rotation_from_euler"]


def rotation_from_rotvec(rotvec: Any) -> np.ndarray:
    """R = exp(Theta^) for the rotation vector Theta = angle * axis (rad, Eq. 5 and 8)."""
    return _c.rotation_from_rotvec(rotvec)


def rotation_from_euler(angles: Any, sequence: str = "xyz") -> np.ndarray:
    """Rotation from Euler angles (rad): ``"xyz"`` extrinsic (R = Rz Ry Rx), ``"XYZ"`` intrinsic."""
    return _c.rotation_from_euler(angles, sequence)


def _attitude(attitude_rotvec: Any, attitude_euler: Any, euler_sequence: str) -> np.ndarray | None:
    if attitude_rotvec is not None and attitude_euler is not None:
        raise ValueError("give at most one of 'attitude_rotvec' and 'attitude_euler'")
    if attitude_rotvec is not None:
        return rotation_from_rotvec(attitude_rotvec)
    if attitude_euler is not None:
        return rotation_from_euler(attitude_euler, euler_sequence)
    return None


@dataclass
class Reference:
    """A reference state (R, r, v, a, omega, omega_dot); arrays, possibly batched over leading axes."""

    R: np.ndarray
    r: np.ndarray
    v: np.ndarray
    a: np.ndarray = field(default_factory=lambda: np.zeros(3))
    omega: np.ndarray = field(default_factory=lambda: np.zeros(3))
    omega_dot: np.ndarray = field(default_factory=lambda: np.zeros(3))

    @classmethod
    def from_dict(cls, d: dict) -> Reference:
        return cls(**{k: np.asarray(d[k]) for k in ("R", "r", "v", "a", "omega", "omega_dot") if k in d})


def _position(state: Any) -> Any:
    if state is None:
        raise TypeError("argument 'state' must be a state (R, r, omega, v) or a position r")
    if hasattr(state, "r"):
        return state.r
    if isinstance(state, (tuple, list)) and len(state) == 4:
        return state[1]
    return state


class Hover:
    """Hover over a point fixed in the spinning body frame B (``frame="body"``) or in N (``"inertial"``).

    A body-fixed point moves in N: r = R_NB(t) p_B, v = w_b x r, a = w_b x (w_b x r), w_b = spin_rate e_z.
    """

    def __init__(
        self,
        point: Any,
        frame: str = "body",
        spin_rate: float = 0.0,
        attitude_rotvec: Any = None,
        attitude_euler: Any = None,
        euler_sequence: str = "xyz",
    ) -> None:
        self._h = _c.Hover(
            point, frame, float(spin_rate), _attitude(attitude_rotvec, attitude_euler, euler_sequence)
        )

    def reference(self, t: Any, state: Any = None) -> Reference:
        """The reference at time(s) t (the state is not needed for hovering)."""
        return Reference.from_dict(self._h.reference(t))


class Orbit:
    """A Keplerian reference orbit (a, e, i, RAAN, argp, M0; rad, m) about ``mu``.

    The reference is the orbit's point closest to the spacecraft: the closest of ``samples`` sampled points
    (``mode="sampled"``, the paper's logic) or the closest point of the ellipse (``"continuous"``), with its
    velocity and acceleration -mu r/|r|^3."""

    def __init__(
        self,
        mu: float,
        a: float,
        e: float,
        i: float,
        raan: float = 0.0,
        argp: float = 0.0,
        m0: float = 0.0,
        samples: int = 3600,
        mode: str = "sampled",
        attitude_rotvec: Any = None,
        attitude_euler: Any = None,
        euler_sequence: str = "xyz",
    ) -> None:
        if isinstance(samples, bool) or int(samples) != samples:
            raise ValueError("argument 'samples' must be an integer >= 3")
        self._o = _c.Orbit(
            float(mu),
            float(a),
            float(e),
            float(i),
            float(raan),
            float(argp),
            float(m0),
            int(samples),
            mode,
            _attitude(attitude_rotvec, attitude_euler, euler_sequence),
        )

    def reference(self, t: float, state: Any) -> Reference:
        """The reference for the state (R, r, omega, v) or position(s) r (..., 3) at time t."""
        return Reference.from_dict(self._o.reference(float(t), _position(state)))

    def distance(self, r: Any) -> np.ndarray:
        """Distance from position(s) r (..., 3) to the orbit, m."""
        return self._o.distance(r)

    def state_at_time(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(r, v) in N at time t from the mean anomaly m0."""
        return self._o.state_at_time(float(t))

    @property
    def period(self) -> float:
        return float(self._o.period)
