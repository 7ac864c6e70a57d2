"""
SO(3)/SE(3) Lie-group operations (docs/design.md section 3)
"""
from __future__ import annotations
import typing
__all__: list[str] = ['ROTATION_TOL', 'hat', 'se3_ad', 'se3_adjoint', 'se3_coad', 'se3_exp', 'se3_hat', 'se3_left_jacobian', 'se3_left_jacobian_inv', 'se3_log', 'se3_right_jacobian', 'se3_right_jacobian_inv', 'se3_vee', 'so3_exp', 'so3_left_jacobian', 'so3_left_jacobian_inv', 'so3_log', 'so3_right_jacobian', 'so3_right_jacobian_inv', 'vee']
def hat(w: typing.Any) -> typing.Any:
    """
    hat(w) -> (..., 3, 3)
    
    Skew-symmetric matrix w^ with w^ x = w x x, for w of shape (..., 3).
    
    Accepts one element or a batch with any leading dimensions and returns a float64 array of the
    matching shape. Raises ValueError naming the argument for a wrong shape or a non-finite value, and
    TypeError for a non-numeric input.
    """
def se3_ad(xi: typing.Any) -> typing.Any:
    """
    se3_ad(xi) -> (..., 6, 6)
    
    ad_xi = [[Theta^, 0], [rho^, Theta^]] (paper Eq. 13), the Lie bracket:
    ad_x y = vee(x^ y^ - y^ x^).
    
    Accepts one element or a batch with any leading dimensions and returns a float64 array of the
    matching shape. Raises ValueError naming the argument for a wrong shape or a non-finite value, and
    TypeError for a non-numeric input.
    """
def se3_adjoint(T: typing.Any) -> typing.Any:
    """
    se3_adjoint(T) -> (..., 6, 6)
    
    Ad_g = [[R, 0], [t^ R, R]] so that Ad_g xi = vee(g xi^ g^-1), in the
    [rotation; translation] ordering.
    
    Accepts one element or a batch with any leading dimensions and returns a float64 array of the
    matching shape. Raises ValueError naming the argument for a wrong shape or a non-finite value, and
    TypeError for a non-numeric input.
    """
def se3_coad(xi: typing.Any) -> typing.Any:
    """
    se3_coad(xi) -> (..., 6, 6)
    
    ad*_xi = ad_xi^T = [[-Theta^, -rho^], [0, -Theta^]], the operator of the
    equations of motion I V_dot = ad*_V I V + u (paper Eq. 11; Eq. 14's signs are wrong, docs/design.md section 3).
    
    Accepts one element or a batch with any leading dimensions and returns a float64 array of the
    matching shape. Raises ValueError naming the argument for a wrong shape or a non-finite value, and
    TypeError for a non-numeric input.
    """
def se3_exp(xi: typing.Any) -> typing.Any:
    """
    se3_exp(xi) -> (..., 4, 4)
    
    Homogeneous transform exp(xi^) of xi = [Theta; rho] (rotation first):
    R = exp(Theta^) (paper Eq. 8), t = J_l(Theta) rho.
    
    Accepts one element or a batch with any leading dimensions and returns a float64 array of the
    matching shape. Raises ValueError naming the argument for a wrong shape or a non-finite value, and
    TypeError for a non-numeric input.
    """
def se3_hat(xi: typing.Any) -> typing.Any:
    """
    se3_hat(xi) -> (..., 4, 4)
    
    The 4x4 matrix xi^ = [[Theta^, rho], [0, 0]] of xi = [Theta; rho]
    (rotation first).
    
    Accepts one element or a batch with any leading dimensions and returns a float64 array of the
    matching shape. Raises ValueError naming the argument for a wrong shape or a non-finite value, and
    TypeError for a non-numeric input.
    """
def se3_left_jacobian(xi: typing.Any) -> typing.Any:
    """
    se3_left_jacobian(xi) -> (..., 6, 6)
    
    J_l(xi) = sum_n ad_xi^n/(n+1)! (ad of paper Eq. 13) =
    [[J_l(Theta), 0], [Q, J_l(Theta)]], so that exp(xi + d) = exp(J_l d) exp(xi) to first order.
    
    Accepts one element or a batch with any leading dimensions and returns a float64 array of the
    matching shape. Raises ValueError naming the argument for a wrong shape or a non-finite value, and
    TypeError for a non-numeric input.
    """
def se3_left_jacobian_inv(xi: typing.Any) -> typing.Any:
    """
    se3_left_jacobian_inv(xi) -> (..., 6, 6)
    
    Inverse of se3_left_jacobian.
    
    Accepts one element or a batch with any leading dimensions and returns a float64 array of the
    matching shape. Raises ValueError naming the argument for a wrong shape or a non-finite value, and
    TypeError for a non-numeric input.
    """
def se3_log(T: typing.Any) -> typing.Any:
    """
    se3_log(T) -> (..., 6)
    
    xi = [Theta; rho] with exp(xi^) = T: Theta = log(R) (paper Eq. 5, 8, angle in
    [0, pi]) and rho = J_l(Theta)^-1 t (the paper's p = S(Theta)^-1 r, Eq. 25-27). T must be a
    homogeneous transform with R a rotation within 1e-6 and bottom row [0, 0, 0, 1].
    
    Accepts one element or a batch with any leading dimensions and returns a float64 array of the
    matching shape. Raises ValueError naming the argument for a wrong shape or a non-finite value, and
    TypeError for a non-numeric input.
    """
def se3_right_jacobian(xi: typing.Any) -> typing.Any:
    """
    se3_right_jacobian(xi) -> (..., 6, 6)
    
    J_r(xi) = J_l(-xi), so that exp(xi + d) = exp(xi) exp(J_r d)
    to first order.
    
    Accepts one element or a batch with any leading dimensions and returns a float64 array of the
    matching shape. Raises ValueError naming the argument for a wrong shape or a non-finite value, and
    TypeError for a non-numeric input.
    """
def se3_right_jacobian_inv(xi: typing.Any) -> typing.Any:
    """
    se3_right_jacobian_inv(xi) -> (..., 6, 6)
    
    Inverse of se3_right_jacobian.
    
    Accepts one element or a batch with any leading dimensions and returns a float64 array of the
    matching shape. Raises ValueError naming the argument for a wrong shape or a non-finite value, and
    TypeError for a non-numeric input.
    """
def se3_vee(X: typing.Any) -> typing.Any:
    """
    se3_vee(X) -> (..., 6)
    
    Inverse of se3_hat: xi = [Theta; rho] of X = [[Theta^, rho], [0, 0]].
    
    Accepts one element or a batch with any leading dimensions and returns a float64 array of the
    matching shape. Raises ValueError naming the argument for a wrong shape or a non-finite value, and
    TypeError for a non-numeric input.
    """
def so3_exp(theta: typing.Any) -> typing.Any:
    """
    so3_exp(theta) -> (..., 3, 3)
    
    Rotation matrix R = exp(Theta^) (paper Eq. 8) of the rotation vector
    Theta = angle * axis (Eq. 5), any angle (no wrap needed).
    
    Accepts one element or a batch with any leading dimensions and returns a float64 array of the
    matching shape. Raises ValueError naming the argument for a wrong shape or a non-finite value, and
    TypeError for a non-numeric input.
    """
def so3_left_jacobian(theta: typing.Any) -> typing.Any:
    """
    so3_left_jacobian(theta) -> (..., 3, 3)
    
    J_l = sum_n (Theta^)^n/(n+1)!, so that exp(Theta + d) =
    exp(J_l d) exp(Theta) to first order (rotation vector as in paper Eq. 5, 8).
    
    Accepts one element or a batch with any leading dimensions and returns a float64 array of the
    matching shape. Raises ValueError naming the argument for a wrong shape or a non-finite value, and
    TypeError for a non-numeric input.
    """
def so3_left_jacobian_inv(theta: typing.Any) -> typing.Any:
    """
    so3_left_jacobian_inv(theta) -> (..., 3, 3)
    
    Inverse of so3_left_jacobian (singular at angles 2 pi k, k != 0).
    
    Accepts one element or a batch with any leading dimensions and returns a float64 array of the
    matching shape. Raises ValueError naming the argument for a wrong shape or a non-finite value, and
    TypeError for a non-numeric input.
    """
def so3_log(R: typing.Any) -> typing.Any:
    """
    so3_log(R) -> (..., 3)
    
    Rotation vector Theta (paper Eq. 5) with R = exp(Theta^) (Eq. 8), angle in
    [0, pi], accurate near 0 and at pi. R must be a rotation within 1e-6 (ValueError otherwise).
    
    Accepts one element or a batch with any leading dimensions and returns a float64 array of the
    matching shape. Raises ValueError naming the argument for a wrong shape or a non-finite value, and
    TypeError for a non-numeric input.
    """
def so3_right_jacobian(theta: typing.Any) -> typing.Any:
    """
    so3_right_jacobian(theta) -> (..., 3, 3)
    
    J_r(Theta) = J_l(-Theta), so that exp(Theta + d) =
    exp(Theta) exp(J_r d) to first order.
    
    Accepts one element or a batch with any leading dimensions and returns a float64 array of the
    matching shape. Raises ValueError naming the argument for a wrong shape or a non-finite value, and
    TypeError for a non-numeric input.
    """
def so3_right_jacobian_inv(theta: typing.Any) -> typing.Any:
    """
    so3_right_jacobian_inv(theta) -> (..., 3, 3)
    
    Inverse of so3_right_jacobian.
    
    Accepts one element or a batch with any leading dimensions and returns a float64 array of the
    matching shape. Raises ValueError naming the argument for a wrong shape or a non-finite value, and
    TypeError for a non-numeric input.
    """
def vee(W: typing.Any) -> typing.Any:
    """
    vee(W) -> (..., 3)
    
    Inverse of hat: the vector w of a skew-symmetric W = w^.
    
    Accepts one element or a batch with any leading dimensions and returns a float64 array of the
    matching shape. Raises ValueError naming the argument for a wrong shape or a non-finite value, and
    TypeError for a non-numeric input.
    """
ROTATION_TOL: float = 1e-06
