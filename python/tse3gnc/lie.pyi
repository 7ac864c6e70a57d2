"""Type stub of tse3gnc.lie (SO(3)/SE(3), docs/design.md section 3).

Shapes in the comments; '...' is any batch."""

import numpy as np
from numpy.typing import ArrayLike, NDArray

ROTATION_TOL: float

def hat(w: ArrayLike) -> NDArray[np.float64]: ...  # (..., 3) -> (..., 3, 3)
def vee(W: ArrayLike) -> NDArray[np.float64]: ...  # (..., 3, 3) -> (..., 3)
def se3_hat(xi: ArrayLike) -> NDArray[np.float64]: ...  # (..., 6) -> (..., 4, 4)
def se3_vee(X: ArrayLike) -> NDArray[np.float64]: ...  # (..., 4, 4) -> (..., 6)
def so3_exp(theta: ArrayLike) -> NDArray[np.float64]: ...  # (..., 3) -> (..., 3, 3), Eq. 5, 8
def so3_log(R: ArrayLike) -> NDArray[np.float64]: ...  # (..., 3, 3) -> (..., 3), angle in [0, pi]
def se3_exp(xi: ArrayLike) -> NDArray[np.float64]: ...  # (..., 6) -> (..., 4, 4)
def se3_log(T: ArrayLike) -> NDArray[np.float64]: ...  # (..., 4, 4) -> (..., 6)
def se3_adjoint(T: ArrayLike) -> NDArray[np.float64]: ...  # (..., 4, 4) -> (..., 6, 6)
def se3_ad(xi: ArrayLike) -> NDArray[np.float64]: ...  # (..., 6) -> (..., 6, 6), Eq. 13
def se3_coad(xi: ArrayLike) -> NDArray[np.float64]: ...  # (..., 6) -> (..., 6, 6), ad^T, Eq. 11
def so3_left_jacobian(theta: ArrayLike) -> NDArray[np.float64]: ...  # (..., 3) -> (..., 3, 3)
def so3_right_jacobian(theta: ArrayLike) -> NDArray[np.float64]: ...  # (..., 3) -> (..., 3, 3)
def so3_left_jacobian_inv(theta: ArrayLike) -> NDArray[np.float64]: ...  # (..., 3) -> (..., 3, 3)
def so3_right_jacobian_inv(theta: ArrayLike) -> NDArray[np.float64]: ...  # (..., 3) -> (..., 3, 3)
def se3_left_jacobian(xi: ArrayLike) -> NDArray[np.float64]: ...  # (..., 6) -> (..., 6, 6)
def se3_right_jacobian(xi: ArrayLike) -> NDArray[np.float64]: ...  # (..., 6) -> (..., 6, 6)
def se3_left_jacobian_inv(xi: ArrayLike) -> NDArray[np.float64]: ...  # (..., 6) -> (..., 6, 6)
def se3_right_jacobian_inv(xi: ArrayLike) -> NDArray[np.float64]: ...  # (..., 6) -> (..., 6, 6)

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
