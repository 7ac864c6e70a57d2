"""Filter baselines on the same TSE(3) model as the UKF (DESIGN.md section 6, "Beyond").

- ``Ekf(body, field, spin_rate, Q, R, x0, P0, measurement="pose", alpha=1e-3, method="rkmk4", substeps=1,
  gate=None, bias=None, t0=0.0)``: a Lie-group extended Kalman filter with the constructor and methods of
  ``tse3gnc.filter.Ukf`` (``alpha`` is accepted and ignored), so the two are interchangeable. Same state,
  error coordinates [Theta, rho, omega, v] of the retraction phi(x, xi) = (g exp(xi_g^), V + xi_V)
  (Eq. 35-36 corrected), propagation (the paper's Eq. 11 through ``tse3gnc.dynamics.propagate``), process
  noise on the right per filter step (Eq. 21) and measurement models (Eq. 25-29) as the UKF.
  ``predict``: P+ = F P F^T + Q with the analytic transition F (RK4 on the error dynamics along the RKMK4
  stages: -ad_V, Euler's linearization J^-1((J w)^ - w^ J), the v x w term, and the gravity wrench's
  dependence on attitude and position, gravity gradient included). ``update``: analytic H
  (blockdiag(I, R, I, I) for ``"pose"``, I for ``"se3_log"``, corrected for a bias), Joseph-form covariance.
  ``jacobians(u, dt)`` returns (F, H) at the current estimate.
- ``Iekf(...)``: the invariant EKF, same constructor and methods. Its error is the left-invariant error of
  the extended pose X = (R, r, u), u = R v (SE_2(3)), with the angular velocity Euclidean:
  [Theta, rho, d_omega, nu] with phi(x, xi) = X exp([Theta, rho, nu]); ``P``, ``nees`` and ``jacobians``
  are in these coordinates. The position residual of the pose measurement is rotated into the predicted body
  frame (a left-invariant observation: H = [I 0] on the pose rows without a bias). Where the model is not
  group affine (gravity, Euler's equation) its transition still depends on the estimate.
- ``BaselineUpdateResult``: the result of ``Ekf.update`` and ``Iekf.update`` with the fields of
  ``tse3gnc.filter.UpdateResult`` (``status``, ``nis``, ``residual``, ``gated``).

Arguments are validated in C++ (TypeError/ValueError naming the argument); the steps never raise.
"""

from __future__ import annotations

from ._core.filter import BaselineUpdateResult, Ekf, Iekf

__all__ = ["BaselineUpdateResult", "Ekf", "Iekf"]
