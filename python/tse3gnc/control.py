"""Geometric tracking control on TSE(3) (paper Eq. 51-56; docs/design.md section 7).

Errors (Eq. 51) in one stated frame: eps_R = R_ref^T R, omega_err = omega - eps_R^T omega_ref (S),
e = r - r_ref (N), v_err = v - R^T v_ref (S). Morse function s(eps_R) = sum_i a_i (eps_R^T e_i) x e_i with
A = diag(a1 > a2 > a3 >= 1) (Eq. 55). The rotational channel is Eq. 56; the translational channel is chosen by
``frame``: ``"inertial"`` (default: backstepping in N, F_N = -m k12 e_dot - m k22 psi_v - m kappa e,
psi_v = e_dot + k12 e), ``"literal"`` (Eq. 52-56 as printed, mixing S and N) or ``"body"``
(backstepping in S).
Options: gravity compensation (subtract the modelled gravity wrench), reference feed-forward, force and torque
limits (by norm or per axis). The wrench is u_c = [M; F] in S, moment first.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _core
from .guidance import Reference

__all__ = ["TrackingController", "morse"]

_c = _core.control


def _state(state: Any) -> tuple[Any, Any, Any, Any]:
    if isinstance(state, (tuple, list)):
        if len(state) != 4:
            raise ValueError("argument 'state' must be (R, r, omega, v)")
        return tuple(state)  # type: ignore[return-value]
    if all(hasattr(state, k) for k in ("R", "r", "omega", "v")):
        return state.R, state.r, state.omega, state.v
    raise TypeError("argument 'state' must be (R, r, omega, v) or have attributes R, r, omega, v")


def _reference(ref: Any) -> tuple[Any, Any, Any, Any, Any, Any]:
    z = np.zeros(3)
    if isinstance(ref, Reference):
        return ref.R, ref.r, ref.v, ref.a, ref.omega, ref.omega_dot
    if isinstance(ref, dict):
        try:
            return (
                ref["R"],
                ref["r"],
                ref.get("v", z),
                ref.get("a", z),
                ref.get("omega", z),
                ref.get("omega_dot", z),
            )
        except KeyError as exc:
            raise ValueError(f"argument 'reference' is missing the key {exc}") from None
    if isinstance(ref, (tuple, list)):
        if not 2 <= len(ref) <= 6:
            raise ValueError("argument 'reference' must be (R, r[, v[, a[, omega[, omega_dot]]]])")
        full = list(ref) + [z] * (6 - len(ref))
        return tuple(full)  # type: ignore[return-value]
    raise TypeError(
        "argument 'reference' must be a guidance.Reference, a dict or a tuple (R, r, v, a, omega)"
    )


def morse(eps_R: Any, a: Any = (1.2, 1.1, 1.0)) -> tuple[float, np.ndarray]:
    """(Phi, s): the Morse potential tr(A (I - eps_R)) and its gradient s(eps_R) (Eq. 55). a: 3 positive
    weights (each at most 1e300); the controller itself requires a1 > a2 > a3 >= 1."""
    return _c.morse(eps_R, a)


class TrackingController:
    """Tracking controller of Eq. 52-56 with K1 = blockdiag(k11, k12), K2 = blockdiag(k21, k22), kappa, A.

    Parameters: ``mass`` (kg), ``inertia`` (3x3, kg m^2, symmetric positive definite), ``k1 = (k11, k12)``,
    ``k2 = (k21, k22)``, ``kappa`` (all > 0), ``a = (a1, a2, a3)`` with a1 > a2 > a3 >= 1, ``frame``
    ("inertial" | "literal" | "body"), ``gravity_compensation``, ``feedforward``, ``max_force`` (N) and
    ``max_torque`` (N m) or None, ``saturation`` ("norm" | "per_axis").
    """

    def __init__(
        self,
        mass: float,
        inertia: Any,
        k1: tuple[float, float] = (0.2, 1.0),
        k2: tuple[float, float] = (1.0, 0.1),
        kappa: float = 0.001,
        a: tuple[float, float, float] = (1.2, 1.1, 1.0),
        frame: str = "inertial",
        gravity_compensation: bool = False,
        feedforward: bool = False,
        max_force: float | None = None,
        max_torque: float | None = None,
        saturation: str = "norm",
    ) -> None:
        inertia = np.asarray(inertia, dtype=float)
        if inertia.shape == (3,):
            inertia = np.diag(inertia)
        k1t, k2t, at = _pair(k1, "k1"), _pair(k2, "k2"), _triple(a, "a")
        self._ctl = _c.TrackingController(
            float(mass),
            inertia,
            k1t,
            k2t,
            float(kappa),
            at,
            frame,
            bool(gravity_compensation),
            bool(feedforward),
            None if max_force is None else float(max_force),
            None if max_torque is None else float(max_torque),
            saturation,
        )

    def wrench(self, state: Any, reference: Any, gravity_wrench: Any = None) -> np.ndarray:
        """u_c = [M; F] in S (Eq. 56), shape (..., 6); batched over leading axes of the state and reference.

        ``gravity_wrench`` ([M_g; F_g] in S) is the modelled gravity wrench, subtracted when the controller
        was built with ``gravity_compensation=True`` (and ignored otherwise)."""
        g = np.zeros(6) if gravity_wrench is None else gravity_wrench
        return self._ctl.wrench(*_state(state), *_reference(reference), g)

    def errors(self, state: Any, reference: Any) -> dict[str, Any]:
        """Tracking errors (Eq. 51, 53-55) of one state: eps_R, eps_r, eps_V, e_dot, s, s_dot, psi, e_trans,
        attitude_error (rad), position_error (m), lyapunov, lyapunov_rate_design."""
        return self._ctl.errors(*_state(state), *_reference(reference))

    def lyapunov(self, state: Any, reference: Any) -> np.ndarray:
        """The design's Lyapunov function V (see control/tracking.hpp), batched."""
        return self._ctl.lyapunov(*_state(state), *_reference(reference))


def _pair(x: Any, name: str) -> tuple[float, float]:
    try:
        a, b = x
        return float(a), float(b)
    except (TypeError, ValueError):
        raise ValueError(f"argument '{name}' must be a pair of numbers") from None


def _triple(x: Any, name: str) -> tuple[float, float, float]:
    try:
        a, b, c = x
        return float(a), float(b), float(c)
    except (TypeError, ValueError):
        raise ValueError(f"argument '{name}' must be three numbers (a1, a2, a3)") from None
