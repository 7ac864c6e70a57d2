"""tse3gnc.filter.Ekf and Iekf: the Lie-group EKF and the invariant EKF from Python. Same interface and
propagation as the Ukf, the Jacobians against central differences computed here with numpy (an
independent lift/retraction), the EKF against the UKF when the problem is linear enough, argument
validation, and a small Monte Carlo NEES check (the 100-run consistency tests run in C++,
tests/cpp/test_ekf.cpp and test_iekf.cpp). The invariant EKF's Jacobians are checked against differences
through an SE_2(3) retraction built here from scipy's expm."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import expm, logm
from scipy.spatial.transform import Rotation

from filter_helpers import P0, RN, SPIN, Q, bennu, body, build, variances, x0
from tse3gnc import dynamics, filter, lie


def args(**kw):
    a = dict(body=body(), field=bennu(), spin_rate=SPIN, Q=Q, R=RN, x0=x0(), P0=P0)
    a.update(kw)
    return a


def se3_exp(xi):
    """SE(3) exponential in numpy (rotation first): R = exp(th^), t = J_l(th) rho."""
    th, rho = xi[:3], xi[3:]
    a = np.linalg.norm(th)
    R = Rotation.from_rotvec(th).as_matrix()
    K = np.array([[0, -th[2], th[1]], [th[2], 0, -th[0]], [-th[1], th[0], 0]])
    if a < 1e-8:
        Jl = np.eye(3) + K / 2
    else:
        Jl = np.eye(3) + (1 - np.cos(a)) / a**2 * K + (a - np.sin(a)) / a**3 * K @ K
    return R, Jl @ rho


def retract(x, xi):
    R, r, w, v = x
    dR, dt = se3_exp(xi[:6])
    return (R @ dR, r + R @ dt, w + xi[6:9], v + xi[9:])


def lift(xh, x):
    Rh, rh, wh, vh = xh
    R, r, w, v = x
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = Rh.T @ R, Rh.T @ (r - rh)
    return np.concatenate([lie.se3_log(T), w - wh, v - vh])


def test_same_interface_and_propagation_as_ukf():
    e = build(filter.Ekf, **args())
    u = build(filter.Ukf, **args())
    assert (e.model.measurement, e.model.method, e.model.substeps, e.gate) == (
        u.model.measurement,
        u.model.method,
        u.model.substeps,
        u.gate,
    )
    wrench = np.array([0.01, -0.02, 0.03, 0.5, -0.2, 0.1])
    for _ in range(5):
        assert e.predict(wrench, 0.1) == u.predict(wrench, 0.1) == "ok"
    for a, b in zip(e.state, u.state, strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-14, atol=1e-12)
    assert e.t == u.t
    res = e.update(filter.measure(x0(), "pose"))
    assert res.status == "ok" and res["status"] == "ok" and not res.gated
    assert res.residual.shape == (12,) and res.nis > 0
    np.linalg.cholesky(e.P)


@pytest.mark.parametrize("measurement", ["pose", "se3_log"])
def test_jacobians_against_central_differences(measurement):
    f = build(filter.Ekf, **args(measurement=measurement, bias=np.linspace(-0.1, 0.1, 12)))
    u = np.array([0.01, -0.02, 0.005, 0.3, -0.1, 0.2])
    F, H = f.jacobians(u, 0.1)
    x = tuple(np.asarray(c) for c in f.state)
    eps = np.repeat([1e-5, 1e-2, 1e-6, 1e-5], 3)
    scale = np.repeat([0.05, 20.0, 0.02, 0.1], 3)

    def prop(xx):
        tr = dynamics.propagate(body(), bennu(), SPIN, *xx, 0.1, 1, method="rkmk4", wrench=u)
        return (tr.R[-1], tr.r[-1], tr.omega[-1], tr.v[-1])

    xp = prop(x)
    z0 = f.measure(x)
    Ffd = np.empty((12, 12))
    Hfd = np.empty((12, 12))
    for i in range(12):
        d = np.zeros(12)
        d[i] = eps[i]
        Ffd[:, i] = (lift(xp, prop(retract(x, d))) - lift(xp, prop(retract(x, -d)))) / (2 * eps[i])
        zp, zm = f.measure(retract(x, d)), f.measure(retract(x, -d))
        Hfd[:, i] = (filter.residual(zp, z0, measurement) - filter.residual(zm, z0, measurement)) / (
            2 * eps[i]
        )

    def rel(A, B):
        Ds = np.diag(1 / scale) @ (A - B) @ np.diag(scale)
        return np.abs(Ds).max() / np.abs(np.diag(1 / scale) @ B @ np.diag(scale)).max()

    # F is RK4 on the variational equation; the differences see the RKMK4 map: O(h^4) apart (~1e-5).
    assert rel(F, Ffd) < 2e-5
    assert rel(H, Hfd) < 1e-8


def test_matches_ukf_when_linear():
    small = dict(P0=variances(1e-4, 0.05, 1e-5, 1e-4), Q=variances(1e-5, 0.01, 1e-5, 1e-4))
    small["R"] = variances(2e-4, 0.05, 2e-5, 2e-4)
    e = build(filter.Ekf, **args(**small))
    u = build(filter.Ukf, **args(**small))
    rng = np.random.default_rng(3)
    for _ in range(10):
        e.predict(np.zeros(6), 0.1)
        u.predict(np.zeros(6), 0.1)
        d = 1 / np.sqrt(np.diag(u.P))
        assert np.abs(d[:, None] * (e.P - u.P) * d[None, :]).max() < 1e-4
        z = filter.measure(u.state, "pose", noise=rng.normal(size=12) * np.sqrt(small["R"]))
        re, ru = e.update(z), u.update(z)
        assert re.nis == pytest.approx(ru.nis, rel=1e-4)
        np.testing.assert_allclose(lift(u.state, e.state) * np.sqrt(1 / np.diag(u.P)), 0, atol=1e-4)


@pytest.mark.parametrize("cls", [filter.Ekf, filter.Iekf])
def test_argument_validation_names_the_argument(cls):
    with pytest.raises(ValueError, match="P0"):
        build(cls, **args(P0=-P0))
    with pytest.raises(ValueError, match="measurement"):
        build(cls, **args(measurement="gps"))
    with pytest.raises(ValueError, match="substeps"):
        build(cls, **args(substeps=0))
    with pytest.raises(TypeError, match="options"):  # the UKF's spreads: not an option of this filter
        cls(filter.Tse3Model(body(), bennu(), SPIN), x0(), P0, Q, RN, filter.UkfOptions(alpha=0.5))
    with pytest.raises(TypeError, match="x0"):
        build(cls, **args(x0=np.zeros(3)))
    f = build(cls, **args(gate=30.0))
    assert f.gate == 30.0
    with pytest.raises(ValueError, match="dt"):
        f.predict(np.zeros(6), -1.0)
    with pytest.raises(ValueError, match="z"):
        f.update(np.zeros(5))
    z = filter.measure(x0(), "pose")
    z[3] += 1e4
    res = f.update(z)
    assert res.status == "gated" and res.gated and res.nis > 30


def small_monte_carlo_nees(cls, draw, seed):
    """Run-averaged NEES of 20 runs of 10 s with truth process noise = Q (the truth's initial error drawn
    through `draw`, the filter's retraction), time-averaged: inside the 95 % interval of the average of 20
    chi-square(12) values ([9.9, 14.3])."""
    rng = np.random.default_rng(seed)
    runs, steps = 20, 100
    nees = np.zeros(steps)
    Lq, Lr, Lp = (np.sqrt(c) for c in (Q, RN, P0))
    for _ in range(runs):
        xt = draw(x0(), Lp * rng.normal(size=12))
        f = build(cls, **args())
        for i in range(steps):
            tr = dynamics.propagate(body(), bennu(), SPIN, *xt, 0.1, 1, method="rkmk4", t0=f.t, substeps=4)
            xt = retract((tr.R[-1], tr.r[-1], tr.omega[-1], tr.v[-1]), Lq * rng.normal(size=12))
            assert f.predict(np.zeros(6), 0.1) == "ok"
            f.update(filter.measure(xt, "pose", noise=Lr * rng.normal(size=12)))
            nees[i] += f.nees(xt) / runs
    lo, hi = filter.chi2_interval(12, runs)
    assert lo < nees.mean() < hi


def test_small_monte_carlo_nees():
    small_monte_carlo_nees(filter.Ekf, retract, 7)


def extended(x):
    """The extended pose X = [[R, r, R v], [0, 1, 0], [0, 0, 1]] (5 x 5)."""
    R, r, _, v = x
    X = np.eye(5)
    X[:3, :3], X[:3, 3], X[:3, 4] = R, r, R @ v
    return X


def se23_retract(x, xi):
    """X exp(xi^) with scipy's expm of the 5 x 5 algebra element; omega additive."""
    A = np.zeros((5, 5))
    th = xi[:3]
    A[:3, :3] = [[0, -th[2], th[1]], [th[2], 0, -th[0]], [-th[1], th[0], 0]]
    A[:3, 3], A[:3, 4] = xi[3:6], xi[9:12]
    Y = extended(x) @ expm(A)
    R = Y[:3, :3]
    return (R, Y[:3, 3], x[2] + xi[6:9], R.T @ Y[:3, 4])


def se23_lift(xh, x):
    L = np.real(logm(np.linalg.solve(extended(xh), extended(x))))
    return np.concatenate([[L[2, 1], L[0, 2], L[1, 0]], L[:3, 3], x[2] - xh[2], L[:3, 4]])


def ekf_to_invariant(v):
    """T = I but the (nu, Theta) block -v^: xi_inv = T xi_ekf to first order."""
    T = np.eye(12)
    T[9:12, 0:3] = -np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return T


def test_iekf_interface_state_and_propagation_match_the_ekf():
    T0 = ekf_to_invariant(x0()[3])
    e = build(filter.Ekf, **args())
    i = build(filter.Iekf, **args(P0=T0 @ np.diag(P0) @ T0.T))
    assert (i.model.measurement, i.model.method, i.model.substeps, i.gate) == (
        e.model.measurement,
        e.model.method,
        e.model.substeps,
        e.gate,
    )
    wrench = np.array([0.01, -0.02, 0.03, 0.5, -0.2, 0.1])
    for _ in range(3):
        assert i.predict(wrench, 0.1) == e.predict(wrench, 0.1) == "ok"
    for a, b in zip(i.state, e.state, strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-14, atol=1e-12)
    # P is in other coordinates: T P_ekf T^T (equal to first order; P is not small here).
    T = ekf_to_invariant(e.state[3])
    d = 1 / np.sqrt(np.diag(i.P))
    assert np.abs(d[:, None] * (i.P - T @ e.P @ T.T) * d[None, :]).max() < 1e-3
    res = i.update(filter.measure(x0(), "pose"))
    assert res.status == "ok" and res.nis > 0
    np.linalg.cholesky(i.P)


@pytest.mark.parametrize("measurement", ["pose", "se3_log"])
def test_iekf_jacobians_against_central_differences(measurement):
    f = build(filter.Iekf, **args(measurement=measurement))
    u = np.array([0.01, -0.02, 0.005, 0.3, -0.1, 0.2])
    F, H = f.jacobians(u, 0.1)
    x = tuple(np.asarray(c) for c in f.state)
    eps = np.repeat([1e-5, 1e-2, 1e-6, 1e-5], 3)
    scale = np.repeat([0.05, 20.0, 0.02, 0.1], 3)

    def prop(xx):
        tr = dynamics.propagate(body(), bennu(), SPIN, *xx, 0.1, 1, method="rkmk4", wrench=u)
        return (tr.R[-1], tr.r[-1], tr.omega[-1], tr.v[-1])

    def inv_residual(z, z0):
        r = filter.residual(z, z0, measurement)
        if measurement == "pose":  # the position residual in the predicted body frame
            r[3:6] = Rotation.from_rotvec(z0[:3]).as_matrix().T @ r[3:6]
        return r

    xp = prop(x)
    z0 = f.measure(x)
    Ffd, Hfd = np.empty((12, 12)), np.empty((12, 12))
    for k in range(12):
        d = np.zeros(12)
        d[k] = eps[k]
        a, b = se23_retract(x, d), se23_retract(x, -d)
        Ffd[:, k] = (se23_lift(xp, prop(a)) - se23_lift(xp, prop(b))) / (2 * eps[k])
        Hfd[:, k] = (inv_residual(f.measure(a), z0) - inv_residual(f.measure(b), z0)) / (2 * eps[k])

    def rel(A, B):
        Ds = np.diag(1 / scale) @ (A - B) @ np.diag(scale)
        return np.abs(Ds).max() / np.abs(np.diag(1 / scale) @ B @ np.diag(scale)).max()

    assert rel(F, Ffd) < 2e-5
    assert rel(H, Hfd) < 1e-7
    if measurement == "pose":  # a left-invariant observation: the pose rows are [I 0]
        np.testing.assert_allclose(H[:6], np.eye(12)[:6], atol=1e-15)


def test_iekf_small_monte_carlo_nees_in_its_own_coordinates():
    small_monte_carlo_nees(filter.Iekf, se23_retract, 9)
