"""SO(3)/SE(3) Lie-group operations (docs/design.md section 3), compiled in C++ (tse3gnc._core.lie).

Conventions: rotation vectors Theta = angle * axis (paper Eq. 5), R = exp(Theta^) (Eq. 8); tangent vectors
and twists are ordered rotation first, xi = [Theta; rho]; ad_xi = [[Theta^, 0], [rho^, Theta^]] (Eq. 13) and
ad*_xi = ad_xi^T, the operator of the equations of motion (Eq. 11). Left and right Jacobians are defined by
exp(xi + d) = exp(J_l(xi) d) exp(xi) = exp(xi) exp(J_r(xi) d) to first order, J_r(xi) = J_l(-xi).

Every function takes one element or a batch with leading dimensions ((..., 3), (..., 3, 3), (..., 6),
(..., 4, 4)) and returns a float64 numpy array of the matching shape. A wrong shape, a non-finite value or,
for so3_log/se3_log/se3_adjoint, a matrix that is not a rotation (homogeneous transform) within 1e-6 raises
ValueError naming the argument; a non-numeric input raises TypeError.

The functions are the compiled ones themselves (no Python wrapper), so a call costs well under a microsecond.
"""

from __future__ import annotations

from ._core.lie import (
    ROTATION_TOL,
    hat,
    se3_ad,
    se3_adjoint,
    se3_coad,
    se3_exp,
    se3_hat,
    se3_left_jacobian,
    se3_left_jacobian_inv,
    se3_log,
    se3_right_jacobian,
    se3_right_jacobian_inv,
    se3_vee,
    so3_exp,
    so3_left_jacobian,
    so3_left_jacobian_inv,
    so3_log,
    so3_right_jacobian,
    so3_right_jacobian_inv,
    vee,
)

__all__ = [
    "ROTATION_TOL",
    "hat",
    "vee",
    "se3_hat",
    "se3_vee",
    "so3_exp",
    "so3_log",
    "se3_exp",
    "se3_log",
    "se3_adjoint",
    "se3_ad",
    "se3_coad",
    "so3_left_jacobian",
    "so3_right_jacobian",
    "so3_left_jacobian_inv",
    "so3_right_jacobian_inv",
    "se3_left_jacobian",
    "se3_right_jacobian",
    "se3_left_jacobian_inv",
    "se3_right_jacobian_inv",
]
