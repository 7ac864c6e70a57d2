"""Rigid-body dynamics on TSE(3) and its integrators (paper Eq. 11-14, docs/design.md sections 3-4).

State: R maps the spacecraft frame S to the inertial frame N, r is the centre of mass in N, omega and v are in
S (V = [omega; v]); I V_dot = ad*_V I V + u_g + u_c with I = blockdiag(J, m I3) (Eq. 12), ad* of Eq. 13 and
the gravity wrench u_g of ``tse3gnc.gravity.rigid_body_wrench``. The field is defined in the small-body frame
B, which spins at ``spin_rate`` about z: r_B = R_NB(t)^T r with R_NB(t) = exp(spin_rate t e_z^).

- ``RigidBody(mass, inertia)``: validated mass properties (inertia (3, 3) or principal moments (3,)).
- ``propagate(body, field, spin_rate, R0, r0, omega0, v0, dt, steps, method="lgvi", wrench=None,
  substeps=1)``: a ``Trajectory`` (t, R, r, omega, v for every output step). ``method`` is "lgvi"
  (the Lee-Leok-McClamroch Lie-group variational integrator: second order, symplectic, R in SO(3) to
  round-off, no energy drift) or "rkmk4" (Runge-Kutta-Munthe-Kaas, fourth order). ``wrench`` is the
  control [M; F] in S, held over each step.
- ``twist_rate(body, V, u)``: V_dot from Eq. 11.

Bad input raises ValueError naming the argument; a propagation that enters the field's invalid domain raises
ValueError saying at which step.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._core import dynamics as _dyn
from ._core.dynamics import RigidBody, twist_rate

__all__ = ["RigidBody", "Trajectory", "propagate", "twist_rate"]


@dataclass(frozen=True)
class Trajectory:
    """Output of ``propagate``: t (n,), R (n, 3, 3) S to N, r (n, 3) in N, omega and v (n, 3) in S."""

    t: NDArray[np.float64]
    R: NDArray[np.float64]
    r: NDArray[np.float64]
    omega: NDArray[np.float64]
    v: NDArray[np.float64]

    def __getitem__(self, key: str) -> NDArray[np.float64]:
        """Dict-style access: traj["r"] is traj.r."""
        if key not in ("t", "R", "r", "omega", "v"):
            raise KeyError(key)
        return getattr(self, key)

    def keys(self) -> tuple[str, ...]:
        return ("t", "R", "r", "omega", "v")


def _integer(value: Any, name: str, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or int(value) < minimum:
        raise ValueError(f"argument '{name}' must be an integer >= {minimum}, got {value!r}")
    return int(value)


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
) -> Trajectory:
    """Integrate Eq. 11 from (R0, r0, omega0, v0) at t0 for ``steps`` output steps of ``dt`` seconds.

    body: RigidBody; field: a gravity field (tse3gnc.gravity or tse3gnc.gravity_hifi) in B; spin_rate [rad/s]
    about z; R0 (3, 3) rotation S to N; r0 (3,) [m] in N; omega0 [rad/s] and v0 [m/s] (3,) in S; dt [s] > 0;
    method "lgvi" or "rkmk4"; wrench None, (6,) or (steps, 6) control [M; F] in S [N m, N] held over each
    output step; substeps >= 1 equal integrator steps per output step.
    """
    steps = _integer(steps, "steps", 0)
    substeps = _integer(substeps, "substeps", 1)
    if not isinstance(method, str):
        raise ValueError(f"argument 'method' must be 'lgvi' or 'rkmk4', got {method!r}")
    out = _dyn.propagate(body, field, spin_rate, R0, r0, omega0, v0, dt, steps, method, wrench, substeps, t0)
    return Trajectory(t=out["t"], R=out["R"], r=out["r"], omega=out["omega"], v=out["v"])
