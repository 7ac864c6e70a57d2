"""tse3gnc.filter: the UKF on TSE(3) from Python (propagation equal to tse3gnc.dynamics.propagate, argument
validation, chi-square statistics against scipy, NEES against an independent numpy computation, and a small
Monte Carlo through theta = pi). The 200-run consistency test runs in C++ (tests/cpp/test_tse3_filter.cpp)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats
from scipy.spatial.transform import Rotation

from filter_helpers import P0, RN, SPIN, Q, bennu, body, build, x0
from tse3gnc import dynamics, filter, lie


def make(**kw):
    args = dict(body=body(), field=bennu(), spin_rate=SPIN, Q=Q, R=RN, x0=x0(), P0=P0)
    args.update(kw)
    return build(filter.Ukf, **args)


@pytest.mark.parametrize("method", ["rkmk4", "lgvi"])
@pytest.mark.parametrize("substeps", [1, 5])
def test_propagation_is_dynamics_propagate(method, substeps):
    u = np.array([0.01, -0.02, 0.03, 0.5, -0.2, 0.1])
    f = make(method=method, substeps=substeps)
    for _ in range(7):
        assert f.predict(u, 0.1) == "ok"
    R0, r0, w0, v0 = x0()
    traj = dynamics.propagate(
        body(), bennu(), SPIN, R0, r0, w0, v0, 0.1, 7, method=method, wrench=u, substeps=substeps
    )
    R, r, w, v = f.state
    assert f.t == pytest.approx(0.7, abs=1e-15)
    assert traj.t[-1] == pytest.approx(f.t, abs=1e-14)
    np.testing.assert_allclose(R, traj.R[-1], rtol=0, atol=1e-13)
    np.testing.assert_allclose(r, traj.r[-1], rtol=1e-14, atol=1e-10)
    np.testing.assert_allclose(w, traj.omega[-1], rtol=0, atol=1e-13)
    np.testing.assert_allclose(v, traj.v[-1], rtol=0, atol=1e-13)


def test_defaults_and_result():
    f = make()
    assert (f.model.measurement, f.model.method, f.model.substeps, f.gate) == ("pose", "rkmk4", 1, None)
    assert f.P.shape == (12, 12)
    np.testing.assert_allclose(np.diag(f.P), P0)
    f.predict(np.zeros(6), 0.1)
    res = f.update(filter.measure(x0(), "pose"))
    assert res.status == "ok" and res["status"] == "ok"
    assert res.residual.shape == (12,) and np.isfinite(res.nis) and res.nis >= 0
    np.linalg.cholesky(f.P)


def test_gate_reports_outlier():
    f = make(gate=float(filter.chi2_quantile(1 - 1e-4, 12)))
    f.predict(np.zeros(6), 0.1)
    state_before, P_before = f.state, f.P
    z = f.measure(f.state)
    z[3] += 20 * np.sqrt(f.P[3, 3] + RN[3]) * 3
    res = f.update(z)
    assert res.status == "gated" and res.gated and res.nis > 400
    np.testing.assert_array_equal(f.P, P_before)
    np.testing.assert_array_equal(f.state[1], state_before[1])


def test_validation_names_arguments():
    with pytest.raises(ValueError, match="'Q'"):
        make(Q=np.ones(11))
    with pytest.raises(ValueError, match="'P0'"):
        make(P0=-np.ones(12))
    bad = np.eye(12)
    bad[0, 1] = bad[1, 0] = 2.0
    with pytest.raises(ValueError, match="'R'"):
        make(R=bad)
    R, r, w, v = x0()
    with pytest.raises(ValueError, match="x0"):
        make(x0=(2 * R, r, w, v))
    with pytest.raises(ValueError, match="'measurement'"):
        make(measurement="position")
    with pytest.raises(ValueError, match="'method'"):
        make(method="euler")
    with pytest.raises(ValueError, match="'substeps'"):
        make(substeps=0)
    with pytest.raises(ValueError, match="'gate'"):
        make(gate=-1.0)
    with pytest.raises(ValueError, match="'bias'"):
        make(bias=np.ones(3))
    with pytest.raises(TypeError, match="'field'"):
        make(field="bennu")
    f = make()
    with pytest.raises(ValueError, match="'z'"):
        f.update(np.zeros(6))
    with pytest.raises(ValueError, match="'z'"):
        f.update(np.full(12, np.nan))
    with pytest.raises(ValueError, match="'u'"):
        f.predict(np.zeros(3), 0.1)
    with pytest.raises(ValueError, match="'dt'"):
        f.predict(np.zeros(6), 0.0)


def test_chi2_against_scipy():
    ps = np.array([1e-8, 1e-4, 0.01, 0.025, 0.05, 0.3, 0.5, 0.7, 0.95, 0.975, 0.99, 1 - 1e-4, 1 - 1e-8])
    worst = 0.0
    for dof in [1, 2, 3, 5, 12, 30, 100, 2400, 144000]:
        q = filter.chi2_quantile(ps, dof)
        ref = stats.chi2.ppf(ps, dof)
        worst = max(worst, float(np.max(np.abs(q / ref - 1))))
        cdf = filter.chi2_cdf(ref, dof)
        np.testing.assert_allclose(cdf, stats.chi2.cdf(ref, dof), rtol=1e-9, atol=1e-300)
    print(f"chi2_quantile vs scipy: max relative difference {worst:.2e}")
    assert worst < 1e-9
    lo, hi = filter.chi2_interval(12, 200, 0.95)
    assert lo == pytest.approx(stats.chi2.ppf(0.025, 2400) / 200, rel=1e-12)
    assert hi == pytest.approx(stats.chi2.ppf(0.975, 2400) / 200, rel=1e-12)


def _lift(xh, x):
    """Independent phi^-1: [log(g_hat^-1 g); V - V_hat] with the SO(3) log from scipy and J_l^-1 in numpy."""
    Rh, rh, wh, vh = xh
    R, r, w, v = x
    th = Rotation.from_matrix(Rh.T @ R).as_rotvec()
    t = Rh.T @ (r - rh)
    a = np.linalg.norm(th)
    K = np.array([[0, -th[2], th[1]], [th[2], 0, -th[0]], [-th[1], th[0], 0]])
    Jinv = np.eye(3) - K / 2 + (1 / a**2 - (1 + np.cos(a)) / (2 * a * np.sin(a))) * K @ K
    return np.concatenate([th, Jinv @ t, w - wh, v - vh])


def test_nees_matches_independent_computation():
    rng = np.random.default_rng(3)
    xh = x0()
    A = rng.standard_normal((12, 12))
    P = A @ A.T / 12 + 0.1 * np.eye(12)
    for _ in range(5):
        xi = rng.standard_normal(12) * np.repeat([0.5, 30.0, 0.1, 0.2], 3)
        g = np.eye(4)
        g[:3, :3], g[:3, 3] = xh[0], xh[1]
        g = g @ lie.se3_exp(xi[:6])
        x = (g[:3, :3], g[:3, 3], xh[2] + xi[6:9], xh[3] + xi[9:])
        e = _lift(xh, x)
        np.testing.assert_allclose(e, xi, rtol=1e-9, atol=1e-9)
        assert filter.nees(x, xh, P) == pytest.approx(e @ np.linalg.solve(P, e), rel=1e-9)


@pytest.mark.parametrize("measurement", ["pose", "se3_log"])
def test_small_monte_carlo_through_pi(measurement):
    """20 runs of 20 s of the 2.8 rad/s Bennu tumble (the rotation vector wraps every ~2 s)."""
    rng = np.random.default_rng(7 + (measurement == "pose"))
    runs, steps, dt = 20, 200, 0.1
    sq, sr, sp = np.sqrt(Q), np.sqrt(RN), np.sqrt(P0)
    nees_sum = nis_sum = 0.0
    closest = np.inf
    for _ in range(runs):
        R0, r0, w0, v0 = x0()
        g = np.eye(4)
        g[:3, :3], g[:3, 3] = R0, r0
        e0 = sp * rng.standard_normal(12)
        g = g @ lie.se3_exp(e0[:6])
        xt = [g[:3, :3], g[:3, 3], w0 + e0[6:9], v0 + e0[9:]]
        f = make(measurement=measurement)
        for k in range(steps):
            tr = dynamics.propagate(body(), bennu(), SPIN, *xt, dt, 1, method="rkmk4", substeps=10, t0=k * dt)
            eta = sq * rng.standard_normal(12)
            g = np.eye(4)
            g[:3, :3], g[:3, 3] = tr.R[-1], tr.r[-1]
            g = g @ lie.se3_exp(eta[:6])
            xt = [g[:3, :3], g[:3, 3], tr.omega[-1] + eta[6:9], tr.v[-1] + eta[9:]]
            closest = min(closest, np.pi - np.linalg.norm(lie.so3_log(xt[0])))
            assert f.predict(np.zeros(6), dt) == "ok"
            z = filter.measure(tuple(xt), measurement, noise=sr * rng.standard_normal(12))
            res = f.update(z)
            assert res.status == "ok"
            nis_sum += res.nis
            nees_sum += f.nees(tuple(xt))
    lo, hi = filter.chi2_interval(12, runs)
    mean_nees, mean_nis = nees_sum / (runs * steps), nis_sum / (runs * steps)
    print(
        f"{measurement}: time-avg NEES {mean_nees:.3f}, NIS {mean_nis:.3f}, interval [{lo:.3f}, {hi:.3f}], "
        f"closest to pi {closest:.1e}"
    )
    assert closest < 0.05
    assert lo < mean_nees < hi
    assert lo < mean_nis < hi
