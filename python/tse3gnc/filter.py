"""Unscented Kalman filter on TSE(3) (UKF-M; paper Eq. 34-50, corrected as in DESIGN.md sections 5-6).

- ``Ukf(body, field, spin_rate, Q, R, x0, P0, measurement="pose", alpha=1e-3, method="rkmk4", substeps=1,
  gate=None, bias=None)``: ``predict(u, dt)`` (u = [M; F] in S, held over the step; returns a status string),
  ``update(z)`` (returns an ``UpdateResult`` with ``status``, ``nis``, ``residual``), properties ``t``,
  ``state`` (R, r, omega, v) and ``P`` (12, 12), ordered [Theta, rho, omega, v] as the retraction
  phi(x, xi) = (g exp(xi_g^), V + xi_V) with phi^-1 = [log(g_hat^-1 g); V - V_hat] (Eq. 35-36, the sign of
  Eq. 36 corrected). The propagation is exactly ``tse3gnc.dynamics.propagate`` over ``substeps`` equal
  steps with the same body, field, spin and method, from t = 0; the process noise is
  (g exp(eta_g^), V + eta_V), eta ~ N(0, Q), once per filter step (Eq. 21, 32). The default integrator is
  RK4 with one substep: over a 0.1 s step on a 2.8 rad/s tumble it errs by ~1e-6 rad, one LGVI step by
  ~4e-3 rad, which is above the process noise and makes the filter over-confident.
- Measurements (12,): ``"pose"`` [rotation vector of R_m; r (N); omega; v (S)] with R_m = R exp(zeta^) and
  the attitude residual log(R_pred^T R_m); ``"se3_log"`` [log_SE3(g_m); V_m] (Eq. 25-27) with
  g_m = g exp(zeta^) and the residual log(exp(xi_pred)^-1 exp(xi_m)). Both are formed on the group and do
  not wrap at pi.
- ``nees(true_state, est_state, P)``, ``chi2_quantile(p, dof)``, ``chi2_cdf(x, dof)``,
  ``chi2_interval(dof, runs, level=0.95)`` (the acceptance interval of an average over ``runs`` runs),
  ``measure(state, measurement="pose", noise=None, bias=None)`` and ``residual(z_meas, z_pred, measurement)``.

Q, R and P0 are (12, 12) symmetric positive definite or (12,) variances; invalid arguments raise ValueError
(or TypeError) naming the argument. The filter steps never raise: they report a status ('ok', 'repaired',
'gated', 'rejected', 'non_finite_input') and leave a valid state and an SPD covariance.
"""

from __future__ import annotations

from ._core.filter import Ukf, UpdateResult, chi2_cdf, chi2_interval, chi2_quantile, measure, nees, residual

__all__ = [
    "Ukf",
    "UpdateResult",
    "chi2_cdf",
    "chi2_interval",
    "chi2_quantile",
    "measure",
    "nees",
    "residual",
]
