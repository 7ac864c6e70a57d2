"""Filters on TSE(3) (docs/design.md section 6): the UKF-M of the paper (Eq. 34-50, corrected), a Lie-group
EKF with analytic Jacobians and an invariant EKF, all three on the same model and with one constructor, in
the order of C++:

    model = Tse3Model(body, field, spin_rate, measurement="pose", method="rkmk4", substeps=1, bias=None)
    f = Ukf(model, x0, P0, Q, R, options=UkfOptions(alpha=1e-3, gate=None), t0=0.0)
    f = Ekf(model, x0, P0, Q, R, options=FilterOptions(gate=None), t0=0.0)    # Iekf likewise

``predict(u, dt)`` (u = [M; F] in S, held over the step) returns a status string; ``update(z)`` returns an
``UpdateResult`` (``status``, ``nis`` with its ``dof``, ``residual``, ``gated``). ``state`` is
(R, r, omega, v) and ``P`` (12, 12) the covariance of the error in the filter's coordinates:
[Theta, rho, omega, v] of phi(x, xi) = (g exp(xi_g^), V + xi_V) for Ukf and Ekf, [Theta, rho, d_omega, nu]
of the left-invariant SE_2(3) error for Iekf. ``Ekf.jacobians(u, dt)`` and ``Iekf.jacobians`` give (F, H).
The propagation is exactly ``tse3gnc.dynamics.propagate`` with the model's body, field, spin and method;
the process noise is applied on the right once per filter step (Eq. 21, 32).

Measurements (12,): ``"pose"`` [rotation vector of R_m; r (N); omega; v (S)] with the attitude residual
log(R_pred^T R_m); ``"se3_log"`` [log_SE3(g_m); V_m] (Eq. 25-27) with the residual
log(exp(xi_pred)^-1 exp(xi_m)); neither wraps at pi. Also ``nees``, ``chi2_quantile``, ``chi2_cdf``,
``chi2_interval`` (the acceptance interval of an average over ``runs`` runs), ``measure`` and ``residual``.

Q, R and P0 are (12, 12) symmetric positive definite or (12,) variances; invalid arguments raise ValueError
or TypeError naming the argument. The filter steps never raise: they report a status ('ok', 'repaired',
'gated', 'rejected', 'non_finite_input') and leave a valid state and an SPD covariance.
"""

from __future__ import annotations

from ._core.filter import (
    Ekf,
    FilterOptions,
    Iekf,
    Tse3Model,
    Ukf,
    UkfOptions,
    UpdateResult,
    chi2_cdf,
    chi2_interval,
    chi2_quantile,
    measure,
    nees,
    residual,
)

__all__ = [
    "Ekf",
    "FilterOptions",
    "Iekf",
    "Tse3Model",
    "Ukf",
    "UkfOptions",
    "UpdateResult",
    "chi2_cdf",
    "chi2_interval",
    "chi2_quantile",
    "measure",
    "nees",
    "residual",
]
